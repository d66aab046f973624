// Tests sim/world.cc: the MuJoCo HexaKopter in the room against the report's model.
#include "bridge/wire/check.h"
#include "bridge/wire/constants.h"
#include "sim/world.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "bridge/wire/check.h"
#include "sim/frames.h"
#include "test/scratch_dir.h"
#include "test/sim/mujoco_warning_guard.h"

namespace hexsim::sim {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

constexpr double kG = 9.81;

// ZYX Euler angles (phi, theta, psi) of R_ned_frd.
Vec3 Euler(const Mat3& R) {
  return Vec3(std::atan2(R(2, 1), R(2, 2)), -std::asin(std::clamp(R(2, 0), -1.0, 1.0)), std::atan2(R(1, 0), R(0, 0)));
}

Mat3 RNedFrd(const Eigen::Quaterniond& q_world_flu) {
  return NedFrdFromWorldFlu(q_world_flu.toRotationMatrix());
}

// eq. (13): Euler-angle rates from body rates (FRD).
Vec3 EulerRates(const Vec3& e, const Vec3& pqr) {
  const double sp = std::sin(e.x()), cp = std::cos(e.x()), tt = std::tan(e.y()), ct = std::cos(e.y());
  Mat3 W;
  W << 1, sp * tt, cp * tt, 0, cp, -sp, 0, sp / ct, cp / ct;
  return W * pqr;
}

// eq. (16): motor setpoints from base and roll/pitch/yaw deltas.
RotorArray Mix(double base, double d_phi, double d_theta, double d_psi) {
  return {base + d_theta - d_psi,         base - d_phi + d_theta + d_psi, base - d_phi - d_theta - d_psi,
          base - d_theta + d_psi,         base + d_phi - d_theta - d_psi, base + d_phi + d_theta + d_psi};
}

double Sum(const RotorArray& a) {
  double s = 0.0;
  for (double v : a) s += v;
  return s;
}

// CoM acceleration (world) from MuJoCo's qacc of the vehicle's free joint.
Vec3 ComAccelWorld(const World& w) {
  const mjModel* m = w.model();
  const mjData* d = w.data();
  const VehicleGeometry g = ReadVehicleGeometry(m, "room");
  const Mat3 R = w.Truth().q_world_flu.toRotationMatrix();
  const Vec3 r = R * g.com_body_m;
  const Vec3 om = R * Vec3(d->qvel + g.dof_adr + 3);
  const Vec3 al = R * Vec3(d->qacc + g.dof_adr + 3);
  return Vec3(d->qacc + g.dof_adr) + al.cross(r) + om.cross(om.cross(r));
}

// Body angular acceleration (FLU) from qacc.
Vec3 AngularAccelBody(const World& w) {
  const VehicleGeometry g = ReadVehicleGeometry(w.model(), "room");
  return Vec3(w.data()->qacc + g.dof_adr + 3);
}

// The vehicle's inertia about the CoM in body FLU.
Mat3 InertiaBody(const World& w) {
  const mjModel* m = w.model();
  const int b = mj_name2id(m, mjOBJ_BODY, kVehicleBodyName);
  const mjtNum* q = m->body_iquat + 4 * b;
  const Mat3 R = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
  return R * Vec3(m->body_inertia + 3 * b).asDiagonal() * R.transpose();
}

double OmegaHover(const World& w) { return std::sqrt(w.params().mass_kg * kG / (6.0 * w.params().k_F)); }

class WorldTest : public ::testing::Test {
 protected:
  void SetUp() override { world_ = World::Load(DefaultRoomModelPath()); }
  testing::MujocoWarningGuard guard_;
  std::unique_ptr<World> world_;
};

TEST_F(WorldTest, HoverAtOmegaHHoldsAltitudeFor10s) {
  // GIVEN the vehicle in free air with all six motors at omega_h, WHEN flown for 10 s,
  // THEN the altitude changes by less than 1 cm.
  world_->Reset(Vec3(0.5, -0.5, 1.5), 0.3, OmegaHover(*world_));
  const double z0 = world_->Truth().p_world_m.z();
  double worst = 0.0;
  for (int k = 1; k <= 100; ++k) {
    world_->StepTo(0.1 * k);
    worst = std::max(worst, std::abs(world_->Truth().p_world_m.z() - z0));
  }
  EXPECT_LT(worst, 0.01);
  EXPECT_NEAR(world_->time_s(), 10.0, 1e-12);
  EXPECT_FALSE(world_->Truth().on_ground);
}

TEST_F(WorldTest, RotorDragSpecificForceInSteadyForwardFlight) {
  // GIVEN a trimmed steady forward flight at 2 m/s (pitch, thrust and roll/pitch/yaw motor
  // deltas solved so that every acceleration vanishes), WHEN flown for 1 s,
  // THEN the body-x specific force is -lambda_1 (sum omega) u / m within 1% (eq. (22)).
  const double speed = 2.0;
  const Vec3 p0(-1.5, 0.0, 1.5);
  world_->Reset(p0, 0.0, OmegaHover(*world_));
  auto apply = [&](const Eigen::Matrix<double, 5, 1>& x) {
    world_->SetMotorSpeeds(Mix(x[1], x[2], x[3], x[4]));
    world_->SetState(p0, Eigen::Quaterniond(Eigen::AngleAxisd(x[0], Vec3::UnitY())), Vec3(speed, 0, 0), Vec3::Zero());
    const Vec3 a = ComAccelWorld(*world_);
    const Vec3 al = AngularAccelBody(*world_);
    Eigen::Matrix<double, 5, 1> r;
    r << a.x(), a.z(), al.x(), al.y(), al.z();
    return r;
  };
  Eigen::Matrix<double, 5, 1> x;
  x << 0.0, OmegaHover(*world_), 0.0, 0.0, 0.0;
  for (int iter = 0; iter < 8; ++iter) {
    const Eigen::Matrix<double, 5, 1> r = apply(x);
    Eigen::Matrix<double, 5, 5> J;
    for (int j = 0; j < 5; ++j) {
      Eigen::Matrix<double, 5, 1> xp = x;
      const double h = j == 0 ? 1e-7 : 1e-5;
      xp[j] += h;
      J.col(j) = (apply(xp) - r) / h;
    }
    x -= J.fullPivLu().solve(r);
  }
  const Eigen::Matrix<double, 5, 1> residual = apply(x);
  ASSERT_LT(residual.norm(), 1e-9) << residual.transpose();
  ASSERT_GT(x[0], 0.0);  // nose down into the drag

  const double m = world_->params().mass_kg;
  const double u0 = world_->Truth().v_flu_m_s.x();
  for (int k = 0; k < 1000; ++k) {
    const TruthState t = world_->Truth();
    const double expected = -world_->params().lambda_1 * Sum(t.omega) * t.v_flu_m_s.x() / m;
    ASSERT_NEAR(t.f_imu_flu_m_s2.x(), expected, 0.01 * std::abs(expected)) << "t=" << t.t_s;
    world_->Step();
  }
  // Steady: the body speed stayed put.
  EXPECT_NEAR(world_->Truth().v_flu_m_s.x(), u0, 0.01 * u0);
}

TEST_F(WorldTest, YawFollowsEq12ThirdRow) {
  // GIVEN hover, WHEN the eps = +1 rotors (1, 3, 5) run faster than the eps = -1 rotors,
  // THEN r (FRD) goes negative as -k_M sum(eps w^2) predicts (counter-clockwise seen from
  // above), with the initial rate of change I^-1 N of eq. (12); and the other way round.
  for (const double sign : {+1.0, -1.0}) {
    const double wh = OmegaHover(*world_);
    world_->Reset(Vec3(0, 0, 1.5), 0.0, wh);
    const RotorArray omega = Mix(wh, 0.0, 0.0, 0.0);
    RotorArray unbalanced = omega;
    for (int i = 0; i < kNumRotors; ++i) unbalanced[i] += sign * world_->params().epsilon[i] * 10.0;
    world_->SetMotorSpeeds(unbalanced);
    double n_frd = 0.0;
    for (int i = 0; i < kNumRotors; ++i) n_frd -= world_->params().k_M * world_->params().epsilon[i] * unbalanced[i] * unbalanced[i];
    EXPECT_EQ(n_frd < 0.0, sign > 0.0);
    const Vec3 alpha_frd = FrdFromFlu(InertiaBody(*world_).inverse() * FluFromFrd(Vec3(0, 0, n_frd)));
    EXPECT_NEAR(FrdFromFlu(AngularAccelBody(*world_)).z(), alpha_frd.z(), 1e-6 * std::abs(alpha_frd.z()));
    world_->StepTo(1.0);
    const TruthState t = world_->Truth();
    const double r_frd = -t.w_flu_rad_s.z();
    EXPECT_LT(sign * r_frd, -0.05) << sign;
    const double psi = Euler(RNedFrd(t.q_world_flu)).z();
    EXPECT_LT(sign * psi, -0.02) << sign;
  }
}

TEST_F(WorldTest, MotorStepReaches63PercentInOneOverKm) {
  const double wh = OmegaHover(*world_);
  world_->Reset(Vec3(0, 0, 2.0), 0.0, wh);
  RotorArray target;
  target.fill(180.0);
  world_->SetMotorSetpoints(target);
  world_->StepTo(1.0 / world_->params().k_m_per_s);
  const TruthState t = world_->Truth();
  for (int i = 0; i < kNumRotors; ++i) {
    const double fraction = (t.omega[i] - wh) / (180.0 - wh);
    EXPECT_NEAR(fraction, 1.0 - std::exp(-1.0), 0.02 * (1.0 - std::exp(-1.0))) << i;
    EXPECT_DOUBLE_EQ(t.omega_des[i], 180.0);
  }
}

TEST_F(WorldTest, AccelerationsMatchEq11AndEulerRatesMatchEq13) {
  // GIVEN an open-loop 5 s motor-setpoint sequence from hover, WHEN simulated,
  // THEN at every step MuJoCo's CoM acceleration, in FRD, equals eq. (11) evaluated on
  // MuJoCo's own state and motor speeds (within 1e-6 of the size of its terms) - plus the two terms of
  // eq. (8) that eq. (9) drops (lambda_2' Omega x k_b, zero here, and the yaw-rate rotor
  // drag r lambda_1 sum(w_i AG_i) x k_b) - and the Euler angles advance as eq. (13).
  const double wh = OmegaHover(*world_);
  world_->Reset(Vec3(0, 0, 3.0), 0.0, wh);
  const VehicleParams& p = world_->params();
  const double m = p.mass_kg;
  const VehicleGeometry g = ReadVehicleGeometry(world_->model(), "room");
  Vec3 a_centre = Vec3::Zero();
  for (const Vec3& r : g.r_rotor_com_body_m) a_centre += r / kNumRotors;

  double worst_eq11 = 0.0, worst_eq13 = 0.0, max_drag = 0.0, max_extra = 0.0, max_tilt = 0.0;
  TruthState prev = world_->Truth();
  const double dt = world_->timestep_s();
  const int steps = static_cast<int>(std::lround(5.0 / dt));
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    // Roll/pitch/yaw deltas faded in over 1 s so that the open-loop attitude oscillates
    // about level instead of drifting (tilt up to ~0.15 rad, speeds up to ~1.5 m/s).
    const double fade = t < 1.0 ? t * t * (3.0 - 2.0 * t) : 1.0;
    world_->SetMotorSetpoints(Mix(wh + 2.0 * std::sin(2 * kPi * 0.4 * t), fade * 2.0 * std::sin(2 * kPi * 1.3 * t),
                                  fade * 2.0 * std::sin(2 * kPi * 1.7 * t), fade * 5.0 * std::sin(2 * kPi * 0.5 * t)));
    world_->Step();
    const TruthState s = world_->Truth();
    ASSERT_FALSE(s.on_ground) << "t=" << s.t_s << " z=" << s.p_world_m.z();

    // eq. (11) in FRD on MuJoCo's state.
    const Mat3 R = RNedFrd(s.q_world_flu);
    const Vec3 e = Euler(R);
    const Vec3 v = FrdFromFlu(s.v_flu_m_s);      // u v w
    const Vec3 pqr = FrdFromFlu(s.w_flu_rad_s);  // p q r
    double sum_w = 0.0, sum_w2 = 0.0;
    Vec3 sum_w_ag = Vec3::Zero();
    for (int i = 0; i < kNumRotors; ++i) {
      sum_w += s.omega[i];
      sum_w2 += s.omega[i] * s.omega[i];
      sum_w_ag += s.omega[i] * FrdFromFlu(g.r_rotor_com_body_m[i] - a_centre);
    }
    const Vec3 gravity(-kG * std::sin(e.y()), kG * std::sin(e.x()) * std::cos(e.y()), kG * std::cos(e.x()) * std::cos(e.y()));
    const Vec3 drag(-p.lambda_1 * sum_w * v.x(), -p.lambda_1 * sum_w * v.y(), 0.0);
    const Vec3 thrust(0.0, 0.0, -p.k_F * sum_w2);
    const Vec3 k_b = Vec3::UnitZ();
    const Vec3 extra = sum_w * p.lambda_2_prime * pqr.cross(k_b) + pqr.z() * p.lambda_1 * sum_w_ag.cross(k_b);
    const Vec3 rhs = gravity + (drag + thrust + extra) / m;
    const Vec3 lhs = R.transpose() * NedFromWorld(ComAccelWorld(*world_));  // = (u'+qw-rv, v'+ru-pw, w'+pv-qu)
    // Relative to the size of the terms (their sum nearly cancels in hover).
    const double scale = gravity.norm() + (drag + thrust + extra).norm() / m;
    worst_eq11 = std::max(worst_eq11, (lhs - rhs).norm() / scale);
    max_drag = std::max(max_drag, drag.norm() / m);
    max_extra = std::max(max_extra, extra.norm() / m);
    max_tilt = std::max(max_tilt, std::max(std::abs(e.x()), std::abs(e.y())));

    // eq. (13): the step's Euler-angle change over dt against the rates at mid-step
    // (MuJoCo turns the attitude at the new body rate over the whole step).
    const Vec3 w_flu = s.w_flu_rad_s;
    const Eigen::Quaterniond q_mid =
        prev.q_world_flu * Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * dt * w_flu.norm(), w_flu.normalized()));
    const Vec3 rates = EulerRates(Euler(RNedFrd(q_mid)), pqr);
    Vec3 de = Euler(R) - Euler(RNedFrd(prev.q_world_flu));
    de.z() = std::remainder(de.z(), 2 * kPi);
    worst_eq13 = std::max(worst_eq13, (de / dt - rates).norm() / std::max(rates.norm(), 1e-3));
    prev = s;
  }
  EXPECT_LT(worst_eq11, 1e-6);
  EXPECT_LT(worst_eq13, 1e-6);
  std::printf("eq. (11) worst relative error %.3g, eq. (13) %.3g, max drag %.3g m/s^2, max eq. (8) extra %.3g m/s^2\n",
              worst_eq11, worst_eq13, max_drag, max_extra);
  // The check is meaningful: drag and tilt are far above the tolerance.
  EXPECT_GT(max_drag, 1e-3);
  EXPECT_GT(max_tilt, 0.02);
  EXPECT_LT(max_tilt, 1.0);
  RecordProperty("max_drag_m_s2", std::to_string(max_drag));
  RecordProperty("max_eq8_extra_m_s2", std::to_string(max_extra));
}

