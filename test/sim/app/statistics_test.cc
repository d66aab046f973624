#include "sim/app/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace hexsim::app {
namespace {

// Reference values from SciPy 1.10 (scipy.special.betainc, scipy.stats.t) and NumPy's
// default (linear) percentile.

TEST(StatisticsTest, SummaryOfASampleLeavesOutNonFiniteValues) {
  const SampleSummary s = Summarize({10, 2, NAN, 4, 1, 3, INFINITY});
  EXPECT_EQ(s.n, 5u);
  EXPECT_DOUBLE_EQ(s.mean, 4.0);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(12.5));  // n - 1 in the denominator
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 10.0);
  EXPECT_DOUBLE_EQ(s.p5, 1.2);
  EXPECT_DOUBLE_EQ(s.p50, 3.0);
  EXPECT_DOUBLE_EQ(s.p95, 8.8);
  EXPECT_NEAR(s.p99, 9.76, 1e-12);
  const SampleSummary none = Summarize({NAN});
  EXPECT_EQ(none.n, 0u);
  EXPECT_TRUE(std::isnan(none.mean));
  EXPECT_EQ(Summarize({7}).std, 0.0);
}

TEST(StatisticsTest, TheSummaryDoesNotDependOnTheOrderOfTheRuns) {
  const SampleSummary a = Summarize({0.1, 0.7, 0.2, 1e-9, 0.3});
  const SampleSummary b = Summarize({0.3, 1e-9, 0.2, 0.7, 0.1});
  EXPECT_EQ(a.mean, b.mean);  // bit for bit
  EXPECT_EQ(a.std, b.std);
}

TEST(StatisticsTest, WilsonIntervalMatchesTheFormula) {
  const RateInterval r = WilsonInterval95(95, 100);
  EXPECT_DOUBLE_EQ(r.rate, 0.95);
  EXPECT_NEAR(r.lo, 0.8882495307680808, 1e-12);
  EXPECT_NEAR(r.hi, 0.9784563208456319, 1e-12);
  // All successes: the upper bound is 1, the lower one below it.
  const RateInterval all = WilsonInterval95(20, 20);
  EXPECT_DOUBLE_EQ(all.hi, 1.0);
  EXPECT_NEAR(all.lo, 0.8389, 1e-4);
  const RateInterval none = WilsonInterval95(0, 0);
  EXPECT_TRUE(std::isnan(none.rate));
  EXPECT_EQ(none.lo, 0.0);
  EXPECT_EQ(none.hi, 1.0);
}

TEST(StatisticsTest, IncompleteBetaAndStudentTMatchScipy) {
  EXPECT_NEAR(RegularizedIncompleteBeta(1, 1, 0.3), 0.3, 1e-14);
  EXPECT_NEAR(RegularizedIncompleteBeta(4, 4, 0.5), 0.5, 1e-14);
  EXPECT_NEAR(RegularizedIncompleteBeta(2.5, 3.5, 0.3), 0.2967529892956661, 1e-12);
  EXPECT_NEAR(RegularizedIncompleteBeta(30, 0.5, 0.9), 0.012282448499852758, 1e-12);
  EXPECT_NEAR(StudentTwoSidedP(1.0, 1.0), 0.5, 1e-12);  // Cauchy
  EXPECT_NEAR(StudentTwoSidedP(1.8257418583505538, 27.981818181818184), 0.07857958786913383, 1e-10);
  EXPECT_NEAR(StudentCritical(0.05, 10), 2.2281388519649385, 1e-9);
  EXPECT_EQ(StudentTwoSidedP(INFINITY, 5), 0.0);
}

TEST(StatisticsTest, WelchTestOfTwoSamples) {
  const TTestResult r = WelchTTest(0.0, 1.0, 10, 1.0, 2.0, 20, 0.01);
  EXPECT_NEAR(r.t, 1.8257418583505538, 1e-12);
  EXPECT_NEAR(r.dof, 27.981818181818184, 1e-9);
  EXPECT_NEAR(r.p_value, 0.07857958786913383, 1e-10);
  EXPECT_NEAR(r.diff_lo, 1.0 - 2.763392330555403 * std::sqrt(0.3), 1e-8);
  EXPECT_NEAR(r.diff_hi, 1.0 + 2.763392330555403 * std::sqrt(0.3), 1e-8);
  const TTestResult same = WelchTTest(1.0, 0.0, 5, 1.0, 0.0, 5, 0.05);
  EXPECT_EQ(same.p_value, 1.0);
  EXPECT_EQ(WelchTTest(1.0, 0.0, 5, 2.0, 0.0, 5, 0.05).p_value, 0.0);
}

TEST(StatisticsTest, PairedTestOfTheSameSeeds) {
  // SciPy: ttest_1samp([0.1, 0.3, -0.1, 0.5, 0.2], 0): t = 2.0, p = 0.1161165235168155;
  // t.ppf(0.975, 4) = 2.7764451051977987.
  const TTestResult r = PairedTTest({0.1, 0.3, -0.1, 0.5, 0.2}, 0.05);
  EXPECT_NEAR(r.t, 2.0, 1e-12);
  EXPECT_EQ(r.dof, 4.0);
  EXPECT_NEAR(r.p_value, 0.1161165235168155, 1e-10);
  const double se = std::sqrt(0.05 / 5.0);  // sample variance of the differences is 0.05
  EXPECT_NEAR(r.diff_lo, 0.2 - 2.7764451051977987 * se, 1e-9);
  EXPECT_EQ(PairedTTest({0.0, 0.0, 0.0}, 0.01).p_value, 1.0);
  EXPECT_LT(PairedTTest({0.2, 0.2, 0.2}, 0.01).p_value, 1e-12);  // 0 up to rounding
}

}  // namespace
}  // namespace hexsim::app
