// The LiPo flight pack: open-circuit voltage against state of charge, internal
// resistance, and the current the motors and the avionics draw from it.
//
// The pack is cells in series, each with the open-circuit voltage OCV(SoC) of a
// piecewise-linear table, and one series resistance R for the whole pack:
//
//   V = cells OCV(SoC) - I R                  terminal voltage
//   I = P_mech / (eta V) + I_avionics         the motors' electrical draw plus the avionics
//   dSoC/dt = -I / capacity
//
// P_mech is the rotors' mechanical power (sum of k_M omega^2 times the shaft speed,
// sim/motor_model.h) and eta the motor and ESC efficiency. The V-I relation is solved
// exactly at each instant: substituting I gives V^2 - (E - R I_av) V + R P_mech / eta = 0
// with E = cells OCV(SoC), whose larger root is the operating point. A demand beyond the
// pack's maximum power (negative discriminant) is served at the maximum-power point
// V = (E - R I_av) / 2, where the pack delivers the most it can. The state of charge is
// integrated explicitly, one physics step at a time, with the current at the step's start.
//
// Plain C++; the pack's parameters are <custom> numerics of models/hexakopter.xml (read
// by sim/model_params.h ReadBatteryParams) that a scenario's `battery:` keys override.
#pragma once

#include <array>
#include <limits>
#include <vector>

#include "bridge/schema/schema.h"

namespace hexsim::sim {

/// One row of the per-cell open-circuit voltage table: state of charge [0-1] and voltage [V].
using OcvRow = std::array<double, 2>;

/// The pack. A default-constructed BatteryParams leaves every pack value to the model
/// (NaN numbers, 0 cells, an empty OCV table; see MergeBatteryParams), which is how a
/// scenario's `battery:` section holds the keys it gives; initial_soc has its own default.
struct BatteryParams {
  static constexpr double kFromModel = std::numeric_limits<double>::quiet_NaN();

  int cells = 0;                                  ///< cells in series [-] (0: the model's)
  double capacity_mAh = kFromModel;               ///< charge of a full pack [mAh]
  double internal_resistance_ohm = kFromModel;    ///< series resistance of the pack [ohm]
  double efficiency = kFromModel;                 ///< motor and ESC efficiency, mechanical / electrical [-]
  double avionics_current_A = kFromModel;         ///< constant draw of the electronics [A]
  /// Terminal voltage at which the model's k_F holds, i.e. at which a rotor spins at its
  /// motor setpoint; also the voltage of the ideal supply [V].
  double nominal_voltage_V = kFromModel;
  std::vector<OcvRow> ocv_cell_V;                 ///< per-cell OCV against SoC, SoC rising from 0 to 1
  double initial_soc = 1.0;                       ///< state of charge at the start of the flight [0-1]
};

/// The schema of BatteryParams (bridge/schema/schema.h): a scenario's `battery:` keys.
/// Values left out of a scenario are not written back (NaN, 0 cells, an empty table);
/// the ranges reject what no pack has, ValidateBatteryParams checks the rest.
template <class V>
void VisitParams(V& v, BatteryParams& p) {
  if (V::kReads || p.cells > 0) v.Int("cells", p.cells, 1, 24);
  v.Num("capacity_mAh", p.capacity_mAh, 1e-3, 1e7);
  v.Num("internal_resistance_ohm", p.internal_resistance_ohm, 0, 100);
  v.Num("efficiency", p.efficiency, 0.01, 1);
  v.Num("avionics_current_A", p.avionics_current_A, 0, 1000);
  v.Num("nominal_voltage_V", p.nominal_voltage_V, 0.1, 1000);
  if (V::kReads || !p.ocv_cell_V.empty()) v.Rows("ocv_cell_V", p.ocv_cell_V, 0, 10);
  v.Num("initial_soc", p.initial_soc, 0, 1);
}

/// Whether the flight has a battery, and the pack values its scenario gives.
struct BatteryOptions {
  /// False: an ideal supply at the model's nominal voltage (`battery: none`), the
  /// World's default; a scenario that leaves `battery:` out has the pack
  /// (app::DefaultScenarioWorld).
  bool enabled = false;
  BatteryParams given;  ///< values that replace the model's (only with enabled)
};

/// `model` with every value that `given` sets (finite numbers, cells > 0, a non-empty
/// table, and initial_soc always) put in its place.
BatteryParams MergeBatteryParams(const BatteryParams& model, const BatteryParams& given);

/// Checks every value `params` sets (a default BatteryParams passes; a merged one sets
/// all); throws hexsim::InputError naming the key ("battery.KEY must be ..."): cells
/// 1-24, capacity_mAh > 0, internal_resistance_ohm >= 0, efficiency in (0, 1],
/// avionics_current_A >= 0, nominal_voltage_V > 0, initial_soc in [0, 1], and an OCV
/// table of at least two rows whose SoC rises strictly from 0 to 1 and whose voltage is
/// positive and never falls.
void ValidateBatteryParams(const BatteryParams& params);

/// The per-cell open-circuit voltage at `soc` [V], linear between the table's rows;
/// `soc` is clamped to [0, 1]. Precondition: params passed ValidateBatteryParams.
double CellOpenCircuitVoltage_V(const BatteryParams& params, double soc);

/// The pack at one instant.
struct BatteryState {
  double soc = 1.0;        ///< state of charge [0-1]
  double voltage_V = 0.0;  ///< terminal voltage [V]
  double current_A = 0.0;  ///< current drawn from the pack [A]
};

/// The terminal voltage and current of a pack at `soc` delivering `p_mech_W` of rotor
/// mechanical power (exact root of the V-I relation above; the maximum-power point
/// beyond the pack's limit). Preconditions: params passed ValidateBatteryParams,
/// p_mech_W >= 0 (checked, aborts).
BatteryState BatteryOutput(const BatteryParams& params, double soc, double p_mech_W);

/// The ideal supply: the nominal voltage whatever the load, the current that
/// `p_mech_W` needs at it, and a state of charge that stays at 1.
BatteryState IdealSupply(const BatteryParams& params, double p_mech_W);

/// The state of charge after drawing `current_A` for `dt_s` from `soc`, not below 0.
/// Precondition: params passed ValidateBatteryParams, dt_s >= 0 (checked, aborts).
double DischargedSoc(const BatteryParams& params, double soc, double current_A, double dt_s);

}  // namespace hexsim::sim
