// Tests sim/frames.h: the conversions between MuJoCo's frames (world, body FLU) and
// the report's (NED, body FRD), by their properties and against the MuJoCo model.
#include "sim/frames.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <random>

#include "sim/model_params.h"
#include "sim/world.h"
#include "test/sim/mujoco_warning_guard.h"

namespace hexsim::sim {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 9.81;

Vec3 RandomVector(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  return Vec3(u(rng), u(rng), u(rng));
}

Mat3 RandomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

// ZYX Euler angles (phi, theta, psi) of R_ned_frd = Rz(psi) Ry(theta) Rx(phi).
Vec3 EulerZyx(const Mat3& R) {
  return Vec3(std::atan2(R(2, 1), R(2, 2)), std::asin(-R(2, 0)), std::atan2(R(1, 0), R(0, 0)));
}

TEST(FramesTest, VectorConversionsRoundTripExactly) {
  // GIVEN seeded random vectors
  std::mt19937_64 rng(11);
  for (int k = 0; k < 1000; ++k) {
    const Vec3 v = RandomVector(rng);
    // THEN there and back is the identity, bit for bit, and the map keeps x
    EXPECT_EQ(WorldFromNed(NedFromWorld(v)), v);
    EXPECT_EQ(NedFromWorld(WorldFromNed(v)), v);
    EXPECT_EQ(FluFromFrd(FrdFromFlu(v)), v);
    EXPECT_EQ(FrdFromFlu(FluFromFrd(v)), v);
    EXPECT_EQ(NedFromWorld(v), Vec3(v.x(), -v.y(), -v.z()));
    EXPECT_EQ(FrdFromFlu(v), Vec3(v.x(), -v.y(), -v.z()));
  }
}

TEST(FramesTest, RotationConversionsRoundTripAndStayRotations) {
  // GIVEN seeded random attitudes R_world_flu
  std::mt19937_64 rng(12);
  for (int k = 0; k < 1000; ++k) {
    const Mat3 R_world_flu = RandomRotation(rng);
    const Mat3 R_ned_frd = NedFrdFromWorldFlu(R_world_flu);
    // THEN the result is a rotation, and converting back gives the input exactly
    EXPECT_TRUE((R_ned_frd * R_ned_frd.transpose()).isIdentity(1e-12)) << k;
    EXPECT_NEAR(R_ned_frd.determinant(), 1.0, 1e-12) << k;
    EXPECT_EQ(WorldFluFromNedFrd(R_ned_frd), R_world_flu) << k;
  }
}

TEST(FramesTest, RotatedVectorsAgreeInBothFrames) {
  // GIVEN a random attitude and a random body vector, a world angular velocity pair
  std::mt19937_64 rng(13);
  for (int k = 0; k < 1000; ++k) {
    const Mat3 R_world_flu = RandomRotation(rng);
    const Vec3 x_flu = RandomVector(rng);
    // THEN rotating then converting equals converting then rotating
    EXPECT_TRUE(NedFromWorld(R_world_flu * x_flu).isApprox(NedFrdFromWorldFlu(R_world_flu) * FrdFromFlu(x_flu), 1e-12));
    // AND cross products map alike (T is a proper rotation, so axial vectors such as
    // angular velocities convert as polar ones do)
    const Vec3 a = RandomVector(rng), b = RandomVector(rng);
    EXPECT_TRUE(NedFromWorld(a.cross(b)).isApprox(NedFromWorld(a).cross(NedFromWorld(b)), 1e-12));
    EXPECT_TRUE(FrdFromFlu(a.cross(b)).isApprox(FrdFromFlu(a).cross(FrdFromFlu(b)), 1e-12));
  }
}

TEST(FramesTest, YawAboutUpIsMinusHeadingAboutDown) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int k = 0; k < 200; ++k) {
    // GIVEN a level body with heading psi in NED
    const double psi = angle(rng);
    const Mat3 R_ned_frd = Eigen::AngleAxisd(psi, Vec3::UnitZ()).toRotationMatrix();
    // THEN in the world it is yawed by WorldYawFromNedYaw(psi) = -psi about z (up)
    const Mat3 R_world_flu = Eigen::AngleAxisd(WorldYawFromNedYaw(psi), Vec3::UnitZ()).toRotationMatrix();
    EXPECT_TRUE(WorldFluFromNedFrd(R_ned_frd).isApprox(R_world_flu, 1e-12)) << psi;
    EXPECT_EQ(NedYawFromWorldYaw(WorldYawFromNedYaw(psi)), psi);
  }
}

// The HexaKopter in the room model, placed in known states through MuJoCo.
class FramesModelTest : public ::testing::Test {
 protected:
  void SetUp() override { world_ = World::Load(DefaultRoomModelPath()); }
  testing::MujocoWarningGuard guard_;
  std::unique_ptr<World> world_;
};

