// The trajectory shapes the flight software flies, each built from a rest state
// (TrajectoryStart: where the previous one ended) and one plain parameter struct, and
// the factory that chains a list of them into a SequenceTrajectory.
//
// Every shape begins and ends at rest and is C2 (position, velocity and acceleration
// continuous; jerk is provided and piecewise continuous), so any two can be chained.
// Headings are held constant except by waypoints, which turn with minimum-jerk
// profiles. Constructors validate their parameters and throw hexsim::InputError
// with a message naming the struct and field ("CircleParams.radius_m must be > 0 ...").
#pragma once

#include <memory>
#include <variant>
#include <vector>

#include <Eigen/Dense>

#include "fsw/control/min_jerk.h"
#include "fsw/control/trajectory.h"

namespace hexsim::fsw {

// ----------------------------------------------------------------------------------
// Parameters (what the application's config maps into).

/// Hold the start point and heading.
struct HoverParams {
  double duration_s = 10.0;  ///< time to hold (>= 0)
};

/// The report's smooth line (its SmoothLinePathDRAFT, with maxVel and the hover time
/// 'shift' as parameters): hover, then move in a straight line to `end_ned_m` with a C2
/// speed profile, then hover.
struct SmoothLineParams {
  Eigen::Vector3d end_ned_m = Eigen::Vector3d::Zero();  ///< end point of the line
  double max_speed_m_s = 0.25;    ///< cruise speed along the line (> 0), the report's maxVel
  double max_accel_m_s2 = 0.25;   ///< peak acceleration of the speed ramps (> 0)
  double hover_before_s = 0.0;    ///< hover at the start before the move (>= 0)
  double hover_after_s = 0.0;     ///< hover at the end after the move (>= 0)
};

/// Vertical minimum-jerk climb from the start point to `height_m` above it.
struct TakeoffParams {
  double height_m = 0.5;              ///< climb height (> 0)
  double max_climb_speed_m_s = 0.3;   ///< peak climb rate (> 0); duration 1.875 height / rate
};

/// Vertical descent to the floor arriving with a final descent rate: a minimum-jerk
/// descent to the touchdown point reached at `touchdown_speed_m_s`, then a minimum-jerk
/// stop `sink_m` below it (the floor stops the vehicle first, so the reference keeps
/// asking for less thrust). The start must be above the touchdown point.
struct LandingParams {
  double touchdown_d_m = 0.0;        ///< d of the vehicle's reference point when it rests on the floor
  double descent_speed_m_s = 0.2;    ///< mean descent rate down to touchdown (> 0, >= touchdown_speed_m_s / 2)
  double touchdown_speed_m_s = 0.1;  ///< descent rate at touchdown (> 0)
  double sink_m = 0.05;              ///< distance below touchdown where the reference comes to rest (> 0)
};

/// One point of a waypoint list.
struct Waypoint {
  Eigen::Vector3d p_ned_m = Eigen::Vector3d::Zero();  ///< position
  double psi_rad = 0.0;                               ///< heading at the waypoint
  double hold_s = 0.0;                                ///< hold time after arriving (>= 0)
};

/// Rest-to-rest minimum-jerk legs from the start to each waypoint in turn, each leg as
/// long as the larger of the speed and yaw-rate bounds require, with the waypoint's hold
/// after it. Heading turns the short way round.
struct WaypointsParams {
  std::vector<Waypoint> waypoints;     ///< at least one
  double max_speed_m_s = 0.5;          ///< peak speed of each leg (> 0)
  double max_yaw_rate_rad_s = 0.5;     ///< peak heading rate of each leg (> 0)
};

/// A horizontal circle through the start point, flown at constant speed between C2
/// speed ramps, heading held.
struct CircleParams {
  double radius_m = 1.0;                  ///< radius (> 0)
  double speed_m_s = 0.5;                 ///< cruise speed (> 0)
  double revolutions = 1.0;               ///< turns to fly (> 0; fractions allowed)
  bool clockwise = true;                  ///< direction seen from above (north towards east)
  double center_bearing_rad = 1.5707963267948966;  ///< direction from the start to the centre, from north towards east
  double max_accel_m_s2 = 0.5;            ///< peak tangential acceleration of the speed ramps (> 0)
};

/// A horizontal figure-eight (lemniscate of Bernoulli) whose crossing point is the start,
/// flown at constant speed (parameterised by arc length) between C2 speed ramps,
/// heading held. Its lobes' tips lie half_length_m from the start along the axis.
struct FigureEightParams {
  double half_length_m = 1.0;       ///< distance from the crossing to each lobe tip (> 0)
  double speed_m_s = 0.5;           ///< cruise speed (> 0)
  double laps = 1.0;                ///< figure-eights to fly (> 0; fractions allowed)
  double axis_bearing_rad = 0.0;    ///< direction of the long axis, from north towards east; the first lobe is on this side
  double max_accel_m_s2 = 0.5;      ///< peak tangential acceleration of the speed ramps (> 0)
};

/// Throws hexsim::InputError naming the field when a value is not finite or out of range.
void Validate(const HoverParams& params);
/// Throws hexsim::InputError naming the field when a value is not finite or out of range.
void Validate(const SmoothLineParams& params);
/// Throws hexsim::InputError naming the field when a value is not finite or out of range.
void Validate(const TakeoffParams& params);
/// Throws hexsim::InputError naming the field when a value is not finite or out of range.
void Validate(const LandingParams& params);
/// Throws hexsim::InputError naming the field (with the waypoint index) when a value is not finite or out of range.
void Validate(const WaypointsParams& params);
/// Throws hexsim::InputError naming the field when a value is not finite or out of range.
void Validate(const CircleParams& params);
/// Throws hexsim::InputError naming the field when a value is not finite or out of range.
void Validate(const FigureEightParams& params);

// ----------------------------------------------------------------------------------
// Shapes.

/// Holds the start point and heading for HoverParams::duration_s.
class HoverTrajectory final : public Trajectory {
 public:
  /// Validates `params` (throws hexsim::InputError naming the field).
  HoverTrajectory(const TrajectoryStart& start, const HoverParams& params);
  /// Returns the reference at `t_s` since the start (see Trajectory::At).
  TrajectorySample At(double t_s) const override;
  /// Returns the total duration (see Trajectory::duration_s).
  double duration_s() const override { return params_.duration_s; }

