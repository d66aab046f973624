// The Cortex Server stage of the Ground Station emulator (report Section III-B1):
// MoCap truth in MuJoCo's frame becomes NED positions and ZYX Euler angles in
// radians. This is where the simulator's truth enters the report's frames (by the
// conversions of sim/frames.h); truth.csv is written from ToNed as well.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "bridge/groundstation/cortex_sample.h"
#include "bridge/schema/schema.h"
#include "sim/truth_state.h"

namespace hexsim::groundstation {

/// Converts truth in MuJoCo frames to a noise-free CortexSample: position NED, ZYX
/// Euler angles of body FRD w.r.t. NED (psi wrapped to [-pi, pi)), body velocity and
/// rates in FRD. Precondition: `truth.q_world_flu` is a unit quaternion.
CortexSample ToNed(const sim::TruthState& truth);

/// MoCap imperfections; every one is off by default.
struct CortexParams {
  double position_jitter_std_m = 0.0;  ///< white noise on n, e, d of each sample
  double angle_jitter_std_rad = 0.0;   ///< white noise on phi, theta, psi of each sample
  double dropout_probability = 0.0;    ///< independent chance that a sample is lost [0, 1]
  double dropout_rate_hz = 0.0;        ///< occlusion episodes per second (Poisson)
  double dropout_mean_s = 0.5;         ///< mean episode length (exponential) [s]
  uint64_t seed = 1;                   ///< seeds every draw of this stage
};

/// Throws hexsim::InputError naming the field and its value when a value is not finite
/// or out of range (negative std, probability outside [0, 1], negative rate,
/// non-positive mean).
void Validate(const CortexParams& params);

/// The schema of CortexParams (bridge/schema/schema.h): a scenario's `mocap:` keys.
/// The seed is derived from the run's seed, not read.
template <class V>
void VisitParams(V& v, CortexParams& p) {
  v.Num("position_jitter_std_m", p.position_jitter_std_m, 0, 1);
  v.Num("angle_jitter_std_rad", p.angle_jitter_std_rad, 0, 1);
  v.Num("dropout_probability", p.dropout_probability, 0, 1);
  v.Num("dropout_rate_hz", p.dropout_rate_hz, 0, 1000);
  v.Num("dropout_mean_s", p.dropout_mean_s, 1e-6, 1e6);
}

/// Counters of the Cortex stage.
struct CortexStats {
  uint64_t samples = 0;            ///< truth samples offered
  uint64_t dropped_random = 0;     ///< lost by dropout_probability
  uint64_t dropped_episode = 0;    ///< lost inside a random or scheduled occlusion
};

/// The Cortex stage: call Process with truth at the MoCap rate (200 Hz). Deterministic
/// for a given seed and call sequence.
class CortexStage {
 public:
  /// Throws hexsim::InputError (see Validate) for bad parameters.
  explicit CortexStage(const CortexParams& params = {});

  /// Converts `truth` (ToNed), adds jitter, and returns the sample, or nullopt when
  /// the sample is lost to a dropout. Precondition: calls in non-decreasing time.
  std::optional<CortexSample> Process(const sim::TruthState& truth) { return Process(ToNed(truth)); }
  /// The same for truth already converted: `truth_ned` = ToNed(truth).
  std::optional<CortexSample> Process(const CortexSample& truth_ned);

  /// Adds an occlusion from `start_s` for `duration_s` (a scenario's MoCap outage).
  void ScheduleDropout(double start_s, double duration_s);

  const CortexStats& stats() const { return stats_; }
  const CortexParams& params() const { return params_; }

 private:
  bool InEpisode(double t_s);

  CortexParams params_;
  CortexStats stats_;
  std::mt19937_64 jitter_rng_;
  std::mt19937_64 dropout_rng_;
  double next_episode_start_s_ = 0.0;
  double episode_end_s_ = -1.0;
  bool episodes_started_ = false;
  std::vector<std::pair<double, double>> scheduled_;  // [start, end)
};

}  // namespace hexsim::groundstation
