#include "sim/world.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "bridge/wire/check.h"
#include "sim/motor_model.h"
#include "sim/rotor_forces.h"

namespace hexsim::sim {

namespace {

using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

// Time a vehicle placed on the floor is given to settle into its contact equilibrium.
constexpr double kSettleTime_s = 0.5;
constexpr char kLoadErrorFallback[] = "MuJoCo could not load the model";

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

Eigen::Vector3d Vec(const mjtNum* v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

// The position of the `<mujoco ...>` root tag's closing '>' in `xml`, skipping
// comments; npos when there is none.
size_t RootTagEnd(const std::string& xml) {
  size_t at = 0;
  for (;;) {
    const size_t open = xml.find('<', at);
    if (open == std::string::npos) return open;
    if (xml.compare(open, 4, "<!--") == 0) {
      at = xml.find("-->", open);
      if (at == std::string::npos) return at;
      continue;
    }
    if (xml.compare(open, 7, "<mujoco") == 0) return xml.find('>', open);
    at = open + 1;
  }
}

// The model the physics steps: the same MJCF compiled with <compiler
// discardvisual="true"/>, which keeps only the geoms that can collide (the feet and
// the floor in mocap_room.xml). MuJoCo computes the pose of every geom at every step,
// and the vehicle has some 60 visual-only ones: a step in the air takes 1.3 us
// instead of 2.1 us without them. MuJoCo computes the inertia from the geoms it keeps,
// so the bodies' masses and inertias are copied from `full`, the model as written.
// Returns nullptr when such a model cannot be made or does not have the bodies,
// joints and sites of `full`; the physics then steps `full` itself.
mjModel* LoadWithoutVisualGeoms(const std::string& path, const mjModel& full) {
  std::ifstream in(path, std::ios::binary);
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t root_end = RootTagEnd(xml);
  if (!in.good() && !in.eof()) return nullptr;
  if (root_end == std::string::npos) return nullptr;
  xml.insert(root_end + 1, "<compiler discardvisual=\"true\"/>");
  // The edited text stands in for the file (MuJoCo looks up the file's name without its
  // directory in the VFS first); included files are still read from the directory.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const std::string name = std::filesystem::path(path).filename().string();
  if (mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(xml.size())) != 0) return nullptr;
  const int index = mj_findFileVFS(vfs.get(), name.c_str());
  if (index < 0) return nullptr;
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1024] = "";
  mjModel* m = mj_loadXML(path.c_str(), vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (m == nullptr) return nullptr;
  if (error[0] != '\0' || m->nbody != full.nbody || m->njnt != full.njnt || m->nq != full.nq ||
      m->nv != full.nv || m->nsite != full.nsite || m->npair != full.npair) {
    mj_deleteModel(m);
    return nullptr;
  }
  CopyBodyInertia(full, m);
  return m;
}

// The lowest point of the vehicle's collision geoms along body z, relative to the body
// point `ref_body_m`.
double ContactBottomZ(const mjModel* m, const VehicleGeometry& g, const Eigen::Vector3d& ref_body_m) {
  double bottom = 0.0;
  bool found = false;
  for (int i = 0; i < m->ngeom; ++i) {
    if (m->geom_bodyid[i] != g.body_id) continue;
    bool collides = m->geom_contype[i] != 0 || m->geom_conaffinity[i] != 0;
    for (int p = 0; p < m->npair && !collides; ++p) {
      collides = m->pair_geom1[p] == i || m->pair_geom2[p] == i;
    }
    if (!collides) continue;
    const double reach = m->geom_type[i] == mjGEOM_SPHERE ? m->geom_size[3 * i] : m->geom_rbound[i];
    const double z = m->geom_pos[3 * i + 2] - ref_body_m.z() - reach;
    bottom = found ? std::min(bottom, z) : z;
    found = true;
  }
  return bottom;
}

// Checks the vehicle mismatch of `options` that needs no model (InputError).
void ValidateVehicleMismatch(const WorldOptions& options) {
  for (int k = 0; k < 3; ++k) {
    const std::string axis = "[" + std::to_string(k) + "]";
    RequireFinitePositive(options.inertia_scale[k], "WorldOptions.inertia_scale" + axis);
    RequireFinite(options.com_offset_flu_m[k], "WorldOptions.com_offset_flu_m" + axis);
  }
  for (int i = 0; i < kNumRotors; ++i) {
    RequireFiniteNonNegative(options.motor_thrust_scale[i],
                             "WorldOptions.motor_thrust_scale[" + std::to_string(i) + "]");
  }
}

}  // namespace

struct World::Impl {
  Impl(std::unique_ptr<mjModel, ModelDeleter> model, const VehicleParams& p, const VehicleGeometry& g,
        const Eigen::Vector3d& com_offset_flu_m, const EnvironmentOptions& env,
        const BatteryParams& pack, bool pack_enabled)
      : m(std::move(model)),
        d(mj_makeData(m.get())),
        params(p),
        geometry(g),
        com_offset_body_m(com_offset_flu_m),
        battery_params(pack),
        battery_enabled(pack_enabled),
        dt_s(m->opt.timestep),
        decay(MotorDecay(p, m->opt.timestep)),
        environment(env, m->opt.timestep),
        contact_bottom_z_m(ContactBottomZ(m.get(), g, g.com_body_m - com_offset_flu_m)) {}

