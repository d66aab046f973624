#include "sim/app/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "bridge/wire/check.h"

namespace hexsim::app {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kZ95 = 1.959963984540054;  // the standard normal's 97.5 % quantile

// The continued fraction of I_x(a, b) (for x below (a + 1) / (a + b + 2), where it
// converges fast), by the modified Lentz method:
// 1 / (1 + d1 / (1 + d2 / (1 + ...))) with
// d(2m+1) = -(a + m)(a + b + m) x / ((a + 2m)(a + 2m + 1)),
// d(2m)   = m (b - m) x / ((a + 2m - 1)(a + 2m)).
double BetaContinuedFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  constexpr double kEps = 1e-15;
  double f = kTiny, c = f, d = 0.0;
  for (int j = 1; j < 10000; ++j) {
    double numerator = 1.0;
    if (j > 1) {
      const int k = j - 1;  // d_k
      const int m = k / 2;
      numerator = (k % 2 == 1) ? -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1))
                               : m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m));
    }
    d = 1.0 + numerator * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + numerator / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = c * d;
    f *= delta;
    if (std::fabs(delta - 1.0) < kEps) break;
  }
  return f;
}

}  // namespace

double Percentile(const std::vector<double>& sorted, double q) {
  HEXSIM_CHECK(!sorted.empty());
  const double rank = q / 100.0 * static_cast<double>(sorted.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(rank));
  if (below + 1 >= sorted.size()) return sorted.back();
  const double w = rank - static_cast<double>(below);
  return sorted[below] + w * (sorted[below + 1] - sorted[below]);
}

SampleSummary Summarize(const std::vector<double>& values) {
  std::vector<double> finite;
  for (double v : values) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  SampleSummary s;
  s.n = finite.size();
  if (finite.empty()) {
    s.mean = s.std = s.min = s.p5 = s.p50 = s.p95 = s.p99 = s.max = kNaN;
    return s;
  }
  // Summed in sorted order, so the result does not depend on the order of the runs.
  std::sort(finite.begin(), finite.end());
  double sum = 0.0;
  for (double v : finite) sum += v;
  s.mean = sum / static_cast<double>(s.n);
  double squares = 0.0;
  for (double v : finite) squares += (v - s.mean) * (v - s.mean);
  s.std = s.n > 1 ? std::sqrt(squares / static_cast<double>(s.n - 1)) : 0.0;
  s.min = finite.front();
  s.max = finite.back();
  s.p5 = Percentile(finite, 5);
  s.p50 = Percentile(finite, 50);
  s.p95 = Percentile(finite, 95);
  s.p99 = Percentile(finite, 99);
  return s;
}

RateInterval WilsonInterval95(size_t successes, size_t trials) {
  HEXSIM_CHECK(successes <= trials);
  RateInterval r;
  if (trials == 0) {
    r.rate = kNaN;
    return r;
  }
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double z2 = kZ95 * kZ95;
  const double denominator = 1.0 + z2 / n;
  const double center = (p + z2 / (2.0 * n)) / denominator;
  const double half = kZ95 / denominator * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n));
  r.rate = p;
  r.lo = std::max(0.0, center - half);
  r.hi = std::min(1.0, center + half);
  return r;
}

double RegularizedIncompleteBeta(double a, double b, double x) {
  HEXSIM_CHECK(a > 0.0 && b > 0.0 && x >= 0.0 && x <= 1.0);
  if (x == 0.0 || x == 1.0) return x;
  if (x > (a + 1.0) / (a + b + 2.0)) return 1.0 - RegularizedIncompleteBeta(b, a, 1.0 - x);
  const double log_front = a * std::log(x) + b * std::log1p(-x) -
                           (std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b));
  return std::exp(log_front) / a * BetaContinuedFraction(a, b, x);
}

double StudentTwoSidedP(double t, double dof) {
  HEXSIM_CHECK(dof > 0.0);
  if (std::isnan(t)) return kNaN;
  if (std::isinf(t)) return 0.0;
  return RegularizedIncompleteBeta(dof / 2.0, 0.5, dof / (dof + t * t));
}

double StudentCritical(double p, double dof) {
  HEXSIM_CHECK(p > 0.0 && p < 1.0 && dof > 0.0);
  double lo = 0.0, hi = 1.0;
  while (StudentTwoSidedP(hi, dof) > p) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (StudentTwoSidedP(mid, dof) > p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TTestResult WelchTTest(double mean_a, double std_a, size_t n_a, double mean_b, double std_b, size_t n_b,
                       double alpha) {
  HEXSIM_CHECK(n_a >= 2 && n_b >= 2 && alpha > 0.0 && alpha < 1.0);
  TTestResult r;
  const double va = std_a * std_a / static_cast<double>(n_a);
  const double vb = std_b * std_b / static_cast<double>(n_b);
  const double diff = mean_b - mean_a;
  const double se = std::sqrt(va + vb);
  if (se == 0.0) {
    r.t = diff == 0.0 ? 0.0 : std::copysign(std::numeric_limits<double>::infinity(), diff);
    r.dof = static_cast<double>(n_a + n_b - 2);
    r.p_value = diff == 0.0 ? 1.0 : 0.0;
    r.diff_lo = r.diff_hi = diff;
    return r;
  }
  r.t = diff / se;
  r.dof = (va + vb) * (va + vb) /
          (va * va / static_cast<double>(n_a - 1) + vb * vb / static_cast<double>(n_b - 1));
  r.p_value = StudentTwoSidedP(r.t, r.dof);
  const double critical = StudentCritical(alpha, r.dof);
  r.diff_lo = diff - critical * se;
  r.diff_hi = diff + critical * se;
  return r;
}

TTestResult PairedTTest(const std::vector<double>& differences, double alpha) {
  HEXSIM_CHECK(differences.size() >= 2 && alpha > 0.0 && alpha < 1.0);
  const SampleSummary d = Summarize(differences);
  HEXSIM_CHECK(d.n == differences.size());
  TTestResult r;
  r.dof = static_cast<double>(d.n - 1);
  const double se = d.std / std::sqrt(static_cast<double>(d.n));
  if (se == 0.0) {
    r.t = d.mean == 0.0 ? 0.0 : std::copysign(std::numeric_limits<double>::infinity(), d.mean);
    r.p_value = d.mean == 0.0 ? 1.0 : 0.0;
    r.diff_lo = r.diff_hi = d.mean;
    return r;
  }
  r.t = d.mean / se;
  r.p_value = StudentTwoSidedP(r.t, r.dof);
  const double critical = StudentCritical(alpha, r.dof);
  r.diff_lo = d.mean - critical * se;
  r.diff_hi = d.mean + critical * se;
  return r;
}

}  // namespace hexsim::app