 private:
  TrajectoryStart start_;
  HoverParams params_;
};

/// The report's smooth line; see SmoothLineParams.
class SmoothLineTrajectory final : public Trajectory {
 public:
  /// Validates `params` (throws hexsim::InputError naming the field).
  SmoothLineTrajectory(const TrajectoryStart& start, const SmoothLineParams& params);
  /// Returns the reference at `t_s` since the start (see Trajectory::At).
  TrajectorySample At(double t_s) const override;
  /// Returns the total duration (see Trajectory::duration_s).
  double duration_s() const override;

 private:
  TrajectoryStart start_;
  SmoothLineParams params_;
  Eigen::Vector3d direction_ned_;  // unit vector (zero for a zero-length line)
  SpeedProfile profile_;
};

/// Vertical minimum-jerk climb; see TakeoffParams.
class TakeoffTrajectory final : public Trajectory {
 public:
  /// Validates `params` (throws hexsim::InputError naming the field).
  TakeoffTrajectory(const TrajectoryStart& start, const TakeoffParams& params);
  /// Returns the reference at `t_s` since the start (see Trajectory::At).
  TrajectorySample At(double t_s) const override;
  /// Returns the total duration (see Trajectory::duration_s).
  double duration_s() const override { return climb_.duration_s(); }

 private:
  TrajectoryStart start_;
  Quintic climb_;  // d(t)
};

/// Vertical descent to the floor with a final descent rate; see LandingParams.
class LandingTrajectory final : public Trajectory {
 public:
  /// Validates `params` and that the start is above the touchdown point (throws
  /// hexsim::InputError naming the field).
  LandingTrajectory(const TrajectoryStart& start, const LandingParams& params);
  /// Returns the reference at `t_s` since the start (see Trajectory::At).
  TrajectorySample At(double t_s) const override;
  /// Returns the total duration (see Trajectory::duration_s).
  double duration_s() const override { return descent_.duration_s() + stop_.duration_s(); }
  /// Returns the time since the start at which the reference reaches the touchdown point.
  double touchdown_time_s() const { return descent_.duration_s(); }

