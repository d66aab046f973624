// Reference trajectories: twice (and, where available, three times) differentiable
// functions of time giving the flat outputs of report Section II-D (position and heading)
// and their derivatives, plus the sequence that chains trajectories in time.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include <Eigen/Dense>

namespace hexsim::fsw {

/// The reference at one instant: flat outputs and their time derivatives, NED and SI.
struct TrajectorySample {
  Eigen::Vector3d p_ned_m = Eigen::Vector3d::Zero();      ///< position
  Eigen::Vector3d v_ned_m_s = Eigen::Vector3d::Zero();    ///< velocity
  Eigen::Vector3d a_ned_m_s2 = Eigen::Vector3d::Zero();   ///< acceleration (feedforward of u_c)
  Eigen::Vector3d j_ned_m_s3 = Eigen::Vector3d::Zero();   ///< jerk (zero where a trajectory does not provide one)
  double psi_rad = 0.0;          ///< heading, wrapped to [-pi, pi)
  double psi_rate_rad_s = 0.0;   ///< heading rate (feedforward of u_c)
};

/// A reference trajectory in its own time, t = 0 at its start. Before 0 it returns its
/// start sample and after duration_s() its end sample with zero derivatives
/// (every implementation here begins and ends at rest).
class Trajectory {
 public:
  virtual ~Trajectory() = default;
  /// Returns the reference at time `t_s` (any finite value) since the trajectory's start.
  virtual TrajectorySample At(double t_s) const = 0;
  /// Returns the length of the trajectory in time, >= 0.
  virtual double duration_s() const = 0;
};

/// The rest state a trajectory starts from: where the previous one ended, or the
/// point the application chooses for the first one.
struct TrajectoryStart {
  Eigen::Vector3d p_ned_m = Eigen::Vector3d::Zero();  ///< start position
  double psi_rad = 0.0;                               ///< start heading
};

/// Returns the rest state at the end of `trajectory` (its sample at duration_s()).
TrajectoryStart EndOf(const Trajectory& trajectory);

/// Wraps a heading (any angle) to [-pi, pi).
double WrapHeading(double angle_rad);

/// Trajectories played one after the other; part i starts when part i-1 ends.
class SequenceTrajectory final : public Trajectory {
 public:
  /// Takes ownership of `parts` (at least one, none null) and checks that at every
  /// join the end sample of one part equals the start sample of the next in p, v, a
  /// (within `join_tolerance` in SI units) and psi (wrapped, same tolerance) and psi';
  /// throws hexsim::InputError naming the join ("join 2 -> 3: velocity ...") when not.
  explicit SequenceTrajectory(std::vector<std::unique_ptr<Trajectory>> parts,
                              double join_tolerance = 1e-6);

  /// Returns the reference at `t_s` since the start (see Trajectory::At).

  TrajectorySample At(double t_s) const override;
  /// Returns the total duration (see Trajectory::duration_s).
  double duration_s() const override { return start_s_.back(); }

  /// Returns the number of parts.
  std::size_t size() const { return parts_.size(); }
  /// Returns the index of the part active at `t_s` (0 before the start, the last part after the end).
  std::size_t PartAt(double t_s) const;
  /// Returns the start time of part `index` in the sequence's time; precondition index < size().
  double part_start_s(std::size_t index) const { return start_s_[index]; }
  /// Returns part `index`; precondition index < size().
  const Trajectory& part(std::size_t index) const { return *parts_[index]; }

 private:
  std::vector<std::unique_ptr<Trajectory>> parts_;
  std::vector<double> start_s_;  // size() + 1 entries; the last is the total duration
};

}  // namespace hexsim::fsw
