#include "bridge/hexgs/axis_mapping.h"

#include <cmath>
#include <stdexcept>

namespace hexsim::hexgs {
namespace {

// Parses "+x" ... "-z" into an axis index and a sign.
void ParseAxis(const std::string& text, const std::string& where, int* index, double* sign) {
  if (text.size() != 2 || (text[0] != '+' && text[0] != '-') || text[1] < 'x' || text[1] > 'z') {
    throw std::invalid_argument(where + " = '" + text + "': expected one of +x -x +y -y +z -z");
  }
  *index = text[1] - 'x';
  *sign = text[0] == '+' ? 1.0 : -1.0;
}

// Rows of the matrix are the named axes; checks a proper right-handed frame.
Eigen::Matrix3d RowsFromAxes(const std::array<std::string, 3>& axes, const std::string& name,
                             std::array<int, 3>* index, std::array<double, 3>* sign) {
  Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 3; ++i) {
    ParseAxis(axes[i], name + "[" + std::to_string(i) + "]", &(*index)[i], &(*sign)[i]);
    for (int j = 0; j < i; ++j) {
      if ((*index)[j] == (*index)[i]) {
        throw std::invalid_argument(name + ": axis " + axes[i].substr(1) + " is used twice");
      }
    }
    R(i, (*index)[i]) = (*sign)[i];
  }
  if (R.determinant() < 0.0) {
    throw std::invalid_argument(name + " = [" + axes[0] + ", " + axes[1] + ", " + axes[2] +
                                "]: a left-handed frame (flip the sign of one axis)");
  }
  return R;
}

}  // namespace

AxisMapping::AxisMapping(const AxisMappingParams& params) : params_(params) {
  ned_from_mocap_ = RowsFromAxes(params.world_north_east_down, "world_north_east_down", &world_index_, &world_sign_);
  std::array<int, 3> body_index{};
  std::array<double, 3> body_sign{};
  frd_from_body_ = RowsFromAxes(params.body_forward_right_down, "body_forward_right_down", &body_index, &body_sign);
  body_from_frd_ = frd_from_body_.transpose();
  if (!params.ned_origin_m.allFinite()) throw std::invalid_argument("ned_origin_m must be finite");
}

// Positions by signed selection and rotations by the same dense products as the
// emulator's Cortex stage, so that both give identical bits for the simulated room.
groundstation::CortexSample AxisMapping::ToCortex(const MocapPose& pose, double t_s) const {
  groundstation::CortexSample s;
  s.t_s = t_s;
  for (int i = 0; i < 3; ++i) {
    const double v = pose.p_mocap_m[world_index_[i]];
    s.p_ned_m[i] = (world_sign_[i] > 0.0 ? v : -v) - params_.ned_origin_m[i];
  }
  const Eigen::Matrix3d R_mocap_body = pose.q_mocap_body.normalized().toRotationMatrix();
  const Eigen::Matrix3d R_ned_frd = ned_from_mocap_ * R_mocap_body * body_from_frd_;
  s.euler_rad = groundstation::EulerZyxFromRotation(R_ned_frd);
  return s;
}

Eigen::Vector3d AxisMapping::MocapFromNed(const Eigen::Vector3d& p_ned_m) const {
  return ned_from_mocap_.transpose() * (p_ned_m + params_.ned_origin_m);
}

}  // namespace hexsim::hexgs
