#include "bridge/groundstation/cortex.h"

#include <cmath>

#include "bridge/groundstation/random.h"
#include "bridge/wire/check.h"
#include "bridge/wire/constants.h"
#include "sim/frames.h"

namespace hexsim::groundstation {
namespace {

// Independent random streams of this stage.
constexpr uint64_t kJitterStream = 1;
constexpr uint64_t kDropoutStream = 2;

}  // namespace

// The Cortex Server's reformatting: world z-up / body FLU to NED / body FRD.
CortexSample ToNed(const sim::TruthState& truth) {
  const Eigen::Matrix3d R_world_flu = truth.q_world_flu.normalized().toRotationMatrix();
  CortexSample s;
  s.t_s = truth.t_s;
  s.p_ned_m = sim::NedFromWorld(truth.p_world_m);
  s.euler_rad = EulerZyxFromRotation(sim::NedFrdFromWorldFlu(R_world_flu));
  s.v_frd_m_s = sim::FrdFromFlu(truth.v_flu_m_s);
  s.w_frd_rad_s = sim::FrdFromFlu(truth.w_flu_rad_s);
  return s;
}

void Validate(const CortexParams& p) {
  RequireFiniteNonNegative(p.position_jitter_std_m, "CortexParams.position_jitter_std_m");
  RequireFiniteNonNegative(p.angle_jitter_std_rad, "CortexParams.angle_jitter_std_rad");
  RequireWithin(p.dropout_probability, 0.0, 1.0, "CortexParams.dropout_probability");
  RequireFiniteNonNegative(p.dropout_rate_hz, "CortexParams.dropout_rate_hz");
  RequireFinitePositive(p.dropout_mean_s, "CortexParams.dropout_mean_s");
}

// Validates before any member is built from the parameters.
static const CortexParams& Checked(const CortexParams& params) {
  Validate(params);
  return params;
}

CortexStage::CortexStage(const CortexParams& params)
    : params_(Checked(params)),
      jitter_rng_(StreamSeed(params.seed, kJitterStream)),
      dropout_rng_(StreamSeed(params.seed, kDropoutStream)) {}

void CortexStage::ScheduleDropout(double start_s, double duration_s) {
  scheduled_.emplace_back(start_s, start_s + duration_s);
}

// Random occlusion episodes form a renewal process: gap ~ Exp(1/rate), length ~
// Exp(mean); times are queried in non-decreasing order.
bool CortexStage::InEpisode(double t_s) {
  for (const auto& [start, end] : scheduled_) {
    if (t_s >= start && t_s < end) return true;
  }
  if (params_.dropout_rate_hz <= 0.0) return false;
  if (!episodes_started_) {
    next_episode_start_s_ = t_s + Exponential(dropout_rng_, 1.0 / params_.dropout_rate_hz);
    episodes_started_ = true;
  }
  while (t_s >= next_episode_start_s_) {
    episode_end_s_ = next_episode_start_s_ + Exponential(dropout_rng_, params_.dropout_mean_s);
    next_episode_start_s_ = episode_end_s_ + Exponential(dropout_rng_, 1.0 / params_.dropout_rate_hz);
  }
  return t_s < episode_end_s_;
}

std::optional<CortexSample> CortexStage::Process(const CortexSample& truth) {
  ++stats_.samples;
  // Dropouts first; the independent draw is made for every sample so the stream
  // of draws does not depend on the episodes.
  const bool lost_random = params_.dropout_probability > 0.0 &&
                           std::uniform_real_distribution<double>()(dropout_rng_) <
                               params_.dropout_probability;
  if (InEpisode(truth.t_s)) {
    ++stats_.dropped_episode;
    return std::nullopt;
  }
  if (lost_random) {
    ++stats_.dropped_random;
    return std::nullopt;
  }
  CortexSample s = truth;
  // MoCap jitter on the measured pose (velocities are the Ground Station's job).
  if (params_.position_jitter_std_m > 0.0) {
    std::normal_distribution<double> n(0.0, params_.position_jitter_std_m);
    for (int i = 0; i < 3; ++i) s.p_ned_m[i] += n(jitter_rng_);
  }
  if (params_.angle_jitter_std_rad > 0.0) {
    std::normal_distribution<double> n(0.0, params_.angle_jitter_std_rad);
    s.euler_rad[0] = WrapPi(s.euler_rad[0] + n(jitter_rng_));
    s.euler_rad[1] = std::max(-kPi / 2, std::min(kPi / 2, s.euler_rad[1] + n(jitter_rng_)));
    s.euler_rad[2] = WrapPi(s.euler_rad[2] + n(jitter_rng_));
  }
  return s;
}

}  // namespace hexsim::groundstation