TEST_F(WorldTest, LandedVehicleRestsAndItsImuReadsPlusG) {
  // GIVEN the vehicle placed on the floor, WHEN left for 2 s with motors off,
  // THEN it rests (no sinking, no creeping) and the IMU reads +g up (contact forces).
  world_->ResetOnFloor(1.0, -0.5, 0.7);
  const TruthState t0 = world_->Truth();
  EXPECT_TRUE(t0.on_ground);
  EXPECT_NEAR(t0.p_world_m.z(), 0.222, 1e-3);
  world_->StepTo(2.0);
  const TruthState t = world_->Truth();
  EXPECT_TRUE(t.on_ground);
  EXPECT_NEAR(t.p_world_m.z(), t0.p_world_m.z(), 1e-6);
  EXPECT_NEAR(t.p_world_m.x(), 1.0, 1e-6);
  EXPECT_LT(t.v_world_m_s.norm(), 1e-6);
  EXPECT_NEAR(t.f_imu_flu_m_s2.z(), world_->gravity_m_s2(), 1e-4);
  EXPECT_NEAR(t.f_imu_flu_m_s2.head<2>().norm(), 0.0, 1e-4);
  EXPECT_EQ(t.omega, RotorArray{});
}

TEST_F(WorldTest, LandingNeitherBouncesNorSinks) {
  // GIVEN the vehicle 5 cm above its resting height descending at 0.5 m/s, motors off
  // (touchdown at 1.1 m/s), WHEN it lands, THEN it stays in contact, never rises above its
  // resting height (no bounce), compresses the contact by at most 5 mm and comes to rest
  // within 0.1 mm of the resting height (no sinking).
  world_->ResetOnFloor(0.0, 0.0, 0.0);
  const double rest_z = world_->Truth().p_world_m.z();
  world_->SetState(Vec3(0, 0, rest_z + 0.05), Eigen::Quaterniond::Identity(), Vec3(0, 0, -0.5), Vec3::Zero());
  bool touched = false;
  double max_z = -1.0, min_z = 1.0;
  for (int k = 0; k < 1500; ++k) {
    world_->Step();
    const TruthState t = world_->Truth();
    touched = touched || t.on_ground;
    if (touched) {
      max_z = std::max(max_z, t.p_world_m.z());
      min_z = std::min(min_z, t.p_world_m.z());
      EXPECT_TRUE(t.on_ground) << t.t_s;
    }
  }
  EXPECT_TRUE(touched);
  EXPECT_LT(max_z - rest_z, 1e-4);
  EXPECT_GT(min_z - rest_z, -0.005);
  EXPECT_NEAR(world_->Truth().p_world_m.z(), rest_z, 1e-4);
}

