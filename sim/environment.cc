#include "sim/environment.h"

#include <algorithm>
#include <cmath>

#include "bridge/wire/check.h"

namespace hexsim::sim {

void ValidateEnvironment(const EnvironmentOptions& o) {
  RequireEach(o.wind_world_m_s, "EnvironmentOptions.wind_world_m_s", RequireFinite);
  RequireFiniteNonNegative(o.gust_std_m_s, "EnvironmentOptions.gust_std_m_s");
  RequireFinitePositive(o.gust_tau_s, "EnvironmentOptions.gust_tau_s");
}

Environment::Environment(const EnvironmentOptions& options, double dt_s) : options_(options) {
  HEXSIM_CHECK(dt_s > 0.0);
  ValidateEnvironment(options_);
  // Exact discretisation: x' = phi x + sigma sqrt(1 - phi^2) n keeps the variance sigma^2.
  phi_ = std::exp(-dt_s / options_.gust_tau_s);
  drive_ = options_.gust_std_m_s * std::sqrt(std::max(0.0, 1.0 - phi_ * phi_));
  Reset();
}

void Environment::Reset() {
  rng_.seed(options_.seed);
  gust_world_m_s_.setZero();
  if (options_.gust_std_m_s > 0.0) {
    // Start in the stationary distribution.
    for (int k = 0; k < 3; ++k) gust_world_m_s_[k] = options_.gust_std_m_s * normal_(rng_);
  }
}

void Environment::Advance() {
  if (options_.gust_std_m_s <= 0.0) return;
  for (int k = 0; k < 3; ++k) gust_world_m_s_[k] = phi_ * gust_world_m_s_[k] + drive_ * normal_(rng_);
}

double GroundEffectGain(double height_m, double prop_radius_m) {
  // Cheeseman and Bennett (1955), limited to z >= R/2.
  const double z = std::max(height_m, 0.5 * prop_radius_m);
  const double ratio = prop_radius_m / (4.0 * z);
  return 1.0 / (1.0 - ratio * ratio);
}

}  // namespace hexsim::sim
