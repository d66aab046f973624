// Tests of fsw/control/controller.cc: the law's pieces (feedforward, feedback, heading
// wrap, integrator with anti-windup) and closed-loop behaviour against a scripted
// point-mass plant of eq. (25) with a lagged attitude loop, stepped in simulated time.
#include "bridge/wire/constants.h"
#include "fsw/control/controller.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "fsw/control/trajectories.h"

namespace hexsim::fsw {
namespace {

// The vehicle as the position loop sees it: eq. (25) translation with the plant's own
// mass, roll/pitch following their setpoints with a first-order lag (the board's inner
// loop), heading by eq. (28) with q taken as theta'.
struct PointMassPlant {
  double mass_kg = 2.0;
  double gravity_m_s2 = 9.81;
  double attitude_lag_s = 0.08;
  Eigen::Vector3d p_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_ned_m_s = Eigen::Vector3d::Zero();
  double phi_rad = 0.0, theta_rad = 0.0, psi_rad = 0.0, q_rad_s = 0.0;

  void Step(const AttitudeCommand& cmd, double dt_s) {
    const FlatnessParams params{mass_kg, gravity_m_s2};
    const Eigen::Vector3d a = AccelerationFromThrust(cmd.thrust_N, phi_rad, theta_rad, psi_rad, params);
    p_ned_m += v_ned_m_s * dt_s + 0.5 * a * dt_s * dt_s;
    v_ned_m_s += a * dt_s;
    const double theta_rate = (cmd.theta_rad - theta_rad) / attitude_lag_s;
    phi_rad += (cmd.phi_rad - phi_rad) / attitude_lag_s * dt_s;
    theta_rad += theta_rate * dt_s;
    q_rad_s = theta_rate;
    psi_rad = WrapHeading(psi_rad + HeadingRateFromBodyRates(phi_rad, theta_rad, q_rad_s, cmd.r_rad_s) * dt_s);
  }

