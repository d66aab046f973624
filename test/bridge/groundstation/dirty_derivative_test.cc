#include "bridge/groundstation/dirty_derivative.h"

#include <gtest/gtest.h>

#include <cmath>

#include "bridge/wire/constants.h"

namespace hexsim::groundstation {
namespace {

TEST(DirtyDerivativeTest, TimeConstantFromCutoff) {
  EXPECT_NEAR(DirtyDerivative(2.0).tau_s(), 1.0 / (4.0 * kPi), 1e-15);
}

TEST(DirtyDerivativeTest, RampConvergesToItsSlope) {
  DirtyDerivative d(2.0);
  for (int k = 0; k <= 50; ++k) {
    const double t = 0.1 * k;
    d.Update(t, Eigen::Vector3d(0.5 * t, -2.0 * t, 1.0));
  }
  EXPECT_NEAR(d.value()[0], 0.5, 1e-9);
  EXPECT_NEAR(d.value()[1], -2.0, 1e-9);
  EXPECT_NEAR(d.value()[2], 0.0, 1e-12);
}

TEST(DirtyDerivativeTest, FirstSampleGivesZero) {
  DirtyDerivative d(2.0);
  EXPECT_EQ(d.Update(0.0, Eigen::Vector3d(5, 5, 5)), Eigen::Vector3d::Zero());
  d.Update(0.1, Eigen::Vector3d(6, 5, 5));
  EXPECT_GT(d.value()[0], 0.0);
  d.Reset();
  EXPECT_EQ(d.value(), Eigen::Vector3d::Zero());
  EXPECT_EQ(d.Update(0.2, Eigen::Vector3d(100, 0, 0)), Eigen::Vector3d::Zero());
}

// The frequency response of s / (tau s + 1): gain w / sqrt(1 + (w tau)^2) at 0.2 Hz
// (slow: nearly the true derivative) and strong attenuation relative to w well above
// the cutoff.
TEST(DirtyDerivativeTest, BandLimitedGain) {
  auto gain_at = [](double f_hz, double cutoff_hz, double ts) {
    DirtyDerivative d(cutoff_hz);
    double peak = 0;
    for (int k = 0; k < static_cast<int>(40.0 / ts); ++k) {
      const double t = k * ts;
      d.Update(t, Eigen::Vector3d(std::sin(2 * kPi * f_hz * t), 0, 0));
      if (t > 20.0) peak = std::max(peak, std::fabs(d.value()[0]));
    }
    return peak / (2 * kPi * f_hz);
  };
  EXPECT_NEAR(gain_at(0.2, 2.0, 0.005), 1.0 / std::sqrt(1.0 + 0.01), 0.01);
  EXPECT_LT(gain_at(10.0, 1.0, 0.005), 0.2);
}

TEST(DirtyDerivativeTest, CallerSuppliedDifferenceHandlesWrap) {
  DirtyDerivative d(2.0);
  d.Update(0.0, Eigen::Vector3d(0, 0, 3.1));
  const Eigen::Vector3d dy(0, 0, 0.1);  // 3.1 -> -3.083: a +0.1 step across the wrap
  d.Update(0.1, Eigen::Vector3d(0, 0, -3.083), &dy);
  EXPECT_GT(d.value()[2], 0.0);
  EXPECT_LT(d.value()[2], 1.0);
}

}  // namespace
}  // namespace hexsim::groundstation
