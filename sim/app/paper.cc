#include "sim/app/paper.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "bridge/schema/yaml_schema.h"
#include "bridge/wire/check.h"
#include "bridge/wire/constants.h"
#include "sim/app/csv_table.h"
#include "sim/app/metrics.h"

namespace hexsim::app {
namespace {

using schema::YamlReader;
constexpr double kBig = 1e300;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The data file as read: tables and findings keyed by name.
struct ValuesFields {
  std::vector<ReportTable> tables;
  std::vector<ReportFinding> findings;
};

void VisitValues(YamlReader& v, ValuesFields& f) {
  v.KeyedList("tables", f.tables, &ReportTable::name, [&](ReportTable& t) {
    v.Required("title");
    v.Required("run");
    v.Required("section");
    v.Required("rows");
    v.Str("title", t.title);
    v.Str("source", t.source);
    v.Str("run", t.run);
    v.Str("section", t.section);
    if (t.section != "estimation" && t.section != "tracking") {
      throw v.Error("section", "must be estimation or tracking");
    }
    v.KeyedList("rows", t.rows, &ReportRow::state, [&](ReportRow& r) {
      v.Required("mean");
      v.Required("std");
      v.Str("label", r.label);
      v.Str("unit", r.unit);
      v.Num("mean", r.mean, -kBig, kBig);
      v.Num("std", r.std, 1e-300, kBig);
      v.Str("source", r.source);
      if (r.label.empty()) r.label = r.state;
    });
  });
  v.KeyedList("findings", f.findings, &ReportFinding::name, [&](ReportFinding& g) {
    v.Required("claim");
    v.Required("measure");
    v.Required("runs");
    v.Str("source", g.source);
    v.Str("claim", g.claim);
    v.Choice("measure", g.measure, PaperMeasureNames());
    v.Strs("runs", g.runs);
    v.Num("value", g.value, -kBig, kBig);
    v.Str("unit", g.unit);
    v.Num("min", g.min, -kBig, kBig);
    v.Num("max", g.max, -kBig, kBig);
    const bool two_runs = g.measure == PaperMeasure::kPositionStdRatio ||
                          g.measure == PaperMeasure::kVelocityUvRmsRatio;
    if (g.runs.size() != (two_runs ? 2u : 1u)) {
      throw v.Error("runs", two_runs ? "this measure compares two runs: give [A, B]" : "this measure reads one run: give [A]");
    }
    if (std::isnan(g.value) && std::isinf(g.min) && std::isinf(g.max)) {
      throw v.Error("", "needs the report's value or a min or max for the claim to hold");
    }
  });
}

struct ReplayFields {
  ReplaySpec spec;
};

void VisitReplay(YamlReader& v, ReplayFields& f) {
  v.Required("name");
  v.Required("of");
  v.Str("name", f.spec.name);
  v.Str("description", f.spec.description);
  v.Str("of", f.spec.of);
  v.Strs("args", f.spec.args);
}

// A number of metrics.json (NaN when absent).
double MetricOr(const nlohmann::json& metrics, const std::string& path) {
  double value = kNaN;
  if (!metrics.is_null()) LookupMetric(metrics, path, &value);
  return value;
}

// The metrics of seed index k of run `name`, null when it has none.
const PaperRun* SeedRun(const PaperRuns& runs, const std::string& name, size_t k) {
  const auto it = runs.find(name);
  if (it == runs.end() || k >= it->second.size() || it->second[k].metrics.is_null()) return nullptr;
  return &it->second[k];
}

double PositionStdSum(const nlohmann::json& m) {
  return MetricOr(m, "estimation.n.std") + MetricOr(m, "estimation.e.std") + MetricOr(m, "estimation.d.std");
}

// The standard deviation of (camera.csv - truth.csv at the Ground Station stamp) of
// camera column `column` (psi wrapped to +-pi); the Ground Station clock of the paper
// scenarios has no offset or drift, so its stamp is simulation time.
double CameraNoiseStd(const std::string& dir, const std::string& column) {
  const CsvTable camera = CsvTable::Read(dir + "/camera.csv");
  const CsvTable truth = CsvTable::Read(dir + "/truth.csv");
  const std::vector<double>& t_truth = truth.Column("t_s");
  const std::vector<double>& stamp = camera.Column("stamp_gs_s");
  const std::vector<double>& c = camera.Column(column);
  const std::vector<double>& t = truth.Column(column);
  if (t_truth.empty()) return kNaN;
  double sum = 0.0, sum_sq = 0.0;
  size_t n = 0, hint = 0;
  for (size_t i = 0; i < stamp.size(); ++i) {
    if (stamp[i] < t_truth.front() || stamp[i] > t_truth.back()) continue;
    double e = c[i] - Interpolate(t_truth, t, stamp[i], &hint);
    if (column == "psi_rad") e = std::remainder(e, 2.0 * kPi);
    sum += e;
    sum_sq += e * e;
    ++n;
  }
  if (n < 2) return kNaN;
  const double mean = sum / static_cast<double>(n);
  return std::sqrt(std::max(0.0, sum_sq / static_cast<double>(n) - mean * mean));
}

// "0.0371", "-0.4482", "1.2e-05": four significant digits.
std::string Num(double x) {
  if (!std::isfinite(x)) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", x);
  return text;
}

// "0.0300 +- 0.0020" (mean +- spread over seeds; the spread alone for one seed is 0).
std::string MeanSpread(const SampleSummary& s) {
  if (s.n == 0) return "-";
  return Num(s.mean) + " +- " + Num(s.n > 1 ? s.std : 0.0);
}

std::string RatioText(double r) {
  if (!std::isfinite(r)) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", r);
  return text;
}

std::string RowVerdict(const TableRowResult& r) {
  if (!std::isfinite(r.std_ratio)) return "not measured";
  if (r.within_factor_2) return "agrees (within 2x)";
  return r.std_ratio > 1.0 ? "ours " + RatioText(r.std_ratio) + "x larger"
                           : "ours " + RatioText(1.0 / r.std_ratio) + "x smaller";
}

std::string BoundText(const ReportFinding& f) {
  const bool lo = std::isfinite(f.min), hi = std::isfinite(f.max);
  if (lo && hi) return "in [" + Num(f.min) + ", " + Num(f.max) + "]";
  if (lo) return ">= " + Num(f.min);
  if (hi) return "<= " + Num(f.max);
  return "within 2x of " + Num(f.value);
}

nlohmann::json TableJson(const TableResult& t) {
  nlohmann::json rows = nlohmann::json::array();
  for (const TableRowResult& r : t.rows) {
    rows.push_back({{"state", r.row.state}, {"label", r.row.label}, {"unit", r.row.unit},
                    {"report_mean", r.row.mean}, {"report_std", r.row.std},
                    {"ours_mean", r.mean.n ? nlohmann::json(r.mean.mean) : nlohmann::json()},
                    {"ours_std", r.std.n ? nlohmann::json(r.std.mean) : nlohmann::json()},
                    {"std_ratio", std::isfinite(r.std_ratio) ? nlohmann::json(r.std_ratio) : nlohmann::json()},
                    {"verdict", RowVerdict(r)}});
  }
  return {{"name", t.table.name}, {"title", t.table.title}, {"source", t.table.source},
          {"section", t.table.section}, {"rows", rows}, {"gap", t.gap}};
}

}  // namespace

const schema::Choices<PaperMeasure>& PaperMeasureNames() {
  static const schema::Choices<PaperMeasure> names = {
      {"position_std_ratio", PaperMeasure::kPositionStdRatio},
      {"camera_fused_rate_hz", PaperMeasure::kCameraFusedRateHz},
      {"camera_noise_position_std", PaperMeasure::kCameraNoisePositionStd},
      {"camera_noise_psi_std", PaperMeasure::kCameraNoisePsiStd},
      {"velocity_uv_rms_ratio", PaperMeasure::kVelocityUvRmsRatio},
      {"std_ratio_v_u", PaperMeasure::kStdRatioVU},
      {"std_ratio_w_uv", PaperMeasure::kStdRatioWUV},
  };
  return names;
}

ReportValues LoadReportValues(const std::string& path) {
  const YAML::Node root = schema::LoadYamlFile(path);
  if (root.IsNull()) throw InputError(path + ": report values file is empty");
  ValuesFields fields;
  schema::ReadParams(root, path, {}, fields, [](YamlReader& v, ValuesFields& f) { VisitValues(v, f); });
  return {fields.tables, fields.findings};
}

bool IsReplaySpecFile(const std::string& path) {
  constexpr const char kSuffix[] = ".replay.yaml";
  constexpr size_t kLength = sizeof(kSuffix) - 1;
  return path.size() >= kLength && path.compare(path.size() - kLength, kLength, kSuffix) == 0;
}

ReplaySpec LoadReplaySpec(const std::string& path) {
  const YAML::Node root = schema::LoadYamlFile(path);
  if (root.IsNull()) throw InputError(path + ": replay spec is empty");
  ReplayFields fields;
  schema::ReadParams(root, path, {}, fields, [](YamlReader& v, ReplayFields& f) { VisitReplay(v, f); });
  return fields.spec;
}

TableResult CompareTable(const ReportTable& table, const PaperRuns& runs) {
  TableResult result;
  result.table = table;
  const auto it = runs.find(table.run);
  std::vector<const nlohmann::json*> seeds;
  if (it != runs.end()) {
    for (const PaperRun& run : it->second) {
      if (!run.metrics.is_null()) seeds.push_back(&run.metrics);
    }
  }
  result.seeds = seeds.size();
  if (it == runs.end()) {
    result.gap = "run " + table.run + " was not made";
  } else if (seeds.empty()) {
    result.gap = "no seed of " + table.run + " has metrics" +
                 (it->second.empty() || it->second.front().failure.empty() ? std::string()
                                                                           : ": " + it->second.front().failure);
  }
  for (const ReportRow& row : table.rows) {
    TableRowResult r;
    r.row = row;
    std::vector<double> means, stds;
    for (const nlohmann::json* m : seeds) {
      means.push_back(MetricOr(*m, table.section + "." + row.state + ".mean"));
      stds.push_back(MetricOr(*m, table.section + "." + row.state + ".std"));
    }
    r.mean = Summarize(means);
    r.std = Summarize(stds);
    if (r.std.n > 0) {
      r.std_ratio = r.std.mean / row.std;
      r.within_factor_2 = r.std_ratio >= 0.5 && r.std_ratio <= 2.0;
    }
    result.rows.push_back(r);
  }
  return result;
}

double MeasureOnSeed(const ReportFinding& f, const PaperRuns& runs, size_t k) {
  const PaperRun* a = SeedRun(runs, f.runs.at(0), k);
  if (a == nullptr) return kNaN;
  const nlohmann::json& m = a->metrics;
  switch (f.measure) {
    case PaperMeasure::kPositionStdRatio:
    case PaperMeasure::kVelocityUvRmsRatio: {
      const PaperRun* b = SeedRun(runs, f.runs.at(1), k);
      if (b == nullptr) return kNaN;
      if (f.measure == PaperMeasure::kPositionStdRatio) return PositionStdSum(m) / PositionStdSum(b->metrics);
      return (MetricOr(m, "estimation.u.rms") + MetricOr(m, "estimation.v.rms")) /
             (MetricOr(b->metrics, "estimation.u.rms") + MetricOr(b->metrics, "estimation.v.rms"));
    }
    case PaperMeasure::kCameraFusedRateHz: {
      double flying_s = 0.0;
      for (const char* mode : {"takeoff", "hover", "track", "land"}) flying_s += MetricOr(m, std::string("modes.") + mode);
      return flying_s > 0.0 ? MetricOr(m, "counts.camera_fused") / flying_s : kNaN;
    }
    case PaperMeasure::kCameraNoisePositionStd:
      return (CameraNoiseStd(a->dir, "n_m") + CameraNoiseStd(a->dir, "e_m") + CameraNoiseStd(a->dir, "d_m")) / 3.0;
    case PaperMeasure::kCameraNoisePsiStd:
      return CameraNoiseStd(a->dir, "psi_rad");
    case PaperMeasure::kStdRatioVU:
      return MetricOr(m, "estimation.v.std") / MetricOr(m, "estimation.u.std");
    case PaperMeasure::kStdRatioWUV:
      return MetricOr(m, "estimation.w.std") /
             std::max(MetricOr(m, "estimation.u.std"), MetricOr(m, "estimation.v.std"));
  }
  return kNaN;
}

FindingResult EvaluateFinding(const ReportFinding& finding, const PaperRuns& runs) {
  FindingResult result;
  result.finding = finding;
  size_t seeds = 0;
  for (const std::string& name : finding.runs) {
    const auto it = runs.find(name);
    if (it == runs.end()) {
      result.gap = "run " + name + " was not made";
      return result;
    }
    seeds = seeds == 0 ? it->second.size() : std::min(seeds, it->second.size());
  }
  std::vector<double> values;
  for (size_t k = 0; k < seeds; ++k) values.push_back(MeasureOnSeed(finding, runs, k));
  result.ours = Summarize(values);
  if (result.ours.n == 0) {
    std::string why;
    for (const std::string& name : finding.runs) {
      for (const PaperRun& run : runs.at(name)) {
        if (!run.failure.empty()) why = ": " + name + ": " + run.failure;
      }
    }
    result.gap = "no seed measured" + why;
    return result;
  }
  if (std::isfinite(finding.value) && finding.value != 0.0) result.ratio = result.ours.mean / finding.value;
  const bool bounded = std::isfinite(finding.min) || std::isfinite(finding.max);
  result.holds = bounded ? result.ours.mean >= finding.min && result.ours.mean <= finding.max
                         : result.ratio >= 0.5 && result.ratio <= 2.0;
  return result;
}

std::string RenderPaperPage(const std::vector<TableResult>& tables,
                            const std::vector<FindingResult>& findings, const PaperPageInfo& info) {
  std::ostringstream out;
  out << "# The report's tables and findings beside ours\n\n"
      << "Generated by `" << info.command << "`; do not edit, regenerate. The report's numbers "
      << "come from `scenarios/paper/" << kReportValuesFile << "` (each with its table, figure or "
      << "section), ours from the runs of `scenarios/paper/`, each flown with " << info.seeds
      << " seed" << (info.seeds == 1 ? "" : "s") << " (" << info.first_seed << " to "
      << info.first_seed + static_cast<uint64_t>(std::max(info.seeds, 1)) - 1 << ").\n\n"
      << "Ours: the mean over the seeds +- their spread (the sample standard deviation of "
      << "the per-seed figure); the column *seeds* counts the seeds behind it. Ratio: our mean "
      << "standard deviation over the report's. A row agrees when the ratio is within a factor "
      << "of 2. Estimation error is estimate minus truth; tracking error is truth minus "
      << "reference (the report's sign convention for Table II is not stated, so its means are "
      << "shown but not judged).\n\n";

  out << "## Summary\n\n| table | run | seeds | rows within 2x |\n|---|---|---|---|\n";
  for (const TableResult& t : tables) {
    size_t within = 0;
    for (const TableRowResult& r : t.rows) within += r.within_factor_2 ? 1 : 0;
    out << "| " << t.table.source.substr(0, t.table.source.find(" (")) << " | `" << t.table.run << "` | "
        << t.seeds << " | "
        << (t.gap.empty() ? std::to_string(within) + " of " + std::to_string(t.rows.size())
                          : "not measured")
        << " |\n";
  }
  size_t holding = 0, measured = 0;
  for (const FindingResult& f : findings) {
    measured += f.gap.empty() ? 1 : 0;
    holding += f.holds ? 1 : 0;
  }
  out << "\nFindings: " << holding << " of " << findings.size() << " hold";
  if (measured < findings.size()) out << " (" << findings.size() - measured << " not measured)";
  out << ".\n\n";

  for (const TableResult& t : tables) {
    out << "## " << t.table.source << ": " << t.table.title << "\n\n";
    const auto source = info.sources.find(t.table.run);
    out << "Ours: `" << t.table.run << "`"
        << (source != info.sources.end() ? " (`" + source->second + "`)" : std::string()) << ", "
        << t.table.section << " error, " << t.seeds << " seed" << (t.seeds == 1 ? "" : "s") << ".\n\n";
    if (!t.gap.empty()) out << "**Not measured:** " << t.gap << ".\n\n";
    out << "| state | report mean | report std | ours mean | ours std | seeds | ratio (std) | verdict |\n"
        << "|---|---|---|---|---|---|---|---|\n";
    for (const TableRowResult& r : t.rows) {
      out << "| " << r.row.label << " [" << r.row.unit << "]"
          << (r.row.source.empty() ? std::string() : " (" + r.row.source + ")") << " | " << Num(r.row.mean)
          << " | " << Num(r.row.std) << " | " << MeanSpread(r.mean) << " | " << MeanSpread(r.std) << " | "
          << r.std.n << " | " << RatioText(r.std_ratio) << " | " << RowVerdict(r) << " |\n";
    }
    out << "\n";
  }

  out << "## Findings (Figs 3-5, the two Ground Station bugs, the orderings)\n\n"
      << "| finding | report | ours | seeds | ratio | holds when | verdict |\n|---|---|---|---|---|---|---|\n";
  for (const FindingResult& f : findings) {
    const ReportFinding& g = f.finding;
    const std::string unit = g.unit.empty() ? "" : " " + g.unit;
    std::string runs;
    for (const std::string& r : g.runs) runs += (runs.empty() ? "`" : " / `") + r + "`";
    out << "| **" << g.name << "** (" << g.source << "): " << g.claim << "; " << runs << " | "
        << (std::isfinite(g.value) ? Num(g.value) + unit : std::string("(ordering)")) << " | "
        << (f.gap.empty() ? MeanSpread(f.ours) + unit : std::string("-")) << " | " << f.ours.n << " | "
        << RatioText(f.ratio) << " | " << BoundText(g) << " | "
        << (!f.gap.empty() ? "not measured: " + f.gap : f.holds ? std::string("holds") : std::string("does not hold"))
        << " |\n";
  }
  out << "\n";
  return out.str();
}

nlohmann::json CompareRunWithReport(const ReportValues& values, const std::string& run_name,
                                    const std::string& run_dir, const nlohmann::json& metrics) {
  PaperRuns runs;
  runs[run_name].push_back(PaperRun{0, run_dir, metrics, ""});
  nlohmann::json tables = nlohmann::json::array(), findings = nlohmann::json::array();
  for (const ReportTable& t : values.tables) {
    if (t.run == run_name) tables.push_back(TableJson(CompareTable(t, runs)));
  }
  for (const ReportFinding& f : values.findings) {
    if (!std::all_of(f.runs.begin(), f.runs.end(), [&](const std::string& r) { return r == run_name; })) continue;
    const FindingResult r = EvaluateFinding(f, runs);
    findings.push_back({{"name", f.name}, {"source", f.source}, {"claim", f.claim}, {"unit", f.unit},
                        {"report", std::isfinite(f.value) ? nlohmann::json(f.value) : nlohmann::json()},
                        {"ours", r.ours.n ? nlohmann::json(r.ours.mean) : nlohmann::json()},
                        {"holds_when", BoundText(f)},
                        {"verdict", !r.gap.empty() ? "not measured" : r.holds ? "holds" : "does not hold"}});
  }
  if (tables.empty() && findings.empty()) return nullptr;
  return {{"run", run_name}, {"tables", tables}, {"findings", findings}};
}

}  // namespace hexsim::app
