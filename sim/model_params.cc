#include "sim/model_params.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <cmath>
#include <sstream>
#include <vector>

#include "bridge/wire/check.h"
#include "bridge/wire/constants.h"

namespace hexsim::sim {

namespace {

constexpr double kLengthTolerance_m = 1e-3;
constexpr double kAngleTolerance_rad = 1e-3;

std::string Describe(const std::string& source, const std::string& what) {
  return source + ": " + what;
}

std::string NumericItem(const std::string& name) {
  return "<custom><numeric name=\"" + name + "\">";
}

// One scalar <custom> numeric with its accepted range.
struct ScalarSpec {
  const char* name;
  double VehicleParams::*field;
  double min;
  double max;
  bool min_exclusive;
};

const ScalarSpec kScalars[] = {
    {"k_F", &VehicleParams::k_F, 0.0, 1.0, true},
    {"k_M", &VehicleParams::k_M, 0.0, 1.0, false},
    {"lambda_1", &VehicleParams::lambda_1, 0.0, 1.0, false},
    {"lambda_2_prime", &VehicleParams::lambda_2_prime, -1.0, 1.0, false},
    {"mu_1", &VehicleParams::mu_1, -1.0, 1.0, false},
    {"mu_2_prime", &VehicleParams::mu_2_prime, -1.0, 1.0, false},
    {"k_m", &VehicleParams::k_m_per_s, 0.0, 1e4, true},
    {"motor_min", &VehicleParams::motor_min, 0.0, 255.0, false},
    {"motor_max", &VehicleParams::motor_max, 0.0, 255.0, true},
    {"arm_length", &VehicleParams::arm_length_m, 0.0, 10.0, true},
    {"alpha", &VehicleParams::alpha_rad, 0.0, kPi / 2.0, true},
    {"h", &VehicleParams::h_m, -1.0, 1.0, false},
    {"prop_radius", &VehicleParams::prop_radius_m, 0.0, 10.0, true},
    {"omega_rad_s_per_unit", &VehicleParams::omega_rad_s_per_unit, 0.0, 1e4, true},
};
constexpr const char* kEpsilonName = "epsilon";

// The values of numeric `name`, or throws naming it when absent.
std::vector<double> NumericData(const mjModel* m, const std::string& source, const std::string& name) {
  const int id = mj_name2id(m, mjOBJ_NUMERIC, name.c_str());
  if (id < 0) throw ModelError(Describe(source, "missing " + NumericItem(name)));
  const int adr = m->numeric_adr[id];
  const int size = m->numeric_size[id];
  std::vector<double> values(m->numeric_data + adr, m->numeric_data + adr + size);
  for (int k = 0; k < size; ++k) {
    if (!std::isfinite(values[k])) {
      throw ModelError(Describe(source, NumericItem(name) + " value " + std::to_string(k) + " is not finite"));
    }
  }
  return values;
}

void CheckRange(const std::string& source, const ScalarSpec& spec, double value) {
  const bool low = spec.min_exclusive ? value <= spec.min : value < spec.min;
  if (!std::isfinite(value) || low || value > spec.max) {
    std::ostringstream msg;
    msg << NumericItem(spec.name) << " = " << value << " is out of range "
        << (spec.min_exclusive ? "(" : "[") << spec.min << ", " << spec.max << "]";
    throw ModelError(Describe(source, msg.str()));
  }
}

int FindSite(const mjModel* m, const std::string& source, const std::string& name, int body_id) {
  const int id = mj_name2id(m, mjOBJ_SITE, name.c_str());
  if (id < 0) throw ModelError(Describe(source, "missing <site name=\"" + name + "\">"));
  if (m->site_bodyid[id] != body_id) {
    throw ModelError(Describe(source, "<site name=\"" + name + "\"> must be a direct child of body \"" +
                                          kVehicleBodyName + "\""));
  }
  return id;
}

Eigen::Vector3d Vec(const mjtNum* v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

}  // namespace

std::string DefaultRoomModelPath() { return HEXSIM_SOURCE_DIR "/models/mocap_room.xml"; }

std::string DefaultVehicleModelPath() { return HEXSIM_SOURCE_DIR "/models/hexakopter.xml"; }

std::vector<std::string> VehicleOverrideNames() {
  std::vector<std::string> names;
  for (const ScalarSpec& spec : kScalars) names.emplace_back(spec.name);
  names.emplace_back(kMassOverrideKey);
  return names;
}

ModelNominals ReadModelNominals(const std::string& room_xml_path) {
  char error[1024] = "";
  mjModel* m = mj_loadXML(room_xml_path.c_str(), nullptr, error, sizeof error);
  if (m == nullptr) throw ModelError(Describe(room_xml_path, error[0] != '\0' ? error : "cannot load"));
  ModelNominals nominals;
  try {
    const int body = mj_name2id(m, mjOBJ_BODY, kVehicleBodyName);
    if (body < 0) throw ModelError(Describe(room_xml_path, std::string("no body \"") + kVehicleBodyName + "\""));
    for (const ScalarSpec& spec : kScalars) {
      const std::vector<double> data = NumericData(m, room_xml_path, spec.name);
      if (data.size() != 1) {
        throw ModelError(Describe(room_xml_path, NumericItem(spec.name) + " must have exactly one value"));
      }
      nominals.vehicle[spec.name] = data[0];
    }
    nominals.vehicle[kMassOverrideKey] = m->body_subtreemass[body];
    nominals.battery = ReadBatteryParams(m, room_xml_path);
  } catch (...) {
    mj_deleteModel(m);
    throw;
  }
  mj_deleteModel(m);
  return nominals;
}

VehicleParams ReadVehicleParams(const mjModel* m, const std::string& source,
                                const std::map<std::string, double>& overrides) {
  VehicleParams p;
  // Reject override keys that name nothing we read.
  for (const auto& [key, value] : overrides) {
    if (key == kMassOverrideKey) continue;
    bool known = false;
    for (const ScalarSpec& spec : kScalars) known = known || key == spec.name;
    if (!known) {
      throw ModelError(Describe(source, "vehicle override \"" + key + "\" is not a scalar " +
                                            NumericItem(key) + " of the model"));
    }
  }
  // Scalars: present, one value, finite, in range (after any override).
  for (const ScalarSpec& spec : kScalars) {
    const std::vector<double> data = NumericData(m, source, spec.name);
    if (data.size() != 1) {
      throw ModelError(Describe(source, NumericItem(spec.name) + " must have exactly one value, has " +
                                            std::to_string(data.size())));
    }
    double value = data[0];
    const auto it = overrides.find(spec.name);
    if (it != overrides.end()) value = it->second;
    CheckRange(source, spec, value);
    p.*spec.field = value;
  }
  if (p.motor_min >= p.motor_max) {
    throw ModelError(Describe(source, NumericItem("motor_min") + " must be below " + NumericItem("motor_max")));
  }
  // Spin directions: six values, each +1 or -1, three of each (eq. (16)).
  const std::vector<double> eps = NumericData(m, source, kEpsilonName);
  if (eps.size() != kNumRotors) {
    throw ModelError(Describe(source, NumericItem(kEpsilonName) + " must have 6 values, has " +
                                          std::to_string(eps.size())));
  }
  double sum = 0.0;
  for (int i = 0; i < kNumRotors; ++i) {
    if (eps[i] != 1.0 && eps[i] != -1.0) {
      throw ModelError(Describe(source, NumericItem(kEpsilonName) + " value " + std::to_string(i) +
                                            " must be +1 or -1"));
    }
    p.epsilon[i] = eps[i];
    sum += eps[i];
  }
  if (sum != 0.0) {
    throw ModelError(Describe(source, NumericItem(kEpsilonName) + " must have three +1 and three -1"));
  }
  // Mass: the vehicle's subtree.
  const int body = mj_name2id(m, mjOBJ_BODY, kVehicleBodyName);
  if (body < 0) throw ModelError(Describe(source, std::string("missing <body name=\"") + kVehicleBodyName + "\">"));
  p.mass_kg = m->body_subtreemass[body];
  return p;
}

BatteryParams ReadBatteryParams(const mjModel* m, const std::string& source) {
  // One value each, except the table's two columns.
  auto scalar = [&](const char* name) {
    const std::vector<double> data = NumericData(m, source, name);
    if (data.size() != 1) {
      throw ModelError(Describe(source, NumericItem(name) + " must have exactly one value, has " +
                                            std::to_string(data.size())));
    }
    return data[0];
  };
  BatteryParams p;
  const double cells = scalar("battery_cells");
  if (cells != std::round(cells) || cells < 1.0 || cells > 24.0) {
    throw ModelError(Describe(source, NumericItem("battery_cells") + " must be a whole number of cells, 1-24"));
  }
  p.cells = static_cast<int>(cells);
  p.capacity_mAh = scalar("battery_capacity_mAh");
  p.internal_resistance_ohm = scalar("battery_internal_resistance_ohm");
  p.efficiency = scalar("battery_efficiency");
  p.avionics_current_A = scalar("battery_avionics_current_A");
  p.nominal_voltage_V = scalar("battery_nominal_voltage_V");
  const std::vector<double> soc = NumericData(m, source, "battery_ocv_soc");
  const std::vector<double> volts = NumericData(m, source, "battery_ocv_cell_V");
  if (soc.size() != volts.size()) {
    throw ModelError(Describe(source, NumericItem("battery_ocv_soc") + " and " + NumericItem("battery_ocv_cell_V") +
                                          " must have the same length"));
  }
  for (size_t k = 0; k < soc.size(); ++k) p.ocv_cell_V.push_back({soc[k], volts[k]});
  // The same rules as a scenario's values; the message names the model's item.
  try {
    ValidateBatteryParams(p);
  } catch (const InputError& e) {
    throw ModelError(Describe(source, std::string("battery <custom> numerics: ") + e.what()));
  }
  return p;
}

VehicleGeometry ReadVehicleGeometry(const mjModel* m, const std::string& source) {
  VehicleGeometry g;
  // The vehicle body and its free joint.
  g.body_id = mj_name2id(m, mjOBJ_BODY, kVehicleBodyName);
  if (g.body_id < 0) {
    throw ModelError(Describe(source, std::string("missing <body name=\"") + kVehicleBodyName + "\">"));
  }
  if (m->body_jntnum[g.body_id] != 1 || m->jnt_type[m->body_jntadr[g.body_id]] != mjJNT_FREE ||
      m->body_parentid[g.body_id] != 0) {
    throw ModelError(Describe(source, std::string("body \"") + kVehicleBodyName +
                                          "\" must be a child of the world with exactly one <freejoint>"));
  }
  for (int b = 0; b < m->nbody; ++b) {
    if (m->body_parentid[b] == g.body_id && b != g.body_id) {
      throw ModelError(Describe(source, std::string("body \"") + kVehicleBodyName +
                                            "\" must be one rigid body without child bodies"));
    }
  }
  const int jnt = m->body_jntadr[g.body_id];
  g.qpos_adr = m->jnt_qposadr[jnt];
  g.dof_adr = m->jnt_dofadr[jnt];
  if (m->body_mass[g.body_id] <= 0.0) {
    throw ModelError(Describe(source, std::string("body \"") + kVehicleBodyName + "\" has no mass"));
  }
  g.com_body_m = Vec(m->body_ipos + 3 * g.body_id);

  // Rotor hubs and thrust axes (site z), relative to the CoM.
  for (int i = 0; i < kNumRotors; ++i) {
    const std::string name = "rotor" + std::to_string(i + 1);
    const int site = FindSite(m, source, name, g.body_id);
    g.r_rotor_com_body_m[i] = Vec(m->site_pos + 3 * site) - g.com_body_m;
    mjtNum mat[9];
    mju_quat2Mat(mat, m->site_quat + 4 * site);
    g.axis_rotor_body[i] = Eigen::Vector3d(mat[2], mat[5], mat[8]).normalized();
  }
  const int imu = FindSite(m, source, kImuSiteName, g.body_id);
  g.r_imu_com_body_m = Vec(m->site_pos + 3 * imu) - g.com_body_m;

  // The floor, when the model has one.
  g.floor_geom_id = mj_name2id(m, mjOBJ_GEOM, kFloorGeomName);
  if (g.floor_geom_id >= 0) {
    if (m->geom_type[g.floor_geom_id] != mjGEOM_PLANE || m->geom_bodyid[g.floor_geom_id] != 0) {
      throw ModelError(Describe(source, std::string("<geom name=\"") + kFloorGeomName +
                                            "\"> must be a plane in the world body"));
    }
    g.floor_z_m = m->geom_pos[3 * g.floor_geom_id + 2];
  }
  return g;
}

void CheckVehicleGeometry(const VehicleParams& p, const VehicleGeometry& g, const std::string& source) {
  // The geometric centre A: centroid of the hubs.
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& r : g.r_rotor_com_body_m) a += r / kNumRotors;
  auto fail = [&](const std::string& item, double model_value, double geometry_value) {
    std::ostringstream msg;
    msg << item << " = " << model_value << " disagrees with the rotor sites and centre of mass ("
        << geometry_value << ")";
    throw ModelError(Describe(source, msg.str()));
  };
  if (std::hypot(a.x(), a.y()) > kLengthTolerance_m) {
    fail("centre of mass offset from the vertical axis through A [m]", 0.0, std::hypot(a.x(), a.y()));
  }
  // h: A above the CoM (body z up).
  if (std::abs(a.z() - p.h_m) > kLengthTolerance_m) fail(NumericItem("h"), p.h_m, a.z());
  for (int i = 0; i < kNumRotors; ++i) {
    const Eigen::Vector3d ag = g.r_rotor_com_body_m[i] - a;
    const std::string rotor = "rotor" + std::to_string(i + 1);
    if (std::abs(ag.z()) > kLengthTolerance_m) fail("height of " + rotor + " above A [m]", 0.0, ag.z());
    const double l1 = std::hypot(ag.x(), ag.y());
    if (std::abs(l1 - p.arm_length_m) > kLengthTolerance_m) fail(NumericItem("arm_length"), p.arm_length_m, l1);
    // Clockwise from forward seen from above: the FLU angle is -(i * 60 deg).
    const double expected = -i * kPi / 3.0;
    const double angle = std::atan2(ag.y(), ag.x());
    if (std::abs(std::remainder(angle - expected, 2.0 * kPi)) > kAngleTolerance_rad) {
      fail("angle of " + rotor + " from forward [rad, FLU]", expected, angle);
    }
    // Arms off the x axis are at alpha from it (l_2 = l_1 sin alpha).
    if (i % 3 != 0) {
      const double alpha = std::atan2(std::abs(ag.y()), std::abs(ag.x()));
      if (std::abs(alpha - p.alpha_rad) > kAngleTolerance_rad) fail(NumericItem("alpha"), p.alpha_rad, alpha);
    }
  }
}

namespace {

// After a change of body masses or inertias: subtree masses, leaves first (bodies are
// numbered parents before children), and MuJoCo's constants that depend on them.
void RecomputeMassConstants(mjModel* m) {
  for (int b = 0; b < m->nbody; ++b) m->body_subtreemass[b] = m->body_mass[b];
  for (int b = m->nbody - 1; b > 0; --b) m->body_subtreemass[m->body_parentid[b]] += m->body_subtreemass[b];
  mjData* d = mj_makeData(m);
  mj_setConst(m, d);
  mj_deleteData(d);
}

// A geom or site placed at its body's inertial frame (sameframe 2) moves when that frame
// does: give it its full offset from the body frame (0) so that it stays where it is.
void DetachFromInertialFrames(mjModel* m) {
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_sameframe[g] == 2) m->geom_sameframe[g] = 0;
  }
  for (int i = 0; i < m->nsite; ++i) {
    if (m->site_sameframe[i] == 2) m->site_sameframe[i] = 0;
  }
}

