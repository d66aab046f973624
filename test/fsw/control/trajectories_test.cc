// Tests of fsw/control/trajectories.cc: every shape's derivatives agree with its
// samples (finite differences / trapezoid rule over a fine time grid, which also finds
// any jump in p, v or a), joins are continuous, and each shape does what its
// parameters say (speeds, heights, arrival, radius, figure-eight speed).
#include "bridge/wire/constants.h"
#include "fsw/control/trajectories.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace hexsim::fsw {
namespace {

// Checks, step by step over [-0.1, T + 0.1], that p' = v, v' = a, a' = j and
// psi' = psi_rate by the trapezoid rule. A jump or a wrong derivative in p, v or psi
// fails outright; jerk may be discontinuous at up to `max_jerk_jumps` instants (where
// the acceleration still has to be continuous).
void ExpectConsistentDerivatives(const Trajectory& tr, int max_jerk_jumps, double dt = 1e-3) {
  double j_max = 0.0;
  for (double t = 0.0; t <= tr.duration_s(); t += dt) j_max = std::max(j_max, tr.At(t).j_ned_m_s3.norm());
  int jerk_jumps = 0;
  for (double t = -0.1; t <= tr.duration_s() + 0.1; t += dt) {
    const TrajectorySample s0 = tr.At(t), s1 = tr.At(t + dt);
    const double ep = (s1.p_ned_m - s0.p_ned_m - 0.5 * dt * (s0.v_ned_m_s + s1.v_ned_m_s)).norm();
    const double ev = (s1.v_ned_m_s - s0.v_ned_m_s - 0.5 * dt * (s0.a_ned_m_s2 + s1.a_ned_m_s2)).norm();
    const double ea = (s1.a_ned_m_s2 - s0.a_ned_m_s2 - 0.5 * dt * (s0.j_ned_m_s3 + s1.j_ned_m_s3)).norm();
    const double epsi = std::abs(WrapHeading(s1.psi_rad - s0.psi_rad) - 0.5 * dt * (s0.psi_rate_rad_s + s1.psi_rate_rad_s));
    ASSERT_LT(ep, 1e-10 + dt * dt * dt * j_max) << "position/velocity at t = " << t;
    ASSERT_LT(ev, 1e-10 + dt * dt * j_max) << "velocity/acceleration at t = " << t;
    ASSERT_LT(epsi, 1e-9) << "heading/heading rate at t = " << t;
    ASSERT_LE((s1.a_ned_m_s2 - s0.a_ned_m_s2).norm(), 1e-10 + dt * j_max * 1.01) << "acceleration jump at t = " << t;
    if (ea > 1e-6) ++jerk_jumps;
  }
  EXPECT_LE(jerk_jumps, max_jerk_jumps);
}

// Checks that the trajectory begins and ends at rest.
void ExpectRestAtEnds(const Trajectory& tr) {
  for (double t : {0.0, tr.duration_s()}) {
    const TrajectorySample s = tr.At(t);
    EXPECT_LT(s.v_ned_m_s.norm(), 1e-9) << t;
    EXPECT_LT(s.a_ned_m_s2.norm(), 1e-9) << t;
    EXPECT_LT(std::abs(s.psi_rate_rad_s), 1e-12) << t;
  }
}

double MaxSpeed(const Trajectory& tr, double dt = 1e-3) {
  double v = 0.0;
  for (double t = 0.0; t <= tr.duration_s(); t += dt) v = std::max(v, tr.At(t).v_ned_m_s.norm());
  return v;
}

const TrajectoryStart kStart{Eigen::Vector3d(0.5, -0.5, -1.0), 0.3};

TEST(HoverTrajectoryTest, HoldsTheStart) {
  const HoverTrajectory h(kStart, HoverParams{4.0});
  EXPECT_DOUBLE_EQ(h.duration_s(), 4.0);
  for (double t : {-1.0, 0.0, 2.0, 9.0}) {
    EXPECT_EQ(h.At(t).p_ned_m, kStart.p_ned_m);
    EXPECT_DOUBLE_EQ(h.At(t).psi_rad, 0.3);
    EXPECT_EQ(h.At(t).v_ned_m_s.norm(), 0.0);
  }
}

TEST(SmoothLineTrajectoryTest, ReportLineAtMaxVel) {
  // The report's line: maxVel 0.25 m/s after a hover.
  SmoothLineParams p;
  p.end_ned_m = Eigen::Vector3d(1.5, -0.5, -1.0);
  p.hover_before_s = 5.0;
  p.hover_after_s = 2.0;
  const SmoothLineTrajectory line(kStart, p);
  ExpectConsistentDerivatives(line, 4);
  ExpectRestAtEnds(line);
  EXPECT_NEAR(MaxSpeed(line), 0.25, 1e-9);
  EXPECT_EQ(line.At(4.99).p_ned_m, kStart.p_ned_m);  // still hovering
  EXPECT_TRUE(line.At(line.duration_s() - 1.0).p_ned_m.isApprox(p.end_ned_m, 1e-12));
  EXPECT_TRUE(line.At(line.duration_s()).p_ned_m.isApprox(p.end_ned_m, 1e-12));
  // Motion is along the line (north only here).
  const TrajectorySample mid = line.At(0.5 * line.duration_s());
  EXPECT_NEAR(mid.v_ned_m_s.y(), 0.0, 1e-15);
  EXPECT_NEAR(mid.v_ned_m_s.z(), 0.0, 1e-15);
  double max_acc = 0.0;
  for (double t = 0; t < line.duration_s(); t += 1e-3) max_acc = std::max(max_acc, line.At(t).a_ned_m_s2.norm());
  EXPECT_NEAR(max_acc, p.max_accel_m_s2, 1e-6);
}

TEST(TakeoffTrajectoryTest, ReachesHeight) {
  const TrajectoryStart floor{Eigen::Vector3d(1.0, 2.0, -0.1), -1.0};
  TakeoffParams p;
  p.height_m = 0.8;
  p.max_climb_speed_m_s = 0.4;
  const TakeoffTrajectory takeoff(floor, p);
  ExpectConsistentDerivatives(takeoff, 2);  // a quintic's jerk jumps at its ends
  ExpectRestAtEnds(takeoff);
  EXPECT_NEAR(takeoff.duration_s(), 1.875 * 0.8 / 0.4, 1e-12);
  const TrajectorySample end = takeoff.At(takeoff.duration_s());
  EXPECT_NEAR(end.p_ned_m.z(), -0.9, 1e-12);
  EXPECT_NEAR(end.p_ned_m.x(), 1.0, 0.0);
  EXPECT_NEAR(MaxSpeed(takeoff), 0.4, 1e-6);
  for (double t = 0.0; t < takeoff.duration_s(); t += 0.01) EXPECT_LE(takeoff.At(t).v_ned_m_s.z(), 0.0);
}

TEST(LandingTrajectoryTest, TouchesDownAtFinalRateAndStopsBelowFloor) {
  LandingParams p;
  p.touchdown_d_m = -0.1;
  p.descent_speed_m_s = 0.25;
  p.touchdown_speed_m_s = 0.15;
  p.sink_m = 0.05;
  const LandingTrajectory land(kStart, p);  // start d = -1.0: 0.9 m above touchdown
  ExpectConsistentDerivatives(land, 3);
  ExpectRestAtEnds(land);
  EXPECT_NEAR(land.touchdown_time_s(), 0.9 / 0.25, 1e-12);
  const TrajectorySample td = land.At(land.touchdown_time_s());
  EXPECT_NEAR(td.p_ned_m.z(), -0.1, 1e-12);
  EXPECT_NEAR(td.v_ned_m_s.z(), 0.15, 1e-12);
  EXPECT_NEAR(land.At(land.duration_s()).p_ned_m.z(), -0.05, 1e-12);
  // Never climbs.
  for (double t = 0.0; t < land.duration_s(); t += 0.005) EXPECT_GE(land.At(t).v_ned_m_s.z(), -1e-12) << t;
}

TEST(LandingTrajectoryTest, StartBelowTouchdownIsAnError) {
  LandingParams p;
  p.touchdown_d_m = -1.5;  // above the start at d = -1.0
  try {
    LandingTrajectory land(kStart, p);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("LandingParams.touchdown_d_m"), std::string::npos);
  }
}

