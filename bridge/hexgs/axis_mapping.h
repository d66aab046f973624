// The MoCap-to-NED conversion of hexgs: which MoCap world axis points north, east and
// down, which axis of the MoCap rigid body points forward, right and down on the
// vehicle, and where the NED origin lies. This is the hardware counterpart of the
// emulator's Cortex stage (bridge/groundstation/cortex.h); with the simulated room's
// mapping (world and body both "+x -y -z") it gives bit for bit the same samples.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "bridge/groundstation/cortex_sample.h"
#include "bridge/hexgs/mocap_pose.h"

namespace hexsim::hexgs {

/// The axis mapping as configured; axes are written "+x", "-y", "+z" and so on.
struct AxisMappingParams {
  /// MoCap world axes pointing north, east and down (simulated room: x north, y west, z up).
  std::array<std::string, 3> world_north_east_down = {"+x", "-y", "-z"};
  /// Rigid-body axes pointing forward, right and down on the vehicle (simulated body: FLU).
  std::array<std::string, 3> body_forward_right_down = {"+x", "-y", "-z"};
  /// The room's NED origin, in MoCap coordinates already turned into NED axes [m]:
  /// p_ned = (mapped MoCap position) - ned_origin_m.
  Eigen::Vector3d ned_origin_m = Eigen::Vector3d::Zero();
};

/// A checked axis mapping.
class AxisMapping {
 public:
  /// Throws std::invalid_argument naming the entry ("world_north_east_down[1] = 'y'")
  /// when an axis is not one of +x -x +y -y +z -z, an axis is used twice, the three
  /// axes form a left-handed frame, or the origin is not finite.
  explicit AxisMapping(const AxisMappingParams& params = {});

  /// Converts a tracked MoCap pose to a CortexSample at time `t_s`: position in NED,
  /// ZYX Euler angles of body FRD w.r.t. NED (psi in [-pi, pi)). The truth velocity
  /// fields stay zero (a MoCap system measures none). Precondition: pose.tracked.
  groundstation::CortexSample ToCortex(const MocapPose& pose, double t_s) const;

  /// The inverse for positions: MoCap coordinates of an NED point (for tests and tools).
  Eigen::Vector3d MocapFromNed(const Eigen::Vector3d& p_ned_m) const;

  /// R_ned_mocap: rows are the MoCap world axes pointing north, east, down.
  const Eigen::Matrix3d& ned_from_mocap() const { return ned_from_mocap_; }
  /// R_frd_body: rows are the rigid-body axes pointing forward, right, down.
  const Eigen::Matrix3d& frd_from_body() const { return frd_from_body_; }

 private:
  AxisMappingParams params_;
  std::array<int, 3> world_index_{};
  std::array<double, 3> world_sign_{};
  Eigen::Matrix3d ned_from_mocap_;
  Eigen::Matrix3d frd_from_body_;
  Eigen::Matrix3d body_from_frd_;
};

}  // namespace hexsim::hexgs
