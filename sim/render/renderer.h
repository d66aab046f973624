// Off-screen rendering of the MoCap room with the vehicle, its EKF estimate as a
// ghost, the reference path, the trail of the true path and a text overlay.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bridge/wire/constants.h"
#include "sim/render/osmesa_context.h"
#include "sim/render/render_error.h"
#include "sim/vehicle_params.h"

namespace hexsim::render {

/// Pose of the vehicle in MuJoCo's frames.
struct VehiclePose {
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();              ///< centre of mass, world (z up)
  Eigen::Quaterniond q_world_flu = Eigen::Quaterniond::Identity();  ///< body FLU -> world
};

/// Converts the logs' pose (NED position; ZYX Euler angles phi, theta, psi of the body
/// FRD frame with respect to NED, as in truth.csv and estimate.csv) to a VehiclePose
/// (world z up, body FLU), by the conversions of sim/frames.h.
VehiclePose PoseFromNed(double n_m, double e_m, double d_m, double phi_rad, double theta_rad,
                        double psi_rad);

/// Which camera a frame is rendered from.
struct View {
  /// Chase camera behind the vehicle, a fixed MoCap camera of the room, or top-down.
  enum class Kind { kChase, kRoom, kTop };
  Kind kind = Kind::kChase;  ///< chase follows the vehicle; room uses a MoCap camera; top looks down
  int room_camera = 1;       ///< MoCap camera number 1-8 (model camera "mocapN") for Kind::kRoom
};

/// Parses "chase", "top" or "room:N" (N = 1..8); throws RenderError quoting the text.
View ParseView(const std::string& text);
/// The text ParseView accepts for `view` ("chase", "top", "room:3").
std::string ViewName(const View& view);

/// Parameters of a Renderer.
struct RenderParams {
  int width_px = 640;   ///< frame width, at most the model's <visual><global offwidth>
  int height_px = 480;  ///< frame height, at most the model's <visual><global offheight>
  View view;            ///< camera
  /// Draws the ghost, reference path, trail and text overlay; off renders the room and
  /// the vehicle only.
  bool overlays = true;
  double chase_distance_m = 2.5;       ///< chase camera: distance from the vehicle
  double chase_elevation_deg = -20.0;  ///< chase camera: elevation (negative looks down)
  int multisamples = 0;                ///< anti-aliasing samples (software GL: 2 or more about doubles the cost)
  /// Light shadows (shadow-casting lights re-render the scene: about twice the cost in
  /// software GL, too slow for 60 frames/s on two cores, so off by default).
  bool shadows = false;
  /// Without light shadows, a soft dark disc on the floor under the vehicle (one geom)
  /// still shows its height; needs the model's plane geom "floor".
  bool blob_shadow = true;
  int shadow_map_px = 1024;            ///< shadow map size (MuJoCo's 4096 default is slow in software GL)
  bool reflections = false;            ///< floor reflections (a second pass of the whole scene)
  /// Slices of built-in round geoms (stacks are half of it); 0 keeps the model's
  /// <visual><quality numslices> (MuJoCo's 28 costs a lot of software-GL time).
  int geom_slices = 12;
  int font_scale_percent = 0;          ///< overlay font 100/150/200/...; 0 picks one from the height
  std::array<float, 4> ghost_rgba = {0.25f, 0.85f, 1.0f, 0.35f};      ///< EKF estimate ghost
  std::array<float, 4> reference_rgba = {1.0f, 0.85f, 0.1f, 0.9f};    ///< reference path
  std::array<float, 4> trail_rgba = {1.0f, 0.25f, 0.2f, 0.9f};        ///< trail (alpha at age 0)
  /// Box geom of the flyable volume, drawn as its 12 edges instead of a translucent
  /// solid (which shadows and z-fights with the floor in software GL); empty, or a
  /// name the model lacks, leaves the model's geoms as they are.
  std::string volume_geom = "flyable_volume";
  std::array<float, 4> volume_rgba = {0.2f, 0.8f, 0.3f, 0.8f};        ///< flyable volume edges
  double trail_length_s = 10.0;        ///< trail points older than this are not drawn
  double line_width_px = 3.0;          ///< width of the path lines
  int max_line_segments = 2000;        ///< reference + trail segments drawn per frame at most
};

/// Text overlay contents; negative or NaN values are shown as "-".
struct OverlayInfo {
  double track_error_m = -1.0;     ///< |truth - reference| position error
  double estimate_error_m = -1.0;  ///< |estimate - truth| position error
  double camera_age_s = -1.0;      ///< time since the last fused camera update (negative: none yet)
  std::string fault;               ///< active fault(s), empty when none
};

/// One point of the true path.
struct TrailPoint {
  double t_s = 0.0;                                     ///< sim time of the point
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();  ///< centre of mass, world (z up)
};

/// The true path of the last `length_s` seconds, thinned to points at least
/// `min_spacing_m` apart (the newest point is always kept).
class Trail {
 public:
  /// Precondition (checked, aborts): length_s > 0, min_spacing_m >= 0.
  explicit Trail(double length_s = 10.0, double min_spacing_m = 0.01);
  /// Appends the position at `t_s` (non-decreasing) and drops points older than the length.
  void Add(double t_s, const Eigen::Vector3d& p_world_m);
  /// The points, oldest first.
  const std::deque<TrailPoint>& points() const { return points_; }