  ControlInput Input(double dt_s) const {
    ControlInput in;
    in.p_ned_m = p_ned_m;
    in.v_ned_m_s = v_ned_m_s;
    in.phi_rad = phi_rad;
    in.theta_rad = theta_rad;
    in.psi_rad = psi_rad;
    in.q_rad_s = q_rad_s;
    in.dt_s = dt_s;
    return in;
  }
};

// Flies `trajectory` for `duration_s` with the controller at 40 Hz (the IMU rate) and
// the plant at 1 kHz; returns the RMS position error over the last `window_s`.
struct FlightResult {
  double rms_error_m = 0.0;
  Eigen::Vector3d final_error_ned_m = Eigen::Vector3d::Zero();
  double final_psi_error_rad = 0.0;
};

FlightResult Fly(const FlatnessLqrController& controller, PointMassPlant* plant,
                 const Trajectory& trajectory, double duration_s, double window_s,
                 bool feedforward = true) {
  const double control_dt = 0.025, plant_dt = 0.001;
  const int substeps = 25;
  ControllerState state;
  FlightResult result;
  double sum_sq = 0.0;
  int count = 0;
  for (double t = 0.0; t < duration_s; t += control_dt) {
    TrajectorySample ref = trajectory.At(t);
    if (!feedforward) {
      ref.a_ned_m_s2.setZero();
      ref.psi_rate_rad_s = 0.0;
    }
    const ControlOutput out = controller.Compute(plant->Input(control_dt), ref, &state);
    for (int k = 0; k < substeps; ++k) plant->Step(out.command, plant_dt);
    if (t >= duration_s - window_s) {
      sum_sq += (plant->p_ned_m - trajectory.At(t + control_dt).p_ned_m).squaredNorm();
      ++count;
    }
  }
  const TrajectorySample end = trajectory.At(duration_s);
  result.rms_error_m = std::sqrt(sum_sq / std::max(count, 1));
  result.final_error_ned_m = plant->p_ned_m - end.p_ned_m;
  result.final_psi_error_rad = WrapHeading(plant->psi_rad - end.psi_rad);
  return result;
}

TEST(ControllerTest, OnTheReferenceTheCommandIsThePureFeedforward) {
  // GIVEN the estimate exactly on a moving reference; THEN the feedback is zero and the
  // command is the flatness inverse of the reference's acceleration and heading rate.
  const FlatnessLqrController c{ControllerParams()};
  CircleParams circle;
  const CircleTrajectory tr({Eigen::Vector3d(0, 0, -1), 0.2}, circle);
  const TrajectorySample ref = tr.At(0.5 * tr.duration_s());
  ControlInput in;
  in.p_ned_m = ref.p_ned_m;
  in.v_ned_m_s = ref.v_ned_m_s;
  in.psi_rad = ref.psi_rad;
  ControllerState state;
  const ControlOutput out = c.Compute(in, ref, &state);
  EXPECT_LT(out.u_feedback.norm(), 1e-15);
  EXPECT_EQ(out.saturation, 0u);
  const ThrustAttitude ta = InvertTranslational(ref.a_ned_m_s2, ref.psi_rad, c.params().vehicle);
  EXPECT_NEAR(out.command.thrust_N, ta.thrust_N, 1e-12);
  EXPECT_NEAR(out.command.phi_rad, ta.phi_rad, 1e-12);
  EXPECT_NEAR(out.command.theta_rad, ta.theta_rad, 1e-12);
  EXPECT_NEAR(out.command.r_rad_s, 0.0, 1e-15);
  // The applied u_c realises the reference acceleration through eq. (25).
  const Eigen::Vector3d a = AccelerationFromThrust(out.command.thrust_N, out.command.phi_rad,
                                                   out.command.theta_rad, ref.psi_rad, c.params().vehicle);
  EXPECT_LT((a - ref.a_ned_m_s2).norm(), 1e-9);
}

TEST(ControllerTest, FeedbackOpposesTheError) {
  const FlatnessLqrController c{ControllerParams()};
  TrajectorySample ref;
  ControlInput in;
  in.p_ned_m = Eigen::Vector3d(0.2, -0.1, 0.3);  // north, west, and below the reference
  ControllerState state;
  const ControlOutput out = c.Compute(in, ref, &state);
  EXPECT_LT(out.u_feedback(0), 0.0);
  EXPECT_GT(out.u_feedback(1), 0.0);
  EXPECT_LT(out.u_feedback(2), 0.0);
  EXPECT_GT(out.command.thrust_N, c.hover_thrust_N());  // climb back
  EXPECT_GT(out.command.theta_rad, 0.0);                // nose up to go south
  EXPECT_GT(out.command.phi_rad, 0.0);                  // roll right to go east
  EXPECT_TRUE(out.error.head<3>().isApprox(in.p_ned_m));
}

TEST(ControllerTest, HeadingErrorIsWrapped) {
  const FlatnessLqrController c{ControllerParams()};
  TrajectorySample ref;
  ref.psi_rad = -3.1;
  ControlInput in;
  in.psi_rad = 3.1;
  ControllerState state;
  const ControlOutput out = c.Compute(in, ref, &state);
  EXPECT_NEAR(out.error(6), 6.2 - 2 * kPi, 1e-12);
  EXPECT_GT(out.command.r_rad_s, 0.0);  // keep turning the short way, through pi
}

TEST(ControllerTest, HoverConvergesFromAnOffset) {
  const FlatnessLqrController c{ControllerParams()};
  PointMassPlant plant;
  plant.p_ned_m = Eigen::Vector3d(0.5, -0.8, -0.2);
  plant.psi_rad = 0.6;
  const HoverTrajectory hover({Eigen::Vector3d(1.5, -0.5, -0.5), 0.0}, HoverParams{20.0});
  const FlightResult r = Fly(c, &plant, hover, 20.0, 2.0);
  EXPECT_LT(r.final_error_ned_m.norm(), 0.01);
  EXPECT_LT(std::abs(r.final_psi_error_rad), 1e-3);
}

TEST(ControllerTest, FeedforwardTracksAFigureEight) {
  // GIVEN a figure-eight at 1 m/s; THEN with feedforward the tracking error is a few
  // centimetres (from the attitude lag and the 40 Hz hold), and several times larger without it.
  const FlatnessLqrController c{ControllerParams()};
  FigureEightParams eight;
  eight.half_length_m = 1.5;
  eight.speed_m_s = 1.0;
  eight.max_accel_m_s2 = 1.0;
  const TrajectoryStart start{Eigen::Vector3d(0, 0, -1), 0.0};
  const FigureEightTrajectory tr(start, eight);
  PointMassPlant with_ff, without_ff;
  with_ff.p_ned_m = without_ff.p_ned_m = start.p_ned_m;
  const double T = tr.duration_s();
  const FlightResult a = Fly(c, &with_ff, tr, T, T - 2.0, true);
  const FlightResult b = Fly(c, &without_ff, tr, T, T - 2.0, false);
  EXPECT_LT(a.rms_error_m, 0.08);
  std::printf("figure-eight rms error: feedforward %.4f m, feedback only %.4f m\n", a.rms_error_m, b.rms_error_m);
  EXPECT_GT(b.rms_error_m, 3.0 * a.rms_error_m);
}

TEST(ControllerTest, IntegratorRemovesAMassError) {
  // GIVEN a plant 10% heavier than the controller believes; THEN without the integrator
  // the vehicle hangs below the reference, with it the offset vanishes.
  ControllerParams params;
  const HoverTrajectory hover({Eigen::Vector3d(0, 0, -1), 0.0}, HoverParams{60.0});
  PointMassPlant heavy;
  heavy.mass_kg = 2.2;
  heavy.p_ned_m = Eigen::Vector3d(0, 0, -1);
  const FlightResult no_int = Fly(FlatnessLqrController(params), &heavy, hover, 60.0, 1.0);
  EXPECT_GT(no_int.final_error_ned_m.z(), 0.1);
  params.lqr.use_integrator = true;
  heavy = PointMassPlant();
  heavy.mass_kg = 2.2;
  heavy.p_ned_m = Eigen::Vector3d(0, 0, -1);
  const FlightResult with_int = Fly(FlatnessLqrController(params), &heavy, hover, 60.0, 1.0);
  EXPECT_LT(std::abs(with_int.final_error_ned_m.z()), 0.005);
}

TEST(ControllerTest, IntegratorDoesNotWindUpWhenSaturated) {
  ControllerParams params;
  params.lqr.use_integrator = true;
  params.integral_limit_m_s = 0.3;
  const FlatnessLqrController c(params);
  TrajectorySample ref;
  ControlInput in;
  in.dt_s = 0.025;
  // A 5 m error saturates the horizontal acceleration: the integral stays at zero.
  in.p_ned_m = Eigen::Vector3d(5.0, 0.0, 0.0);
  ControllerState state;
  for (int i = 0; i < 100; ++i) {
    const ControlOutput out = c.Compute(in, ref, &state);
    ASSERT_NE(out.saturation & kSatAccelHorizontal, 0u);
    ASSERT_FALSE(out.integrating);
  }
  EXPECT_EQ(state.integral_p_error_ned_m_s, Eigen::Vector3d::Zero());
  // A small steady error integrates, clamped to the limit.
  in.p_ned_m = Eigen::Vector3d(0.05, -0.05, 0.0);
  for (int i = 0; i < 1000; ++i) c.Compute(in, ref, &state);
  EXPECT_NEAR(state.integral_p_error_ned_m_s.x(), 0.3, 1e-12);
  EXPECT_NEAR(state.integral_p_error_ned_m_s.y(), -0.3, 1e-12);
  EXPECT_NEAR(state.integral_p_error_ned_m_s.z(), 0.0, 1e-12);
  // Without the integrator the state is never touched.
  ControllerState untouched;
  FlatnessLqrController(ControllerParams()).Compute(in, ref, &untouched);
  EXPECT_EQ(untouched.integral_p_error_ned_m_s, Eigen::Vector3d::Zero());
}

TEST(ControllerTest, BadParametersNameTheField) {
  ControllerParams params;
  params.integral_limit_m_s = 0.0;
  try {
    FlatnessLqrController c(params);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ControllerParams.integral_limit_m_s"), std::string::npos);
  }
  params = ControllerParams();
  params.limits.max_tilt_rad = -0.1;
  EXPECT_THROW(FlatnessLqrController{params}, std::invalid_argument);
  params = ControllerParams();
  params.lqr.r_acc_per_m2_s4[1] = 0.0;
  EXPECT_THROW(FlatnessLqrController{params}, std::invalid_argument);
}

}  // namespace
}  // namespace hexsim::fsw