TEST_F(WorldTest, TakesOffFromTheFloor) {
  world_->ResetOnFloor(0.0, 0.0, 0.0);
  RotorArray climb;
  climb.fill(160.0);
  world_->SetMotorSetpoints(climb);
  world_->StepTo(1.5);
  const TruthState t = world_->Truth();
  EXPECT_FALSE(t.on_ground);
  EXPECT_GT(t.p_world_m.z(), 0.5);
  EXPECT_LT(t.q_world_flu.angularDistance(Eigen::Quaterniond::Identity()), 0.01);
}

TEST_F(WorldTest, FailedMotorGivesNoThrust) {
  const double wh = OmegaHover(*world_);
  world_->Reset(Vec3(0, 0, 2.0), 0.0, wh);
  world_->SetMotorFailed(0, true);
  world_->Step();
  // One of six rotors lost: the CoM accelerates down at g/6 (the others still at ~omega_h).
  EXPECT_NEAR(ComAccelWorld(*world_).z(), -kG / 6.0, 0.01 * kG / 6.0);
  world_->StepTo(0.5);
  EXPECT_LT(world_->Truth().omega[0], 1.0e-2 * wh);
  EXPECT_NEAR(world_->Truth().omega[1], wh, 1e-9);
  world_->SetMotorFailed(0, false);
  world_->StepTo(1.0);
  EXPECT_GT(world_->Truth().omega[0], 0.99 * wh);
}

