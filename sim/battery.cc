#include "sim/battery.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "bridge/wire/check.h"

namespace hexsim::sim {

namespace {

// Coulombs per mAh.
constexpr double kCoulombPerMah = 3.6;

bool Given(double value) { return !std::isnan(value); }

void CheckOcvTable(const std::vector<OcvRow>& table) {
  constexpr char kKey[] = "battery.ocv_cell_V";
  if (table.size() < 2) {
    throw InputError(std::string(kKey) + " must have at least two rows [soc, V], has " +
                     std::to_string(table.size()));
  }
  if (table.front()[0] != 0.0 || table.back()[0] != 1.0) {
    throw InputError(std::string(kKey) + " must run from SoC 0 to SoC 1");
  }
  for (size_t k = 0; k < table.size(); ++k) {
    const std::string row = std::string(kKey) + " row " + std::to_string(k);
    RequireFinitePositive(table[k][1], row + " voltage");
    if (k == 0) continue;
    if (!(table[k][0] > table[k - 1][0])) {
      throw InputError(row + ": SoC must rise strictly from row to row");
    }
    if (table[k][1] < table[k - 1][1]) {
      throw InputError(row + ": voltage must not fall as SoC rises (the table is not monotonic)");
    }
  }
}

}  // namespace

BatteryParams MergeBatteryParams(const BatteryParams& model, const BatteryParams& given) {
  BatteryParams p = model;
  if (given.cells > 0) p.cells = given.cells;
  if (Given(given.capacity_mAh)) p.capacity_mAh = given.capacity_mAh;
  if (Given(given.internal_resistance_ohm)) p.internal_resistance_ohm = given.internal_resistance_ohm;
  if (Given(given.efficiency)) p.efficiency = given.efficiency;
  if (Given(given.avionics_current_A)) p.avionics_current_A = given.avionics_current_A;
  if (Given(given.nominal_voltage_V)) p.nominal_voltage_V = given.nominal_voltage_V;
  if (!given.ocv_cell_V.empty()) p.ocv_cell_V = given.ocv_cell_V;
  p.initial_soc = given.initial_soc;
  return p;
}

void ValidateBatteryParams(const BatteryParams& p) {
  // Each value that is set; NaN, 0 cells and an empty table leave it to the model.
  if (p.cells != 0) RequireWithin(p.cells, 1, 24, "battery.cells");
  if (Given(p.capacity_mAh)) RequireFinitePositive(p.capacity_mAh, "battery.capacity_mAh");
  if (Given(p.internal_resistance_ohm)) {
    RequireFiniteNonNegative(p.internal_resistance_ohm, "battery.internal_resistance_ohm");
  }
  if (Given(p.efficiency)) {
    RequireFinitePositive(p.efficiency, "battery.efficiency");
    RequireWithin(p.efficiency, 0.0, 1.0, "battery.efficiency");
  }
  if (Given(p.avionics_current_A)) RequireFiniteNonNegative(p.avionics_current_A, "battery.avionics_current_A");
  if (Given(p.nominal_voltage_V)) RequireFinitePositive(p.nominal_voltage_V, "battery.nominal_voltage_V");
  RequireWithin(p.initial_soc, 0.0, 1.0, "battery.initial_soc");
  if (!p.ocv_cell_V.empty()) CheckOcvTable(p.ocv_cell_V);
}

double CellOpenCircuitVoltage_V(const BatteryParams& p, double soc) {
  // Linear between the two rows around soc (the table spans SoC 0 to 1).
  const std::vector<OcvRow>& t = p.ocv_cell_V;
  HEXSIM_CHECK(t.size() >= 2);
  const double s = std::clamp(soc, 0.0, 1.0);
  size_t k = 1;
  while (k + 1 < t.size() && t[k][0] < s) ++k;
  const double f = (s - t[k - 1][0]) / (t[k][0] - t[k - 1][0]);
  return t[k - 1][1] + f * (t[k][1] - t[k - 1][1]);
}

BatteryState BatteryOutput(const BatteryParams& p, double soc, double p_mech_W) {
  HEXSIM_CHECK(p_mech_W >= 0.0);
  // V^2 - (E - R I_av) V + R P / eta = 0: the larger root, or the maximum-power point.
  const double e_V = p.cells * CellOpenCircuitVoltage_V(p, soc);
  const double r = p.internal_resistance_ohm;
  const double p_elec_W = p_mech_W / p.efficiency;
  const double b_V = e_V - r * p.avionics_current_A;
  const double discriminant = b_V * b_V - 4.0 * r * p_elec_W;
  BatteryState s;
  s.soc = soc;
  s.voltage_V = 0.5 * (b_V + std::sqrt(std::max(0.0, discriminant)));
  if (s.voltage_V <= 0.0) {
    // Not even the avionics can be served: the pack is shorted through R.
    s.voltage_V = 0.0;
    s.current_A = r > 0.0 ? e_V / r : 0.0;
    return s;
  }
  s.current_A = p_elec_W / s.voltage_V + p.avionics_current_A;
  return s;
}

BatteryState IdealSupply(const BatteryParams& p, double p_mech_W) {
  BatteryState s;
  s.soc = 1.0;
  s.voltage_V = p.nominal_voltage_V;
  s.current_A = p_mech_W / (p.efficiency * p.nominal_voltage_V) + p.avionics_current_A;
  return s;
}

double DischargedSoc(const BatteryParams& p, double soc, double current_A, double dt_s) {
  HEXSIM_CHECK(dt_s >= 0.0);
  // dSoC/dt = -I / capacity, explicit over one step.
  return std::max(0.0, soc - current_A * dt_s / (p.capacity_mAh * kCoulombPerMah));
}

}  // namespace hexsim::sim