TEST_F(FramesModelTest, YawedLeftInMujocoIsNegativeHeadingInNed) {
  // GIVEN the vehicle yawed +90 deg about MuJoCo's z (up): its nose points west
  world_->SetState(Vec3(1.0, 2.0, 1.5), Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, Vec3::UnitZ())), Vec3::Zero(),
                   Vec3::Zero());
  const TruthState truth = world_->Truth();
  const Mat3 R_ned_frd = NedFrdFromWorldFlu(truth.q_world_flu.toRotationMatrix());
  // THEN its heading is psi = -90 deg, its nose points along -east, level
  const Vec3 euler = EulerZyx(R_ned_frd);
  EXPECT_NEAR(euler[2], -kPi / 2, 1e-9);
  EXPECT_NEAR(euler[0], 0.0, 1e-9);
  EXPECT_NEAR(euler[1], 0.0, 1e-9);
  EXPECT_TRUE((R_ned_frd * Vec3::UnitX()).isApprox(Vec3(0.0, -1.0, 0.0), 1e-9));
  // AND its position is north 1, east -2 (2 m west), down -1.5 (1.5 m up)
  EXPECT_TRUE(NedFromWorld(truth.p_world_m).isApprox(Vec3(1.0, -2.0, -1.5), 1e-12));
  // AND NED and FRD put the vehicle where MuJoCo does
  EXPECT_EQ(WorldFromNed(NedFromWorld(truth.p_world_m)), truth.p_world_m);
}

TEST_F(FramesModelTest, RollRightAndNoseUpArePositiveEulerAngles) {
  // GIVEN the vehicle rolled +0.3 rad about FLU x (left side up, so right side down)
  world_->SetState(Vec3(0.0, 0.0, 1.5), Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Vec3::UnitX())), Vec3::Zero(),
                   Vec3::Zero());
  Vec3 euler = EulerZyx(NedFrdFromWorldFlu(world_->Truth().q_world_flu.toRotationMatrix()));
  // THEN phi = +0.3
  EXPECT_TRUE(euler.isApprox(Vec3(0.3, 0.0, 0.0), 1e-9)) << euler.transpose();
  // GIVEN the vehicle pitched -0.2 rad about FLU y (left): nose up
  world_->SetState(Vec3(0.0, 0.0, 1.5), Eigen::Quaterniond(Eigen::AngleAxisd(-0.2, Vec3::UnitY())), Vec3::Zero(),
                   Vec3::Zero());
  euler = EulerZyx(NedFrdFromWorldFlu(world_->Truth().q_world_flu.toRotationMatrix()));
  // THEN theta = +0.2
  EXPECT_TRUE(euler.isApprox(Vec3(0.0, 0.2, 0.0), 1e-9)) << euler.transpose();
}

TEST_F(FramesModelTest, VelocitiesAndRatesConvertAsMujocoMovesTheBody) {
  // GIVEN the vehicle yawed +90 deg (nose west), motors off, moving 1 m/s west and
  // 0.5 m/s up, turning left at 0.8 rad/s about its z (up)
  const double yaw_rate_flu = 0.8;
  world_->SetState(Vec3(0.0, 0.0, 1.5), Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, Vec3::UnitZ())),
                   Vec3(0.0, 1.0, 0.5), Vec3(0.0, 0.0, yaw_rate_flu));
  const TruthState before = world_->Truth();
  // THEN the NED velocity has v_e = -1 (westward) and v_d = -0.5 (upward)
  EXPECT_TRUE(NedFromWorld(before.v_world_m_s).isApprox(Vec3(0.0, -1.0, -0.5), 1e-9));
  // AND in body FRD the vehicle moves forward (u = +1) and up (w = -0.5)
  EXPECT_TRUE(FrdFromFlu(before.v_flu_m_s).isApprox(Vec3(1.0, 0.0, -0.5), 1e-9));
  // AND its yaw rate is r = -0.8 (a left turn seen from above)
  const Vec3 w_frd = FrdFromFlu(before.w_flu_rad_s);
  EXPECT_NEAR(w_frd.z(), -yaw_rate_flu, 1e-12);

  // WHEN MuJoCo integrates 50 ms
  world_->StepTo(0.05);
  const TruthState after = world_->Truth();
  // THEN the NED heading changed by r dt, and the position by the NED velocity (the
  // vehicle falls freely; gravity pulls down, +d)
  const double psi_before = EulerZyx(NedFrdFromWorldFlu(before.q_world_flu.toRotationMatrix()))[2];
  const double psi_after = EulerZyx(NedFrdFromWorldFlu(after.q_world_flu.toRotationMatrix()))[2];
  const double dt = after.t_s - before.t_s;
  EXPECT_NEAR(psi_after - psi_before, w_frd.z() * dt, 1e-6);
  const Vec3 dp_ned = NedFromWorld(after.p_world_m) - NedFromWorld(before.p_world_m);
  EXPECT_NEAR(dp_ned.y(), -1.0 * dt, 1e-3);
  EXPECT_NEAR(dp_ned.z(), -0.5 * dt + 0.5 * kG * dt * dt, 1e-3);
}

TEST_F(FramesModelTest, SpecificForceAtRestPointsUpInFluAndDownNegativeInFrd) {
  // GIVEN the vehicle resting on its landing gear, yawed 30 deg
  world_->ResetOnFloor(0.0, 0.0, 0.5);
  const TruthState truth = world_->Truth();
  ASSERT_TRUE(truth.on_ground);
  // THEN the accelerometer's specific force is +g along FLU z, i.e. -g along FRD z
  // (the report's accelerometer at rest)
  const Vec3 f_frd = FrdFromFlu(truth.f_imu_flu_m_s2);
  EXPECT_NEAR(f_frd.z(), -kG, 0.05);
  EXPECT_NEAR(f_frd.head<2>().norm(), 0.0, 0.05);
}

}  // namespace
}  // namespace hexsim::sim
