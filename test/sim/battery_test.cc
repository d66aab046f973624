// Tests sim/battery.cc: the LiPo pack's OCV table, its V-I operating point, discharge,
// merging of a scenario's values into the model's and the checks naming the key.
#include "sim/battery.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "bridge/wire/check.h"

namespace hexsim::sim {
namespace {

using ::testing::HasSubstr;

// A 4S pack with a three-row table.
BatteryParams Pack() {
  BatteryParams p;
  p.cells = 4;
  p.capacity_mAh = 5000;
  p.internal_resistance_ohm = 0.05;
  p.efficiency = 0.7;
  p.avionics_current_A = 1.0;
  p.nominal_voltage_V = 14.8;
  p.ocv_cell_V = {{0.0, 3.0}, {0.5, 3.8}, {1.0, 4.2}};
  return p;
}

std::string Rejection(const BatteryParams& p) {
  try {
    ValidateBatteryParams(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CellOpenCircuitVoltage, InterpolatesLinearlyAndClampsSoc) {
  const BatteryParams p = Pack();
  EXPECT_DOUBLE_EQ(CellOpenCircuitVoltage_V(p, 0.0), 3.0);
  EXPECT_DOUBLE_EQ(CellOpenCircuitVoltage_V(p, 0.5), 3.8);
  EXPECT_DOUBLE_EQ(CellOpenCircuitVoltage_V(p, 1.0), 4.2);
  EXPECT_DOUBLE_EQ(CellOpenCircuitVoltage_V(p, 0.25), 3.4);
  EXPECT_DOUBLE_EQ(CellOpenCircuitVoltage_V(p, 0.75), 4.0);
  EXPECT_DOUBLE_EQ(CellOpenCircuitVoltage_V(p, -0.1), 3.0);
  EXPECT_DOUBLE_EQ(CellOpenCircuitVoltage_V(p, 1.2), 4.2);
}

TEST(BatteryOutput, SatisfiesBothHalvesOfTheViRelation) {
  // GIVEN random loads and states of charge (seeded)
  const BatteryParams p = Pack();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> soc(0.0, 1.0), power(0.0, 600.0);
  for (int k = 0; k < 200; ++k) {
    const double s = soc(rng), p_mech = power(rng);
    // WHEN the operating point is solved
    const BatteryState b = BatteryOutput(p, s, p_mech);
    // THEN V = cells OCV - I R and I = P / (eta V) + I_avionics
    EXPECT_NEAR(b.voltage_V, 4 * CellOpenCircuitVoltage_V(p, s) - b.current_A * 0.05, 1e-9);
    EXPECT_NEAR(b.current_A, p_mech / (0.7 * b.voltage_V) + 1.0, 1e-9);
    EXPECT_EQ(b.soc, s);
  }
}

TEST(BatteryOutput, BeyondTheMaximumPowerTheVoltageIsHalfTheSource) {
  BatteryParams p = Pack();
  p.avionics_current_A = 0.0;
  // E = 16.8 V, R = 0.05 ohm: at most E^2 / 4R = 1411 W electrical.
  const BatteryState b = BatteryOutput(p, 1.0, 5000.0);
  EXPECT_NEAR(b.voltage_V, 8.4, 1e-12);
}

TEST(IdealSupply, HoldsTheNominalVoltage) {
  const BatteryState b = IdealSupply(Pack(), 175.0);
  EXPECT_EQ(b.voltage_V, 14.8);
  EXPECT_NEAR(b.current_A, 175.0 / (0.7 * 14.8) + 1.0, 1e-12);
  EXPECT_EQ(b.soc, 1.0);
}

TEST(DischargedSoc, IntegratesTheCurrentAgainstTheCapacity) {
  const BatteryParams p = Pack();
  // 18 A for 1000 s from a 5000 mAh (18000 C) pack empties it exactly.
  EXPECT_NEAR(DischargedSoc(p, 1.0, 18.0, 500.0), 0.5, 1e-12);
  EXPECT_EQ(DischargedSoc(p, 0.1, 18.0, 500.0), 0.0);
}

TEST(MergeBatteryParams, GivenValuesReplaceTheModelsOthersStay) {
  BatteryParams given;
  given.capacity_mAh = 2200;
  given.initial_soc = 0.6;
  const BatteryParams merged = MergeBatteryParams(Pack(), given);
  EXPECT_EQ(merged.capacity_mAh, 2200);
  EXPECT_EQ(merged.initial_soc, 0.6);
  EXPECT_EQ(merged.cells, 4);
  EXPECT_EQ(merged.internal_resistance_ohm, 0.05);
  EXPECT_EQ(merged.ocv_cell_V.size(), 3u);
  EXPECT_EQ(Rejection(merged), "");
}

TEST(ValidateBatteryParams, DefaultAndCompletePacksPass) {
  EXPECT_EQ(Rejection(BatteryParams{}), "");
  EXPECT_EQ(Rejection(Pack()), "");
}

TEST(ValidateBatteryParams, BadValuesNameTheKey) {
  BatteryParams p = Pack();
  p.capacity_mAh = -5000;
  EXPECT_THAT(Rejection(p), HasSubstr("battery.capacity_mAh must be finite and > 0"));
  p = Pack();
  p.initial_soc = 1.5;
  EXPECT_THAT(Rejection(p), HasSubstr("battery.initial_soc must be within [0, 1]"));
  p = Pack();
  p.initial_soc = -0.1;
  EXPECT_THAT(Rejection(p), HasSubstr("battery.initial_soc"));
  p = Pack();
  p.efficiency = 1.2;
  EXPECT_THAT(Rejection(p), HasSubstr("battery.efficiency"));
  p = Pack();
  p.internal_resistance_ohm = -0.01;
  EXPECT_THAT(Rejection(p), HasSubstr("battery.internal_resistance_ohm"));
}

TEST(ValidateBatteryParams, OcvTableMustBeMonotonicFromSoc0To1) {
  BatteryParams p = Pack();
  p.ocv_cell_V = {{0.0, 3.0}, {0.5, 3.9}, {1.0, 3.8}};  // voltage falls
  EXPECT_THAT(Rejection(p), HasSubstr("battery.ocv_cell_V row 2: voltage must not fall"));
  p.ocv_cell_V = {{0.0, 3.0}, {0.6, 3.5}, {0.5, 3.8}, {1.0, 4.2}};  // SoC goes back
  EXPECT_THAT(Rejection(p), HasSubstr("battery.ocv_cell_V row 2: SoC must rise"));
  p.ocv_cell_V = {{0.1, 3.0}, {1.0, 4.2}};
  EXPECT_THAT(Rejection(p), HasSubstr("battery.ocv_cell_V must run from SoC 0 to SoC 1"));
  p.ocv_cell_V = {{0.0, 3.0}};
  EXPECT_THAT(Rejection(p), HasSubstr("battery.ocv_cell_V must have at least two rows"));
}

}  // namespace
}  // namespace hexsim::sim
