#include "sim/render/renderer.h"

#include <GL/gl.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "bridge/wire/check.h"
#include "bridge/wire/constants.h"
#include "sim/frames.h"

namespace hexsim::render {

namespace {

// Rotor spin directions epsilon_i of eq. (2)/(12) when the model has no "epsilon"
// numeric: +1 for motors 1, 3, 5.
constexpr std::array<double, sim::kNumRotors> kDefaultEpsilon = {+1, -1, +1, -1, +1, -1};

// MuJoCo reports errors through mju_user_error, whose default handler exits the
// process. While a Guard lives, such an error throws RenderError instead.
void ThrowMujocoError(const char* message) {
  throw RenderError(std::string("MuJoCo renderer: ") + message);
}

class MujocoErrorGuard {
 public:
  MujocoErrorGuard() : previous_(mju_user_error) { mju_user_error = ThrowMujocoError; }
  ~MujocoErrorGuard() { mju_user_error = previous_; }
  MujocoErrorGuard(const MujocoErrorGuard&) = delete;
  MujocoErrorGuard& operator=(const MujocoErrorGuard&) = delete;

 private:
  void (*previous_)(const char*);
};

// The font scale MuJoCo offers nearest to the request.
int FontScale(int percent, int height_px) {
  if (percent <= 0) percent = height_px >= 1000 ? 200 : height_px >= 700 ? 150 : 100;
  static const int kScales[] = {mjFONTSCALE_50,  mjFONTSCALE_100, mjFONTSCALE_150,
                                mjFONTSCALE_200, mjFONTSCALE_250, mjFONTSCALE_300};
  int best = mjFONTSCALE_100;
  for (int s : kScales) {
    if (std::abs(s - percent) < std::abs(best - percent)) best = s;
  }
  return best;
}

// "1.23 m", or "-" for an unknown (negative or NaN) value.
std::string Format(double value, const char* format) {
  if (!(value >= 0.0)) return "-";
  char text[64];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

}  // namespace

VehiclePose PoseFromNed(double n_m, double e_m, double d_m, double phi_rad, double theta_rad,
                        double psi_rad) {
  // ZYX Euler angles: R_ned_frd = Rz(psi) Ry(theta) Rx(phi).
  const Eigen::Matrix3d R_ned_frd =
      (Eigen::AngleAxisd(psi_rad, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(theta_rad, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(phi_rad, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  VehiclePose pose;
  pose.p_world_m = sim::WorldFromNed(Eigen::Vector3d(n_m, e_m, d_m));
  pose.q_world_flu = Eigen::Quaterniond(sim::WorldFluFromNedFrd(R_ned_frd)).normalized();
  return pose;
}

View ParseView(const std::string& text) {
  View view;
  if (text == "chase") {
    view.kind = View::Kind::kChase;
  } else if (text == "top") {
    view.kind = View::Kind::kTop;
  } else if (text.size() == 6 && text.compare(0, 5, "room:") == 0 && text[5] >= '1' &&
             text[5] <= '8') {
    view.kind = View::Kind::kRoom;
    view.room_camera = text[5] - '0';
  } else {
    throw RenderError("unknown view '" + text + "' (expected chase, top or room:1 .. room:8)");
  }
  return view;
}

std::string ViewName(const View& view) {
  switch (view.kind) {
    case View::Kind::kChase: return "chase";
    case View::Kind::kTop: return "top";
    case View::Kind::kRoom: return "room:" + std::to_string(view.room_camera);
  }
  return "chase";
}

// ---------------------------------------------------------------------------- Trail

Trail::Trail(double length_s, double min_spacing_m)
    : length_s_(length_s), min_spacing_m_(min_spacing_m) {
  HEXSIM_CHECK(length_s > 0.0 && min_spacing_m >= 0.0);
}

void Trail::Add(double t_s, const Eigen::Vector3d& p_world_m) {
  // The newest point always replaces a last point closer than the spacing, so the
  // trail ends at the vehicle.
  if (points_.size() >= 2 &&
      (points_[points_.size() - 2].p_world_m - p_world_m).norm() < min_spacing_m_) {
    points_.back() = {t_s, p_world_m};
  } else {
    points_.push_back({t_s, p_world_m});
  }
  while (!points_.empty() && points_.front().t_s < t_s - length_s_) points_.pop_front();
}

// ---------------------------------------------------------------------- PropSpinner

PropSpinner::PropSpinner(double rad_s_per_unit) : rad_s_per_unit_(rad_s_per_unit) {
  HEXSIM_CHECK(rad_s_per_unit >= 0.0);
}

void PropSpinner::Advance(const sim::RotorArray& omega, double dt_s) {
  HEXSIM_CHECK(dt_s >= 0.0);
  for (int i = 0; i < sim::kNumRotors; ++i) {
    const double rate = std::max(0.0, omega[i]) * rad_s_per_unit_;
    angles_rad_[i] = std::fmod(angles_rad_[i] + rate * dt_s, 2.0 * kPi);
  }
}

// ------------------------------------------------------------------------- Renderer

struct Renderer::Impl {
  std::unique_ptr<OsMesaContext> gl;
  mjModel* model = nullptr;
  mjData* data = nullptr;
  mjvScene scene;
  mjrContext context;
  mjvOption option;
  mjvCamera camera;
  bool scene_made = false;
  bool context_made = false;

  int free_qpos_adr = -1;                         // vehicle free joint in qpos
  int vehicle_root = -1;                          // body_rootid of the vehicle
  Eigen::Vector3d com_body_m = Eigen::Vector3d::Zero();  // CoM in the vehicle body frame
  std::vector<int> prop_rotor_of_geom;            // per geom: rotor index 0-5 or -1
  std::array<int, sim::kNumRotors> rotor_site{};  // site id per rotor or -1
  std::array<double, sim::kNumRotors> epsilon = kDefaultEpsilon;  // spin directions
  int volume_geom_id = -1;                        // box drawn as edges, or -1
  double floor_z_m = 0.0;                         // height of the floor plane
  bool has_floor = false;
  double vehicle_radius_m = 0.0;                  // horizontal extent of the vehicle
  int room_camera_id = -1;
  int top_camera_id = -1;
  std::vector<uint8_t> readback;

  ~Impl() {
    if (context_made) mjr_freeContext(&context);
    if (scene_made) mjv_freeScene(&scene);
    if (data != nullptr) mj_deleteData(data);
    if (model != nullptr) mj_deleteModel(model);
  }

  void SetVehiclePose(const VehiclePose& pose) {
    // The poses given are of the centre of mass; the free joint holds the body origin.
    const Eigen::Quaterniond q = pose.q_world_flu.normalized();
    const Eigen::Vector3d origin = pose.p_world_m - q * com_body_m;
    mjtNum* qpos = data->qpos + free_qpos_adr;
    for (int k = 0; k < 3; ++k) qpos[k] = origin[k];
    qpos[3] = q.w();
    qpos[4] = q.x();
    qpos[5] = q.y();
    qpos[6] = q.z();
  }

  mjvGeom* NewGeom() {
    if (scene.ngeom >= scene.maxgeom) return nullptr;
    return scene.geoms + scene.ngeom++;
  }

  // Path lines are not scene geoms (one draw call each, drawn again in every light
  // pass): they are collected here and drawn in one pass after mjr_render.
  struct LineVertex {
    float pos[3];
    float rgba[4];
  };
  std::vector<LineVertex> line_vertices;  // pairs: one segment per two vertices

  void AddSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const float rgba[4]) {
    for (const Eigen::Vector3d* p : {&a, &b}) {
      LineVertex v;
      for (int k = 0; k < 3; ++k) v.pos[k] = static_cast<float>((*p)[k]);
      for (int k = 0; k < 4; ++k) v.rgba[k] = rgba[k];
      line_vertices.push_back(v);
    }
  }

  // Draws the collected segments with the projection and view mjr_render used
  // (the scene's average GL camera, frustum widened to the viewport's aspect), depth
  // tested against the rendered scene, blended, all GL state restored afterwards.
  void DrawLines(const mjrRect& viewport, double width_px) {
    if (line_vertices.empty()) return;
    const mjvGLCamera cam = mjv_averageCamera(scene.camera, scene.camera + 1);
    const double aspect = static_cast<double>(viewport.width) / viewport.height;
    const double half_width = 0.5 * aspect * (cam.frustum_top - cam.frustum_bottom);
    const Eigen::Vector3d eye(cam.pos[0], cam.pos[1], cam.pos[2]);
    const Eigen::Vector3d f = Eigen::Vector3d(cam.forward[0], cam.forward[1], cam.forward[2]).normalized();
    const Eigen::Vector3d side =
        f.cross(Eigen::Vector3d(cam.up[0], cam.up[1], cam.up[2])).normalized();
    const Eigen::Vector3d up = side.cross(f);
    Eigen::Matrix4d view = Eigen::Matrix4d::Identity();  // look-at: rows side, up, -forward
    view.block<1, 3>(0, 0) = side.transpose();
    view.block<1, 3>(1, 0) = up.transpose();
    view.block<1, 3>(2, 0) = -f.transpose();
    view.block<3, 1>(0, 3) = -view.block<3, 3>(0, 0) * eye;

    glPushAttrib(GL_ALL_ATTRIB_BITS);
    glMatrixMode(GL_PROJECTION);
    glPushMatrix();
    glLoadIdentity();
    glFrustum(cam.frustum_center - half_width, cam.frustum_center + half_width, cam.frustum_bottom,
              cam.frustum_top, cam.frustum_near, cam.frustum_far);
    glMatrixMode(GL_MODELVIEW);
    glPushMatrix();
    glLoadMatrixd(view.data());  // column-major, as OpenGL expects
    for (int unit = 1; unit >= 0; --unit) {
      glActiveTexture(GL_TEXTURE0 + unit);
      glDisable(GL_TEXTURE_2D);
      glDisable(GL_TEXTURE_CUBE_MAP);
      glDisable(GL_TEXTURE_GEN_S);
      glDisable(GL_TEXTURE_GEN_T);
      glDisable(GL_TEXTURE_GEN_R);
      glDisable(GL_TEXTURE_GEN_Q);
    }
    glDisable(GL_LIGHTING);
    glDisable(GL_FOG);
    glDisable(GL_CULL_FACE);
    glDisable(GL_STENCIL_TEST);
    for (int plane = 0; plane < 6; ++plane) glDisable(GL_CLIP_PLANE0 + plane);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_FALSE);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glLineWidth(static_cast<float>(width_px));
    glBegin(GL_LINES);
    for (const LineVertex& v : line_vertices) {
      glColor4fv(v.rgba);
      glVertex3fv(v.pos);
    }
    glEnd();
    glMatrixMode(GL_MODELVIEW);
    glPopMatrix();
    glMatrixMode(GL_PROJECTION);
    glPopMatrix();
    glPopAttrib();
  }

  // Removes the flyable-volume box from the scene and draws its 12 edges instead.
  void ReplaceVolumeByEdges(const float rgba[4]) {
    int kept = 0;
    for (int i = 0; i < scene.ngeom; ++i) {
      const mjvGeom& g = scene.geoms[i];
      if (g.objtype == mjOBJ_GEOM && g.objid == volume_geom_id) continue;
      scene.geoms[kept++] = g;
    }
    scene.ngeom = kept;
    const Eigen::Vector3d centre = Eigen::Map<const Eigen::Vector3d>(data->geom_xpos + 3 * volume_geom_id);
    const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> R =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data->geom_xmat + 9 * volume_geom_id);
    const Eigen::Vector3d half = Eigen::Map<const Eigen::Vector3d>(model->geom_size + 3 * volume_geom_id);
    auto corner = [&](int bits) {
      const Eigen::Vector3d sign((bits & 1) ? 1.0 : -1.0, (bits & 2) ? 1.0 : -1.0, (bits & 4) ? 1.0 : -1.0);
      return Eigen::Vector3d(centre + R * half.cwiseProduct(sign));
    };
    // An edge joins two corners that differ in one coordinate.
    for (int a = 0; a < 8; ++a) {
      for (int bit = 1; bit < 8; bit <<= 1) {
        if ((a & bit) == 0) AddSegment(corner(a), corner(a | bit), rgba);
      }
    }
  }

  // Turns the already added geoms of each propeller about its rotor axis.
  void SpinProps(const sim::RotorArray& angle_rad, int first_geom, int end_geom) {
    for (int i = first_geom; i < end_geom; ++i) {
      mjvGeom& g = scene.geoms[i];
      if (g.objtype != mjOBJ_GEOM || g.objid < 0) continue;
      const int rotor = prop_rotor_of_geom[static_cast<size_t>(g.objid)];
      if (rotor < 0) continue;
      // Pivot and axis: the rotor site's origin and z axis, else the geom's own.
      Eigen::Vector3d centre;
      Eigen::Vector3d axis;
      const int site = rotor_site[static_cast<size_t>(rotor)];
      if (site >= 0) {
        centre = Eigen::Map<const Eigen::Vector3d>(data->site_xpos + 3 * site);
        const mjtNum* m = data->site_xmat + 9 * site;
        axis = Eigen::Vector3d(m[2], m[5], m[8]);
      } else {
        centre = Eigen::Vector3f(g.pos[0], g.pos[1], g.pos[2]).cast<double>();
        axis = Eigen::Vector3d(g.mat[2], g.mat[5], g.mat[8]);
      }
      const double signed_angle = -epsilon[static_cast<size_t>(rotor)] * angle_rad[rotor];
      const Eigen::Matrix3d spin = Eigen::AngleAxisd(signed_angle, axis.normalized()).toRotationMatrix();
      Eigen::Matrix3d mat;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) mat(r, c) = g.mat[3 * r + c];
      const Eigen::Matrix3d turned = spin * mat;
      const Eigen::Vector3d pos =
          centre + spin * (Eigen::Vector3f(g.pos[0], g.pos[1], g.pos[2]).cast<double>() - centre);
      for (int r = 0; r < 3; ++r) {
        g.pos[r] = static_cast<float>(pos[r]);
        for (int c = 0; c < 3; ++c) g.mat[3 * r + c] = static_cast<float>(turned(r, c));
      }
    }
  }
};

Renderer::Renderer(const mjModel* model, const RenderParams& params)
    : impl_(std::make_unique<Impl>()), params_(params) {
  HEXSIM_CHECK(model != nullptr);
  Impl& s = *impl_;

  // Frame size within the model's offscreen buffer.
  const int off_w = model->vis.global.offwidth;
  const int off_h = model->vis.global.offheight;
  if (params_.width_px <= 0 || params_.height_px <= 0 || params_.width_px > off_w ||
      params_.height_px > off_h) {
    throw RenderError("frame size " + std::to_string(params_.width_px) + "x" +
                      std::to_string(params_.height_px) +
                      " is not within the model's offscreen buffer " + std::to_string(off_w) +
                      "x" + std::to_string(off_h) + " (<visual><global offwidth offheight>)");
  }

  // Own copy of the model (render quality set here) and own data.
  s.model = mj_copyModel(nullptr, model);
  s.model->vis.quality.offsamples = std::max(0, params_.multisamples);
  s.model->vis.quality.shadowsize = std::max(64, params_.shadow_map_px);
  if (params_.geom_slices > 0) {
    s.model->vis.quality.numslices = std::max(6, params_.geom_slices);
    s.model->vis.quality.numstacks = std::max(4, params_.geom_slices / 2);
  }
  s.data = mj_makeData(s.model);

  // The vehicle: the body of the first free joint.
  int vehicle_body = -1;
  for (int j = 0; j < s.model->njnt && vehicle_body < 0; ++j) {
    if (s.model->jnt_type[j] == mjJNT_FREE) {
      s.free_qpos_adr = s.model->jnt_qposadr[j];
      vehicle_body = s.model->jnt_bodyid[j];
      s.vehicle_root = s.model->body_rootid[vehicle_body];
    }
  }
  if (vehicle_body < 0) throw RenderError("the model has no free-flying body to render as the vehicle");

  // Centre of mass in the vehicle body frame: kinematics at the identity pose.
  mju_copy(s.data->qpos, s.model->qpos0, s.model->nq);
  for (int k = 0; k < 3; ++k) s.data->qpos[s.free_qpos_adr + k] = 0.0;
  s.data->qpos[s.free_qpos_adr + 3] = 1.0;
  for (int k = 4; k < 7; ++k) s.data->qpos[s.free_qpos_adr + k] = 0.0;
  mj_kinematics(s.model, s.data);
  mj_comPos(s.model, s.data);
  s.com_body_m = Eigen::Map<const Eigen::Vector3d>(s.data->subtree_com + 3 * vehicle_body);

  // Propeller geoms and rotor sites by name.
  s.prop_rotor_of_geom.assign(static_cast<size_t>(s.model->ngeom), -1);
  for (int g = 0; g < s.model->ngeom; ++g) {
    const char* name = mj_id2name(s.model, mjOBJ_GEOM, g);
    if (name == nullptr || std::strncmp(name, "prop", 4) != 0) continue;
    const char digit = name[4];
    if (digit < '1' || digit > '6' || (name[5] != '\0' && name[5] != '_')) continue;
    s.prop_rotor_of_geom[static_cast<size_t>(g)] = digit - '1';
  }
  const int eps_id = mj_name2id(s.model, mjOBJ_NUMERIC, "epsilon");
  if (eps_id >= 0 && s.model->numeric_size[eps_id] == sim::kNumRotors) {
    for (int i = 0; i < sim::kNumRotors; ++i) {
      s.epsilon[static_cast<size_t>(i)] = s.model->numeric_data[s.model->numeric_adr[eps_id] + i] >= 0.0 ? 1.0 : -1.0;
    }
  }
  for (int i = 0; i < sim::kNumRotors; ++i) {
    const std::string site = "rotor" + std::to_string(i + 1);
    s.rotor_site[static_cast<size_t>(i)] = mj_name2id(s.model, mjOBJ_SITE, site.c_str());
  }

  // The floor (for the blob shadow) and the vehicle's horizontal extent.
  const int floor = mj_name2id(s.model, mjOBJ_GEOM, "floor");
  if (floor >= 0 && s.model->geom_type[floor] == mjGEOM_PLANE) {
    s.has_floor = true;
    s.floor_z_m = s.data->geom_xpos[3 * floor + 2];
  }
  for (int g = 0; g < s.model->ngeom; ++g) {
    if (s.model->body_rootid[s.model->geom_bodyid[g]] != s.vehicle_root) continue;
    const double* p = s.data->geom_xpos + 3 * g;
    s.vehicle_radius_m = std::max(s.vehicle_radius_m, std::hypot(p[0], p[1]) + s.model->geom_size[3 * g]);
  }

  // The flyable volume, if the model has it as a box.
  if (!params_.volume_geom.empty()) {
    const int id = mj_name2id(s.model, mjOBJ_GEOM, params_.volume_geom.c_str());
    if (id >= 0 && s.model->geom_type[id] == mjGEOM_BOX) s.volume_geom_id = id;
  }

  // Cameras.
  if (params_.view.kind == View::Kind::kRoom) {
    const std::string name = "mocap" + std::to_string(params_.view.room_camera);
    s.room_camera_id = mj_name2id(s.model, mjOBJ_CAMERA, name.c_str());
    if (s.room_camera_id < 0) {
      throw RenderError("view " + ViewName(params_.view) + ": the model has no camera '" + name + "'");
    }
  }
  s.top_camera_id = mj_name2id(s.model, mjOBJ_CAMERA, "top");

  // Visualisation options: geoms of the default groups, no sites.
  mjv_defaultOption(&s.option);
  for (int g = 0; g < mjNGROUP; ++g) s.option.sitegroup[g] = 0;
  mjv_defaultCamera(&s.camera);

  // Abstract scene: the model twice (vehicle and ghost) plus a few markers.
  mjv_defaultScene(&s.scene);
  mjv_makeScene(s.model, &s.scene, 2 * s.model->ngeom + 16);
  s.scene_made = true;
  s.scene.flags[mjRND_SHADOW] = params_.shadows ? 1 : 0;
  s.scene.flags[mjRND_REFLECTION] = params_.reflections ? 1 : 0;

  // OpenGL: OSMesa context, then MuJoCo's context drawing into its offscreen buffer.
  s.gl = std::make_unique<OsMesaContext>(params_.width_px, params_.height_px);
  mjr_defaultContext(&s.context);
  {
    MujocoErrorGuard guard;
    mjr_makeContext(s.model, &s.context, FontScale(params_.font_scale_percent, params_.height_px));
    s.context_made = true;
    mjr_setBuffer(mjFB_OFFSCREEN, &s.context);
  }
  if (s.context.currentBuffer != mjFB_OFFSCREEN) {
    throw RenderError("MuJoCo renderer: the offscreen framebuffer is not available in the OSMesa context");
  }
  s.readback.resize(static_cast<size_t>(params_.width_px) * static_cast<size_t>(params_.height_px) * 3);
}

Renderer::~Renderer() {
  // MuJoCo's GL resources must be freed with their context current.
  if (impl_ && impl_->gl) {
    try {
      impl_->gl->MakeCurrent();
    } catch (const RenderError&) {
      impl_->context_made = false;  // nothing can be freed without the context
    }
  }
}

void Renderer::Render(const FrameInput& input, std::vector<uint8_t>* rgb) {
  Impl& s = *impl_;
  s.gl->MakeCurrent();

  // Kinematics of the true pose in our own data.
  s.SetVehiclePose(input.vehicle);
  mj_kinematics(s.model, s.data);
  mj_comPos(s.model, s.data);
  mj_camlight(s.model, s.data);

  // Camera.
  const Eigen::Matrix3d R = input.vehicle.q_world_flu.normalized().toRotationMatrix();
  switch (params_.view.kind) {
    case View::Kind::kChase: {
      s.camera.type = mjCAMERA_FREE;
      for (int k = 0; k < 3; ++k) s.camera.lookat[k] = input.vehicle.p_world_m[k];
      s.camera.distance = params_.chase_distance_m;
      s.camera.azimuth = std::atan2(R(1, 0), R(0, 0)) * 180.0 / kPi;  // behind, along the heading
      s.camera.elevation = params_.chase_elevation_deg;
      break;
    }
    case View::Kind::kRoom:
      s.camera.type = mjCAMERA_FIXED;
      s.camera.fixedcamid = s.room_camera_id;
      break;
    case View::Kind::kTop:
      if (s.top_camera_id >= 0) {
        s.camera.type = mjCAMERA_FIXED;
        s.camera.fixedcamid = s.top_camera_id;
      } else {
        s.camera.type = mjCAMERA_FREE;
        for (int k = 0; k < 3; ++k) s.camera.lookat[k] = s.model->stat.center[k];
        s.camera.distance = 1.6 * s.model->stat.extent;
        s.camera.azimuth = 180.0;
        s.camera.elevation = -89.9;
      }
      break;
  }

  // The room and the vehicle, with spinning propellers.
  mjv_updateScene(s.model, s.data, &s.option, nullptr, &s.camera, mjCAT_ALL, &s.scene);
  s.SpinProps(input.prop_angle_rad, 0, s.scene.ngeom);
  s.line_vertices.clear();
  if (s.volume_geom_id >= 0) s.ReplaceVolumeByEdges(params_.volume_rgba.data());

  // Blob shadow: darker and tighter the nearer the vehicle is to the floor.
  if (!params_.shadows && params_.blob_shadow && s.has_floor) {
    const double height_m = input.vehicle.p_world_m.z() - s.floor_z_m;
    mjvGeom* g = height_m > 0.0 ? s.NewGeom() : nullptr;
    if (g != nullptr) {
      const double r = s.vehicle_radius_m * (0.8 + 0.1 * std::min(height_m, 3.0));
      const mjtNum size[3] = {r, 0.0005, 0.0};  // cylinder: radius, half-height
      const mjtNum pos[3] = {input.vehicle.p_world_m.x(), input.vehicle.p_world_m.y(), s.floor_z_m + 0.002};
      const float rgba[4] = {0.0f, 0.0f, 0.0f, static_cast<float>(0.45 * std::max(0.2, 1.0 - height_m / 3.0))};
      mjv_initGeom(g, mjGEOM_CYLINDER, size, pos, nullptr, rgba);
      g->category = mjCAT_DECOR;
      g->transparent = 1;
      g->specular = 0.0f;
    }
  }

  if (params_.overlays) {
    // The EKF estimate: the vehicle's geoms again at the estimated pose, translucent.
    if (input.estimate) {
      const int first = s.scene.ngeom;
      s.SetVehiclePose(*input.estimate);
      mj_kinematics(s.model, s.data);
      mjv_addGeoms(s.model, s.data, &s.option, nullptr, mjCAT_DYNAMIC, &s.scene);
      s.SpinProps(input.prop_angle_rad, first, s.scene.ngeom);
      int kept = first;
      for (int i = first; i < s.scene.ngeom; ++i) {
        mjvGeom g = s.scene.geoms[i];
        const bool vehicle_geom = g.objtype == mjOBJ_GEOM && g.objid >= 0 &&
                                  s.model->body_rootid[s.model->geom_bodyid[g.objid]] == s.vehicle_root;
        if (!vehicle_geom) continue;
        for (int k = 0; k < 4; ++k) g.rgba[k] = params_.ghost_rgba[static_cast<size_t>(k)];
        g.transparent = 1;
        g.emission = 0.3f;
        g.segid = -1;
        g.category = mjCAT_DECOR;
        s.scene.geoms[kept++] = g;
      }
      s.scene.ngeom = kept;
    }

    // Path lines share a segment budget: reference first, then the trail.
    int budget = params_.max_line_segments;
    if (input.reference_world_m != nullptr && input.reference_world_m->size() >= 2) {
      const auto& ref = *input.reference_world_m;
      const size_t segments = ref.size() - 1;
      const size_t stride = segments > static_cast<size_t>(budget / 2) ? segments / static_cast<size_t>(budget / 2) + 1 : 1;
      size_t prev = 0;
      for (size_t i = stride; prev < segments; i += stride) {
        const size_t next = std::min(i, segments);
        s.AddSegment(ref[prev], ref[next], params_.reference_rgba.data());
        --budget;
        prev = next;
      }
    }
    if (input.reference_now_world_m) {
      mjvGeom* g = s.NewGeom();
      if (g != nullptr) {
        const mjtNum size[3] = {0.03, 0.03, 0.03};
        const mjtNum pos[3] = {input.reference_now_world_m->x(), input.reference_now_world_m->y(),
                               input.reference_now_world_m->z()};
        mjv_initGeom(g, mjGEOM_SPHERE, size, pos, nullptr, params_.reference_rgba.data());
        g->category = mjCAT_DECOR;
        g->emission = 0.5f;
      }
    }
    if (input.trail != nullptr && input.trail->size() >= 2 && budget > 0) {
      const auto& trail = *input.trail;
      const size_t segments = trail.size() - 1;
      const size_t stride = segments > static_cast<size_t>(budget) ? segments / static_cast<size_t>(budget) + 1 : 1;
      // Newest segments first so that a thinned trail still reaches the vehicle.
      size_t end = trail.size() - 1;
      while (end > 0) {
        const size_t begin = end >= stride ? end - stride : 0;
        const double age_s = input.t_s - trail[end].t_s;
        const double fade = 1.0 - age_s / params_.trail_length_s;
        if (fade > 0.0) {
          float rgba[4] = {params_.trail_rgba[0], params_.trail_rgba[1], params_.trail_rgba[2],
                           static_cast<float>(params_.trail_rgba[3] * fade)};
          s.AddSegment(trail[begin].p_world_m, trail[end].p_world_m, rgba);
        }
        end = begin;
      }
    }
  }

  // Draw, overlay the text, read back.
  const mjrRect viewport = {0, 0, params_.width_px, params_.height_px};
  mjr_render(viewport, &s.scene, &s.context);
  s.DrawLines(viewport, params_.line_width_px);
  if (params_.overlays) {
    const std::string labels = "time\ntrack error\nestimate error\ncamera age\nfault";
    char time_text[32];
    std::snprintf(time_text, sizeof(time_text), "%.2f s", input.t_s);
    const std::string values = std::string(time_text) + "\n" +
                               Format(input.overlay.track_error_m, "%.3f m") + "\n" +
                               Format(input.overlay.estimate_error_m, "%.3f m") + "\n" +
                               Format(input.overlay.camera_age_s, "%.2f s") + "\n" +
                               (input.overlay.fault.empty() ? "none" : input.overlay.fault);
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, labels.c_str(), values.c_str(), &s.context);
    mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMRIGHT, viewport, ViewName(params_.view).c_str(), nullptr,
                &s.context);
  }
  mjr_readPixels(s.readback.data(), nullptr, viewport, &s.context);

  // OpenGL rows run bottom to top; frames run top to bottom.
  const size_t row_bytes = static_cast<size_t>(params_.width_px) * 3;
  rgb->resize(s.readback.size());
  for (int y = 0; y < params_.height_px; ++y) {
    std::memcpy(rgb->data() + row_bytes * static_cast<size_t>(y),
                s.readback.data() + row_bytes * static_cast<size_t>(params_.height_px - 1 - y), row_bytes);
  }
}

}  // namespace hexsim::render