// Body `b`'s inertial frame no longer coincides with its body frame: switch off the
// compiler's shortcuts that assumed it did (sameframe, a diagonal mass matrix), then
// recount the consecutive simple dofs as the compiler does.
void MarkInertialFrameMoved(mjModel* m, int b) {
  m->body_sameframe[b] = 0;
  m->body_simple[b] = 0;
  int count = 0;
  for (int i = m->nv - 1; i >= 0; --i) {
    count = m->body_simple[m->dof_bodyid[i]] ? count + 1 : 0;
    m->dof_simplenum[i] = count;
  }
  DetachFromInertialFrames(m);
}

// The inertia tensor about the CoM of body `b`, in the body frame.
Eigen::Matrix3d InertiaTensorBody(const mjModel* m, int b) {
  const mjtNum* q = m->body_iquat + 4 * b;
  const Eigen::Matrix3d R = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
  return R * Vec(m->body_inertia + 3 * b).asDiagonal() * R.transpose();
}

}  // namespace

void ScaleVehicleMass(mjModel* m, int body_id, double mass_kg, const std::string& source) {
  if (!std::isfinite(mass_kg) || mass_kg <= 0.0) {
    throw ModelError(Describe(source, std::string("vehicle override \"") + kMassOverrideKey + "\" = " +
                                          std::to_string(mass_kg) + " must be a positive mass"));
  }
  const double factor = mass_kg / m->body_subtreemass[body_id];
  m->body_mass[body_id] *= factor;
  for (int k = 0; k < 3; ++k) m->body_inertia[3 * body_id + k] *= factor;
  RecomputeMassConstants(m);
}