TEST_F(WorldTest, WindActsThroughRotorDrag) {
  // GIVEN hover in a 1.5 m/s wind from the south (blowing north, +x), THEN the rotors see
  // an airspeed of -1.5 m/s and the body-x specific force is +lambda_1 (sum omega) 1.5 / m.
  EnvironmentOptions env;
  env.wind_world_m_s = Vec3(1.5, 0, 0);
  world_->SetEnvironment(env);
  const double wh = OmegaHover(*world_);
  world_->Reset(Vec3(0, 0, 2.0), 0.0, wh);
  const double expected = world_->params().lambda_1 * 6.0 * wh * 1.5 / world_->params().mass_kg;
  const Vec3 f_com_body = world_->Truth().q_world_flu.inverse() * (ComAccelWorld(*world_) + Vec3(0, 0, kG));
  EXPECT_NEAR(f_com_body.x(), expected, 1e-9);
  world_->StepTo(2.0);
  EXPECT_GT(world_->Truth().v_world_m_s.x(), 0.05);
}

TEST_F(WorldTest, GustsAreSeededAndDeterministic) {
  EnvironmentOptions env;
  env.gust_std_m_s = 1.0;
  env.gust_tau_s = 0.5;
  env.seed = 11;
  auto run = [&](uint64_t seed) {
    env.seed = seed;
    world_->SetEnvironment(env);
    world_->Reset(Vec3(0, 0, 2.0), 0.0, OmegaHover(*world_));
    world_->StepTo(2.0);
    return world_->Truth();
  };
  const TruthState a = run(11), b = run(11), c = run(12);
  EXPECT_EQ(a.p_world_m, b.p_world_m);
  EXPECT_EQ(a.q_world_flu.coeffs(), b.q_world_flu.coeffs());
  EXPECT_NE(a.p_world_m, c.p_world_m);
  EXPECT_GT(a.p_world_m.head<2>().norm(), 1e-4);
}

TEST_F(WorldTest, GroundEffectRaisesThrustNearTheFloor) {
  const double wh = OmegaHover(*world_);
  const Vec3 p(0, 0, 0.30);  // hubs 0.345 m above the floor
  world_->Reset(p, 0.0, wh);
  const double a_off = ComAccelWorld(*world_).z();
  EnvironmentOptions env;
  env.ground_effect = true;
  world_->SetEnvironment(env);
  world_->Reset(p, 0.0, wh);
  const double gain = GroundEffectGain(0.345, world_->params().prop_radius_m);
  EXPECT_NEAR(a_off, 0.0, 1e-9);
  EXPECT_NEAR(ComAccelWorld(*world_).z(), (gain - 1.0) * kG, 1e-6);
}

TEST_F(WorldTest, StepToLandsOnWholeSteps) {
  world_->Reset(Vec3(0, 0, 2.0), 0.0, OmegaHover(*world_));
  world_->StepTo(0.5);
  EXPECT_EQ(world_->time_s(), 0.5);
  EXPECT_EQ(world_->data()->time, 0.5);
  world_->StepTo(0.5);
  EXPECT_EQ(world_->time_s(), 0.5);
  world_->StepTo(0.5004);
  EXPECT_NEAR(world_->time_s(), 0.501, 1e-12);
  for (int k = 0; k < 100000; ++k) world_->Step();
  EXPECT_NEAR(world_->time_s(), 100.501, 1e-9);
}

TEST_F(WorldTest, SetpointsAreClampedAndZeroIsOff) {
  world_->Reset(Vec3(0, 0, 2.0), 0.0, 0.0);
  world_->SetMotorSetpoints({0.0, 3.0, 100.0, 250.0, -5.0, 229.0});
  EXPECT_EQ(world_->Truth().omega_des, (RotorArray{0.0, 8.0, 100.0, 230.0, 0.0, 229.0}));
  EXPECT_EQ(world_->motor_setpoints(), world_->Truth().omega_des);
}

TEST(WorldOptionsTest, TimestepAndMassOverride) {
  testing::MujocoWarningGuard guard;
  WorldOptions o;
  o.timestep_s = 0.002;
  o.param_overrides = {{"mass_kg", 2.4}, {"k_F", 0.0002}};
  const std::unique_ptr<World> w = World::Load(DefaultRoomModelPath(), o);
  EXPECT_EQ(w->timestep_s(), 0.002);
  EXPECT_NEAR(w->params().mass_kg, 2.4, 1e-12);
  EXPECT_EQ(w->params().k_F, 0.0002);
  // Hover still holds with the new mass and k_F.
  w->Reset(Vec3(0, 0, 1.5), 0.0, std::sqrt(2.4 * kG / (6.0 * 0.0002)));
  w->StepTo(3.0);
  EXPECT_NEAR(w->Truth().p_world_m.z(), 1.5, 0.005);
  o.timestep_s = 0.0;
  EXPECT_THROW(World::Load(DefaultRoomModelPath(), o), std::invalid_argument);
}

// ------------------------------------------------------------------------ bad input

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

template <typename F>
void ExpectModelError(F f, std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "no ModelError";
  } catch (const ModelError& e) {
    for (const std::string& part : parts) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << "'" << part << "' not in: " << e.what();
    }
  }
}

// A copy of the room in a temporary folder, with the vehicle file edited.
std::string RoomWithVehicle(const std::string& dir_name, const std::string& vehicle_text) {
  const std::string dir = scratch::Path("world_test", dir_name);
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/hexakopter.xml") << vehicle_text;
  std::ofstream(dir + "/mocap_room.xml") << ReadFile(DefaultRoomModelPath());
  return dir + "/mocap_room.xml";
}

TEST(WorldLoadTest, VehicleAloneLoadsWithoutAFloor) {
  testing::MujocoWarningGuard guard;
  const std::unique_ptr<World> w = World::Load(DefaultVehicleModelPath());
  w->ResetOnFloor(0.0, 0.0, 0.0);
  EXPECT_NEAR(w->Truth().p_world_m.z(), 0.222, 1e-6);  // feet at z = 0, not settled
  EXPECT_EQ(w->time_s(), 0.0);
}

// The physics steps a copy of the model without its visual-only geoms (world.cc,
// LoadWithoutVisualGeoms); the renderer gets the model as written.
bool Collides(const mjModel* m, int geom) {
  if (m->geom_contype[geom] != 0 || m->geom_conaffinity[geom] != 0) return true;
  for (int p = 0; p < m->npair; ++p) {
    if (m->pair_geom1[p] == geom || m->pair_geom2[p] == geom) return true;
  }
  return false;
}