TEST(WaypointsTrajectoryTest, ArrivesAtEachWaypointWithinBounds) {
  WaypointsParams p;
  p.waypoints = {{Eigen::Vector3d(1.5, -0.5, -1.0), 0.3, 2.0},
                 {Eigen::Vector3d(1.5, 1.0, -1.5), 2.0, 0.0},
                 {Eigen::Vector3d(1.5, 1.0, -1.5), -2.5, 1.0},  // turn on the spot
                 {Eigen::Vector3d(0.0, 0.0, -1.0), -2.5, 0.5}};
  p.max_speed_m_s = 0.6;
  p.max_yaw_rate_rad_s = 0.5;
  const WaypointsTrajectory w(kStart, p);
  ExpectConsistentDerivatives(w, 16);
  ExpectRestAtEnds(w);
  for (std::size_t i = 0; i < p.waypoints.size(); ++i) {
    const TrajectorySample s = w.At(w.arrival_s(i));
    EXPECT_TRUE(s.p_ned_m.isApprox(p.waypoints[i].p_ned_m, 1e-12)) << i;
    EXPECT_NEAR(WrapHeading(s.psi_rad - p.waypoints[i].psi_rad), 0.0, 1e-12) << i;
    EXPECT_LT(s.v_ned_m_s.norm(), 1e-12);
  }
  // The hold of waypoint 0 lasts 2 s.
  EXPECT_TRUE(w.At(w.arrival_s(0) + 1.9).p_ned_m.isApprox(p.waypoints[0].p_ned_m, 1e-12));
  EXPECT_LE(MaxSpeed(w), 0.6 + 1e-9);
  double max_yaw_rate = 0.0;
  for (double t = 0.0; t < w.duration_s(); t += 1e-3) max_yaw_rate = std::max(max_yaw_rate, std::abs(w.At(t).psi_rate_rad_s));
  EXPECT_LE(max_yaw_rate, 0.5 + 1e-9);
  // From 2.0 to -2.5 rad the short way is through pi (positive rate).
  const double mid = 0.5 * (w.arrival_s(1) + w.arrival_s(2));
  EXPECT_GT(w.At(mid).psi_rate_rad_s, 0.0);
}

