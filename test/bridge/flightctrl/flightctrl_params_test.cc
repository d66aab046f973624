// Validation of the emulated board's parameters (bridge/flightctrl/flightctrl_params.cc):
// the defaults pass, every field out of its range is rejected with a message naming
// it, and the edges of each range are accepted.
#include "bridge/flightctrl/flightctrl_params.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hexsim::flightctrl {
namespace {

using ::testing::HasSubstr;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The message ValidateFlightCtrlParams throws for `p`, or "" when it accepts them.
std::string Rejection(const FlightCtrlParams& p) {
  try {
    ValidateFlightCtrlParams(p);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

struct Field {
  const char* name;
  double FlightCtrlParams::*member;
};

// Fields that must be finite and > 0.
const Field kPositive[] = {
    {"loop_period_s", &FlightCtrlParams::loop_period_s},
    {"debug_lapse_s", &FlightCtrlParams::debug_lapse_s},
    {"external_timeout_s", &FlightCtrlParams::external_timeout_s},
    {"motor_test_timeout_s", &FlightCtrlParams::motor_test_timeout_s},
    {"angle_rad_per_stick_unit", &FlightCtrlParams::angle_rad_per_stick_unit},
    {"yaw_rate_rad_s_per_stick_unit", &FlightCtrlParams::yaw_rate_rad_s_per_stick_unit},
    {"gas_min_unit", &FlightCtrlParams::gas_min_unit},
    {"motor_resolution_unit", &FlightCtrlParams::motor_resolution_unit},
};

// Fields that must be finite and >= 0.
const Field kNonNegative[] = {
    {"stick_p", &FlightCtrlParams::stick_p},
    {"angle_gain_unit_per_rad", &FlightCtrlParams::angle_gain_unit_per_rad},
    {"rate_gain_unit_per_rad_s", &FlightCtrlParams::rate_gain_unit_per_rad_s},
    {"angle_integral_gain_unit_per_rad_s", &FlightCtrlParams::angle_integral_gain_unit_per_rad_s},
    {"angle_integral_limit_unit", &FlightCtrlParams::angle_integral_limit_unit},
    {"attitude_limit_unit", &FlightCtrlParams::attitude_limit_unit},
    {"yaw_rate_gain_unit_per_rad_s", &FlightCtrlParams::yaw_rate_gain_unit_per_rad_s},
    {"yaw_rate_integral_gain_unit_per_rad", &FlightCtrlParams::yaw_rate_integral_gain_unit_per_rad},
    {"yaw_limit_unit", &FlightCtrlParams::yaw_limit_unit},
    {"integrator_min_gas_unit", &FlightCtrlParams::integrator_min_gas_unit},
    {"acc_correction_window", &FlightCtrlParams::acc_correction_window},
};

TEST(FlightCtrlParamsTest, DefaultsAreValidAndThoseOfTheStockBoard) {
  const FlightCtrlParams p;
  EXPECT_EQ(Rejection(p), "");
  EXPECT_EQ(p.baud, 57600);
  EXPECT_NEAR(1.0 / p.loop_period_s, 488.28125, 1e-9);  // 2 firmware ms of 1.024 ms
  EXPECT_EQ(p.gas_min_unit, 8.0);
  EXPECT_EQ(p.gas_max_unit, 230.0);
  EXPECT_GT(p.external_control, 128);  // Poti1: external control follows the switch
}

TEST(FlightCtrlParamsTest, PositiveFieldsRejectZeroNegativeAndNonFiniteNamingTheField) {
  for (const Field& f : kPositive) {
    for (double bad : {0.0, -1.0, kNan, kInf}) {
      FlightCtrlParams p;
      p.*f.member = bad;
      EXPECT_THAT(Rejection(p), HasSubstr(std::string("FlightCtrlParams.") + f.name + " must be finite and > 0"))
          << f.name << " = " << bad;
    }
    FlightCtrlParams p;
    p.*f.member = 1e-3;
    EXPECT_EQ(Rejection(p), "") << f.name;
  }
}

TEST(FlightCtrlParamsTest, NonNegativeFieldsAcceptZeroAndRejectNegativeAndNonFinite) {
  for (const Field& f : kNonNegative) {
    for (double bad : {-1e-9, kNan, kInf}) {
      FlightCtrlParams p;
      p.*f.member = bad;
      EXPECT_THAT(Rejection(p), HasSubstr(std::string("FlightCtrlParams.") + f.name + " must be finite and >= 0"))
          << f.name << " = " << bad;
    }
    FlightCtrlParams p;
    p.*f.member = 0.0;
    EXPECT_EQ(Rejection(p), "") << f.name;
  }
}

TEST(FlightCtrlParamsTest, BaudMustBeAStandardRate) {
  FlightCtrlParams p;
  p.baud = 57601;
  EXPECT_THAT(Rejection(p), HasSubstr("FlightCtrlParams.baud 57601 is not a standard serial rate"));
  for (int baud : {9600, 38400, 115200}) {
    p.baud = baud;
    EXPECT_EQ(Rejection(p), "") << baud;
  }
}

TEST(FlightCtrlParamsTest, GasMinMustBeBelowGasMaxAndGasMaxAtMost255) {
  FlightCtrlParams p;
  p.gas_min_unit = 100.0;
  p.gas_max_unit = 100.0;
  EXPECT_THAT(Rejection(p), HasSubstr("need 0 < gas_min_unit < gas_max_unit <= 255"));
  p.gas_max_unit = 255.5;
  EXPECT_THAT(Rejection(p), HasSubstr("gas_max_unit <= 255"));
  p.gas_max_unit = 0.0;
  EXPECT_THAT(Rejection(p), HasSubstr("FlightCtrlParams.gas_max_unit must be finite and > 0"));
  p.gas_max_unit = 255.0;
  EXPECT_EQ(Rejection(p), "");
}

TEST(FlightCtrlParamsTest, ExternalControlIsAByte) {
  FlightCtrlParams p;
  for (int bad : {-1, 256}) {
    p.external_control = bad;
    EXPECT_THAT(Rejection(p), HasSubstr("FlightCtrlParams.external_control must be within [0, 255], got " +
                                        std::to_string(bad)));
  }
  for (int good : {0, 129, 255}) {
    p.external_control = good;
    EXPECT_EQ(Rejection(p), "") << good;
  }
}

TEST(FlightCtrlParamsTest, AccCorrectionTauMayBeZeroOrNegativeButNotNan) {
  FlightCtrlParams p;
  p.acc_correction_tau_s = 0.0;  // correction off
  EXPECT_EQ(Rejection(p), "");
  p.acc_correction_tau_s = -1.0;
  EXPECT_EQ(Rejection(p), "");
  p.acc_correction_tau_s = kNan;
  EXPECT_THAT(Rejection(p), HasSubstr("FlightCtrlParams.acc_correction_tau_s must be finite"));
}

TEST(FlightCtrlParamsTest, LabelOverridesNeedAnAnalogIndexAndAtMost16Characters) {
  FlightCtrlParams p;
  p.label_overrides = {{0, "AngleNick"}, {31, "exactly16chars.."}};
  EXPECT_EQ(Rejection(p), "");
  p.label_overrides = {{32, "Motor7"}};
  EXPECT_THAT(Rejection(p), HasSubstr("FlightCtrlParams.label_overrides[32]"));
  p.label_overrides = {{-1, "Motor7"}};
  EXPECT_THAT(Rejection(p), HasSubstr("FlightCtrlParams.label_overrides[-1]"));
  p.label_overrides = {{20, "seventeen chars.."}};
  EXPECT_THAT(Rejection(p), HasSubstr("label_overrides[20]: index must be 0-31 and the label at most 16 "
                                      "characters, got 'seventeen chars..'"));
}

}  // namespace
}  // namespace hexsim::flightctrl