TEST(WorldLoadTest, ThePhysicsModelKeepsOnlyCollidingGeomsAndTheFullInertia) {
  testing::MujocoWarningGuard guard;
  const std::unique_ptr<World> w = World::Load(DefaultRoomModelPath());
  const mjModel* physics = w->model();
  const mjModel* visual = w->visual_model();
  EXPECT_GT(visual->ngeom, 60);
  EXPECT_EQ(physics->ngeom, 5);  // the floor and the four feet
  for (int g = 0; g < physics->ngeom; ++g) EXPECT_TRUE(Collides(physics, g)) << "geom " << g;
  EXPECT_GE(mj_name2id(physics, mjOBJ_GEOM, "floor"), 0);
  EXPECT_LT(mj_name2id(physics, mjOBJ_GEOM, "stereo_camera"), 0);
  EXPECT_GE(mj_name2id(visual, mjOBJ_GEOM, "stereo_camera"), 0);
  ASSERT_EQ(physics->nbody, visual->nbody);
  EXPECT_EQ(physics->nq, visual->nq);
  EXPECT_EQ(physics->nsite, visual->nsite);
  for (int b = 0; b < physics->nbody; ++b) {
    EXPECT_EQ(physics->body_mass[b], visual->body_mass[b]) << "body " << b;
    EXPECT_EQ(physics->body_subtreemass[b], visual->body_subtreemass[b]) << "body " << b;
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(physics->body_ipos[3 * b + k], visual->body_ipos[3 * b + k]);
      EXPECT_EQ(physics->body_inertia[3 * b + k], visual->body_inertia[3 * b + k]);
    }
  }
  EXPECT_EQ(physics->stat.meaninertia, visual->stat.meaninertia);
  EXPECT_NEAR(w->params().mass_kg, 2.0, 1e-12);
}

// Steps copies of both models under the same applied wrench, through free flight and
// a landing, and returns the largest difference of qpos and qvel.
double LargestDifferenceStepping(const mjModel* a_model, const mjModel* b_model, int steps) {
  mjModel* models[2] = {mj_copyModel(nullptr, a_model), mj_copyModel(nullptr, b_model)};
  mjData* data[2] = {mj_makeData(models[0]), mj_makeData(models[1])};
  const int body = mj_name2id(models[0], mjOBJ_BODY, kVehicleBodyName);
  for (mjData* d : data) {
    d->qpos[2] = 0.6;
    d->qvel[0] = 0.4;
    d->qvel[3] = 0.5;
    d->qvel[5] = -0.3;
  }
  double worst = 0.0;
  for (int k = 0; k < steps; ++k) {
    for (int i = 0; i < 2; ++i) {
      mjtNum* f = data[i]->xfrc_applied + 6 * body;
      f[2] = 15.0 + 3.0 * std::sin(0.01 * k);  // less than the weight: it lands
      f[3] = 0.02 * std::cos(0.003 * k);
      mj_step(models[i], data[i]);
    }
    for (int j = 0; j < models[0]->nq; ++j) worst = std::max(worst, std::fabs(data[0]->qpos[j] - data[1]->qpos[j]));
    for (int j = 0; j < models[0]->nv; ++j) worst = std::max(worst, std::fabs(data[0]->qvel[j] - data[1]->qvel[j]));
  }
  EXPECT_GT(data[0]->ncon, 0) << "the flight did not end on the floor";
  for (int i = 0; i < 2; ++i) {
    mj_deleteData(data[i]);
    mj_deleteModel(models[i]);
  }
  return worst;
}

TEST(WorldLoadTest, ThePhysicsModelStepsExactlyAsTheModelAsWritten) {
  testing::MujocoWarningGuard guard;
  const std::unique_ptr<World> w = World::Load(DefaultRoomModelPath());
  EXPECT_EQ(LargestDifferenceStepping(w->model(), w->visual_model(), 3000), 0.0);
}

TEST(WorldLoadTest, APairOnAVisualOnlyGeomStillCollides) {
  // The stereo camera (contype = conaffinity = 0) made a contact pair with the floor.
  std::string room = ReadFile(DefaultRoomModelPath());
  const std::string first_pair = "<pair geom1=\"foot1\"";
  ASSERT_NE(room.find(first_pair), std::string::npos);
  room.replace(room.find(first_pair), first_pair.size(), "<pair geom1=\"stereo_camera\"");
  const std::string dir = scratch::Path("world_test", "camera_pair");
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/hexakopter.xml") << ReadFile(DefaultVehicleModelPath());
  std::ofstream(dir + "/mocap_room.xml") << room;
  testing::MujocoWarningGuard guard;
  const std::unique_ptr<World> w = World::Load(dir + "/mocap_room.xml");
  EXPECT_GE(mj_name2id(w->model(), mjOBJ_GEOM, "stereo_camera"), 0);
  EXPECT_EQ(w->model()->npair, w->visual_model()->npair);
  EXPECT_EQ(LargestDifferenceStepping(w->model(), w->visual_model(), 3000), 0.0);
}

TEST(WorldLoadTest, ASingleCollisionGeomOffTheCentreOfMassStepsAsWritten) {
  // Only foot1 collides: compiled alone it would put the body's centre of mass at the
  // foot, and MuJoCo marks such a geom as sitting at the inertial frame. The copied
  // inertia must not leave it there.
  std::string vehicle = ReadFile(DefaultVehicleModelPath());
  std::string room = ReadFile(DefaultRoomModelPath());
  for (const char* foot : {"foot2", "foot3", "foot4"}) {
    const std::string geom = std::string("<geom name=\"") + foot + "\" class=\"hk_contact\"";
    ASSERT_NE(vehicle.find(geom), std::string::npos) << foot;
    vehicle.replace(vehicle.find(geom), geom.size(), std::string("<geom name=\"") + foot + "\" class=\"hk_body\"");
    const size_t pair = room.find(std::string("<pair geom1=\"") + foot + "\"");
    ASSERT_NE(pair, std::string::npos) << foot;
    room.erase(pair, room.find('\n', pair) - pair);
  }
  const std::string dir = scratch::Path("world_test", "one_foot");
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/hexakopter.xml") << vehicle;
  std::ofstream(dir + "/mocap_room.xml") << room;
  testing::MujocoWarningGuard guard;
  const std::unique_ptr<World> w = World::Load(dir + "/mocap_room.xml");
  EXPECT_EQ(w->model()->ngeom, 2);  // the floor and foot1
  EXPECT_EQ(LargestDifferenceStepping(w->model(), w->visual_model(), 3000), 0.0);
}

TEST(WorldLoadTest, MissingFileNamesIt) {
  ExpectModelError([] { World::Load("/nonexistent/room.xml"); }, {"/nonexistent/room.xml"});
}

TEST(WorldLoadTest, MalformedXmlNamesFileAndLine) {
  std::string vehicle = ReadFile(DefaultVehicleModelPath());
  vehicle.replace(vehicle.find("</custom>"), 9, "</custo>");
  const std::string path = RoomWithVehicle("malformed", vehicle);
  ExpectModelError([&] { World::Load(path); }, {path, "XML", "Line"});
}

