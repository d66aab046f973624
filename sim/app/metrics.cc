#include "sim/app/metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include "bridge/groundstation/cortex_sample.h"
#include "bridge/wire/check.h"
#include "bridge/wire/line_file.h"
#include "sim/app/csv_table.h"

namespace hexsim::app {
namespace {

using groundstation::WrapPi;

// Interpolates an angle across a +-pi wrap by interpolating the wrapped step.
double InterpolateAngle(const std::vector<double>& t, const std::vector<double>& a, double tq,
                        size_t* hint) {
  const double lower = Interpolate(t, a, tq, hint);
  const size_t i = *hint;
  if (i + 1 >= t.size() || tq <= t.front() || tq >= t.back()) return lower;
  const double span = t[i + 1] - t[i];
  const double w = span > 0.0 ? (tq - t[i]) / span : 0.0;
  return WrapPi(a[i] + w * WrapPi(a[i + 1] - a[i]));
}

// For each time of `tq`: whether the truth at `t` covers it, i.e. it lies between two
// truth rows at most `max_gap_s` apart (all true when max_gap_s is infinite: the
// truth is gapless, and a time past its last row is left to the callers' own check).
std::vector<bool> CoveredByTruth(const std::vector<double>& t, const std::vector<double>& tq, double max_gap_s) {
  std::vector<bool> covered(tq.size(), true);
  if (!std::isfinite(max_gap_s)) return covered;
  for (size_t k = 0; k < tq.size(); ++k) {
    const auto after = std::lower_bound(t.begin(), t.end(), tq[k]);
    if (after == t.end()) {
      covered[k] = false;
    } else if (*after != tq[k]) {
      covered[k] = after != t.begin() && *after - *(after - 1) <= max_gap_s;
    }
  }
  return covered;
}

nlohmann::json ToJson(const ErrorStats& s) {
  return {{"mean", s.mean}, {"std", s.std}, {"rms", s.rms}, {"samples", s.samples}};
}

struct StateColumn {
  const char* name;       // metric name (the report's state symbol)
  const char* estimate;   // estimate.csv column
  const char* truth;      // truth.csv column
  bool angle;
};

// Touchdown metrics: a flight rose more than kFlownM above where it stood; a contact is
// within kContactM of that floor; a motor below kIdleMotorUnit is at idle (hover is
// about 140 units).
constexpr double kFlownM = 0.1;
constexpr double kContactM = 0.005;
constexpr double kIdleMotorUnit = 20.0;

// The two-sided 95 % interval of the chi-square distribution with 3 degrees of freedom.
constexpr double kChi2Dof3Lower95 = 0.2158;
constexpr double kChi2Dof3Upper95 = 9.3484;

constexpr StateColumn kStates[] = {
    {"n", "n_m", "n_m", false},           {"e", "e_m", "e_m", false},
    {"d", "d_m", "d_m", false},           {"phi", "phi_rad", "phi_rad", true},
    {"theta", "theta_rad", "theta_rad", true}, {"psi", "psi_rad", "psi_rad", true},
    {"u", "u_m_s", "u_m_s", false},       {"v", "v_m_s", "v_m_s", false},
    {"w", "w_m_s", "w_m_s", false},
};

}  // namespace

ErrorStats ComputeStats(const std::vector<double>& errors) {
  ErrorStats s;
  s.samples = errors.size();
  // No samples, no statistic: NaN (null in metrics.json) fails any expect bound on it.
  if (errors.empty()) {
    s.mean = s.std = s.rms = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  double sum = 0.0, sum_sq = 0.0;
  for (double e : errors) {
    sum += e;
    sum_sq += e * e;
  }
  const double n = static_cast<double>(errors.size());
  s.mean = sum / n;
  s.rms = std::sqrt(sum_sq / n);
  double var = 0.0;
  for (double e : errors) var += (e - s.mean) * (e - s.mean);
  s.std = std::sqrt(var / n);
  return s;
}

void WriteFswClock(const std::string& run_dir, double fsw_time_at_sim_zero_s) {
  const std::string path = run_dir + "/" + kFswClockFile;
  const nlohmann::json clock = {{"fsw_clock", "monotonic"},
                                {"fsw_time_at_sim_zero_s", fsw_time_at_sim_zero_s}};
  wire::WriteWholeFile(path, clock.dump(2) + "\n");
}

double FswTimeAtSimZero_s(const std::string& run_dir) {
  const std::string path = run_dir + "/" + kFswClockFile;
  std::ifstream in(path);
  // No file: hexfsw ran on the sim clock.
  if (!in) return 0.0;
  const nlohmann::json clock = nlohmann::json::parse(in, nullptr, false);
  HEXSIM_REQUIRE(clock.is_object() && clock.contains("fsw_time_at_sim_zero_s") &&
                     clock["fsw_time_at_sim_zero_s"].is_number(),
                 path + ": not a JSON object with a number fsw_time_at_sim_zero_s");
  return clock["fsw_time_at_sim_zero_s"].get<double>();
}

nlohmann::json ComputeErrorMetrics(const std::string& run_dir, const MetricsOptions& options) {
  const CsvTable truth = CsvTable::Read(run_dir + "/truth.csv");
  const CsvTable estimate = CsvTable::Read(run_dir + "/estimate.csv");
  const CsvTable control = CsvTable::Read(run_dir + "/control.csv");
  const std::vector<double>& t_truth = truth.Column("t_s");
  nlohmann::json out;

  // hexfsw's log times on sim time, truth.csv's clock (unchanged when it ran on it).
  const double fsw_time_at_sim_zero_s = FswTimeAtSimZero_s(run_dir);
  auto on_sim_time = [fsw_time_at_sim_zero_s](std::vector<double> t_fsw_s) {
    for (double& t : t_fsw_s) t -= fsw_time_at_sim_zero_s;
    return t_fsw_s;
  };
  const std::vector<double> t_est = on_sim_time(estimate.Column("t_s"));
  const std::vector<double> t_ctl = on_sim_time(control.Column("t_s"));
  const std::vector<bool> est_has_truth = CoveredByTruth(t_truth, t_est, options.truth_max_gap_s);
  const std::vector<bool> ctl_has_truth = CoveredByTruth(t_truth, t_ctl, options.truth_max_gap_s);

  // Which estimate rows fall in flight: the control mode in force at their time.
  const std::vector<std::string>& mode = control.TextColumn("mode");
  std::vector<bool> in_flight(t_est.size(), false);
  for (size_t i = 0, c = 0; i < t_est.size(); ++i) {
    while (c + 1 < t_ctl.size() && t_ctl[c + 1] <= t_est[i]) ++c;
    in_flight[i] = !t_ctl.empty() && t_ctl[c] <= t_est[i] &&
                   std::find(options.flight_modes.begin(), options.flight_modes.end(), mode[c]) !=
                       options.flight_modes.end();
  }

  // Estimation error, estimate minus truth interpolated at the estimate's time.
  for (const StateColumn& s : kStates) {
    const std::vector<double>& est = estimate.Column(s.estimate);
    const std::vector<double>& tru = truth.Column(s.truth);
    std::vector<double> errors;
    size_t hint = 0;
    for (size_t i = 0; i < t_est.size(); ++i) {
      if (!in_flight[i] || !est_has_truth[i] || t_est[i] < options.start_s || t_est[i] > options.end_s ||
          t_est[i] > t_truth.back()) {
        continue;
      }
      if (s.angle) {
        errors.push_back(WrapPi(est[i] - InterpolateAngle(t_truth, tru, t_est[i], &hint)));
      } else {
        errors.push_back(est[i] - Interpolate(t_truth, tru, t_est[i], &hint));
      }
    }
    out["estimation"][s.name] = ToJson(ComputeStats(errors));
  }

  // Time in each flight mode, from control.csv's rows (each holds until the next).
  for (const char* m : {"wait", "takeoff", "hover", "track", "land", "idle", "failsafe"}) out["modes"][m] = 0.0;
  for (size_t c = 0; c + 1 < t_ctl.size(); ++c) {
    out["modes"][mode[c]] = out["modes"].value(mode[c], 0.0) + (t_ctl[c + 1] - t_ctl[c]);
  }

  // NEES of the position and of the body velocity on the filter's own (diagonal)
  // variances, per counted row: e^T diag(P)^-1 e, chi-square with 3 dof when the filter
  // is consistent.
  struct NeesGroup {
    const char* name;
    StateColumn states[3];
    const char* variance[3];
  };
  const NeesGroup groups[] = {
      {"position", {kStates[0], kStates[1], kStates[2]}, {"P_n", "P_e", "P_d"}},
      {"velocity", {kStates[6], kStates[7], kStates[8]}, {"P_u", "P_v", "P_w"}},
  };
  for (const NeesGroup& g : groups) {
    // An estimate.csv without the variances (not hexfsw's) has no NEES.
    if (!estimate.Has(g.variance[0]) || !estimate.Has(g.variance[1]) || !estimate.Has(g.variance[2])) {
      continue;
    }
    std::vector<double> nees;
    int inside = 0;
    size_t hints[3] = {0, 0, 0};
    const std::vector<double>* est[3];
    const std::vector<double>* tru[3];
    const std::vector<double>* var[3];
    for (int k = 0; k < 3; ++k) {
      est[k] = &estimate.Column(g.states[k].estimate);
      tru[k] = &truth.Column(g.states[k].truth);
      var[k] = &estimate.Column(g.variance[k]);
    }
    for (size_t i = 0; i < t_est.size(); ++i) {
      if (!in_flight[i] || !est_has_truth[i] || t_est[i] < options.start_s || t_est[i] > options.end_s ||
          t_est[i] > t_truth.back()) {
        continue;
      }
      double value = 0.0;
      for (int k = 0; k < 3; ++k) {
        const double e = (*est[k])[i] - Interpolate(t_truth, *tru[k], t_est[i], &hints[k]);
        value += e * e / (*var[k])[i];
      }
      nees.push_back(value);
      if (value >= kChi2Dof3Lower95 && value <= kChi2Dof3Upper95) ++inside;
    }
    const ErrorStats stats = ComputeStats(nees);
    out["nees"][g.name] = {{"mean", stats.mean},
                           {"in_95", nees.empty() ? std::numeric_limits<double>::quiet_NaN()
                                                  : static_cast<double>(inside) / nees.size()},
                           {"samples", stats.samples}};
  }

  // The touchdown, from truth alone: the floor is where the vehicle stood at the start;
  // the first contact is the first instant after the highest point within kContactM of
  // it; then how far it rose again above its lowest point since, while the motors ran,
  // and how long until every motor setpoint was at idle and how high it was then.
  {
    const std::vector<double>& d = truth.Column("d_m");
    const double floor_d_m = d.front();
    size_t highest = 0;
    for (size_t i = 0; i < d.size(); ++i) if (d[i] < d[highest]) highest = i;
    size_t contact = d.size();
    if (floor_d_m - d[highest] > kFlownM) {
      for (size_t i = highest; i < d.size(); ++i) {
        if (d[i] >= floor_d_m - kContactM) {
          contact = i;
          break;
        }
      }
    }
    // A truth without the motor setpoints (one made from a MoCap record) has no touchdown.
    if (contact < d.size() && truth.Has("omega_des_1")) {
      std::vector<const std::vector<double>*> setpoints;
      for (int k = 1; k <= 6; ++k) setpoints.push_back(&truth.Column("omega_des_" + std::to_string(k)));
      double climb_m = 0.0;
      double lowest_d_m = d[contact];
      size_t idle = d.size();
      for (size_t i = contact; i < d.size(); ++i) {
        if (idle == d.size()) {
          bool all_idle = true;
          for (const std::vector<double>* column : setpoints) all_idle = all_idle && (*column)[i] < kIdleMotorUnit;
          if (all_idle) idle = i;
        }
        lowest_d_m = std::max(lowest_d_m, d[i]);
        if (idle == d.size()) climb_m = std::max(climb_m, lowest_d_m - d[i]);
      }
      out["touchdown"]["contact_s"] = t_truth[contact];
      out["touchdown"]["climb_after_contact_m"] = climb_m;
      if (idle < d.size()) {
        out["touchdown"]["idle_after_contact_s"] = t_truth[idle] - t_truth[contact];
        out["touchdown"]["height_at_idle_m"] = floor_d_m - d[idle];
      }
    }
  }

  // Tracking error, truth minus reference, over the rows flown in a tracking mode.
  const struct {
    const char* name;
    const char* ref;
    const char* truth;
    bool angle;
  } kTracked[] = {{"n", "ref_n_m", "n_m", false},
                  {"e", "ref_e_m", "e_m", false},
                  {"d", "ref_d_m", "d_m", false},
                  {"psi", "ref_psi_rad", "psi_rad", true}};
  for (const auto& axis : kTracked) {
    const std::vector<double>& ref = control.Column(axis.ref);
    const std::vector<double>& tru = truth.Column(axis.truth);
    std::vector<double> errors;
    size_t hint = 0;
    for (size_t i = 0; i < t_ctl.size(); ++i) {
      if (!ctl_has_truth[i] || t_ctl[i] < options.start_s || t_ctl[i] > options.end_s ||
          t_ctl[i] > t_truth.back()) {
        continue;
      }
      if (std::find(options.tracking_modes.begin(), options.tracking_modes.end(), mode[i]) ==
          options.tracking_modes.end()) {
        continue;
      }
      const double e = axis.angle ? InterpolateAngle(t_truth, tru, t_ctl[i], &hint) - ref[i]
                                  : Interpolate(t_truth, tru, t_ctl[i], &hint) - ref[i];
      errors.push_back(axis.angle ? WrapPi(e) : e);
    }
    out["tracking"][axis.name] = ToJson(ComputeStats(errors));
  }

  // The position error's length over the same rows: its rms is the root of the three
  // axes' mean squares summed, the one number a tuning is judged by.
  {
    const std::vector<double>& ref_n = control.Column("ref_n_m");
    const std::vector<double>& ref_e = control.Column("ref_e_m");
    const std::vector<double>& ref_d = control.Column("ref_d_m");
    std::vector<double> lengths;
    size_t hints[3] = {0, 0, 0};
    for (size_t i = 0; i < t_ctl.size(); ++i) {
      if (!ctl_has_truth[i] || t_ctl[i] < options.start_s || t_ctl[i] > options.end_s ||
          t_ctl[i] > t_truth.back()) {
        continue;
      }
      if (std::find(options.tracking_modes.begin(), options.tracking_modes.end(), mode[i]) ==
          options.tracking_modes.end()) {
        continue;
      }
      const double en = Interpolate(t_truth, truth.Column("n_m"), t_ctl[i], &hints[0]) - ref_n[i];
      const double ee = Interpolate(t_truth, truth.Column("e_m"), t_ctl[i], &hints[1]) - ref_e[i];
      const double ed = Interpolate(t_truth, truth.Column("d_m"), t_ctl[i], &hints[2]) - ref_d[i];
      lengths.push_back(std::sqrt(en * en + ee * ee + ed * ed));
    }
    out["tracking"]["position"] = ToJson(ComputeStats(lengths));
  }

  // The largest tilt (angle between body down and NED down, acos(cos phi cos theta))
  // of the truth rows in the metrics window.
  {
    const std::vector<double>& phi = truth.Column("phi_rad");
    const std::vector<double>& theta = truth.Column("theta_rad");
    double max_tilt_rad = 0.0;
    size_t rows = 0;
    for (size_t i = 0; i < t_truth.size(); ++i) {
      if (t_truth[i] < options.start_s || t_truth[i] > options.end_s) continue;
      const double c = std::clamp(std::cos(phi[i]) * std::cos(theta[i]), -1.0, 1.0);
      max_tilt_rad = std::max(max_tilt_rad, std::acos(c));
      ++rows;
    }
    out["attitude"]["max_tilt_rad"] =
        rows > 0 ? max_tilt_rad : std::numeric_limits<double>::quiet_NaN();
  }
  return out;
}

bool LookupMetric(const nlohmann::json& metrics, const std::string& path, double* value) {
  const nlohmann::json* node = &metrics;
  std::istringstream parts(path);
  std::string part;
  while (std::getline(parts, part, '.')) {
    if (!node->is_object() || !node->contains(part)) return false;
    node = &(*node)[part];
  }
  if (node->is_boolean()) {
    *value = node->get<bool>() ? 1.0 : 0.0;
    return true;
  }
  if (!node->is_number()) return false;
  *value = node->get<double>();
  return true;
}

std::vector<ExpectResult> EvaluateExpectations(const nlohmann::json& metrics,
                                               const std::vector<ExpectBound>& bounds) {
  std::vector<ExpectResult> results;
  for (const ExpectBound& b : bounds) {
    ExpectResult r;
    r.bound = b;
    if (!LookupMetric(metrics, b.metric, &r.value)) {
      r.failure = b.metric + ": no such metric";
    } else if (std::isnan(r.value) || r.value < b.min || r.value > b.max) {
      std::ostringstream text;
      text << b.metric << " = " << r.value << " outside [" << b.min << ", " << b.max << "]";
      r.failure = text.str();
    } else {
      r.pass = true;
    }
    results.push_back(r);
  }
  return results;
}

void AddExpectVerdict(const std::vector<ExpectBound>& bounds, nlohmann::json* metrics) {
  HEXSIM_CHECK(metrics != nullptr);
  // Every bound on the metrics as they are, before the verdict is added to them.
  const std::vector<ExpectResult> results = EvaluateExpectations(*metrics, bounds);
  nlohmann::json expect = nlohmann::json::array();
  std::vector<std::string> failed;
  for (const ExpectResult& r : results) {
    expect.push_back({{"metric", r.bound.metric}, {"min", r.bound.min}, {"max", r.bound.max},
                      {"value", r.value}, {"pass", r.pass}});
    if (!r.pass) failed.push_back(r.failure);
  }
  (*metrics)["expect"] = expect;
  (*metrics)["failed"] = failed;
  (*metrics)["pass"] = failed.empty();
}

nlohmann::json CountCameraStatuses(const std::string& camera_csv_path) {
  const CsvTable camera = CsvTable::Read(camera_csv_path);
  nlohmann::json counts = nlohmann::json::object();
  for (const char* status : {"fused", "gated", "stale", "duplicate"}) {
    counts[std::string("camera_") + status] = 0;
  }
  counts["camera_gated_streak"] = 0;
  // A table without rows has no text column to count.
  if (camera.rows() == 0) return counts;
  int streak = 0;
  for (const std::string& status : camera.TextColumn("status")) {
    counts["camera_" + status] = counts.value("camera_" + status, 0) + 1;
    // Gated fixes since the last fused one (a stale or duplicate row between them does
    // not end the run).
    if (status == "gated") ++streak;
    if (status == "fused") streak = 0;
    counts["camera_gated_streak"] = std::max(counts["camera_gated_streak"].get<int>(), streak);
  }
  return counts;
}

nlohmann::json ReadFswCounters(const std::string& events_log_path) {
  std::ifstream log(events_log_path);
  std::string line, last;
  while (std::getline(log, line)) {
    if (line.find(" stats: ") != std::string::npos) last = line;
  }
  nlohmann::json counters = nlohmann::json::object();
  if (last.empty()) return counters;
  // key=value fields after the marker; a value that is not a number is skipped.
  std::istringstream fields(last.substr(last.find(" stats: ") + 8));
  std::string field;
  while (fields >> field) {
    const size_t eq = field.find('=');
    if (eq == std::string::npos) continue;
    char* end = nullptr;
    const double value = std::strtod(field.c_str() + eq + 1, &end);
    if (end != nullptr && *end == '\0') counters["fsw_" + field.substr(0, eq)] = value;
  }
  return counters;
}

}  // namespace hexsim::app
