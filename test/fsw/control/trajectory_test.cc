// Tests of fsw/control/trajectory.cc: heading wrap, EndOf, and the sequence's timing
// and join checks.
#include "bridge/wire/constants.h"
#include "fsw/control/trajectory.h"

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fsw/control/trajectories.h"

namespace hexsim::fsw {
namespace {

TEST(TrajectoryTest, WrapHeadingMapsToHalfOpenInterval) {
  EXPECT_NEAR(WrapHeading(0.5), 0.5, 1e-15);
  EXPECT_NEAR(WrapHeading(kPi), -kPi, 1e-15);
  EXPECT_NEAR(WrapHeading(-kPi), -kPi, 1e-15);
  EXPECT_NEAR(WrapHeading(3 * kPi + 0.25), -kPi + 0.25, 1e-12);
  EXPECT_NEAR(WrapHeading(-7.0), -7.0 + 2 * kPi, 1e-12);
}

std::unique_ptr<Trajectory> Hover(const Eigen::Vector3d& p, double psi, double duration) {
  return std::make_unique<HoverTrajectory>(TrajectoryStart{p, psi}, HoverParams{duration});
}

TEST(SequenceTest, PlaysPartsInTurn) {
  const Eigen::Vector3d a(1, 2, -1);
  TakeoffParams takeoff;
  takeoff.height_m = 1.0;
  std::vector<std::unique_ptr<Trajectory>> parts;
  parts.push_back(Hover(a, 0.3, 2.0));
  parts.push_back(std::make_unique<TakeoffTrajectory>(TrajectoryStart{a, 0.3}, takeoff));
  const double climb_s = parts.back()->duration_s();
  parts.push_back(Hover(a - Eigen::Vector3d(0, 0, 1), 0.3, 3.0));
  const SequenceTrajectory seq(std::move(parts));
  EXPECT_EQ(seq.size(), 3u);
  EXPECT_NEAR(seq.duration_s(), 5.0 + climb_s, 1e-12);
  EXPECT_EQ(seq.PartAt(-1.0), 0u);
  EXPECT_EQ(seq.PartAt(1.9), 0u);
  EXPECT_EQ(seq.PartAt(2.0), 1u);
  EXPECT_EQ(seq.PartAt(2.0 + climb_s + 0.1), 2u);
  EXPECT_EQ(seq.PartAt(100.0), 2u);
  EXPECT_DOUBLE_EQ(seq.part_start_s(1), 2.0);
  // In the middle of the climb the sequence equals the takeoff at its own time.
  const TrajectorySample mid = seq.At(2.0 + 0.5 * climb_s);
  EXPECT_NEAR(mid.p_ned_m.z(), -1.5, 1e-12);
  EXPECT_LT(mid.v_ned_m_s.z(), 0.0);
  // After the end it holds the last point.
  EXPECT_NEAR(seq.At(1e3).p_ned_m.z(), -2.0, 1e-12);
  const TrajectoryStart end = EndOf(seq);
  EXPECT_TRUE(end.p_ned_m.isApprox(Eigen::Vector3d(1, 2, -2), 1e-12));
  EXPECT_DOUBLE_EQ(end.psi_rad, 0.3);
}

// Returns the message SequenceTrajectory throws for the parts, or "".
std::string SequenceError(std::vector<std::unique_ptr<Trajectory>> parts) {
  try {
    SequenceTrajectory seq(std::move(parts));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SequenceTest, RejectsDiscontinuousJoins) {
  std::vector<std::unique_ptr<Trajectory>> jump;
  jump.push_back(Hover(Eigen::Vector3d::Zero(), 0.0, 1.0));
  jump.push_back(Hover(Eigen::Vector3d(0, 0, -0.1), 0.0, 1.0));
  EXPECT_NE(SequenceError(std::move(jump)).find("join 0 -> 1: position"), std::string::npos);

  std::vector<std::unique_ptr<Trajectory>> turn;
  turn.push_back(Hover(Eigen::Vector3d::Zero(), 0.0, 1.0));
  turn.push_back(Hover(Eigen::Vector3d::Zero(), 0.0, 1.0));
  turn.push_back(Hover(Eigen::Vector3d::Zero(), 0.5, 1.0));
  EXPECT_NE(SequenceError(std::move(turn)).find("join 1 -> 2: heading"), std::string::npos);

  // A heading of +pi joins -pi: the same direction.
  std::vector<std::unique_ptr<Trajectory>> wrap;
  wrap.push_back(Hover(Eigen::Vector3d::Zero(), kPi - 1e-9, 1.0));
  wrap.push_back(Hover(Eigen::Vector3d::Zero(), -kPi + 1e-9, 1.0));
  EXPECT_EQ(SequenceError(std::move(wrap)), "");

  EXPECT_NE(SequenceError({}).find("no parts"), std::string::npos);
}

}  // namespace
}  // namespace hexsim::fsw