TEST(WorldLoadTest, MissingCustomParameterNamesFileAndItem) {
  std::string vehicle = ReadFile(DefaultVehicleModelPath());
  const size_t at = vehicle.find("    <numeric name=\"lambda_1\"");
  vehicle.erase(at, vehicle.find('\n', at) - at);
  const std::string path = RoomWithVehicle("no_lambda_1", vehicle);
  ExpectModelError([&] { World::Load(path); }, {path, "missing", "lambda_1"});
}

TEST(WorldLoadTest, UnknownOverrideNamesIt) {
  WorldOptions o;
  o.param_overrides = {{"k_f", 1e-4}};
  ExpectModelError([&] { World::Load(DefaultRoomModelPath(), o); }, {"mocap_room.xml", "\"k_f\""});
}

// ------------------------------------------------------------ a vehicle unlike its model

// The six rotor hubs in the world frame (the geometry the MoCap and the rotors share).
std::array<Vec3, kNumRotors> HubsWorld(const World& w) {
  std::array<Vec3, kNumRotors> hubs;
  for (int i = 0; i < kNumRotors; ++i) {
    const int site = mj_name2id(w.model(), mjOBJ_SITE, ("rotor" + std::to_string(i + 1)).c_str());
    hubs[i] = Vec3(w.data()->site_xpos + 3 * site);
  }
  return hubs;
}

std::unique_ptr<World> LoadWith(const WorldOptions& o) { return World::Load(DefaultRoomModelPath(), o); }

TEST(WorldMismatchTest, InertiaScaleDividesTheAngularAccelerationAboutEachAxis) {
  // GIVEN the nominal vehicle and one whose inertia is scaled by s = (1.2, 0.8, 1.1) per
  // FLU axis, both in free air with motor deltas that give a pure roll, pitch or yaw torque,
  // WHEN the accelerations are computed, THEN the angular acceleration about the torque's
  // axis j is 1/s_j times the nominal one, while the mass and the translational
  // acceleration are unchanged.
  testing::MujocoWarningGuard guard;
  const std::unique_ptr<World> nominal = World::Load(DefaultRoomModelPath());
  WorldOptions o;
  o.inertia_scale = Vec3(1.2, 0.8, 1.1);
  const std::unique_ptr<World> scaled = LoadWith(o);
  EXPECT_EQ(scaled->params().mass_kg, nominal->params().mass_kg);
  // Every moment of inertia scales by s_j; the product I_xz by sqrt(s_x s_z).
  const Mat3 I0 = InertiaBody(*nominal), I1 = InertiaBody(*scaled);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(I1(j, j), o.inertia_scale[j] * I0(j, j), 1e-12) << j;
  EXPECT_NEAR(I1(0, 2), std::sqrt(1.2 * 1.1) * I0(0, 2), 1e-12);
  const double w = OmegaHover(*nominal);
  const RotorArray torques[3] = {Mix(w, 10, 0, 0), Mix(w, 0, 10, 0), Mix(w, 0, 0, 10)};
  for (int j = 0; j < 3; ++j) {
    SCOPED_TRACE(j);
    for (World* world : {nominal.get(), scaled.get()}) {
      world->Reset(Vec3(0, 0, 1.5), 0.0, 0.0);
      world->SetMotorSpeeds(torques[j]);
    }
    const Vec3 a0 = AngularAccelBody(*nominal), a1 = AngularAccelBody(*scaled);
    EXPECT_GT(std::abs(a0[j]), 0.5);
    EXPECT_NEAR(a1[j], a0[j] / o.inertia_scale[j], 1e-9 * std::abs(a0[j]));
    EXPECT_NEAR((ComAccelWorld(*scaled) - ComAccelWorld(*nominal)).norm(), 0.0, 1e-12);
  }
}

TEST(WorldMismatchTest, InertiaScaleWithoutARigidBodyIsAModelError) {
  // The nominal principal moments are about 0.029, 0.039, 0.058 kg m^2: tripling I_zz
  // breaks I_xx + I_yy >= I_zz.
  WorldOptions o;
  o.inertia_scale = Vec3(1.0, 1.0, 3.0);
  ExpectModelError([&] { LoadWith(o); }, {"mocap_room.xml", "triangle inequality"});
  o.inertia_scale = Vec3(1.0, -1.0, 1.0);
  EXPECT_THROW(LoadWith(o), InputError);
}

TEST(WorldMismatchTest, ComOffsetMovesTheCentreOfMassAndNotTheGeometry) {
  // GIVEN a vehicle whose CoM is 1 cm forward and 0.5 cm left of the model's,
  // WHEN placed like the nominal one, THEN the truth point is where it was placed, the
  // rotor hubs are where the nominal vehicle's are, the true CoM is offset from the truth
  // point by R * offset, and the mass is unchanged.
  testing::MujocoWarningGuard guard;
  const std::unique_ptr<World> nominal = World::Load(DefaultRoomModelPath());
  WorldOptions o;
  o.com_offset_flu_m = Vec3(0.01, 0.005, 0.0);
  const std::unique_ptr<World> offset = LoadWith(o);
  EXPECT_EQ(offset->params().mass_kg, nominal->params().mass_kg);
  const Vec3 p(0.3, -0.2, 1.5);
  const double yaw = 0.7;
  for (World* world : {nominal.get(), offset.get()}) world->Reset(p, yaw, 0.0);
  EXPECT_NEAR((offset->Truth().p_world_m - p).norm(), 0.0, 1e-12);
  const std::array<Vec3, kNumRotors> h0 = HubsWorld(*nominal), h1 = HubsWorld(*offset);
  for (int i = 0; i < kNumRotors; ++i) EXPECT_NEAR((h1[i] - h0[i]).norm(), 0.0, 1e-12) << i;
  const int body = mj_name2id(offset->model(), mjOBJ_BODY, kVehicleBodyName);
  const Vec3 com(offset->data()->xipos + 3 * body);
  const Vec3 expected = p + Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * o.com_offset_flu_m;
  EXPECT_NEAR((com - expected).norm(), 0.0, 1e-12);
  // The same on the floor: the gear stands where the nominal gear stands.
  for (World* world : {nominal.get(), offset.get()}) world->ResetOnFloor(0.5, 0.5, 0.0);
  EXPECT_NEAR((offset->Truth().p_world_m - nominal->Truth().p_world_m).norm(), 0.0, 1e-4);
}