 private:
  TrajectoryStart start_;
  Quintic descent_;  // d(t) down to touchdown, ending at touchdown_speed_m_s
  Quintic stop_;     // d(t) from touchdown to rest sink_m below it
};

/// Minimum-jerk legs through a waypoint list; see WaypointsParams.
class WaypointsTrajectory final : public Trajectory {
 public:
  /// Validates `params` (throws hexsim::InputError naming the field).
  WaypointsTrajectory(const TrajectoryStart& start, const WaypointsParams& params);
  /// Returns the reference at `t_s` since the start (see Trajectory::At).
  TrajectorySample At(double t_s) const override;
  /// Returns the total duration (see Trajectory::duration_s).
  double duration_s() const override { return legs_.empty() ? 0.0 : legs_.back().end_s; }
  /// Returns the time since the start at which waypoint `index` is reached (its hold begins);
  /// precondition index < number of waypoints.
  double arrival_s(std::size_t index) const { return legs_[index].move_end_s; }

 private:
  struct Leg {
    double start_s;     // leg start (move begins)
    double move_end_s;  // move ends, hold begins
    double end_s;       // hold ends
    Eigen::Vector3d from_ned_m, to_ned_m;
    double psi_from_rad, psi_to_rad;  // psi_to unwrapped relative to psi_from
  };
  std::vector<Leg> legs_;
};

/// A horizontal circle through the start; see CircleParams.
class CircleTrajectory final : public Trajectory {
 public:
  /// Validates `params` (throws hexsim::InputError naming the field).
  CircleTrajectory(const TrajectoryStart& start, const CircleParams& params);
  /// Returns the reference at `t_s` since the start (see Trajectory::At).
  TrajectorySample At(double t_s) const override;
  /// Returns the total duration (see Trajectory::duration_s).
  double duration_s() const override { return profile_.duration_s(); }
  /// Returns the centre of the circle.
  const Eigen::Vector3d& center_ned_m() const { return center_ned_m_; }

 private:
  TrajectoryStart start_;
  CircleParams params_;
  Eigen::Vector3d center_ned_m_;
  double angle0_rad_;  // polar angle of the start about the centre (from north towards east)
  SpeedProfile profile_;
};

/// A horizontal lemniscate through the start, parameterised by arc length; see
/// FigureEightParams.
class FigureEightTrajectory final : public Trajectory {
 public:
  /// Validates `params` (throws hexsim::InputError naming the field).
  FigureEightTrajectory(const TrajectoryStart& start, const FigureEightParams& params);
  /// Returns the reference at `t_s` since the start (see Trajectory::At).
  TrajectorySample At(double t_s) const override;
  /// Returns the total duration (see Trajectory::duration_s).
  double duration_s() const override { return profile_.duration_s(); }
  /// Returns the arc length of one full figure-eight [m] (about 5.2441 half_length_m).
  double lap_length_m() const { return lap_length_m_; }

 private:
  double ArcLengthTo(double phi_rad) const;  // arc length from the start phase to phi within one lap
  double PhaseAt(double s_m) const;          // inverse of ArcLengthTo, any s >= 0

  TrajectoryStart start_;
  FigureEightParams params_;
  std::vector<double> table_s_m_;  // cumulative arc length at equally spaced phases of one lap
  double lap_length_m_;
  SpeedProfile profile_;
};

// ----------------------------------------------------------------------------------
// Chaining.

/// One entry of a trajectory list, as the application's config describes it.
using TrajectorySegment =
    std::variant<HoverParams, SmoothLineParams, TakeoffParams, LandingParams,
                 WaypointsParams, CircleParams, FigureEightParams>;

/// Returns the config name of the segment's type: "hover", "smooth_line", "takeoff",
/// "land", "waypoints", "circle" or "figure8".
const char* SegmentTypeName(const TrajectorySegment& segment);

/// Builds the shape `segment` describes, starting at rest at `start`; throws
/// hexsim::InputError naming the field on bad parameters.
std::unique_ptr<Trajectory> MakeTrajectory(const TrajectoryStart& start,
                                           const TrajectorySegment& segment);

/// Builds the segments one after the other, each starting where the previous one
/// ends, the first at `start`; throws hexsim::InputError whose message begins
/// "segment I (TYPE): " when segment I (0-based) is invalid, or when the list is empty.
std::unique_ptr<SequenceTrajectory> MakeSequence(const TrajectoryStart& start,
                                                 const std::vector<TrajectorySegment>& segments);

}  // namespace hexsim::fsw