TEST(CircleTrajectoryTest, StaysOnTheCircleAtTheGivenSpeed) {
  CircleParams p;
  p.radius_m = 1.2;
  p.speed_m_s = 0.8;
  p.revolutions = 1.5;
  p.center_bearing_rad = kPi / 2;  // centre to the east of the start
  const CircleTrajectory c(kStart, p);
  ExpectConsistentDerivatives(c, 4);
  ExpectRestAtEnds(c);
  EXPECT_TRUE(c.center_ned_m().isApprox(kStart.p_ned_m + Eigen::Vector3d(0, 1.2, 0), 1e-12));
  for (double t = 0.0; t <= c.duration_s(); t += 0.05) {
    const TrajectorySample s = c.At(t);
    EXPECT_NEAR((s.p_ned_m - c.center_ned_m()).norm(), 1.2, 1e-12);
    EXPECT_DOUBLE_EQ(s.p_ned_m.z(), kStart.p_ned_m.z());
    EXPECT_DOUBLE_EQ(s.psi_rad, 0.3);
  }
  EXPECT_NEAR(MaxSpeed(c), 0.8, 1e-9);
  // At cruise the acceleration is the centripetal v^2 / R.
  EXPECT_NEAR(c.At(0.5 * c.duration_s()).a_ned_m_s2.norm(), 0.8 * 0.8 / 1.2, 1e-9);
  // Clockwise from the west point of the circle: first northwards.
  EXPECT_GT(c.At(0.5).v_ned_m_s.x(), 0.0);
  // After 1.5 turns it ends on the opposite side, 2 R east of the start.
  EXPECT_TRUE(c.At(c.duration_s()).p_ned_m.isApprox(kStart.p_ned_m + Eigen::Vector3d(0, 2.4, 0), 1e-9));
  p.clockwise = false;
  EXPECT_LT(CircleTrajectory(kStart, p).At(0.5).v_ned_m_s.x(), 0.0);
}

TEST(FigureEightTrajectoryTest, FliesTheGivenSpeedThroughTheStart) {
  FigureEightParams p;
  p.half_length_m = 1.5;
  p.speed_m_s = 1.0;
  p.laps = 2.0;
  p.axis_bearing_rad = 0.0;
  p.max_accel_m_s2 = 1.0;
  const FigureEightTrajectory f(kStart, p);
  EXPECT_NEAR(f.lap_length_m(), 5.244115108584239 * 1.5, 1e-9);  // 2 x the lemniscate constant
  ExpectConsistentDerivatives(f, 4);
  ExpectRestAtEnds(f);
  // Maximum speed is the given speed, held constant on the cruise segment.
  EXPECT_NEAR(MaxSpeed(f), 1.0, 1e-9);
  const double ramp_s = 1.5 * p.speed_m_s / p.max_accel_m_s2;
  for (double t = ramp_s + 0.01; t < f.duration_s() - ramp_s - 0.01; t += 0.1) {
    EXPECT_NEAR(f.At(t).v_ned_m_s.norm(), 1.0, 1e-9) << t;
  }
  // Ends where it started (two full laps) and stays in the plane of the start.
  EXPECT_TRUE(f.At(f.duration_s()).p_ned_m.isApprox(kStart.p_ned_m, 1e-9));
  // Lobe tips half_length_m along the axis; the +axis lobe comes first.
  double n_max = -1e9, n_min = 1e9, t_at_max = 0, t_at_min = 0;
  for (double t = 0.0; t <= f.duration_s() / p.laps; t += 1e-3) {
    const Eigen::Vector3d d = f.At(t).p_ned_m - kStart.p_ned_m;
    EXPECT_NEAR(d.z(), 0.0, 1e-15);
    if (d.x() > n_max) { n_max = d.x(); t_at_max = t; }
    if (d.x() < n_min) { n_min = d.x(); t_at_min = t; }
  }
  EXPECT_NEAR(n_max, 1.5, 1e-5);
  EXPECT_NEAR(n_min, -1.5, 1e-5);
  EXPECT_LT(t_at_max, t_at_min);
}

