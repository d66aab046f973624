#include "fsw/estimation/ground_anchor.h"

#include <stdexcept>
#include <string>

#include "bridge/wire/check.h"

namespace hexsim::fsw {

void Validate(const GroundAnchorParams& params) {
  if (params.imu_window_samples < 1) {
    throw std::invalid_argument("ground anchor: imu_window_samples = " +
                                std::to_string(params.imu_window_samples) + ", must be >= 1");
  }
}

ImuStepFilter AddImuObserved(Estimator* estimator, const ImuSample& sample) {
  HEXSIM_CHECK(estimator != nullptr);
  ImuStepFilter filter;
  filter.initialized_before = estimator->initialized();
  filter.p_before_ned_m = estimator->state().segment<3>(kN);
  estimator->AddImu(sample);
  filter.initialized_after = estimator->initialized();
  filter.x_after = estimator->state();
  return filter;
}

GroundAnchor::GroundAnchor(const GroundAnchorParams& params) : params_(params) {
  Validate(params_);
}

EstimatorOutput GroundAnchor::BeginFrame(bool resting, const EstimatorOutput& predicted,
                                         const StateVec& x_posterior,
                                         GroundAnchorState* state) const {
  HEXSIM_CHECK(state != nullptr);
  state->resting = resting;
  EstimatorOutput held = predicted;
  // Held by the floor: the anchored position, no velocity.
  if (resting && predicted.initialized) {
    held.x.segment<3>(kN) = x_posterior.segment<3>(kN);
    held.x.segment<3>(kU).setZero();
  }
  return held;
}

std::optional<RestRestart> GroundAnchor::AfterImu(const ImuSample& sample,
                                                  const ImuStepFilter& filter,
                                                  GroundAnchorState* state) const {
  HEXSIM_CHECK(state != nullptr);
  // The window a re-anchored filter starts from.
  state->recent_imu.push_back(sample);
  while (state->recent_imu.size() > static_cast<size_t>(params_.imu_window_samples)) {
    state->recent_imu.pop_front();
  }
  if (!state->resting || !filter.initialized_before || !filter.initialized_after) {
    return std::nullopt;
  }
  // The propagated attitude and biases, at the resting position with no velocity;
  // where it rests is the floor it cannot sink through once the motors spin up.
  RestRestart restart;
  restart.x = filter.x_after;
  restart.x.segment<3>(kN) = filter.p_before_ned_m;
  restart.x.segment<3>(kU).setZero();
  restart.floor_d_m = filter.p_before_ned_m[2];
  state->floor_d_m = restart.floor_d_m;
  return restart;
}

std::optional<Estimator> GroundAnchor::ReanchorForFix(const EstimatorParams& params,
                                                      bool initialized,
                                                      GroundAnchorState* state) const {
  HEXSIM_CHECK(state != nullptr);
  if (!state->resting || !initialized) return std::nullopt;
  // A fresh start that the fix will initialise, attitude and gyro bias from the
  // samples at rest.
  std::optional<Estimator> fresh(std::in_place, params);
  fresh->SetFloor(state->floor_d_m);
  for (const ImuSample& sample : state->recent_imu) fresh->AddImu(sample);
  ++state->anchors;
  return fresh;
}

}  // namespace hexsim::fsw
