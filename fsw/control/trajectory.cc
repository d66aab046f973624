#include "fsw/control/trajectory.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "bridge/wire/check.h"
#include "bridge/wire/constants.h"

namespace hexsim::fsw {
namespace {

// Throws when a join differs by more than `tolerance` in the named quantity.
void CheckJoin(double difference, double tolerance, std::size_t index, const char* what) {
  if (!(difference <= tolerance)) {
    std::ostringstream s;
    s << "SequenceTrajectory: join " << index - 1 << " -> " << index << ": " << what
      << " differs by " << difference << " (tolerance " << tolerance << ")";
    throw InputError(s.str());
  }
}

}  // namespace

double WrapHeading(double angle_rad) {
  double wrapped = std::fmod(angle_rad + kPi, 2.0 * kPi);
  if (wrapped < 0.0) wrapped += 2.0 * kPi;
  return wrapped - kPi;
}

TrajectoryStart EndOf(const Trajectory& trajectory) {
  const TrajectorySample end = trajectory.At(trajectory.duration_s());
  return TrajectoryStart{end.p_ned_m, end.psi_rad};
}

SequenceTrajectory::SequenceTrajectory(std::vector<std::unique_ptr<Trajectory>> parts,
                                       double join_tolerance)
    : parts_(std::move(parts)) {
  if (parts_.empty()) throw InputError("SequenceTrajectory: no parts");
  for (std::size_t i = 0; i < parts_.size(); ++i) {
    if (!parts_[i]) {
      throw InputError("SequenceTrajectory: part " + std::to_string(i) + " is null");
    }
  }
  // Start times are the running sum of the durations.
  start_s_.assign(1, 0.0);
  for (const auto& part : parts_) start_s_.push_back(start_s_.back() + part->duration_s());

  // Each join must be continuous in p, v, a, psi and psi'.
  for (std::size_t i = 1; i < parts_.size(); ++i) {
    const TrajectorySample end = parts_[i - 1]->At(parts_[i - 1]->duration_s());
    const TrajectorySample begin = parts_[i]->At(0.0);
    CheckJoin((end.p_ned_m - begin.p_ned_m).norm(), join_tolerance, i, "position");
    CheckJoin((end.v_ned_m_s - begin.v_ned_m_s).norm(), join_tolerance, i, "velocity");
    CheckJoin((end.a_ned_m_s2 - begin.a_ned_m_s2).norm(), join_tolerance, i, "acceleration");
    CheckJoin(std::abs(WrapHeading(end.psi_rad - begin.psi_rad)), join_tolerance, i, "heading");
    CheckJoin(std::abs(end.psi_rate_rad_s - begin.psi_rate_rad_s), join_tolerance, i,
              "heading rate");
  }
}

std::size_t SequenceTrajectory::PartAt(double t_s) const {
  // The last start time <= t_s, among the parts' starts.
  const auto it = std::upper_bound(start_s_.begin(), start_s_.end() - 1, t_s);
  if (it == start_s_.begin()) return 0;
  return static_cast<std::size_t>(it - start_s_.begin()) - 1;
}

TrajectorySample SequenceTrajectory::At(double t_s) const {
  const std::size_t index = PartAt(t_s);
  return parts_[index]->At(t_s - start_s_[index]);
}

}  // namespace hexsim::fsw