  std::unique_ptr<mjModel, ModelDeleter> m;       // the physics: collision geoms only
  std::unique_ptr<mjModel, ModelDeleter> visual;  // every geom, for drawing
  std::unique_ptr<mjData, DataDeleter> d;
  VehicleParams params;
  VehicleGeometry geometry;            // about the actual CoM
  Eigen::Vector3d com_offset_body_m;   // actual minus modelled CoM, body FLU
  BatteryParams battery_params;
  bool battery_enabled;  // false: the ideal supply
  BatteryState supply;   // at the current instant
  double dt_s;
  double decay;  // exp(-k_m dt), eq. (15)
  MotorState motors;
  Environment environment;
  double contact_bottom_z_m;
  int64_t steps = 0;

  RowMajor3 R_world_body() const { return Eigen::Map<const RowMajor3>(d->xmat + 9 * geometry.body_id); }
  Eigen::Vector3d w_body() const { return Vec(d->qvel + geometry.dof_adr + 3); }
  // CoM minus body origin, world frame.
  Eigen::Vector3d r_com_world() const {
    return Vec(d->xipos + 3 * geometry.body_id) - Vec(d->xpos + 3 * geometry.body_id);
  }
  // The modelled CoM (the truth point, TruthState) minus the body origin, world frame.
  Eigen::Vector3d r_ref_world() const { return r_com_world() - R_world_body() * com_offset_body_m; }
  // Velocity of the point body origin + r_world, world frame (the free joint's linear
  // velocity is the body origin's).
  Eigen::Vector3d v_point_world(const Eigen::Vector3d& r_world) const {
    const Eigen::Vector3d w_world = R_world_body() * w_body();
    return Vec(d->qvel + geometry.dof_adr) + w_world.cross(r_world);
  }
  Eigen::Vector3d v_com_world() const { return v_point_world(r_com_world()); }

  // Rotor forces for the current kinematics into xfrc_applied (world frame, at the CoM).
  void ApplyRotorWrench() {
    const RowMajor3 R = R_world_body();
    RotorInputs in;
    in.omega = motors.omega;
    in.failed = motors.failed;
    in.w_flu_rad_s = w_body();
    in.v_air_flu_m_s = R.transpose() * (v_com_world() - environment.wind_world_m_s());
    if (environment.options().ground_effect) {
      const double com_z = d->xipos[3 * geometry.body_id + 2];
      for (int i = 0; i < kNumRotors; ++i) {
        const double hub_z = com_z + (R * geometry.r_rotor_com_body_m[i]).z();
        in.thrust_gain[i] = GroundEffectGain(hub_z - geometry.floor_z_m, params.prop_radius_m);
      }
    }
    const BodyWrench w = RotorWrench(params, geometry.r_rotor_com_body_m, geometry.axis_rotor_body, in);
    Eigen::Map<Eigen::Vector3d> force(d->xfrc_applied + 6 * geometry.body_id);
    Eigen::Map<Eigen::Vector3d> torque(d->xfrc_applied + 6 * geometry.body_id + 3);
    force = R * w.force_body_N;
    torque = R * w.torque_body_N_m;
  }

