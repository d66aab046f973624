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

#include <array>
#include <memory>
#include <variant>
#include <vector>

#include <Eigen/Dense>

#include "fsw/control/min_jerk.h"
#include "fsw/control/trajectory.h"
#include "bridge/schema/schema.h"
#include "bridge/wire/constants.h"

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

/// The way back onto a plan after a failsafe hold paused its clock at `plan_pause_s`:
/// the plan's clock restarts smoothly, its rate rising from 0 to 1 as 3 x^2 - 2 x^3
/// (x = t / duration_s), so the reference moves off along the plan's own path without
/// a step in velocity or acceleration; and the offset from the plan's paused point to
/// the hold point `from` (tracking error and drift at the hold) fades out on a
/// minimum-jerk quintic over the same time, as does the heading's. At duration_s the
/// reference is the plan's at plan_pause_s + duration_s / 2 (end_plan_s()), in p, v, a
/// and psi, so the plan continues from there. Unlike the shapes above it ends in motion.
class RejoinTrajectory final : public Trajectory {
 public:
  /// Keeps a reference to `plan`, which must outlive this. Throws hexsim::InputError
  /// when a value is not finite or duration_s is not > 0.
  RejoinTrajectory(const Trajectory& plan, double plan_pause_s, const TrajectoryStart& from,
                   double duration_s);
  /// Returns the reference at `t_s` since the start (see Trajectory::At); after
  /// duration_s() the plan's at end_plan_s() + (t_s - duration_s()).
  TrajectorySample At(double t_s) const override;
  /// Returns the total duration (see Trajectory::duration_s).
  double duration_s() const override { return duration_s_; }
  /// Returns the plan's time reached at duration_s(): plan_pause_s + duration_s / 2.
  double end_plan_s() const { return plan_pause_s_ + 0.5 * duration_s_; }

 private:
  const Trajectory& plan_;
  double plan_pause_s_;
  double duration_s_;
  std::array<Quintic, 3> offset_;  // n, e, d: from - plan(pause) down to 0
  Quintic psi_offset_;             // heading: the same
};

/// Returns how long a RejoinTrajectory onto `plan` paused at `plan_pause_s` from `from`
/// takes: the rest-to-rest time of the offset at `max_speed_m_s` (RestToRestDuration),
/// at least `min_s`. Precondition (checked, aborts): max_speed_m_s > 0.
double RejoinDuration(const Trajectory& plan, double plan_pause_s, const TrajectoryStart& from,
                      double max_speed_m_s, double min_s);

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

/// The segment types by their YAML name, in the order of TrajectorySegment's
/// alternatives (the names of SegmentTypeName()).
enum class SegmentType { kHover, kSmoothLine, kTakeoff, kLand, kWaypoints, kCircle, kFigure8 };
inline const schema::Choices<SegmentType>& SegmentTypes() {
  static const schema::Choices<SegmentType> kTypes = {
      {"hover", SegmentType::kHover},         {"smooth_line", SegmentType::kSmoothLine},
      {"takeoff", SegmentType::kTakeoff},     {"land", SegmentType::kLand},
      {"waypoints", SegmentType::kWaypoints}, {"circle", SegmentType::kCircle},
      {"figure8", SegmentType::kFigure8}};
  return kTypes;
}

/// The schema of one trajectory segment (bridge/schema/schema.h): the `type` tag, then
/// only the keys that type has. A reader switches `segment` to the type it reads.
template <class V>
void VisitParams(V& v, TrajectorySegment& segment) {
  SegmentType type = static_cast<SegmentType>(segment.index());
  type = v.Peek("type", type, SegmentTypes());
  if (static_cast<size_t>(type) != segment.index()) {
    switch (type) {
      case SegmentType::kHover: segment = HoverParams{}; break;
      case SegmentType::kSmoothLine: segment = SmoothLineParams{}; break;
      case SegmentType::kTakeoff: segment = TakeoffParams{}; break;
      case SegmentType::kLand: segment = LandingParams{}; break;
      case SegmentType::kWaypoints: segment = WaypointsParams{}; break;
      case SegmentType::kCircle: segment = CircleParams{}; break;
      case SegmentType::kFigure8: segment = FigureEightParams{}; break;
    }
  }
  v.Choice("type", type, SegmentTypes());
  if (auto* s = std::get_if<HoverParams>(&segment)) {
    v.Num("duration_s", s->duration_s, 0, 1e5);
  } else if (auto* s = std::get_if<SmoothLineParams>(&segment)) {
    v.Nums("end_ned_m", s->end_ned_m, -1000, 1000);
    v.Num("max_speed_m_s", s->max_speed_m_s, 0.001, 10);
    v.Num("max_accel_m_s2", s->max_accel_m_s2, 0.001, 20);
    v.Num("hover_before_s", s->hover_before_s, 0, 1e5);
    v.Num("hover_after_s", s->hover_after_s, 0, 1e5);
  } else if (auto* s = std::get_if<TakeoffParams>(&segment)) {
    v.Num("height_m", s->height_m, 0.01, 100);
    v.Num("max_climb_speed_m_s", s->max_climb_speed_m_s, 0.001, 10);
  } else if (auto* s = std::get_if<LandingParams>(&segment)) {
    v.Num("descent_speed_m_s", s->descent_speed_m_s, 0.001, 10);
    v.Num("touchdown_speed_m_s", s->touchdown_speed_m_s, 0.001, 10);
    v.Num("sink_m", s->sink_m, 0.001, 10);
  } else if (auto* s = std::get_if<WaypointsParams>(&segment)) {
    v.List("waypoints", s->waypoints, [&](Waypoint& w) {
      v.Nums("p_ned_m", w.p_ned_m, -1000, 1000);
      v.Num("psi_rad", w.psi_rad, -kPi, kPi);
      v.Num("hold_s", w.hold_s, 0, 1e5);
    });
    v.Num("max_speed_m_s", s->max_speed_m_s, 0.001, 10);
    v.Num("max_yaw_rate_rad_s", s->max_yaw_rate_rad_s, 0.001, 10);
  } else if (auto* s = std::get_if<CircleParams>(&segment)) {
    v.Num("radius_m", s->radius_m, 0.01, 1000);
    v.Num("speed_m_s", s->speed_m_s, 0.001, 10);
    v.Num("revolutions", s->revolutions, 0.001, 1e4);
    v.Bool("clockwise", s->clockwise);
    v.Num("center_bearing_rad", s->center_bearing_rad, -2 * kPi, 2 * kPi);
    v.Num("max_accel_m_s2", s->max_accel_m_s2, 0.001, 20);
  } else if (auto* s = std::get_if<FigureEightParams>(&segment)) {
    v.Num("half_length_m", s->half_length_m, 0.01, 1000);
    v.Num("speed_m_s", s->speed_m_s, 0.001, 10);
    v.Num("laps", s->laps, 0.001, 1e4);
    v.Num("axis_bearing_rad", s->axis_bearing_rad, -2 * kPi, 2 * kPi);
    v.Num("max_accel_m_s2", s->max_accel_m_s2, 0.001, 20);
  }
}

}  // namespace hexsim::fsw