TEST(FigureEightTrajectoryTest, AxisBearingRotatesTheFigure) {
  FigureEightParams p;
  p.axis_bearing_rad = kPi / 2;  // long axis east
  const FigureEightTrajectory f(kStart, p);
  double e_max = 0.0, n_abs_max = 0.0;
  for (double t = 0.0; t <= f.duration_s(); t += 0.01) {
    const Eigen::Vector3d d = f.At(t).p_ned_m - kStart.p_ned_m;
    e_max = std::max(e_max, d.y());
    n_abs_max = std::max(n_abs_max, std::abs(d.x()));
  }
  EXPECT_NEAR(e_max, 1.0, 1e-4);
  EXPECT_LT(n_abs_max, 0.4);  // the lobes' half width is about 0.354 a
}

TEST(SequenceOfShapesTest, ChainsEveryShapeContinuously) {
  // GIVEN a flight using every shape; WHEN chained; THEN p, v, a are continuous at
  // every join and the whole sequence passes the derivative checks.
  const TrajectoryStart floor{Eigen::Vector3d(0.0, 0.0, -0.1), 0.0};
  TakeoffParams takeoff;
  takeoff.height_m = 0.9;
  SmoothLineParams line;
  line.end_ned_m = Eigen::Vector3d(1.5, -0.5, -1.0);
  line.hover_before_s = 1.0;
  CircleParams circle;
  circle.revolutions = 0.75;
  FigureEightParams eight;
  WaypointsParams waypoints;
  waypoints.waypoints = {{Eigen::Vector3d(0.0, 0.0, -1.0), 1.0, 1.0}};
  LandingParams land;
  land.touchdown_d_m = -0.1;
  const std::vector<TrajectorySegment> segments = {
      HoverParams{2.0}, takeoff, line, circle, eight, waypoints, land};
  const auto seq = MakeSequence(floor, segments);
  ASSERT_EQ(seq->size(), segments.size());
  for (std::size_t i = 1; i < seq->size(); ++i) {
    const double t = seq->part_start_s(i);
    const TrajectorySample l = seq->At(t - 1e-9), r = seq->At(t + 1e-9);
    EXPECT_LT((l.p_ned_m - r.p_ned_m).norm(), 1e-8) << "join " << i;
    EXPECT_LT((l.v_ned_m_s - r.v_ned_m_s).norm(), 1e-8) << "join " << i;
    EXPECT_LT((l.a_ned_m_s2 - r.a_ned_m_s2).norm(), 1e-7) << "join " << i;
    EXPECT_LT(std::abs(WrapHeading(l.psi_rad - r.psi_rad)), 1e-8) << "join " << i;
  }
  ExpectConsistentDerivatives(*seq, 40);
  ExpectRestAtEnds(*seq);
  EXPECT_NEAR(seq->At(seq->duration_s()).p_ned_m.z(), -0.05, 1e-9);
}

TEST(SequenceOfShapesTest, ErrorsNameSegmentAndField) {
  CircleParams bad;
  bad.radius_m = -1.0;
  try {
    MakeSequence(kStart, {HoverParams{1.0}, TakeoffParams{}, bad});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("segment 2 (circle): CircleParams.radius_m", 0), 0u) << e.what();
  }
  EXPECT_THROW(MakeSequence(kStart, {}), std::invalid_argument);
}

