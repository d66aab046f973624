#include "fsw/control/trajectories.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "bridge/wire/check.h"
#include "bridge/wire/constants.h"

namespace hexsim::fsw {
namespace {

// ---------------------------------------------------------------------------------
// A rest sample at a point.

TrajectorySample RestAt(const Eigen::Vector3d& p_ned_m, double psi_rad) {
  TrajectorySample s;
  s.p_ned_m = p_ned_m;
  s.psi_rad = WrapHeading(psi_rad);
  return s;
}

// The horizontal unit vector at a bearing (from north towards east).
Eigen::Vector3d Bearing(double bearing_rad) {
  return Eigen::Vector3d(std::cos(bearing_rad), std::sin(bearing_rad), 0.0);
}

// ---------------------------------------------------------------------------------
// Value and first three derivatives of a function of the lemniscate's phase, with the
// product and quotient rules (Leibniz) to third order.

struct Jet {
  double v, d1, d2, d3;
};

Jet operator*(const Jet& f, const Jet& g) {
  return {f.v * g.v, f.d1 * g.v + f.v * g.d1, f.d2 * g.v + 2 * f.d1 * g.d1 + f.v * g.d2,
          f.d3 * g.v + 3 * f.d2 * g.d1 + 3 * f.d1 * g.d2 + f.v * g.d3};
}

Jet operator/(const Jet& f, const Jet& g) {
  Jet h;
  h.v = f.v / g.v;
  h.d1 = (f.d1 - h.v * g.d1) / g.v;
  h.d2 = (f.d2 - 2 * h.d1 * g.d1 - h.v * g.d2) / g.v;
  h.d3 = (f.d3 - 3 * h.d2 * g.d1 - 3 * h.d1 * g.d2 - h.v * g.d3) / g.v;
  return h;
}

// Lemniscate of Bernoulli with half-length a, in (axis, right of axis) coordinates:
// P(phi) = a [cos phi, sin phi cos phi] / (1 + sin^2 phi); P(-pi/2) = 0.
struct CurvePoint {
  Eigen::Vector2d p, d1, d2, d3;  // P and its derivatives with respect to phi
};

CurvePoint Lemniscate(double a, double phi) {
  const double s = std::sin(phi), c = std::cos(phi);
  const Jet sj{s, c, -s, -c};
  const Jet cj{c, -s, -c, s};
  const Jet one{1.0, 0.0, 0.0, 0.0};
  const Jet sq = sj * sj;
  const Jet den{one.v + sq.v, sq.d1, sq.d2, sq.d3};
  const Jet x = cj / den;
  const Jet y = (sj * cj) / den;
  CurvePoint out;
  out.p = a * Eigen::Vector2d(x.v, y.v);
  out.d1 = a * Eigen::Vector2d(x.d1, y.d1);
  out.d2 = a * Eigen::Vector2d(x.d2, y.d2);
  out.d3 = a * Eigen::Vector2d(x.d3, y.d3);
  return out;
}

constexpr double kLemniscateStartPhase = -0.5 * kPi;
constexpr int kLemniscateTableSize = 512;

// 8-point Gauss-Legendre nodes and weights on [-1, 1].
constexpr std::array<double, 8> kGaussNodes = {
    -0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
    0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
constexpr std::array<double, 8> kGaussWeights = {
    0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
    0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};

// Integral of |P'(phi)| over [phi0, phi1].
double LemniscateArc(double a, double phi0, double phi1) {
  const double half = 0.5 * (phi1 - phi0);
  const double mid = 0.5 * (phi1 + phi0);
  double sum = 0.0;
  for (std::size_t i = 0; i < kGaussNodes.size(); ++i) {
    sum += kGaussWeights[i] * Lemniscate(a, mid + half * kGaussNodes[i]).d1.norm();
  }
  return sum * half;
}

// Derivatives of a planar curve with respect to its arc length s, from those with
// respect to its parameter: with g = |P'|, phi_s = 1/g, phi_ss = -g'/g^3 and
// phi_sss = -g''/g^4 + 3 g'^2/g^5.
struct ArcDerivatives {
  Eigen::Vector2d p, p_s, p_ss, p_sss;
};

ArcDerivatives ByArcLength(const CurvePoint& c) {
  const double g = c.d1.norm();
  const double g1 = c.d1.dot(c.d2) / g;
  const double g2 = (c.d2.squaredNorm() + c.d1.dot(c.d3)) / g - g1 * g1 / g;
  const double f1 = 1.0 / g;
  const double f2 = -g1 / (g * g * g);
  const double f3 = -g2 / (g * g * g * g) + 3.0 * g1 * g1 / (g * g * g * g * g);
  ArcDerivatives out;
  out.p = c.p;
  out.p_s = c.d1 * f1;
  out.p_ss = c.d2 * f1 * f1 + c.d1 * f2;
  out.p_sss = c.d3 * f1 * f1 * f1 + 3.0 * c.d2 * f1 * f2 + c.d1 * f3;
  return out;
}

// A horizontal path sample from arc-length derivatives and the speed profile s(t):
// v = p_s s', a = p_ss s'^2 + p_s s'', j = p_sss s'^3 + 3 p_ss s' s'' + p_s s'''.
void FillFromPath(const Eigen::Vector3d& p, const Eigen::Vector3d& p_s,
                  const Eigen::Vector3d& p_ss, const Eigen::Vector3d& p_sss,
                  const ScalarSample& s, TrajectorySample* out) {
  out->p_ned_m = p;
  out->v_ned_m_s = p_s * s.dx;
  out->a_ned_m_s2 = p_ss * s.dx * s.dx + p_s * s.ddx;
  out->j_ned_m_s3 = p_sss * s.dx * s.dx * s.dx + 3.0 * p_ss * s.dx * s.ddx + p_s * s.dddx;
}

// The rest-to-rest minimum-jerk shape h(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 on a leg of
// duration T, with its time derivatives.
ScalarSample UnitMinJerk(double t_s, double T) {
  const double x = std::clamp(t_s / T, 0.0, 1.0);
  ScalarSample s;
  s.x = x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
  s.dx = x * x * (30.0 + x * (-60.0 + 30.0 * x)) / T;
  s.ddx = x * (60.0 + x * (-180.0 + 120.0 * x)) / (T * T);
  s.dddx = (60.0 + x * (-360.0 + 360.0 * x)) / (T * T * T);
  return s;
}

}  // namespace

// -----------------------------------------------------------------------------------
// Validation.

void Validate(const HoverParams& params) {
  RequireFiniteNonNegative(params.duration_s, "HoverParams.duration_s");
}

void Validate(const SmoothLineParams& params) {
  RequireEach(params.end_ned_m, "SmoothLineParams.end_ned_m", RequireFinite);
  RequireFinitePositive(params.max_speed_m_s, "SmoothLineParams.max_speed_m_s");
  RequireFinitePositive(params.max_accel_m_s2, "SmoothLineParams.max_accel_m_s2");
  RequireFiniteNonNegative(params.hover_before_s, "SmoothLineParams.hover_before_s");
  RequireFiniteNonNegative(params.hover_after_s, "SmoothLineParams.hover_after_s");
}

void Validate(const TakeoffParams& params) {
  RequireFinitePositive(params.height_m, "TakeoffParams.height_m");
  RequireFinitePositive(params.max_climb_speed_m_s, "TakeoffParams.max_climb_speed_m_s");
}

void Validate(const LandingParams& params) {
  RequireFinite(params.touchdown_d_m, "LandingParams.touchdown_d_m");
  RequireFinitePositive(params.descent_speed_m_s, "LandingParams.descent_speed_m_s");
  RequireFinitePositive(params.touchdown_speed_m_s, "LandingParams.touchdown_speed_m_s");
  RequireFinitePositive(params.sink_m, "LandingParams.sink_m");
  // Below half the touchdown rate the minimum-jerk descent would overshoot and climb.
  if (params.descent_speed_m_s < 0.5 * params.touchdown_speed_m_s) {
    ThrowFieldError("LandingParams.descent_speed_m_s", "at least half of touchdown_speed_m_s",
                    params.descent_speed_m_s);
  }
}

void Validate(const WaypointsParams& params) {
  HEXSIM_REQUIRE(!params.waypoints.empty(), "WaypointsParams.waypoints must hold at least one waypoint");
  for (std::size_t i = 0; i < params.waypoints.size(); ++i) {
    const std::string name = "WaypointsParams.waypoints[" + std::to_string(i) + "]";
    RequireEach(params.waypoints[i].p_ned_m, name + ".p_ned_m", RequireFinite);
    RequireFinite(params.waypoints[i].psi_rad, name + ".psi_rad");
    RequireFiniteNonNegative(params.waypoints[i].hold_s, name + ".hold_s");
  }
  RequireFinitePositive(params.max_speed_m_s, "WaypointsParams.max_speed_m_s");
  RequireFinitePositive(params.max_yaw_rate_rad_s, "WaypointsParams.max_yaw_rate_rad_s");
}

void Validate(const CircleParams& params) {
  RequireFinitePositive(params.radius_m, "CircleParams.radius_m");
  RequireFinitePositive(params.speed_m_s, "CircleParams.speed_m_s");
  RequireFinitePositive(params.revolutions, "CircleParams.revolutions");
  RequireFinite(params.center_bearing_rad, "CircleParams.center_bearing_rad");
  RequireFinitePositive(params.max_accel_m_s2, "CircleParams.max_accel_m_s2");
}

void Validate(const FigureEightParams& params) {
  RequireFinitePositive(params.half_length_m, "FigureEightParams.half_length_m");
  RequireFinitePositive(params.speed_m_s, "FigureEightParams.speed_m_s");
  RequireFinitePositive(params.laps, "FigureEightParams.laps");
  RequireFinite(params.axis_bearing_rad, "FigureEightParams.axis_bearing_rad");
  RequireFinitePositive(params.max_accel_m_s2, "FigureEightParams.max_accel_m_s2");
}

namespace {
// Validates the start state every shape is built from.
void ValidateStart(const TrajectoryStart& start) {
  RequireEach(start.p_ned_m, "TrajectoryStart.p_ned_m", RequireFinite);
  RequireFinite(start.psi_rad, "TrajectoryStart.psi_rad");
}

template <typename Params>
const Params& Checked(const TrajectoryStart& start, const Params& params) {
  ValidateStart(start);
  Validate(params);
  return params;
}
}  // namespace

// -----------------------------------------------------------------------------------
// Hover.

HoverTrajectory::HoverTrajectory(const TrajectoryStart& start, const HoverParams& params)
    : start_(start), params_(Checked(start, params)) {}

TrajectorySample HoverTrajectory::At(double /*t_s*/) const {
  return RestAt(start_.p_ned_m, start_.psi_rad);
}

// -----------------------------------------------------------------------------------
// Smooth line: hover, C2 speed profile along the line, hover.

SmoothLineTrajectory::SmoothLineTrajectory(const TrajectoryStart& start,
                                           const SmoothLineParams& params)
    : start_(start),
      params_(Checked(start, params)),
      direction_ned_(Eigen::Vector3d::Zero()),
      profile_((params.end_ned_m - start.p_ned_m).norm(), params.max_speed_m_s,
               params.max_accel_m_s2) {
  const double length_m = profile_.length_m();
  if (length_m > 0.0) direction_ned_ = (params_.end_ned_m - start_.p_ned_m) / length_m;
}

double SmoothLineTrajectory::duration_s() const {
  return params_.hover_before_s + profile_.duration_s() + params_.hover_after_s;
}

TrajectorySample SmoothLineTrajectory::At(double t_s) const {
  const ScalarSample s = profile_.At(t_s - params_.hover_before_s);
  TrajectorySample out = RestAt(start_.p_ned_m + direction_ned_ * s.x, start_.psi_rad);
  out.v_ned_m_s = direction_ned_ * s.dx;
  out.a_ned_m_s2 = direction_ned_ * s.ddx;
  out.j_ned_m_s3 = direction_ned_ * s.dddx;
  return out;
}

// -----------------------------------------------------------------------------------
// Rejoin: the plan's clock restarted smoothly, the offset to the hold point faded out.

namespace {
Quintic FadeOut(double offset, double duration_s) {
  return Quintic(offset, 0.0, 0.0, 0.0, 0.0, 0.0, duration_s);
}
}  // namespace

RejoinTrajectory::RejoinTrajectory(const Trajectory& plan, double plan_pause_s,
                                   const TrajectoryStart& from, double duration_s)
    : plan_(plan),
      plan_pause_s_(plan_pause_s),
      duration_s_(duration_s),
      offset_{FadeOut(from.p_ned_m.x() - plan.At(plan_pause_s).p_ned_m.x(), duration_s),
              FadeOut(from.p_ned_m.y() - plan.At(plan_pause_s).p_ned_m.y(), duration_s),
              FadeOut(from.p_ned_m.z() - plan.At(plan_pause_s).p_ned_m.z(), duration_s)},
      // The heading's offset the shorter way round.
      psi_offset_(FadeOut(WrapHeading(from.psi_rad - plan.At(plan_pause_s).psi_rad), duration_s)) {
  if (!std::isfinite(plan_pause_s)) throw InputError("RejoinTrajectory: plan_pause_s must be finite");
}

TrajectorySample RejoinTrajectory::At(double t_s) const {
  if (t_s >= duration_s_) return plan_.At(end_plan_s() + (t_s - duration_s_));
  // The plan's time tau(t) and its derivatives: tau' = 3 x^2 - 2 x^3, x = t / T.
  const double T = duration_s_;
  const double x = std::clamp(t_s / T, 0.0, 1.0);
  const double tau = plan_pause_s_ + T * (x * x * x - 0.5 * x * x * x * x);
  const double tau_1 = 3.0 * x * x - 2.0 * x * x * x;
  const double tau_2 = 6.0 * x * (1.0 - x) / T;
  const double tau_3 = t_s > 0.0 ? (6.0 - 12.0 * x) / (T * T) : 0.0;  // at rest before the start
  const TrajectorySample p = plan_.At(tau);
  TrajectorySample out;
  out.v_ned_m_s = p.v_ned_m_s * tau_1;
  out.a_ned_m_s2 = p.a_ned_m_s2 * tau_1 * tau_1 + p.v_ned_m_s * tau_2;
  out.j_ned_m_s3 = p.j_ned_m_s3 * tau_1 * tau_1 * tau_1 + 3.0 * p.a_ned_m_s2 * tau_1 * tau_2 +
                   p.v_ned_m_s * tau_3;
  for (int i = 0; i < 3; ++i) {
    const ScalarSample o = offset_[i].At(t_s);
    out.p_ned_m[i] = p.p_ned_m[i] + o.x;
    out.v_ned_m_s[i] += o.dx;
    out.a_ned_m_s2[i] += o.ddx;
    out.j_ned_m_s3[i] += o.dddx;
  }
  const ScalarSample psi = psi_offset_.At(t_s);
  out.psi_rad = WrapHeading(p.psi_rad + psi.x);
  out.psi_rate_rad_s = p.psi_rate_rad_s * tau_1 + psi.dx;
  return out;
}

double RejoinDuration(const Trajectory& plan, double plan_pause_s, const TrajectoryStart& from,
                      double max_speed_m_s, double min_s) {
  HEXSIM_CHECK(max_speed_m_s > 0.0);
  const double offset_m = (from.p_ned_m - plan.At(plan_pause_s).p_ned_m).norm();
  return std::max(min_s, RestToRestDuration(offset_m, max_speed_m_s));
}

// -----------------------------------------------------------------------------------
// Takeoff: d(t) minimum jerk from the start to height_m above it.

namespace {
double ClimbDuration(const TrajectoryStart& start, const TakeoffParams& params) {
  Checked(start, params);
  return RestToRestDuration(params.height_m, params.max_climb_speed_m_s);
}
}  // namespace

TakeoffTrajectory::TakeoffTrajectory(const TrajectoryStart& start, const TakeoffParams& params)
    : start_(start),
      climb_(start.p_ned_m.z(), 0.0, 0.0, start.p_ned_m.z() - params.height_m, 0.0, 0.0,
             ClimbDuration(start, params)) {}

TrajectorySample TakeoffTrajectory::At(double t_s) const {
  const ScalarSample d = climb_.At(t_s);
  TrajectorySample out = RestAt(start_.p_ned_m, start_.psi_rad);
  out.p_ned_m.z() = d.x;
  out.v_ned_m_s.z() = d.dx;
  out.a_ned_m_s2.z() = d.ddx;
  out.j_ned_m_s3.z() = d.dddx;
  return out;
}

// -----------------------------------------------------------------------------------
// Landing: minimum jerk down to touchdown at the touchdown rate, then minimum jerk to
// rest sink_m lower. The stop takes 2 sink / v_td, the shortest time in which that
// quintic never reverses.

namespace {
double LandingHeight(const TrajectoryStart& start, const LandingParams& params) {
  Checked(start, params);
  const double height_m = params.touchdown_d_m - start.p_ned_m.z();
  if (!(height_m > 0.0)) {
    std::ostringstream s;
    s << "LandingParams.touchdown_d_m (" << params.touchdown_d_m
      << ") must be below the start (d = " << start.p_ned_m.z() << ")";
    throw InputError(s.str());
  }
  return height_m;
}
}  // namespace

LandingTrajectory::LandingTrajectory(const TrajectoryStart& start, const LandingParams& params)
    : start_(start),
      descent_(start.p_ned_m.z(), 0.0, 0.0, params.touchdown_d_m, params.touchdown_speed_m_s,
               0.0, LandingHeight(start, params) / params.descent_speed_m_s),
      stop_(params.touchdown_d_m, params.touchdown_speed_m_s, 0.0,
            params.touchdown_d_m + params.sink_m, 0.0, 0.0,
            2.0 * params.sink_m / params.touchdown_speed_m_s) {}

TrajectorySample LandingTrajectory::At(double t_s) const {
  const ScalarSample d = t_s < descent_.duration_s() ? descent_.At(t_s)
                                                     : stop_.At(t_s - descent_.duration_s());
  TrajectorySample out = RestAt(start_.p_ned_m, start_.psi_rad);
  out.p_ned_m.z() = d.x;
  out.v_ned_m_s.z() = d.dx;
  out.a_ned_m_s2.z() = d.ddx;
  out.j_ned_m_s3.z() = d.dddx;
  return out;
}

// -----------------------------------------------------------------------------------
// Waypoints: one rest-to-rest leg per waypoint, then its hold.

WaypointsTrajectory::WaypointsTrajectory(const TrajectoryStart& start,
                                         const WaypointsParams& params) {
  Checked(start, params);
  double t_s = 0.0;
  Eigen::Vector3d from = start.p_ned_m;
  double psi_from = start.psi_rad;
  for (const Waypoint& w : params.waypoints) {
    Leg leg;
    leg.start_s = t_s;
    leg.from_ned_m = from;
    leg.to_ned_m = w.p_ned_m;
    leg.psi_from_rad = psi_from;
    leg.psi_to_rad = psi_from + WrapHeading(w.psi_rad - psi_from);
    const double move_s =
        std::max(RestToRestDuration((leg.to_ned_m - from).norm(), params.max_speed_m_s),
                 RestToRestDuration(leg.psi_to_rad - psi_from, params.max_yaw_rate_rad_s));
    leg.move_end_s = t_s + move_s;
    leg.end_s = leg.move_end_s + w.hold_s;
    legs_.push_back(leg);
    t_s = leg.end_s;
    from = w.p_ned_m;
    psi_from = leg.psi_to_rad;
  }
}

TrajectorySample WaypointsTrajectory::At(double t_s) const {
  // The first leg whose end is after t_s (the last leg after the end).
  auto it = std::upper_bound(legs_.begin(), legs_.end(), t_s,
                             [](double t, const Leg& leg) { return t < leg.end_s; });
  if (it == legs_.end()) --it;
  const Leg& leg = *it;
  const double move_s = leg.move_end_s - leg.start_s;
  if (t_s <= leg.start_s || move_s <= 0.0) {
    return RestAt(t_s <= leg.start_s ? leg.from_ned_m : leg.to_ned_m,
                  t_s <= leg.start_s ? leg.psi_from_rad : leg.psi_to_rad);
  }
  const ScalarSample h = UnitMinJerk(t_s - leg.start_s, move_s);
  const bool moving = t_s < leg.move_end_s;
  const Eigen::Vector3d dp = leg.to_ned_m - leg.from_ned_m;
  const double dpsi = leg.psi_to_rad - leg.psi_from_rad;
  TrajectorySample out = RestAt(leg.from_ned_m + dp * h.x, leg.psi_from_rad + dpsi * h.x);
  if (moving) {
    out.v_ned_m_s = dp * h.dx;
    out.a_ned_m_s2 = dp * h.ddx;
    out.j_ned_m_s3 = dp * h.dddx;
    out.psi_rate_rad_s = dpsi * h.dx;
  }
  return out;
}

// -----------------------------------------------------------------------------------
// Circle: polar angle alpha = alpha0 + sigma s / R about the centre.

CircleTrajectory::CircleTrajectory(const TrajectoryStart& start, const CircleParams& params)
    : start_(start),
      params_(Checked(start, params)),
      center_ned_m_(start.p_ned_m + params.radius_m * Bearing(params.center_bearing_rad)),
      angle0_rad_(params.center_bearing_rad + kPi),
      profile_(2.0 * kPi * params.radius_m * params.revolutions, params.speed_m_s,
               params.max_accel_m_s2) {}

TrajectorySample CircleTrajectory::At(double t_s) const {
  const ScalarSample s = profile_.At(t_s);
  const double R = params_.radius_m;
  const double sigma = params_.clockwise ? 1.0 : -1.0;
  const double alpha = angle0_rad_ + sigma * s.x / R;
  // Derivatives with respect to arc length of c + R [cos alpha, sin alpha, 0].
  const Eigen::Vector3d radial(std::cos(alpha), std::sin(alpha), 0.0);
  const Eigen::Vector3d tangent(-std::sin(alpha), std::cos(alpha), 0.0);
  TrajectorySample out = RestAt(start_.p_ned_m, start_.psi_rad);
  FillFromPath(center_ned_m_ + R * radial, sigma * tangent, -radial / R,
               -sigma * tangent / (R * R), s, &out);
  return out;
}

// -----------------------------------------------------------------------------------
// Figure-eight: the lemniscate parameterised by arc length through a table of the
// cumulative arc length over one lap and Newton's method within a table interval.

namespace {
// Cumulative arc length at kLemniscateTableSize + 1 equally spaced phases of one lap.
std::vector<double> LemniscateTable(double a) {
  const double step = 2.0 * kPi / kLemniscateTableSize;
  std::vector<double> table(1, 0.0);
  for (int k = 0; k < kLemniscateTableSize; ++k) {
    const double phi0 = kLemniscateStartPhase + k * step;
    table.push_back(table.back() + LemniscateArc(a, phi0, phi0 + step));
  }
  return table;
}
}  // namespace

FigureEightTrajectory::FigureEightTrajectory(const TrajectoryStart& start,
                                             const FigureEightParams& params)
    : start_(start),
      params_(Checked(start, params)),
      table_s_m_(LemniscateTable(params_.half_length_m)),
      lap_length_m_(table_s_m_.back()),
      profile_(lap_length_m_ * params_.laps, params_.speed_m_s, params_.max_accel_m_s2) {}

double FigureEightTrajectory::ArcLengthTo(double phi_rad) const {
  const double step = 2.0 * kPi / kLemniscateTableSize;
  const double u = (phi_rad - kLemniscateStartPhase) / step;
  const int k = std::clamp(static_cast<int>(std::floor(u)), 0, kLemniscateTableSize - 1);
  const double phi_k = kLemniscateStartPhase + k * step;
  return table_s_m_[k] + LemniscateArc(params_.half_length_m, phi_k, phi_rad);
}

double FigureEightTrajectory::PhaseAt(double s_m) const {
  const double step = 2.0 * kPi / kLemniscateTableSize;
  const double laps = std::floor(s_m / lap_length_m_);
  const double r = s_m - laps * lap_length_m_;
  // Table interval holding r, linear first guess, then Newton on ArcLengthTo(phi) = r.
  const auto it = std::upper_bound(table_s_m_.begin(), table_s_m_.end(), r);
  const int k = std::clamp(static_cast<int>(it - table_s_m_.begin()) - 1, 0,
                           kLemniscateTableSize - 1);
  const double frac = (r - table_s_m_[k]) / (table_s_m_[k + 1] - table_s_m_[k]);
  double phi = kLemniscateStartPhase + (k + frac) * step;
  for (int it_newton = 0; it_newton < 8; ++it_newton) {
    const double g = Lemniscate(params_.half_length_m, phi).d1.norm();
    const double delta = (ArcLengthTo(phi) - r) / g;
    phi -= delta;
    if (std::abs(delta) < 1e-15) break;
  }
  return phi + laps * 2.0 * kPi;
}

TrajectorySample FigureEightTrajectory::At(double t_s) const {
  const ScalarSample s = profile_.At(t_s);
  const ArcDerivatives c = ByArcLength(Lemniscate(params_.half_length_m, PhaseAt(s.x)));
  // (axis, right of axis) coordinates to NED, about the start point.
  const Eigen::Vector3d axis = Bearing(params_.axis_bearing_rad);
  const Eigen::Vector3d right = Bearing(params_.axis_bearing_rad + 0.5 * kPi);
  const auto ned = [&](const Eigen::Vector2d& v) -> Eigen::Vector3d {
    return axis * v.x() + right * v.y();
  };
  TrajectorySample out = RestAt(start_.p_ned_m, start_.psi_rad);
  FillFromPath(start_.p_ned_m + ned(c.p), ned(c.p_s), ned(c.p_ss), ned(c.p_sss), s, &out);
  return out;
}

// -----------------------------------------------------------------------------------
// Factory and chaining.

const char* SegmentTypeName(const TrajectorySegment& segment) {
  return std::visit(
      [](const auto& params) -> const char* {
        using T = std::decay_t<decltype(params)>;
        if constexpr (std::is_same_v<T, HoverParams>) {
          return "hover";
        } else if constexpr (std::is_same_v<T, SmoothLineParams>) {
          return "smooth_line";
        } else if constexpr (std::is_same_v<T, TakeoffParams>) {
          return "takeoff";
        } else if constexpr (std::is_same_v<T, LandingParams>) {
          return "land";
        } else if constexpr (std::is_same_v<T, WaypointsParams>) {
          return "waypoints";
        } else if constexpr (std::is_same_v<T, CircleParams>) {
          return "circle";
        } else {
          static_assert(std::is_same_v<T, FigureEightParams>);
          return "figure8";
        }
      },
      segment);
}

std::unique_ptr<Trajectory> MakeTrajectory(const TrajectoryStart& start,
                                           const TrajectorySegment& segment) {
  return std::visit(
      [&](const auto& params) -> std::unique_ptr<Trajectory> {
        using T = std::decay_t<decltype(params)>;
        if constexpr (std::is_same_v<T, HoverParams>) {
          return std::make_unique<HoverTrajectory>(start, params);
        } else if constexpr (std::is_same_v<T, SmoothLineParams>) {
          return std::make_unique<SmoothLineTrajectory>(start, params);
        } else if constexpr (std::is_same_v<T, TakeoffParams>) {
          return std::make_unique<TakeoffTrajectory>(start, params);
        } else if constexpr (std::is_same_v<T, LandingParams>) {
          return std::make_unique<LandingTrajectory>(start, params);
        } else if constexpr (std::is_same_v<T, WaypointsParams>) {
          return std::make_unique<WaypointsTrajectory>(start, params);
        } else if constexpr (std::is_same_v<T, CircleParams>) {
          return std::make_unique<CircleTrajectory>(start, params);
        } else {
          static_assert(std::is_same_v<T, FigureEightParams>);
          return std::make_unique<FigureEightTrajectory>(start, params);
        }
      },
      segment);
}

std::unique_ptr<SequenceTrajectory> MakeSequence(
    const TrajectoryStart& start, const std::vector<TrajectorySegment>& segments) {
  HEXSIM_REQUIRE(!segments.empty(), "trajectory: the segment list is empty");
  std::vector<std::unique_ptr<Trajectory>> parts;
  TrajectoryStart next = start;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    try {
      parts.push_back(MakeTrajectory(next, segments[i]));
    } catch (const std::invalid_argument& e) {
      throw InputError("segment " + std::to_string(i) + " (" + SegmentTypeName(segments[i]) +
                       "): " + e.what());
    }
    next = EndOf(*parts.back());
  }
  return std::make_unique<SequenceTrajectory>(std::move(parts));
}

}  // namespace hexsim::fsw