TEST(WorldMismatchTest, ComOffsetTurnsEqualRotorSpeedsIntoAPitchingMoment) {
  // GIVEN the CoM 1 cm forward of the model's and six equal rotor speeds (hover),
  // WHEN the rotor wrench is applied, THEN its moment about the moved CoM is
  // (A - G') x F = F x offset (the thrust acts behind the CoM): +T d about body y (FLU),
  // i.e. nose down, and after 0.3 s of flight the vehicle has pitched nose down.
  testing::MujocoWarningGuard guard;
  WorldOptions o;
  const double d = 0.01;
  o.com_offset_flu_m = Vec3(d, 0.0, 0.0);
  const std::unique_ptr<World> w = LoadWith(o);
  w->Reset(Vec3(0, 0, 1.5), 0.0, OmegaHover(*w));
  const int body = mj_name2id(w->model(), mjOBJ_BODY, kVehicleBodyName);
  const Vec3 force(w->data()->xfrc_applied + 6 * body);
  const Vec3 torque(w->data()->xfrc_applied + 6 * body + 3);
  const double thrust = force.z();
  EXPECT_NEAR(thrust, w->params().mass_kg * kG, 1e-9);
  EXPECT_NEAR((torque - force.cross(o.com_offset_flu_m)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(torque.y(), thrust * d, 1e-12);
  EXPECT_GT(AngularAccelBody(*w).y(), 0.0);
  w->StepTo(0.3);
  const Vec3 euler = Euler(RNedFrd(w->Truth().q_world_flu));
  EXPECT_LT(euler.y(), -0.01);              // theta < 0: nose down
  EXPECT_LT(std::abs(euler.x()), 1e-3);     // no roll
}

TEST(WorldMismatchTest, ComOffsetOutsideTheRotorsIsAnInputError) {
  WorldOptions o;
  o.com_offset_flu_m = Vec3(0.3, 0.0, 0.0);
  EXPECT_THROW(LoadWith(o), InputError);
  o.com_offset_flu_m = Vec3(std::nan(""), 0.0, 0.0);
  EXPECT_THROW(LoadWith(o), InputError);
}

TEST(WorldMismatchTest, WeakMotorTipsTheVehicleTowardIt) {
  // GIVEN motor 6 (front left, 300 deg clockwise from forward) at 85% thrust and six equal
  // speeds, WHEN flown for 0.3 s, THEN the total thrust lacks 0.15 of one rotor's, the
  // vehicle rolls left and pitches nose down (toward rotor 6), and hub 6 is the lowest.
  testing::MujocoWarningGuard guard;
  WorldOptions o;
  o.motor_thrust_scale = {1, 1, 1, 1, 1, 0.85};
  const std::unique_ptr<World> w = LoadWith(o);
  EXPECT_EQ(w->params().motor_thrust_scale, o.motor_thrust_scale);
  const double omega = OmegaHover(*w);
  w->Reset(Vec3(0, 0, 1.5), 0.0, omega);
  const int body = mj_name2id(w->model(), mjOBJ_BODY, kVehicleBodyName);
  const double k_F = w->params().k_F;
  EXPECT_NEAR(w->data()->xfrc_applied[6 * body + 2], 5.85 * k_F * omega * omega, 1e-9);
  w->StepTo(0.3);
  const Vec3 euler = Euler(RNedFrd(w->Truth().q_world_flu));
  EXPECT_LT(euler.x(), -0.005);  // phi < 0: left side down
  EXPECT_LT(euler.y(), -0.005);  // theta < 0: nose down
  const std::array<Vec3, kNumRotors> hubs = HubsWorld(*w);
  for (int i = 0; i < 5; ++i) EXPECT_LT(hubs[5].z(), hubs[i].z()) << i;
  o.motor_thrust_scale[2] = -0.1;
  EXPECT_THROW(LoadWith(o), InputError);
}

TEST(WorldMismatchTest, IdentityMismatchFliesExactlyAsTheModel) {
  // GIVEN the default options and options that spell out the identity (scale 1, offset 0),
  // WHEN both fly the same motor steps, THEN the truth is bit-identical.
  const std::unique_ptr<World> a = World::Load(DefaultRoomModelPath());
  WorldOptions o;
  o.inertia_scale = Vec3(1, 1, 1);
  o.com_offset_flu_m = Vec3::Zero();
  o.motor_thrust_scale = {1, 1, 1, 1, 1, 1};
  const std::unique_ptr<World> b = LoadWith(o);
  for (World* w : {a.get(), b.get()}) {
    w->Reset(Vec3(0, 0, 1.5), 0.2, 140.0);
    w->SetMotorSetpoints(Mix(140.0, 3, -2, 1));
    w->StepTo(1.0);
  }
  EXPECT_EQ(a->Truth().p_world_m, b->Truth().p_world_m);
  EXPECT_EQ(a->Truth().q_world_flu.coeffs(), b->Truth().q_world_flu.coeffs());
  EXPECT_EQ(a->Truth().f_imu_flu_m_s2, b->Truth().f_imu_flu_m_s2);
}

// --- The battery --------------------------------------------------------------

// The vehicle alone (no floor), the model's pack (or the ideal supply), motors at
// `omega` in the air.
std::unique_ptr<World> BatteryWorld(const BatteryOptions& battery, double omega) {
  WorldOptions o;
  o.battery = battery;
  std::unique_ptr<World> w = World::Load(DefaultVehicleModelPath(), o);
  w->Reset(Vec3(0, 0, 10), 0.0, omega);
  return w;
}

BatteryOptions ModelPack() {
  BatteryOptions b;
  b.enabled = true;
  return b;
}

// The rotors' mechanical power at equal speeds omega, from the model's constants.
double HoverPower_W(const VehicleParams& p, double omega) {
  return 6.0 * p.k_M * omega * omega * omega * p.omega_rad_s_per_unit;
}

// The test's own reading of the per-cell OCV table.
double TableCellVoltage(const BatteryParams& p, double soc) {
  for (size_t k = 1; k < p.ocv_cell_V.size(); ++k) {
    if (soc <= p.ocv_cell_V[k][0]) {
      const OcvRow& a = p.ocv_cell_V[k - 1];
      const OcvRow& b = p.ocv_cell_V[k];
      return a[1] + (soc - a[0]) / (b[0] - a[0]) * (b[1] - a[1]);
    }
  }
  return p.ocv_cell_V.back()[1];
}

TEST(WorldBatteryTest, HoverAtConstantThrustDrawsTheCurrentItsPowerPredicts) {
  testing::MujocoWarningGuard guard;
  // GIVEN the model's full pack and the six motors at the hover speed
  const double omega_h = 139.0;
  const std::unique_ptr<World> w = BatteryWorld(ModelPack(), omega_h);
  const BatteryParams& b = w->battery_params();
  // WHEN the pack carries the rotors' mechanical power
  const double p_mech_W = HoverPower_W(w->params(), omega_h);
  // THEN the current is P / (eta V) + I_avionics at the terminal voltage, which the test
  // finds by fixed-point iteration of V = E - I R (within 2 %)
  const double e_V = b.cells * TableCellVoltage(b, 1.0);
  double v_V = e_V;
  for (int k = 0; k < 100; ++k) {
    v_V = e_V - b.internal_resistance_ohm * (p_mech_W / (b.efficiency * v_V) + b.avionics_current_A);
  }
  const double expected_A = p_mech_W / (b.efficiency * v_V) + b.avionics_current_A;
  const TruthState t = w->Truth();
  EXPECT_NEAR(t.battery_current_A, expected_A, 0.02 * expected_A);
  EXPECT_NEAR(t.battery_V, v_V, 1e-6);
  // A 2 kg hexacopter hovers on 15-20 A from a 4S pack.
  EXPECT_GT(t.battery_current_A, 15.0);
  EXPECT_LT(t.battery_current_A, 20.0);
}

TEST(WorldBatteryTest, VoltageOverA270sHoverFollowsOcvMinusIR) {
  testing::MujocoWarningGuard guard;
  // GIVEN the model's full pack and constant hover setpoints
  const std::unique_ptr<World> w = BatteryWorld(ModelPack(), 139.0);
  const BatteryParams& b = w->battery_params();
  const double dt_s = w->timestep_s();
  // WHEN it hovers 4.5 minutes, the test summing the charge drawn step by step
  double drawn_C = 0.0;
  double last_V = w->Truth().battery_V;
  const int steps = static_cast<int>(std::lround(270.0 / dt_s));
  for (int k = 1; k <= steps; ++k) {
    drawn_C += w->battery().current_A * dt_s;
    w->Step();
    // Held in place (the thrust of a full pack would climb): the state, not the motors.
    if (k % 1000 == 0) w->SetState(Vec3(0, 0, 10), Eigen::Quaterniond::Identity(), Vec3::Zero(), Vec3::Zero());
    if (k % 30000 != 0) continue;
    // THEN at every 30 s the state of charge is what the current drew, the voltage is
    // cells OCV(SoC) - I R, and the voltage has fallen
    const TruthState t = w->Truth();
    const double soc = 1.0 - drawn_C / (b.capacity_mAh * 3.6);
    EXPECT_NEAR(t.battery_soc, soc, 1e-9) << t.t_s;
    EXPECT_NEAR(t.battery_V, b.cells * TableCellVoltage(b, soc) - t.battery_current_A * b.internal_resistance_ohm,
                1e-6)
        << t.t_s;
    EXPECT_LT(t.battery_V, last_V) << t.t_s;
    last_V = t.battery_V;
  }
  // About 1.3 Ah of 5 Ah drawn: a quarter of the pack.
  EXPECT_NEAR(w->battery().soc, 0.74, 0.03);
}

TEST(WorldBatteryTest, ThrustPerMotorUnitScalesWithTheSquareOfTheVoltage) {
  testing::MujocoWarningGuard guard;
  // GIVEN packs with a flat OCV of 3.5 V and 4.2 V per cell, no resistance, no avionics
  auto thrust_at = [](double cell_V, double* battery_V, double* omega) {
    BatteryOptions pack = ModelPack();
    pack.given.internal_resistance_ohm = 0.0;
    pack.given.avionics_current_A = 0.0;
    pack.given.ocv_cell_V = {{0.0, cell_V}, {1.0, cell_V}};
    const std::unique_ptr<World> w = BatteryWorld(pack, 139.0);
    // WHEN the motors have followed the same setpoint for 2 s (40 time constants)
    w->SetMotorSetpoints({139, 139, 139, 139, 139, 139});
    w->StepTo(2.0);
    w->SetState(Vec3(0, 0, 10), Eigen::Quaterniond::Identity(), Vec3::Zero(), Vec3::Zero());
    *battery_V = w->battery().voltage_V;
    *omega = w->Truth().omega[0];
    const mjtNum* f = w->data()->xfrc_applied + 6 * mj_name2id(w->model(), mjOBJ_BODY, "hexakopter");
    return std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  };
  double v_low = 0, v_high = 0, omega_low = 0, omega_high = 0;
  const double f_low = thrust_at(3.5, &v_low, &omega_low);
  const double f_high = thrust_at(4.2, &v_high, &omega_high);
  // THEN rotor speed is setpoint x V / V_nominal and thrust goes as its square
  EXPECT_DOUBLE_EQ(v_low, 14.0);
  EXPECT_DOUBLE_EQ(v_high, 16.8);
  EXPECT_NEAR(omega_low, 139.0 * 14.0 / 14.8, 1e-9);
  EXPECT_NEAR(omega_high, 139.0 * 16.8 / 14.8, 1e-9);
  EXPECT_NEAR(f_low / f_high, (14.0 / 16.8) * (14.0 / 16.8), 1e-9);
}

TEST(WorldBatteryTest, IdealSupplyKeepsTheNominalVoltageAndTheSetpoint) {
  testing::MujocoWarningGuard guard;
  // GIVEN no battery (the default)
  const std::unique_ptr<World> w = BatteryWorld(BatteryOptions{}, 0.0);
  w->SetMotorSetpoints({150, 150, 150, 150, 150, 150});
  // WHEN the motors run for 60 s
  w->StepTo(60.0);
  // THEN the supply stays at the model's nominal voltage and the motors reach the setpoint
  const TruthState t = w->Truth();
  EXPECT_EQ(t.battery_V, 14.8);
  EXPECT_EQ(t.battery_soc, 1.0);
  EXPECT_NEAR(t.omega[0], 150.0, 1e-9);
  EXPECT_NEAR(t.battery_current_A, HoverPower_W(w->params(), 150.0) / (0.7 * 14.8) + 1.0, 1e-6);
}

TEST(WorldBatteryTest, BadBatteryValuesAreErrorsNamingTheKey) {
  testing::MujocoWarningGuard guard;
  auto rejection = [](const BatteryOptions& b) -> std::string {
    WorldOptions o;
    o.battery = b;
    try {
      World::Load(DefaultVehicleModelPath(), o);
    } catch (const hexsim::InputError& e) {
      return e.what();
    }
    return "";
  };
  BatteryOptions b = ModelPack();
  b.given.capacity_mAh = -1.0;
  EXPECT_NE(rejection(b).find("battery.capacity_mAh"), std::string::npos) << rejection(b);
  b = ModelPack();
  b.given.initial_soc = 1.1;
  EXPECT_NE(rejection(b).find("battery.initial_soc"), std::string::npos) << rejection(b);
  b = ModelPack();
  b.given.ocv_cell_V = {{0.0, 3.7}, {0.5, 3.6}, {1.0, 4.2}};
  EXPECT_NE(rejection(b).find("battery.ocv_cell_V"), std::string::npos) << rejection(b);
}

}  // namespace
}  // namespace hexsim::sim