// Returns the message of Validate(params), or "" when valid.
template <typename Params>
std::string ValidationError(const Params& params) {
  try {
    Validate(params);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(TrajectoryParamsTest, ValidationNamesTheField) {
  EXPECT_NE(ValidationError(HoverParams{-1.0}).find("HoverParams.duration_s"), std::string::npos);
  SmoothLineParams line;
  line.max_speed_m_s = 0.0;
  EXPECT_NE(ValidationError(line).find("SmoothLineParams.max_speed_m_s"), std::string::npos);
  line = SmoothLineParams();
  line.end_ned_m.y() = std::nan("");
  EXPECT_NE(ValidationError(line).find("SmoothLineParams.end_ned_m[1]"), std::string::npos);
  EXPECT_NE(ValidationError(TakeoffParams{0.0, 0.3}).find("TakeoffParams.height_m"), std::string::npos);
  LandingParams land;
  land.descent_speed_m_s = 0.01;  // below half the touchdown rate
  EXPECT_NE(ValidationError(land).find("LandingParams.descent_speed_m_s"), std::string::npos);
  WaypointsParams w;
  EXPECT_NE(ValidationError(w).find("WaypointsParams.waypoints"), std::string::npos);
  w.waypoints = {Waypoint{}, Waypoint{Eigen::Vector3d::Zero(), 0.0, -2.0}};
  EXPECT_NE(ValidationError(w).find("WaypointsParams.waypoints[1].hold_s"), std::string::npos);
  CircleParams c;
  c.revolutions = 0.0;
  EXPECT_NE(ValidationError(c).find("CircleParams.revolutions"), std::string::npos);
  FigureEightParams f;
  f.speed_m_s = -1.0;
  EXPECT_NE(ValidationError(f).find("FigureEightParams.speed_m_s"), std::string::npos);
  EXPECT_EQ(ValidationError(FigureEightParams()), "");
  EXPECT_STREQ(SegmentTypeName(TrajectorySegment(f)), "figure8");
  EXPECT_STREQ(SegmentTypeName(TrajectorySegment(land)), "land");
}

TEST(RejoinTrajectoryTest, FromRestAtTheHoldPointOntoTheMovingPlanWithoutASteps) {
  // GIVEN a circle paused mid-turn (at cruise speed) and a hold point 0.3 m off it,
  // turned 0.2 rad from the plan's heading
  CircleParams p;
  p.radius_m = 1.0;
  p.speed_m_s = 0.5;
  p.revolutions = 2.0;
  const CircleTrajectory plan(kStart, p);
  const double pause_s = 6.0;
  const TrajectorySample paused = plan.At(pause_s);
  ASSERT_NEAR(paused.v_ned_m_s.norm(), 0.5, 1e-9);
  const TrajectoryStart hold{paused.p_ned_m + Eigen::Vector3d(0.2, -0.2, 0.1), paused.psi_rad + 0.2};
  const double T = RejoinDuration(plan, pause_s, hold, 0.3, 2.0);
  EXPECT_NEAR(T, std::max(2.0, 1.875 * std::sqrt(0.09) / 0.3), 1e-12);
  const RejoinTrajectory rejoin(plan, pause_s, hold, T);
  // THEN it starts at rest at the hold point ...
  const TrajectorySample s0 = rejoin.At(0.0);
  EXPECT_TRUE(s0.p_ned_m.isApprox(hold.p_ned_m, 1e-12));
  EXPECT_LT(s0.v_ned_m_s.norm(), 1e-12);
  EXPECT_LT(s0.a_ned_m_s2.norm(), 1e-12);
  EXPECT_NEAR(s0.psi_rad, WrapHeading(hold.psi_rad), 1e-12);
  // ... ends on the plan at pause + T / 2 in p, v, a and psi ...
  EXPECT_DOUBLE_EQ(rejoin.end_plan_s(), pause_s + 0.5 * T);
  const TrajectorySample end = rejoin.At(T - 1e-9), on_plan = plan.At(pause_s + 0.5 * T);
  EXPECT_LT((end.p_ned_m - on_plan.p_ned_m).norm(), 1e-8);
  EXPECT_LT((end.v_ned_m_s - on_plan.v_ned_m_s).norm(), 1e-7);
  EXPECT_LT((end.a_ned_m_s2 - on_plan.a_ned_m_s2).norm(), 1e-6);
  EXPECT_NEAR(WrapHeading(end.psi_rad - on_plan.psi_rad), 0.0, 1e-9);
  // ... and continues as the plan after T
  EXPECT_TRUE(rejoin.At(T + 1.0).p_ned_m.isApprox(plan.At(pause_s + 0.5 * T + 1.0).p_ned_m, 1e-12));
  // AND it is C2 throughout, its speed never above the plan's plus the offset's
  ExpectConsistentDerivatives(rejoin, 4);
  EXPECT_LT(MaxSpeed(rejoin), 0.5 + 0.3 + 1e-9);
}

}  // namespace
}  // namespace hexsim::fsw
