// Optional environment effects on the rotors: constant wind, Gauss-Markov gusts, ground effect.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>

#include "sim/standard_normal.h"
#include "bridge/schema/schema.h"

namespace hexsim::sim {

/// Optional environment effects; each is off unless a caller turns it on.
struct EnvironmentOptions {
  Eigen::Vector3d wind_world_m_s = Eigen::Vector3d::Zero();  ///< constant wind (world frame)
  double gust_std_m_s = 0.0;         ///< std of the gust velocity (first-order Gauss-Markov), 0 = off
  double gust_tau_s = 2.0;           ///< correlation time of the gusts
  bool ground_effect = false;        ///< thrust gain near the floor (Cheeseman-Bennett)
  uint64_t seed = 1;                 ///< seeds the gust process
};

/// Checks `options`: finite wind, gust_std_m_s >= 0, gust_tau_s > 0.
/// Throws hexsim::InputError naming the offending field.
void ValidateEnvironment(const EnvironmentOptions& options);

/// The schema of the gust and ground-effect options (bridge/schema/schema.h): a
/// scenario's `environment:` keys. The wind is given there in NED (the scenario's
/// frame) and converted by the scenario loader; the seed is derived from the run's.
template <class V>
void VisitParams(V& v, EnvironmentOptions& o) {
  v.Num("gust_std_m_s", o.gust_std_m_s, 0, 20);
  v.Num("gust_tau_s", o.gust_tau_s, 1e-3, 1e3);
  v.Bool("ground_effect", o.ground_effect);
}

/// The air around the vehicle: wind velocity now, advanced one physics step at a time.
/// Gusts are three independent first-order Gauss-Markov processes (one per world axis)
/// with stationary standard deviation gust_std_m_s and correlation time gust_tau_s,
/// started from their stationary distribution, drawn from a std::mt19937_64 seeded by seed.
class Environment {
 public:
  /// Throws hexsim::InputError as ValidateEnvironment. Precondition (checked, aborts):
  /// dt_s > 0.
  Environment(const EnvironmentOptions& options, double dt_s);

  /// Restarts the gust process from the seed.
  void Reset();
  /// Advances the gusts by one step of dt_s (exact discretisation of the Gauss-Markov process).
  void Advance();

  /// Wind plus gust velocity, world frame [m/s].
  Eigen::Vector3d wind_world_m_s() const { return options_.wind_world_m_s + gust_world_m_s_; }
  const EnvironmentOptions& options() const { return options_; }

 private:
  EnvironmentOptions options_;
  double phi_ = 0.0;      // one-step correlation exp(-dt / tau)
  double drive_ = 0.0;    // one-step driving noise std
  std::mt19937_64 rng_;
  StandardNormal normal_;
  Eigen::Vector3d gust_world_m_s_ = Eigen::Vector3d::Zero();
};

/// Cheeseman-Bennett ground effect, T_in_ground / T_free = 1 / (1 - (R / 4z)^2), for a rotor
/// of radius `prop_radius_m` at height `height_m` above the floor. The height is limited
/// below to R / 2 (gain 4/3), where the formula leaves its range of validity; far above the
/// floor the gain tends to 1. Precondition: prop_radius_m > 0, not checked here (it runs
/// for every rotor at every physics step; the model loader checks the vehicle's radius).
double GroundEffectGain(double height_m, double prop_radius_m);

}  // namespace hexsim::sim