void ScaleVehicleInertia(mjModel* m, int body_id, const Eigen::Vector3d& scale_flu, const std::string& source) {
  HEXSIM_CHECK(scale_flu.allFinite() && scale_flu.minCoeff() > 0.0);
  // D I D in the body frame, then back to principal moments and axes (MuJoCo's form).
  const Eigen::Vector3d d = scale_flu.cwiseSqrt();
  const Eigen::Matrix3d scaled = d.asDiagonal() * InertiaTensorBody(m, body_id) * d.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scaled);
  HEXSIM_CHECK(eigen.info() == Eigen::Success);
  const Eigen::Vector3d moments = eigen.eigenvalues();
  Eigen::Matrix3d axes = eigen.eigenvectors();
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
  if (moments[0] + moments[1] < moments[2]) {
    std::ostringstream msg;
    msg << "vehicle inertia scaled by (" << scale_flu.x() << ", " << scale_flu.y() << ", " << scale_flu.z()
        << ") has principal moments " << moments[0] << ", " << moments[1] << ", " << moments[2]
        << " that violate the triangle inequality (no rigid body has them)";
    throw ModelError(Describe(source, msg.str()));
  }
  const Eigen::Quaterniond q(axes);
  const double quat[4] = {q.w(), q.x(), q.y(), q.z()};
  for (int k = 0; k < 3; ++k) m->body_inertia[3 * body_id + k] = moments[k];
  for (int k = 0; k < 4; ++k) m->body_iquat[4 * body_id + k] = quat[k];
  MarkInertialFrameMoved(m, body_id);
  RecomputeMassConstants(m);
}