 private:
  double length_s_;
  double min_spacing_m_;
  std::deque<TrailPoint> points_;
};

/// Turns motor speeds into drawn propeller angles. Real rotor speeds (about 100
/// rev/s) alias into random-looking motion at video frame rates, so the drawn rate is
/// proportional to omega but scaled down: the default turns a propeller at 5 rev/s at
/// Gas_Max (230), 60 degrees per frame at 30 fps, so the spin direction stays readable.
class PropSpinner {
 public:
  /// `rad_s_per_unit`: drawn angular rate per motor unit [rad/s per unit]; >= 0 (checked, aborts).
  explicit PropSpinner(double rad_s_per_unit = 5.0 * 2.0 * kPi / 230.0);
  /// Advances every angle by omega_i * rad_s_per_unit * dt_s (dt_s >= 0; checked, aborts).
  void Advance(const sim::RotorArray& omega, double dt_s);
  /// Angle of each propeller along its own direction of rotation [rad], in [0, 2 pi).
  const sim::RotorArray& angles_rad() const { return angles_rad_; }

 private:
  double rad_s_per_unit_;
  sim::RotorArray angles_rad_{};
};

/// Everything one frame shows. The pointers may be null (nothing drawn).
struct FrameInput {
  double t_s = 0.0;                             ///< sim time shown in the overlay
  VehiclePose vehicle;                          ///< true pose
  sim::RotorArray prop_angle_rad{};             ///< from PropSpinner; index 0 is motor 1
  std::optional<VehiclePose> estimate;          ///< EKF pose, drawn as a translucent ghost
  const std::vector<Eigen::Vector3d>* reference_world_m = nullptr;  ///< reference path polyline
  std::optional<Eigen::Vector3d> reference_now_world_m;             ///< current reference point
  const std::deque<TrailPoint>* trail = nullptr;                    ///< true path, oldest first
  OverlayInfo overlay;                                              ///< text overlay
};

/// Renders frames of a MuJoCo model in its own OSMesa context, from poses given by the
/// caller: it keeps its own copy of the model and its own mjData, sets the vehicle's
/// free joint and runs kinematics there, so it never touches a simulation's mjData and
/// can equally re-render a run from its logs.
///
/// The vehicle is the model's first body with a free joint. Propeller geoms are those
/// named "propN" or "propN_..." (N = 1..6); each is turned about the z axis of site
/// "rotorN", clockwise seen from above for epsilon_N = +1 (the model's "epsilon"
/// numeric, else eq. (12): motors 1, 3, 5).
/// Not copyable; use from one thread at a time.
class Renderer {
 public:
  /// Copies `model` and sets up the scene and the OSMesa/MuJoCo contexts. Throws
  /// RenderError when the frame is larger than the model's offscreen buffer, the view
  /// names a camera the model lacks, the model has no free-flying vehicle, or OpenGL
  /// set-up fails (the message says which). Precondition (checked, aborts): `model`
  /// is not null.
  Renderer(const mjModel* model, const RenderParams& params);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders `input` and stores the frame in `rgb` (resized to 3 * width * height
  /// bytes, top row first). Throws RenderError if the OSMesa context cannot be made
  /// current.
  void Render(const FrameInput& input, std::vector<uint8_t>* rgb);

  /// The parameters in use.
  const RenderParams& params() const { return params_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  RenderParams params_;
};

}  // namespace hexsim::render
