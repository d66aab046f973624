#include "bridge/groundstation/random.h"

#include <algorithm>

#include "bridge/wire/check.h"

namespace hexsim::groundstation {

uint64_t StreamSeed(uint64_t seed, uint64_t stream) {
  // SplitMix64 of seed + golden-ratio multiples of the stream index.
  uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double TruncatedNormal(std::mt19937_64& rng, double mean, double std) {
  HEXSIM_CHECK(std >= 0.0);
  if (std == 0.0) return std::max(mean, 0.0);
  HEXSIM_CHECK(mean > -3.0 * std);
  std::normal_distribution<double> normal(mean, std);
  for (;;) {
    const double x = normal(rng);
    if (x >= 0.0) return x;
  }
}

double Exponential(std::mt19937_64& rng, double mean_s) {
  HEXSIM_CHECK(mean_s > 0.0);
  return std::exponential_distribution<double>(1.0 / mean_s)(rng);
}

}  // namespace hexsim::groundstation
