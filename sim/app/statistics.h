// The statistics of Monte Carlo campaigns: sample moments and percentiles of a metric
// over runs, the Wilson score interval of a success rate, and Welch's two-sample t test
// that a statistical golden uses to tell a tuning change from seed noise.
#pragma once

#include <cstddef>
#include <vector>

namespace hexsim::app {

/// Summary of one metric over the runs that produced it.
struct SampleSummary {
  size_t n = 0;       ///< finite values
  double mean = 0.0;  ///< NaN (like every field below) when n = 0
  double std = 0.0;   ///< sample standard deviation (n - 1 in the denominator; 0 when n = 1)
  double min = 0.0;
  double p5 = 0.0;    ///< percentiles, linear between the closest ranks
  double p50 = 0.0;
  double p95 = 0.0;
  double p99 = 0.0;
  double max = 0.0;
};

/// Summarises the finite values of `values` (NaN and infinities are left out).
SampleSummary Summarize(const std::vector<double>& values);

/// The `q`-th percentile (0-100) of `sorted` (ascending, not empty), linear between
/// the closest ranks: rank q/100 x (n - 1).
double Percentile(const std::vector<double>& sorted, double q);

/// Wilson score interval of a success rate.
struct RateInterval {
  double rate = 0.0;  ///< successes / trials (NaN without trials)
  double lo = 0.0;    ///< 0 without trials
  double hi = 1.0;    ///< 1 without trials
};

/// The 95 % Wilson score interval (z = 1.959964) of `successes` out of `trials`.
/// Precondition: successes <= trials.
RateInterval WilsonInterval95(size_t successes, size_t trials);

/// Result of a t test of a difference of means (Welch's, or the paired test).
struct TTestResult {
  double t = 0.0;         ///< (mean_b - mean_a) / standard error of the difference
  double dof = 0.0;       ///< degrees of freedom (Welch-Satterthwaite, or n - 1 paired)
  double p_value = 1.0;   ///< two-sided
  double diff_lo = 0.0;   ///< the (1 - alpha) confidence interval of mean_b - mean_a
  double diff_hi = 0.0;
};

/// Welch's t test of mean_b - mean_a from each sample's mean, sample std and size, with
/// the two-sided (1 - alpha) interval of the difference. Two samples of zero spread give
/// p = 1 when their means are equal, else p = 0. Preconditions: n_a, n_b >= 2,
/// 0 < alpha < 1.
TTestResult WelchTTest(double mean_a, double std_a, size_t n_a, double mean_b, double std_b, size_t n_b,
                       double alpha);

/// The paired t test of the mean of `differences` (b_i - a_i of the same seeds) against
/// 0, with the two-sided (1 - alpha) interval of that mean. Differences that are all
/// zero give p = 1; exactly equal nonzero ones (no spread), p = 0. Preconditions: at
/// least 2 differences, all finite; 0 < alpha < 1.
TTestResult PairedTTest(const std::vector<double>& differences, double alpha);

/// Student's t distribution with `dof` degrees of freedom: P(|T| >= |t|).
/// Precondition: dof > 0.
double StudentTwoSidedP(double t, double dof);

/// The t with P(|T| >= t) = `p` for `dof` degrees of freedom (bisection on
/// StudentTwoSidedP). Preconditions: 0 < p < 1, dof > 0.
double StudentCritical(double p, double dof);

/// The regularized incomplete beta function I_x(a, b). Preconditions: a, b > 0,
/// 0 <= x <= 1.
double RegularizedIncompleteBeta(double a, double b, double x);

}  // namespace hexsim::app
