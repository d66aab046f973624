// Seeded random draws shared by the Ground Station emulator's stages.
#pragma once

#include <cstdint>
#include <random>

namespace hexsim::groundstation {

/// Derives the seed of an independent random stream `stream` from a component's
/// `seed` (SplitMix64 finaliser), so that switching one corruption on or off does
/// not change the draws of the others.
uint64_t StreamSeed(uint64_t seed, uint64_t stream);

/// Draws from a normal distribution with `mean` and `std` truncated at 0 (negative
/// draws are redrawn). Preconditions (checked, abort): std >= 0, and mean > -3 std when
/// std > 0 (so the redraw loop ends quickly); std == 0 returns max(mean, 0).
double TruncatedNormal(std::mt19937_64& rng, double mean, double std);

/// Draws an exponential interval with mean `mean_s` (precondition, checked, aborts:
/// mean_s > 0).
double Exponential(std::mt19937_64& rng, double mean_s);

}  // namespace hexsim::groundstation
