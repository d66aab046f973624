// The axis mapping: the simulated room's mapping reproduces the emulator's Cortex stage
// bit for bit; a Y-up MoCap room (Motive's default) maps known poses right; bad axis
// lists are rejected naming the entry.
#include "bridge/hexgs/axis_mapping.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "bridge/groundstation/cortex.h"
#include "bridge/wire/constants.h"
#include "test/bridge/groundstation/test_truth.h"

namespace hexsim::hexgs {
namespace {

using ::testing::HasSubstr;

TEST(AxisMappingTest, SimulatedRoomMappingEqualsTheCortexStageBitForBit) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  const AxisMapping mapping;  // world and body "+x -y -z"
  for (int i = 0; i < 500; ++i) {
    const sim::TruthState truth = groundstation::testing::TruthFromNed(
        i * 0.005, {u(rng), u(rng), u(rng)}, u(rng), u(rng), 2.5 * u(rng));
    MocapPose pose;
    pose.t_source_s = truth.t_s;
    pose.p_mocap_m = truth.p_world_m;
    pose.q_mocap_body = truth.q_world_flu;
    const groundstation::CortexSample want = groundstation::ToNed(truth);
    const groundstation::CortexSample got = mapping.ToCortex(pose, truth.t_s);
    ASSERT_EQ(got.p_ned_m, want.p_ned_m);
    ASSERT_EQ(got.euler_rad, want.euler_rad);
  }
  // Level at rest, exactly: signed zeros included.
  MocapPose level;
  const groundstation::CortexSample got = mapping.ToCortex(level, 0.0);
  sim::TruthState truth;
  const groundstation::CortexSample want = groundstation::ToNed(truth);
  EXPECT_EQ(std::signbit(got.euler_rad[0]), std::signbit(want.euler_rad[0]));
  EXPECT_EQ(std::signbit(got.p_ned_m[1]), std::signbit(want.p_ned_m[1]));
}

TEST(AxisMappingTest, YUpRoomMapsKnownPoses) {
  // GIVEN a Y-up MoCap room: x north, y up, z east; rigid body x forward, y up, z right
  AxisMappingParams params;
  params.world_north_east_down = {"+x", "+z", "-y"};
  params.body_forward_right_down = {"+x", "+z", "-y"};
  params.ned_origin_m = {0.5, 0.0, 0.0};
  const AxisMapping mapping(params);
  // WHEN the body is 1.2 m up, 2 m east, 1.5 m north, turned 90 deg about MoCap up (y)
  MocapPose pose;
  pose.p_mocap_m = {1.5, 1.2, 2.0};
  pose.q_mocap_body = Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()));
  const groundstation::CortexSample s = mapping.ToCortex(pose, 3.0);
  // THEN NED is (1.0, 2.0, -1.2) and the heading is -90 deg (a left turn seen from above:
  // rotating +x toward -z, i.e. from north toward west)
  EXPECT_NEAR(s.p_ned_m.x(), 1.0, 1e-12);
  EXPECT_NEAR(s.p_ned_m.y(), 2.0, 1e-12);
  EXPECT_NEAR(s.p_ned_m.z(), -1.2, 1e-12);
  EXPECT_NEAR(s.euler_rad[0], 0.0, 1e-12);
  EXPECT_NEAR(s.euler_rad[1], 0.0, 1e-12);
  EXPECT_NEAR(s.euler_rad[2], -kPi / 2, 1e-12);
  EXPECT_EQ(s.t_s, 3.0);
  EXPECT_TRUE(mapping.MocapFromNed(s.p_ned_m).isApprox(pose.p_mocap_m, 1e-12));
}

TEST(AxisMappingTest, RejectsBadAxesNamingTheEntry) {
  const auto error_of = [](std::array<std::string, 3> world, std::array<std::string, 3> body) {
    AxisMappingParams p;
    p.world_north_east_down = world;
    p.body_forward_right_down = body;
    try {
      AxisMapping m(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error_of({"+x", "y", "-z"}, {"+x", "-y", "-z"}), HasSubstr("world_north_east_down[1] = 'y'"));
  EXPECT_THAT(error_of({"+x", "-x", "-z"}, {"+x", "-y", "-z"}), HasSubstr("used twice"));
  EXPECT_THAT(error_of({"+x", "+y", "-z"}, {"+x", "-y", "-z"}), HasSubstr("left-handed"));
  EXPECT_THAT(error_of({"+x", "-y", "-z"}, {"+w", "-y", "-z"}), HasSubstr("body_forward_right_down[0]"));
}

}  // namespace
}  // namespace hexsim::hexgs