  // The supply's voltage and current for the current motor speeds and state of charge.
  void UpdateSupply() {
    const double p_mech_W = RotorMechanicalPower_W(params, motors);
    supply = battery_enabled ? BatteryOutput(battery_params, supply.soc, p_mech_W)
                             : IdealSupply(battery_params, p_mech_W);
  }

  // Everything MuJoCo computes for the current qpos/qvel, with the rotor wrench in between.
  void Forward() {
    mjModel* model = m.get();
    mjData* data = d.get();
    mj_step1(model, data);  // positions, contacts, velocities
    ApplyRotorWrench();
    UpdateSupply();
    mj_fwdActuation(model, data);
    mj_fwdAcceleration(model, data);
    mj_fwdConstraint(model, data);
    mj_sensorAcc(model, data);
    mj_checkAcc(model, data);
  }

  // Places the modelled CoM at p with attitude q and the given velocities.
  void Place(const Eigen::Vector3d& p_world_m, const Eigen::Quaterniond& q_in, const Eigen::Vector3d& v_world_m_s,
             const Eigen::Vector3d& w_flu_rad_s) {
    const Eigen::Quaterniond q = q_in.normalized();
    const Eigen::Vector3d r_ref_world = q * (geometry.com_body_m - com_offset_body_m);
    mjtNum* qpos = d->qpos + geometry.qpos_adr;
    mjtNum* qvel = d->qvel + geometry.dof_adr;
    const Eigen::Vector3d origin = p_world_m - r_ref_world;
    const Eigen::Vector3d v_origin = v_world_m_s - (q * w_flu_rad_s).cross(r_ref_world);
    for (int k = 0; k < 3; ++k) {
      qpos[k] = origin[k];
      qvel[k] = v_origin[k];
      qvel[3 + k] = w_flu_rad_s[k];
    }
    qpos[3] = q.w();
    qpos[4] = q.x();
    qpos[5] = q.y();
    qpos[6] = q.z();
  }

  // Back to t = 0 with the vehicle at rest at p, motors at `omega`.
  void ResetTo(const Eigen::Vector3d& p_world_m, double yaw_rad, double omega) {
    mj_resetData(m.get(), d.get());
    steps = 0;
    d->time = 0.0;
    Place(p_world_m, Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ())),
          Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    const double omega_set = ClampSetpoint(omega, params);
    motors = MotorState{};
    motors.omega.fill(omega_set);
    motors.omega_des.fill(omega_set);
    supply.soc = battery_enabled ? battery_params.initial_soc : 1.0;
    environment.Reset();
    Forward();
  }

  void Step() {
    // Semi-implicit Euler with the accelerations computed for the current state.
    mj_Euler(m.get(), d.get());
    ++steps;
    d->time = static_cast<double>(steps) * dt_s;
    // eq. (15) at the supply's voltage, the battery and the gusts over the same step
    // (the ideal supply's ratio is exactly 1).
    AdvanceMotors(decay, supply.voltage_V / battery_params.nominal_voltage_V, &motors);
    if (battery_enabled) supply.soc = DischargedSoc(battery_params, supply.soc, supply.current_A, dt_s);
    environment.Advance();
    Forward();
  }
};

World::World() = default;
World::~World() = default;

