#include "fsw/estimation/ground_anchor.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

namespace hexsim::fsw {
namespace {

constexpr double kImuPeriodS = 0.025;

// An IMU frame of a vehicle at rest on a level floor, motors off: the accelerometers
// read the floor's push (specific force -g along body down), the gyros nothing.
ImuSample AtRest(double t_s) {
  ImuSample s;
  s.t_s = t_s;
  s.f_body_m_s2 = Eigen::Vector3d(0.0, 0.0, -9.81);
  return s;
}

// A state with every entry set, so that a test sees which ones change.
StateVec Numbered(double base) {
  StateVec x;
  for (int i = 0; i < x.size(); ++i) x[i] = base + 0.1 * i;
  return x;
}

// A filter initialised at rest from `samples` IMU frames and one fix at `p_ned_m`.
Estimator InitializedAtRest(const Eigen::Vector3d& p_ned_m, int samples) {
  Estimator est(EstimatorParams{});
  for (int k = 0; k < samples; ++k) est.AddImu(AtRest(k * kImuPeriodS));
  const CameraStatus status = est.AddCamera(CameraFix{(samples - 1) * kImuPeriodS, p_ned_m, 0.0});
  EXPECT_EQ(status, CameraStatus::kUsedForInit);
  return est;
}

TEST(GroundAnchorParamsTest, AnEmptyImuWindowIsRejected) {
  EXPECT_NO_THROW(GroundAnchor(GroundAnchorParams{1}));
  EXPECT_THROW(GroundAnchor(GroundAnchorParams{0}), std::invalid_argument);
}

TEST(GroundAnchorTest, AtRestTheEstimateIsHeldAtThePosteriorPositionWithoutVelocity) {
  // GIVEN a prediction that has moved away from the posterior and picked up velocity
  const GroundAnchor anchor(GroundAnchorParams{});
  GroundAnchorState state;
  EstimatorOutput predicted;
  predicted.initialized = true;
  predicted.x = Numbered(1.0);
  const StateVec posterior = Numbered(5.0);
  // WHEN a resting frame begins
  const EstimatorOutput held = anchor.BeginFrame(true, predicted, posterior, &state);
  // THEN the frame is marked resting, the position is the posterior's, the velocity
  // zero, and attitude and biases are the prediction's
  EXPECT_TRUE(state.resting);
  EXPECT_EQ(held.x[kN], 5.0);
  EXPECT_EQ(held.x[kE], 5.1);
  EXPECT_EQ(held.x[kD], 5.2);
  EXPECT_EQ(held.x.segment<3>(kU), Eigen::Vector3d::Zero());
  EXPECT_EQ(held.x.segment<6>(kPhi), predicted.x.segment<6>(kPhi));
}

TEST(GroundAnchorTest, InTheAirOrUninitialisedTheEstimateIsThePrediction) {
  const GroundAnchor anchor(GroundAnchorParams{});
  GroundAnchorState state;
  EstimatorOutput predicted;
  predicted.initialized = true;
  predicted.x = Numbered(1.0);
  // GIVEN a frame in the air: THEN the prediction passes unchanged
  EXPECT_EQ(anchor.BeginFrame(false, predicted, Numbered(5.0), &state).x, predicted.x);
  EXPECT_FALSE(state.resting);
  // GIVEN a resting frame with no initialised filter: THEN it passes unchanged too
  predicted.initialized = false;
  EXPECT_EQ(anchor.BeginFrame(true, predicted, Numbered(5.0), &state).x, predicted.x);
  EXPECT_TRUE(state.resting);
}

TEST(GroundAnchorTest, TheImuWindowKeepsTheLatestSamplesInOrder) {
  // GIVEN a window of three samples
  const GroundAnchor anchor(GroundAnchorParams{3});
  GroundAnchorState state;
  // WHEN five frames pass (resting or not makes no difference to the window)
  for (int k = 0; k < 5; ++k) {
    anchor.BeginFrame(k % 2 == 0, EstimatorOutput{}, StateVec::Zero(), &state);
    anchor.AfterImu(AtRest(k * kImuPeriodS), ImuStepFilter{}, &state);
  }
  // THEN it holds the last three, oldest first
  ASSERT_EQ(state.recent_imu.size(), 3u);
  EXPECT_DOUBLE_EQ(state.recent_imu[0].t_s, 2 * kImuPeriodS);
  EXPECT_DOUBLE_EQ(state.recent_imu[2].t_s, 4 * kImuPeriodS);
}

TEST(GroundAnchorTest, AfterAnImuStepAtRestTheFilterRestartsWhereItRests) {
  // GIVEN a resting frame whose IMU step moved the filter down by a centimetre
  const GroundAnchor anchor(GroundAnchorParams{});
  GroundAnchorState state;
  anchor.BeginFrame(true, EstimatorOutput{}, StateVec::Zero(), &state);
  ImuStepFilter filter;
  filter.initialized_before = filter.initialized_after = true;
  filter.p_before_ned_m = Eigen::Vector3d(1.0, 2.0, -0.04);
  filter.x_after = Numbered(0.0);
  filter.x_after[kD] = -0.03;
  // WHEN the step is reported
  const std::optional<RestRestart> restart = anchor.AfterImu(AtRest(0.0), filter, &state);
  // THEN the restart is at the position before the step with no velocity, with the
  // propagated attitude and biases, and its d is the floor from now on
  ASSERT_TRUE(restart.has_value());
  EXPECT_EQ(restart->x.segment<3>(kN), Eigen::Vector3d(1.0, 2.0, -0.04));
  EXPECT_EQ(restart->x.segment<3>(kU), Eigen::Vector3d::Zero());
  EXPECT_EQ(restart->x.segment<6>(kPhi), filter.x_after.segment<6>(kPhi));
  EXPECT_EQ(restart->floor_d_m, -0.04);
  EXPECT_EQ(state.floor_d_m, -0.04);
}

TEST(GroundAnchorTest, NoRestartInTheAirOrAcrossAFilterStartOrLoss) {
  const GroundAnchor anchor(GroundAnchorParams{});
  ImuStepFilter filter;
  filter.initialized_before = filter.initialized_after = true;
  filter.p_before_ned_m = Eigen::Vector3d(0.0, 0.0, -0.04);
  // GIVEN a frame in the air: THEN no restart and no floor
  GroundAnchorState state;
  anchor.BeginFrame(false, EstimatorOutput{}, StateVec::Zero(), &state);
  EXPECT_FALSE(anchor.AfterImu(AtRest(0.0), filter, &state).has_value());
  EXPECT_EQ(state.floor_d_m, std::numeric_limits<double>::infinity());
  // GIVEN resting frames where the filter was not yet, or is no longer, initialised:
  // THEN no restart either
  anchor.BeginFrame(true, EstimatorOutput{}, StateVec::Zero(), &state);
  filter.initialized_before = false;
  EXPECT_FALSE(anchor.AfterImu(AtRest(0.025), filter, &state).has_value());
  filter.initialized_before = true;
  filter.initialized_after = false;
  EXPECT_FALSE(anchor.AfterImu(AtRest(0.05), filter, &state).has_value());
  EXPECT_EQ(state.floor_d_m, std::numeric_limits<double>::infinity());
}

TEST(GroundAnchorTest, ACameraFixAtRestReanchorsAFreshFilterOnTheKeptSamplesAndFloor) {
  // GIVEN a resting vehicle whose floor is at d = -0.05 and whose window holds 4 samples
  const GroundAnchor anchor(GroundAnchorParams{4});
  GroundAnchorState state;
  state.floor_d_m = -0.05;
  anchor.BeginFrame(true, EstimatorOutput{}, StateVec::Zero(), &state);
  for (int k = 0; k < 6; ++k) anchor.AfterImu(AtRest(k * kImuPeriodS), ImuStepFilter{}, &state);
  // WHEN a fix arrives while the filter is initialised
  std::optional<Estimator> fresh = anchor.ReanchorForFix(EstimatorParams{}, true, &state);
  // THEN a new, uninitialised filter has taken the four kept samples, and the
  // anchoring is counted
  ASSERT_TRUE(fresh.has_value());
  EXPECT_FALSE(fresh->initialized());
  EXPECT_EQ(fresh->counters().imu_samples, 4u);
  EXPECT_EQ(state.anchors, 1u);
  // AND the fix initialises it where it was taken
  const double t_last_s = 5 * kImuPeriodS;
  ASSERT_EQ(fresh->AddCamera(CameraFix{t_last_s, Eigen::Vector3d(0.3, 0.4, -0.05), 0.0}),
            CameraStatus::kUsedForInit);
  EXPECT_DOUBLE_EQ(fresh->state()[kN], 0.3);
  // AND it keeps the floor: with the motors off the next step predicts a fall, which
  // the floor stops at d = -0.05
  ASSERT_EQ(fresh->AddImu(AtRest(t_last_s + kImuPeriodS)), ImuStatus::kProcessed);
  EXPECT_EQ(fresh->state()[kD], -0.05);
  EXPECT_LE(fresh->state()[kW], 0.0);
}

TEST(GroundAnchorTest, NoReanchoringInTheAirOrBeforeTheFilterStarts) {
  const GroundAnchor anchor(GroundAnchorParams{});
  GroundAnchorState state;
  anchor.BeginFrame(false, EstimatorOutput{}, StateVec::Zero(), &state);
  EXPECT_FALSE(anchor.ReanchorForFix(EstimatorParams{}, true, &state).has_value());
  anchor.BeginFrame(true, EstimatorOutput{}, StateVec::Zero(), &state);
  EXPECT_FALSE(anchor.ReanchorForFix(EstimatorParams{}, false, &state).has_value());
  EXPECT_EQ(state.anchors, 0u);
}

TEST(GroundAnchorTest, TwoSecondsAtRestKeepTheFilterOnTheFloorWhereAPlainOneFalls) {
  // GIVEN two filters initialised at rest at d = -0.05, one under the anchoring
  const Eigen::Vector3d p_rest_ned_m(0.2, -0.1, -0.05);
  Estimator anchored = InitializedAtRest(p_rest_ned_m, 20);
  Estimator plain = InitializedAtRest(p_rest_ned_m, 20);
  const GroundAnchor anchor(GroundAnchorParams{});
  GroundAnchorState state;
  // WHEN two seconds of resting frames pass (motors off, so the model predicts a fall)
  double t_s = 19 * kImuPeriodS;
  for (int k = 0; k < 80; ++k) {
    t_s += kImuPeriodS;
    const ImuSample sample = AtRest(t_s);
    const EstimatorOutput held =
        anchor.BeginFrame(true, anchored.PredictOutput(sample), anchored.state(), &state);
    EXPECT_EQ(held.x.segment<3>(kN), p_rest_ned_m);
    const ImuStepFilter filter = AddImuObserved(&anchored, sample);
    if (const std::optional<RestRestart> restart = anchor.AfterImu(sample, filter, &state)) {
      const StateCov P = anchored.covariance();
      anchored.InitializeAt(sample, restart->x, P);
      anchored.SetFloor(restart->floor_d_m);
    }
    plain.AddImu(sample);
  }
  // THEN the anchored filter is where it rests, at rest, on its floor; the plain one
  // has fallen by metres (1/2 g t^2 = 19.6 m)
  EXPECT_EQ(anchored.state().segment<3>(kN), p_rest_ned_m);
  EXPECT_EQ(anchored.state().segment<3>(kU), Eigen::Vector3d::Zero());
  EXPECT_EQ(state.floor_d_m, -0.05);
  EXPECT_GT(plain.state()[kD] - p_rest_ned_m[2], 10.0);
}

}  // namespace
}  // namespace hexsim::fsw
