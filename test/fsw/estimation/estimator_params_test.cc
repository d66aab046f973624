#include "fsw/estimation/estimator_params.h"

#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace hexsim::fsw {
namespace {

// The message of the std::invalid_argument thrown for `p`, or "" when valid.
std::string ErrorOf(const EstimatorParams& p) {
  try {
    ValidateEstimatorParams(p);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(EstimatorParams, DefaultsAreValid) {
  EXPECT_EQ(ErrorOf(EstimatorParams{}), "");
}

TEST(EstimatorParams, EachBadValueIsNamed) {
  // GIVEN one bad field at a time
  // THEN the error names that field (and entry, for vectors)
  EstimatorParams p;
  p.mass_kg = -1.0;
  EXPECT_NE(ErrorOf(p).find("mass_kg"), std::string::npos) << ErrorOf(p);

  p = EstimatorParams{};
  p.R_cam_var[3] = 0.0;
  EXPECT_NE(ErrorOf(p).find("R_cam_var[3]"), std::string::npos) << ErrorOf(p);

  p = EstimatorParams{};
  p.G_diag_psd[5] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(ErrorOf(p).find("G_diag_psd[5]"), std::string::npos) << ErrorOf(p);

  p = EstimatorParams{};
  p.substeps = 0;
  EXPECT_NE(ErrorOf(p).find("substeps"), std::string::npos) << ErrorOf(p);

  p = EstimatorParams{};
  p.imu_gap_max_s = 0.05;  // below the hiccup threshold
  EXPECT_NE(ErrorOf(p).find("imu_gap_max_s"), std::string::npos) << ErrorOf(p);

  p = EstimatorParams{};
  p.max_delay_s = -0.1;
  EXPECT_NE(ErrorOf(p).find("max_delay_s"), std::string::npos) << ErrorOf(p);

  p = EstimatorParams{};
  p.init_camera_fixes = 0;
  EXPECT_NE(ErrorOf(p).find("init_camera_fixes"), std::string::npos) << ErrorOf(p);
}

}  // namespace
}  // namespace hexsim::fsw