std::unique_ptr<World> World::Load(const std::string& room_xml_path, const WorldOptions& options) {
  if (!std::isfinite(options.timestep_s) || options.timestep_s <= 0.0 || options.timestep_s > 0.01) {
    ThrowFieldError("WorldOptions.timestep_s", "in (0, 0.01] s", options.timestep_s);
  }
  ValidateEnvironment(options.environment);
  ValidateVehicleMismatch(options);

  // Compile the MJCF; MuJoCo's error buffer names the element and line.
  char error[1024] = "";
  std::unique_ptr<mjModel, ModelDeleter> visual(mj_loadXML(room_xml_path.c_str(), nullptr, error, sizeof error));
  if (!visual) throw ModelError(room_xml_path + ": " + (error[0] != '\0' ? error : kLoadErrorFallback));
  if (error[0] != '\0') throw ModelError(room_xml_path + ": MuJoCo compiler warning: " + error);
  if (visual->opt.integrator != mjINT_EULER) {
    throw ModelError(room_xml_path + ": <option integrator> must be \"Euler\" (the rotor forces are "
                                     "applied between MuJoCo's step stages)");
  }
  visual->opt.timestep = options.timestep_s;
  std::unique_ptr<mjModel, ModelDeleter> m(LoadWithoutVisualGeoms(room_xml_path, *visual));
  if (!m) m.reset(mj_copyModel(nullptr, visual.get()));
  m->opt.timestep = options.timestep_s;

  // Vehicle geometry, mass override, parameters, and their consistency.
  const VehicleGeometry modelled = ReadVehicleGeometry(m.get(), room_xml_path);
  const int body = modelled.body_id;
  const auto mass = options.param_overrides.find(kMassOverrideKey);
  if (mass != options.param_overrides.end()) ScaleVehicleMass(m.get(), body, mass->second, room_xml_path);
  VehicleParams params = ReadVehicleParams(m.get(), room_xml_path, options.param_overrides);
  CheckVehicleGeometry(params, modelled, room_xml_path);

  // The vehicle as it differs from its model: inertia, CoM, rotor strengths. The rotor
  // lever arms are then read about the moved CoM.
  if (options.inertia_scale != Eigen::Vector3d::Ones()) {
    ScaleVehicleInertia(m.get(), body, options.inertia_scale, room_xml_path);
  }
  if (options.com_offset_flu_m.norm() >= params.arm_length_m) {
    ThrowFieldError("WorldOptions.com_offset_flu_m (length)", "shorter than arm_length",
                    options.com_offset_flu_m.norm());
  }
  if (options.com_offset_flu_m != Eigen::Vector3d::Zero()) OffsetVehicleCom(m.get(), body, options.com_offset_flu_m);
  const VehicleGeometry geometry = ReadVehicleGeometry(m.get(), room_xml_path);
  params.motor_thrust_scale = options.motor_thrust_scale;
  // The pack: the model's, with the values the options give (the ideal supply uses only
  // its nominal voltage and efficiency).
  BatteryParams pack = ReadBatteryParams(m.get(), room_xml_path);
  if (options.battery.enabled) {
    ValidateBatteryParams(options.battery.given);
    pack = MergeBatteryParams(pack, options.battery.given);
    ValidateBatteryParams(pack);
  }

  std::unique_ptr<World> world(new World());
  world->impl_ = std::make_unique<Impl>(std::move(m), params, geometry, options.com_offset_flu_m,
                                        options.environment, pack, options.battery.enabled);
  world->impl_->supply.soc = options.battery.enabled ? pack.initial_soc : 1.0;
  world->impl_->visual = std::move(visual);
  // Start from the model's own initial pose, at rest, motors off.
  world->impl_->Forward();
  return world;
}

const VehicleParams& World::params() const { return impl_->params; }

const BatteryParams& World::battery_params() const { return impl_->battery_params; }

const BatteryState& World::battery() const { return impl_->supply; }

const RotorArray& World::motor_setpoints() const { return impl_->motors.omega_des; }

void World::SetMotorSetpoints(const RotorArray& omega_des) {
  for (int i = 0; i < kNumRotors; ++i) impl_->motors.omega_des[i] = ClampSetpoint(omega_des[i], impl_->params);
}

void World::SetMotorSpeeds(const RotorArray& omega) {
  for (int i = 0; i < kNumRotors; ++i) {
    impl_->motors.omega_des[i] = ClampSetpoint(omega[i], impl_->params);
    impl_->motors.omega[i] = impl_->motors.omega_des[i];
  }
  impl_->Forward();
}

void World::SetMotorFailed(int index, bool failed) {
  HEXSIM_CHECK_MSG(index >= 0 && index < kNumRotors, "motor index outside 0-5");
  impl_->motors.failed[index] = failed;
}

void World::SetEnvironment(const EnvironmentOptions& environment) {
  impl_->environment = Environment(environment, impl_->dt_s);
  impl_->Forward();
}

