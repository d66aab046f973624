// The Ground Station emulator's seeded draws (bridge/groundstation/random.cc): stream
// seeds are SplitMix64, repeat for a seed and give uncorrelated streams; the truncated
// normal and the exponential have the moments of their distributions.
#include "bridge/groundstation/random.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bitset>
#include <cmath>
#include <random>
#include <set>
#include <vector>

namespace hexsim::groundstation {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kDraws = 200000;

struct Moments {
  double mean = 0.0;
  double std = 0.0;
  double min = INFINITY;
};

template <typename Draw>
Moments MomentsOf(Draw draw, int n) {
  double sum = 0.0, sum_sq = 0.0;
  Moments m;
  for (int i = 0; i < n; ++i) {
    const double x = draw();
    sum += x;
    sum_sq += x * x;
    m.min = std::min(m.min, x);
  }
  m.mean = sum / n;
  m.std = std::sqrt(sum_sq / n - m.mean * m.mean);
  return m;
}

// Pearson correlation of the first `n` standard normal draws of two generators.
double Correlation(std::mt19937_64 a, std::mt19937_64 b, int n) {
  std::normal_distribution<double> normal_a, normal_b;
  double sab = 0.0, saa = 0.0, sbb = 0.0, sa = 0.0, sb = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = normal_a(a), y = normal_b(b);
    sa += x;
    sb += y;
    sab += x * y;
    saa += x * x;
    sbb += y * y;
  }
  const double cov = sab / n - (sa / n) * (sb / n);
  return cov / std::sqrt((saa / n - (sa / n) * (sa / n)) * (sbb / n - (sb / n) * (sb / n)));
}

TEST(StreamSeedTest, IsSplitMix64OfTheSeedAdvancedByTheStream) {
  // SplitMix64 seeded with 0 gives 0xE220A8397B1DCDAF first and 0x6E789E6AA1B965F4
  // second: streams 0 and 1 of seed 0.
  EXPECT_EQ(StreamSeed(0, 0), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(StreamSeed(0, 1), 0x6E789E6AA1B965F4ULL);
}

TEST(StreamSeedTest, RepeatsForASeedAndDiffersAcrossSeedsAndStreams) {
  EXPECT_EQ(StreamSeed(42, 3), StreamSeed(42, 3));
  std::set<uint64_t> seen;
  for (uint64_t seed = 0; seed < 64; ++seed) {
    for (uint64_t stream = 0; stream < 16; ++stream) seen.insert(StreamSeed(seed, stream));
  }
  EXPECT_EQ(seen.size(), 64u * 16u);
}

TEST(StreamSeedTest, OneSeedBitChangesAboutHalfTheBits) {
  // GIVEN every single-bit change of a scenario seed
  double flipped = 0.0;
  int fewest = 64;
  for (int bit = 0; bit < 64; ++bit) {
    const uint64_t diff = StreamSeed(7, 2) ^ StreamSeed(7 ^ (1ULL << bit), 2);
    const int n = static_cast<int>(std::bitset<64>(diff).count());
    flipped += n;
    fewest = std::min(fewest, n);
  }
  // THEN the stream seed changes in about 32 of its 64 bits, never in only a few.
  EXPECT_NEAR(flipped / 64.0, 32.0, 3.0);
  EXPECT_GE(fewest, 16);
}

TEST(StreamSeedTest, NamedStreamsAndAdjacentSeedsAreUncorrelated) {
  constexpr int n = 100000;
  const double bound = 5.0 / std::sqrt(static_cast<double>(n));
  // Two streams of one seed (e.g. noise and delay of one Ground Station).
  EXPECT_LT(std::fabs(Correlation(std::mt19937_64(StreamSeed(3, 0)), std::mt19937_64(StreamSeed(3, 1)), n)),
            bound);
  // One stream of two adjacent scenario seeds.
  EXPECT_LT(std::fabs(Correlation(std::mt19937_64(StreamSeed(3, 0)), std::mt19937_64(StreamSeed(4, 0)), n)),
            bound);
  // The check can fail: a generator is fully correlated with itself.
  EXPECT_NEAR(Correlation(std::mt19937_64(StreamSeed(3, 0)), std::mt19937_64(StreamSeed(3, 0)), n), 1.0, 1e-12);
}

TEST(TruncatedNormalTest, ZeroStdReturnsTheMeanClampedAtZero) {
  std::mt19937_64 rng(1);
  const std::mt19937_64 before = rng;
  EXPECT_EQ(TruncatedNormal(rng, 0.19, 0.0), 0.19);
  EXPECT_EQ(TruncatedNormal(rng, 0.0, 0.0), 0.0);
  EXPECT_TRUE(rng == before);  // no draw consumed
}

TEST(TruncatedNormalTest, FarFromZeroHasTheMomentsOfTheNormal) {
  // The report's link delay, 0.19 +- 0.06 s: truncation at 0 is 3.2 std away.
  std::mt19937_64 rng(5);
  const Moments m = MomentsOf([&] { return TruncatedNormal(rng, 0.19, 0.06); }, kDraws);
  const double sem = 0.06 / std::sqrt(static_cast<double>(kDraws));
  EXPECT_NEAR(m.mean, 0.19, 5.0 * sem);
  EXPECT_NEAR(m.std, 0.06, 0.06 * 0.01);
  EXPECT_GE(m.min, 0.0);
}

TEST(TruncatedNormalTest, AtZeroMeanIsTheHalfNormal) {
  // Half of the draws are redrawn: mean std sqrt(2/pi), variance std^2 (1 - 2/pi).
  std::mt19937_64 rng(6);
  const Moments m = MomentsOf([&] { return TruncatedNormal(rng, 0.0, 2.0); }, kDraws);
  EXPECT_NEAR(m.mean, 2.0 * std::sqrt(2.0 / kPi), 0.01);
  EXPECT_NEAR(m.std, 2.0 * std::sqrt(1.0 - 2.0 / kPi), 0.01);
  EXPECT_GE(m.min, 0.0);
  EXPECT_LT(m.min, 1e-3);  // draws reach down to the truncation
}

TEST(TruncatedNormalTest, RepeatsForASeed) {
  std::mt19937_64 a(StreamSeed(9, 1)), b(StreamSeed(9, 1));
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(TruncatedNormal(a, 0.01, 0.02), TruncatedNormal(b, 0.01, 0.02)) << i;
}

TEST(ExponentialTest, HasTheMomentsAndTailOfTheExponential) {
  std::mt19937_64 rng(8);
  std::vector<double> x(kDraws);
  for (double& v : x) v = Exponential(rng, 2.5);
  const Moments m = MomentsOf([&, i = 0]() mutable { return x[i++]; }, kDraws);
  EXPECT_NEAR(m.mean, 2.5, 5.0 * 2.5 / std::sqrt(static_cast<double>(kDraws)));
  EXPECT_NEAR(m.std, 2.5, 2.5 * 0.02);
  EXPECT_GT(m.min, 0.0);
  // P(X > mean) = 1/e.
  const double above = static_cast<double>(std::count_if(x.begin(), x.end(), [](double v) { return v > 2.5; }));
  EXPECT_NEAR(above / kDraws, std::exp(-1.0), 0.005);
}

TEST(ExponentialTest, RepeatsForASeed) {
  std::mt19937_64 a(StreamSeed(9, 4)), b(StreamSeed(9, 4));
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(Exponential(a, 0.3), Exponential(b, 0.3)) << i;
}

}  // namespace
}  // namespace hexsim::groundstation