void OffsetVehicleCom(mjModel* m, int body_id, const Eigen::Vector3d& offset_flu_m) {
  HEXSIM_CHECK(offset_flu_m.allFinite());
  for (int k = 0; k < 3; ++k) m->body_ipos[3 * body_id + k] += offset_flu_m[k];
  MarkInertialFrameMoved(m, body_id);
  RecomputeMassConstants(m);
}

void CopyBodyInertia(const mjModel& from, mjModel* to) {
  HEXSIM_CHECK(from.nbody == to->nbody);
  for (int b = 0; b < from.nbody; ++b) {
    to->body_mass[b] = from.body_mass[b];
    for (int k = 0; k < 3; ++k) {
      to->body_ipos[3 * b + k] = from.body_ipos[3 * b + k];
      to->body_inertia[3 * b + k] = from.body_inertia[3 * b + k];
    }
    for (int k = 0; k < 4; ++k) to->body_iquat[4 * b + k] = from.body_iquat[4 * b + k];
    // The compiler's shortcuts that depend on where the inertial frame is.
    to->body_sameframe[b] = from.body_sameframe[b];
    to->body_simple[b] = from.body_simple[b];
  }
  // A geom or site placed at `to`'s own inertial frame is not at the copied one.
  DetachFromInertialFrames(to);
  to->stat = from.stat;
  RecomputeMassConstants(to);
}

}  // namespace hexsim::sim