void World::Reset(const Eigen::Vector3d& p_world_m, double yaw_rad, double omega) {
  impl_->ResetTo(p_world_m, yaw_rad, omega);
}

void World::ResetOnFloor(double x_m, double y_m, double yaw_rad) {
  Impl& s = *impl_;
  // Feet just touching the floor, motors off.
  const Eigen::Vector3d p(x_m, y_m, s.geometry.floor_z_m - s.contact_bottom_z_m);
  s.ResetTo(p, yaw_rad, 0.0);
  if (s.geometry.floor_geom_id < 0) return;
  // Let the contacts settle, then start again at rest from there.
  const int settle_steps = static_cast<int>(std::ceil(kSettleTime_s / s.dt_s));
  for (int k = 0; k < settle_steps; ++k) s.Step();
  const TruthState settled = Truth();
  s.steps = 0;
  s.d->time = 0.0;
  s.Place(settled.p_world_m, settled.q_world_flu, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  mju_zero(s.d->qacc_warmstart, s.m->nv);
  s.supply.soc = s.battery_enabled ? s.battery_params.initial_soc : 1.0;
  s.environment.Reset();
  s.Forward();
}

void World::SetState(const Eigen::Vector3d& p_world_m, const Eigen::Quaterniond& q_world_flu,
                     const Eigen::Vector3d& v_world_m_s, const Eigen::Vector3d& w_flu_rad_s) {
  impl_->Place(p_world_m, q_world_flu, v_world_m_s, w_flu_rad_s);
  impl_->Forward();
}

void World::Step() { impl_->Step(); }

void World::StepTo(double t_s) {
  // The first step index at or after t_s, robust to rounding of t_s / dt.
  const double target = std::ceil(t_s / impl_->dt_s - 1e-9);
  while (static_cast<double>(impl_->steps) < target) impl_->Step();
}

double World::time_s() const { return static_cast<double>(impl_->steps) * impl_->dt_s; }

double World::timestep_s() const { return impl_->dt_s; }

double World::gravity_m_s2() const { return -impl_->m->opt.gravity[2]; }

TruthState World::Truth() const {
  const Impl& s = *impl_;
  const int body = s.geometry.body_id;
  const RowMajor3 R = s.R_world_body();
  TruthState t;
  t.t_s = time_s();
  t.p_world_m = Vec(s.d->xipos + 3 * body) - R * s.com_offset_body_m;
  const mjtNum* q = s.d->xquat + 4 * body;
  t.q_world_flu = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  t.w_flu_rad_s = s.w_body();
  t.v_world_m_s = s.v_point_world(s.r_ref_world());
  t.v_flu_m_s = R.transpose() * t.v_world_m_s;

  // Specific force at the IMU: its acceleration minus gravity, from MuJoCo's qacc (which
  // includes the contact forces), moved from the body origin to the IMU site.
  const Eigen::Vector3d w_world = R * t.w_flu_rad_s;
  const Eigen::Vector3d alpha_world = R * Vec(s.d->qacc + s.geometry.dof_adr + 3);
  const Eigen::Vector3d r_imu_world = s.r_com_world() + R * s.geometry.r_imu_com_body_m;
  const Eigen::Vector3d a_imu_world = Vec(s.d->qacc + s.geometry.dof_adr) + alpha_world.cross(r_imu_world) +
                                      w_world.cross(w_world.cross(r_imu_world));
  t.f_imu_flu_m_s2 = R.transpose() * (a_imu_world - Vec(s.m->opt.gravity));

  t.omega = s.motors.omega;
  t.omega_des = s.motors.omega_des;
  t.battery_V = s.supply.voltage_V;
  t.battery_current_A = s.supply.current_A;
  t.battery_soc = s.supply.soc;
  for (int c = 0; c < s.d->ncon && !t.on_ground; ++c) {
    const mjContact& con = s.d->contact[c];
    t.on_ground = s.m->geom_bodyid[con.geom1] == body || s.m->geom_bodyid[con.geom2] == body;
  }
  return t;
}

const mjModel* World::model() const { return impl_->m.get(); }

const mjModel* World::visual_model() const { return impl_->visual.get(); }

const mjData* World::data() const { return impl_->d.get(); }

}  // namespace hexsim::sim
