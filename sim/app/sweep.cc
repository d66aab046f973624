#include "sim/app/sweep.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "bridge/schema/yaml_schema.h"
#include "bridge/wire/check.h"
#include "bridge/wire/line_file.h"
#include "sim/app/child_process.h"
#include "sim/app/dispersion.h"
#include "sim/app/process_pool.h"
#include "sim/app/runner.h"
#include "sim/app/scenario.h"
#include "sim/app/statistics.h"
#include "sim/app/wall_clock.h"

namespace hexsim::app {
namespace fs = std::filesystem;
namespace {

using schema::YamlReader;

// The metrics a sweep aggregates when its file names none.
const std::vector<std::string>& DefaultSweepMetrics() {
  static const std::vector<std::string> kMetrics = {
      "estimation.n.std", "estimation.e.std", "estimation.d.std",
      "tracking.n.std",   "tracking.e.std",   "tracking.d.std"};
  return kMetrics;
}

// The sweep file's keys, with the two ways of giving its seeds.
struct SweepFields {
  SweepSpec spec;
  long long runs = 0;
  std::array<double, 2> seeds = {-1.0, -1.0};
  YAML::Node grid;
  YAML::Node points;
};

template <class V>
void VisitSweep(V& v, SweepFields& f) {
  SweepSpec& s = f.spec;
  v.Required("name");
  v.Str("name", s.name);
  v.Str("description", s.description);
  v.Required("scenarios");
  v.Strs("scenarios", s.scenarios);
  v.Int("runs", f.runs, 1, 10000000);
  v.Nums("seeds", f.seeds, 0, 9.0e15);
  v.Raw("dispersions", s.dispersions);
  v.Raw("grid", f.grid);
  v.Raw("points", f.points);
  VisitExpectBounds(v, s.expect);
  v.Strs("metrics", s.metrics);
  v.Section("acceptance", [&] { v.Num("min_success_rate", s.min_success_rate, 0, 1); });
  v.Section("worst", [&] {
    v.Int("count", s.worst_count, 0, 1000);
    v.Str("by", s.worst_by);
  });
  v.Num("run_timeout_s", s.run_timeout_s, 1, 1e7);
}

bool IsSafeName(const std::string& name) {
  if (name.empty()) return false;
  for (char c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.') return false;
  }
  return name != "." && name != "..";
}

// Sets flow style on `node` and everything in it (a parsed node keeps the style it was
// written in, which the emitter follows over its own setting).
void SetFlowStyle(YAML::Node node) {
  if (!node.IsSequence() && !node.IsMap()) return;
  node.SetStyle(YAML::EmitterStyle::Flow);
  for (auto it = node.begin(); it != node.end(); ++it) SetFlowStyle(node.IsMap() ? it->second : *it);
}

// A YAML value as one line of flow YAML (also one written in block style).
std::string FlowText(const YAML::Node& node) {
  const YAML::Node flow = YAML::Clone(node);
  SetFlowStyle(flow);
  YAML::Emitter out;
  out << YAML::Flow << flow;
  return out.c_str();
}

// Writes `text` to `path` through a temporary file of a unique name in its folder
// and a rename, so that readers see the old or the new file, never a part, and shards
// on other machines (whose process ids may be the same) never share a temporary.
void WriteAtomically(const std::string& path, const std::string& text) {
  std::string tmp = path + ".tmpXXXXXX";
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) throw OutputError(wire::WriteErrorText(tmp, errno));
  const auto fail = [&](int error) {
    ::unlink(tmp.c_str());
    throw OutputError(wire::WriteErrorText(tmp, error));
  };
  size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n <= 0) {
      const int error = n < 0 ? errno : EIO;
      ::close(fd);
      fail(error);
    }
    written += static_cast<size_t>(n);
  }
  if (::fchmod(fd, 0644) != 0) {
    const int error = errno;
    ::close(fd);
    fail(error);
  }
  if (::close(fd) != 0) fail(errno);
  std::error_code renamed;
  fs::rename(tmp, path, renamed);
  if (renamed) {
    ::unlink(tmp.c_str());
    throw OutputError("cannot write " + path + ": " + renamed.message());
  }
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The points of a sweep: the grid's every combination (the first key varies slowest),
// the named points, or "nominal".
std::vector<SweepPoint> MakePoints(const SweepFields& spec, const YamlReader& reader) {
  std::vector<SweepPoint> points;
  if (spec.grid.IsMap() && spec.points.IsMap()) {
    throw reader.ErrorFor("points", "give grid or points, not both");
  }
  if (spec.grid.IsMap() && spec.grid.size() > 0) {
    std::vector<std::pair<std::string, std::vector<std::string>>> axes;
    for (const auto& axis : spec.grid) {
      if (!axis.first.IsScalar()) throw reader.ErrorFor("grid", "a key must be a plain name (a key path)");
      const std::string key = axis.first.Scalar();
      if (!axis.second.IsSequence() || axis.second.size() == 0) {
        throw reader.ErrorFor("grid", "'" + key + "' must be a non-empty list of values");
      }
      std::vector<std::string> values;
      for (const auto& value : axis.second) values.push_back(FlowText(value));
      axes.emplace_back(key, values);
    }
    constexpr size_t kMaxPoints = 100000;
    size_t total = 1;
    for (const auto& axis : axes) {
      if (axis.second.size() > kMaxPoints / total) throw reader.ErrorFor("grid", "has more than 100000 points");
      total *= axis.second.size();
    }
    for (size_t p = 0; p < total; ++p) {
      SweepPoint point;
      point.name = "p" + std::to_string(p);
      size_t rest = p;
      std::vector<std::pair<std::string, std::string>> set(axes.size());
      for (size_t a = axes.size(); a-- > 0;) {
        set[a] = {axes[a].first, axes[a].second[rest % axes[a].second.size()]};
        rest /= axes[a].second.size();
      }
      point.set = set;
      points.push_back(point);
    }
  } else if (spec.points.IsMap() && spec.points.size() > 0) {
    for (const auto& entry : spec.points) {
      SweepPoint point;
      if (!entry.first.IsScalar()) throw reader.ErrorFor("points", "a point name must be a plain name");
      point.name = entry.first.Scalar();
      if (!IsSafeName(point.name) || point.name.find('.') != std::string::npos) {
        throw reader.ErrorFor("points", "'" + point.name + "' is not a point name (letters, digits, _ -)");
      }
      if (!entry.second.IsMap()) throw reader.ErrorFor("points", "'" + point.name + "' must map key paths to values");
      for (const auto& kv : entry.second) {
        if (!kv.first.IsScalar()) {
          throw reader.ErrorFor("points", "'" + point.name + "': a key must be a plain name (a key path)");
        }
        point.set.emplace_back(kv.first.Scalar(), FlowText(kv.second));
      }
      points.push_back(point);
    }
  } else {
    points.push_back({"nominal", {}});
  }
  return points;
}

// The case file text: the scenario with the point applied and the sweep's dispersions
// and expect bounds added.
std::string CaseText(const SweepSpec& spec, const std::string& scenario_path, const SweepPoint& point) {
  YAML::Node root = schema::LoadYamlFile(scenario_path);
  if (!root.IsMap()) throw InputError(scenario_path + ": a scenario file must be a mapping");
  for (const auto& [key, value] : point.set) schema::ApplyOverride(root, key + "=" + value);
  if (spec.dispersions.IsMap() && spec.dispersions.size() > 0) {
    if (!root["dispersions"].IsDefined() || root["dispersions"].IsNull()) root["dispersions"] = YAML::Node(YAML::NodeType::Map);
    YAML::Node dispersions = root["dispersions"];
    for (const auto& law : spec.dispersions) dispersions[law.first.as<std::string>()] = YAML::Clone(law.second);
  }
  if (!spec.expect.empty()) {
    if (!root["expect"].IsDefined() || root["expect"].IsNull()) root["expect"] = YAML::Node(YAML::NodeType::Map);
    YAML::Node expect = root["expect"];
    // A metric both bound takes the sweep's bound (as a dispersion both give takes the
    // sweep's law): a sweep of shorter flights may need fewer samples than the scenario.
    for (const ExpectBound& b : spec.expect) {
      YAML::Node bound(YAML::NodeType::Map);
      if (b.min > -1e300) bound["min"] = schema::FormatDouble(b.min);
      if (b.max < 1e300) bound["max"] = schema::FormatDouble(b.max);
      expect[b.metric] = bound;
    }
  }
  YAML::Emitter out;
  out << root;
  std::string header = "# " + fs::path(scenario_path).filename().string() + " in sweep " + spec.name + ", point " + point.name;
  for (const auto& [key, value] : point.set) header += (&key == &point.set.front().first ? ": " : ", ") + key + "=" + value;
  return header + "\n# Fly it with: hexsim run THIS_FILE --seed K --out DIR\n" + out.c_str() + "\n";
}

nlohmann::json ReadJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": malformed JSON: " + e.what());
  }
}

// Dotted names of every leaf of `node` (metrics.json's `dispersed`).
void Flatten(const nlohmann::json& node, const std::string& prefix, nlohmann::json* out) {
  if (node.is_object()) {
    for (const auto& [key, value] : node.items()) Flatten(value, prefix.empty() ? key : prefix + "." + key, out);
  } else {
    (*out)[prefix] = node;
  }
}

std::string CsvField(const nlohmann::json& value) {
  if (value.is_null()) return "";
  if (value.is_boolean()) return value.get<bool>() ? "1" : "0";
  if (value.is_number_integer()) return std::to_string(value.get<long long>());
  if (value.is_number_unsigned()) return std::to_string(value.get<unsigned long long>());
  if (value.is_number()) {
    const double v = value.get<double>();
    return std::isfinite(v) ? schema::FormatDouble(v) : "nan";
  }
  std::string text = value.is_string() ? value.get<std::string>() : value.dump();
  if (text.find_first_of(",\"\n") != std::string::npos) {
    std::string quoted = "\"";
    for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    return quoted + "\"";
  }
  return text;
}

double NumberOr(const nlohmann::json& value, double fallback) {
  return value.is_number() ? value.get<double>() : fallback;
}

std::string ExitText(const nlohmann::json& record) {
  if (record.value("timed_out", false)) return "timeout";
  if (record.contains("signal")) return "signal " + std::to_string(record["signal"].get<int>());
  return std::to_string(record.value("exit_code", -1));
}

std::string FormatDuration(double s) {
  if (!std::isfinite(s) || s < 0) return "--";
  char text[32];
  const long total = std::lround(s);
  if (total >= 3600) {
    std::snprintf(text, sizeof text, "%ldh%02ldm", total / 3600, (total / 60) % 60);
  } else {
    std::snprintf(text, sizeof text, "%ldm%02lds", total / 60, total % 60);
  }
  return text;
}

// The progress line of a running sweep.
class SweepProgress {
 public:
  SweepProgress(std::string name, size_t total, size_t already_done, bool enabled)
      : name_(std::move(name)), total_(total), done_(already_done), start_s_(WallNow_s()),
        enabled_(enabled), tty_(::isatty(STDERR_FILENO) != 0) {}

  void RunEnded(bool failed) {
    ++done_;
    ++done_now_;
    failed_ += failed ? 1 : 0;
    Print(false);
  }
  void Finish() { Print(true); }

 private:
  void Print(bool final_line) {
    if (!enabled_) return;
    const double now_s = WallNow_s();
    const size_t step = std::max<size_t>(1, total_ / 10);
    if (!final_line && (tty_ ? now_s - last_s_ < 0.25 : done_ % step != 0)) return;
    if (final_line && !tty_ && printed_done_ == done_) return;
    last_s_ = now_s;
    printed_done_ = done_;
    const double elapsed_s = now_s - start_s_;
    const double eta_s = done_now_ > 0 ? elapsed_s / static_cast<double>(done_now_) *
                                             static_cast<double>(total_ - done_) : NAN;
    const int width = 24;
    const int filled = total_ > 0 ? static_cast<int>(width * done_ / total_) : width;
    std::string bar = std::string(filled, '#') + std::string(width - filled, ' ');
    std::fprintf(stderr, "%s%s [%s] %zu/%zu runs  %zu failed  %s elapsed  ETA %s%s", tty_ ? "\r" : "",
                 name_.c_str(), bar.c_str(), done_, total_, failed_, FormatDuration(elapsed_s).c_str(),
                 FormatDuration(eta_s).c_str(), tty_ && !final_line ? "   " : "\n");
    std::fflush(stderr);
  }

  std::string name_;
  size_t total_;
  size_t done_;
  size_t done_now_ = 0;
  size_t printed_done_ = static_cast<size_t>(-1);
  size_t failed_ = 0;
  double start_s_;
  double last_s_ = -1e9;
  bool enabled_;
  bool tty_;
};

}  // namespace

// ---------------------------------------------------------------------------------
// Sweep files and plans.

SweepSpec ReadSweep(const std::string& path) {
  const YAML::Node root = schema::LoadYamlFile(path);
  if (root.IsNull()) throw InputError(path + ": sweep file is empty");
  SweepFields fields;
  const YamlReader reader = schema::ReadParams(root, path, {}, fields,
                                               [](YamlReader& v, SweepFields& f) { VisitSweep(v, f); });
  SweepSpec spec = fields.spec;
  spec.file = path;
  if (!IsSafeName(spec.name)) throw reader.ErrorFor("name", "must be letters, digits, _ - . only");
  if (spec.scenarios.empty()) throw reader.ErrorFor("scenarios", "must name at least one scenario file");
  const bool has_runs = reader.Given("runs"), has_seeds = reader.Given("seeds");
  if (has_runs == has_seeds) throw reader.ErrorFor(has_runs ? "seeds" : "runs", "give runs: N or seeds: [first, last], one of them");
  if (has_runs) {
    spec.first_seed = 1;
    spec.last_seed = static_cast<uint64_t>(fields.runs);
  } else {
    if (fields.seeds[0] != std::floor(fields.seeds[0]) || fields.seeds[1] != std::floor(fields.seeds[1]) ||
        fields.seeds[0] > fields.seeds[1]) {
      throw reader.ErrorFor("seeds", "must be whole numbers [first, last] with first <= last");
    }
    spec.first_seed = static_cast<uint64_t>(fields.seeds[0]);
    spec.last_seed = static_cast<uint64_t>(fields.seeds[1]);
  }
  // The laws are checked here, against the sweep file's lines.
  ReadDispersions(root["dispersions"], path);
  const fs::path folder = fs::path(path).parent_path();
  for (std::string& scenario : spec.scenarios) {
    if (fs::path(scenario).is_relative()) scenario = (folder / scenario).lexically_normal().string();
    if (!fs::is_regular_file(scenario)) throw reader.ErrorFor("scenarios", scenario + ": no such scenario file");
  }
  if (spec.metrics.empty()) spec.metrics = DefaultSweepMetrics();
  if (spec.worst_by.empty()) spec.worst_by = spec.metrics.front();
  if (std::find(spec.metrics.begin(), spec.metrics.end(), spec.worst_by) == spec.metrics.end()) {
    throw reader.ErrorFor("worst.by", "'" + spec.worst_by + "' must be one of metrics");
  }
  spec.points = MakePoints(fields, reader);
  return spec;
}

std::string SweepPlan::RunDir(const SweepRun& run) const {
  return "runs/" + scenario_names[run.scenario] + "/" + points[run.point].name + "/seed_" + std::to_string(run.seed);
}

const std::string& SweepPlan::CaseFile(const SweepRun& run) const {
  return case_files[run.scenario * points.size() + run.point];
}

SweepPlan PlanSweep(const SweepSpec& spec) {
  SweepPlan plan;
  plan.name = spec.name;
  plan.metrics = spec.metrics;
  plan.min_success_rate = spec.min_success_rate;
  plan.worst_count = spec.worst_count;
  plan.worst_by = spec.worst_by;
  plan.points = spec.points;
  std::set<std::string> taken;
  for (const std::string& scenario : spec.scenarios) {
    std::string name = fs::path(scenario).stem().string();
    if (!IsSafeName(name)) name = "scenario";
    const std::string base = name;
    for (int k = 2; taken.count(name) > 0; ++k) name = base + "_" + std::to_string(k);
    taken.insert(name);
    plan.scenario_names.push_back(name);
  }
  for (size_t s = 0; s < spec.scenarios.size(); ++s) {
    for (const SweepPoint& point : plan.points) {
      const std::string file = "scenarios/" + plan.scenario_names[s] + "." + point.name + ".yaml";
      std::string text;
      try {
        text = CaseText(spec, spec.scenarios[s], point);
        LoadScenarioText(text, file, {"seed=" + std::to_string(spec.first_seed)});
      } catch (const std::exception& e) {
        // The case text is written anew: an error the scenario file itself has with the
        // point's values is told of that file, at its line.
        std::string problem = e.what();
        std::vector<std::string> set = {"seed=" + std::to_string(spec.first_seed)};
        for (const auto& [key, value] : point.set) set.push_back(key + "=" + value);
        try {
          LoadScenario(spec.scenarios[s], set);
        } catch (const std::exception& own) {
          problem = own.what();
        }
        throw InputError(spec.file + ": scenario " + spec.scenarios[s] + " at point " + point.name + ": " + problem);
      }
      plan.case_files.push_back(file);
      plan.case_texts.push_back(text);
    }
  }
  const uint64_t seeds = spec.last_seed - spec.first_seed + 1;
  constexpr uint64_t kMaxRuns = 10000000ULL;
  if (seeds > kMaxRuns / plan.case_files.size()) throw InputError(spec.file + ": more than 10 million runs");
  for (size_t s = 0; s < spec.scenarios.size(); ++s) {
    for (size_t p = 0; p < plan.points.size(); ++p) {
      for (uint64_t seed = spec.first_seed; seed <= spec.last_seed; ++seed) {
        plan.runs.push_back({plan.runs.size(), s, p, seed});
      }
    }
  }
  return plan;
}

std::string PlanJson(const SweepPlan& plan) {
  nlohmann::json j;
  j["sweep"] = plan.name;
  j["scenarios"] = plan.scenario_names;
  nlohmann::json points = nlohmann::json::array();
  for (const SweepPoint& p : plan.points) {
    nlohmann::json set = nlohmann::json::array();
    for (const auto& [key, value] : p.set) set.push_back({key, value});
    points.push_back({{"name", p.name}, {"set", set}});
  }
  j["points"] = points;
  nlohmann::json cases = nlohmann::json::array();
  for (size_t i = 0; i < plan.case_files.size(); ++i) {
    cases.push_back({{"file", plan.case_files[i]}, {"text", plan.case_texts[i]}});
  }
  j["cases"] = cases;
  // Runs as [scenario, point, seed], in order.
  nlohmann::json runs = nlohmann::json::array();
  for (const SweepRun& r : plan.runs) runs.push_back({r.scenario, r.point, r.seed});
  j["runs"] = runs;
  j["metrics"] = plan.metrics;
  j["min_success_rate"] = plan.min_success_rate;
  j["worst_count"] = plan.worst_count;
  j["worst_by"] = plan.worst_by;
  return j.dump(1) + "\n";
}

SweepPlan ParsePlan(const std::string& text, const std::string& source) {
  SweepPlan plan;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    plan.name = j.at("sweep").get<std::string>();
    plan.scenario_names = j.at("scenarios").get<std::vector<std::string>>();
    for (const auto& p : j.at("points")) {
      SweepPoint point;
      point.name = p.at("name").get<std::string>();
      for (const auto& kv : p.at("set")) point.set.emplace_back(kv.at(0).get<std::string>(), kv.at(1).get<std::string>());
      plan.points.push_back(point);
    }
    for (const auto& c : j.at("cases")) {
      plan.case_files.push_back(c.at("file").get<std::string>());
      plan.case_texts.push_back(c.at("text").get<std::string>());
    }
    for (const auto& r : j.at("runs")) {
      plan.runs.push_back({plan.runs.size(), r.at(0).get<size_t>(), r.at(1).get<size_t>(), r.at(2).get<uint64_t>()});
    }
    plan.metrics = j.at("metrics").get<std::vector<std::string>>();
    plan.min_success_rate = j.at("min_success_rate").get<double>();
    plan.worst_count = j.at("worst_count").get<int>();
    plan.worst_by = j.at("worst_by").get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source + ": malformed sweep plan: " + e.what());
  }
  if (plan.points.empty() || plan.case_files.size() != plan.scenario_names.size() * plan.points.size()) {
    throw InputError(source + ": malformed sweep plan: cases do not match scenarios x points");
  }
  for (const SweepRun& r : plan.runs) {
    if (r.scenario >= plan.scenario_names.size() || r.point >= plan.points.size()) {
      throw InputError(source + ": malformed sweep plan: run " + std::to_string(r.index) + " out of range");
    }
  }
  return plan;
}

void WritePlan(const SweepPlan& plan, const std::string& dir) {
  fs::create_directories(dir + "/scenarios");
  const std::string text = PlanJson(plan);
  const std::string plan_path = dir + "/plan.json";
  if (fs::exists(plan_path)) {
    if (ReadText(plan_path) != text) {
      throw InputError(dir + " holds another sweep (its plan.json differs from this one's): use another --out, or remove it");
    }
  } else {
    WriteAtomically(plan_path, text);
  }
  for (size_t i = 0; i < plan.case_files.size(); ++i) {
    const std::string path = dir + "/" + plan.case_files[i];
    if (!fs::exists(path) || ReadText(path) != plan.case_texts[i]) WriteAtomically(path, plan.case_texts[i]);
  }
}

SweepPlan ReadPlan(const std::string& dir) {
  const std::string path = dir + "/plan.json";
  if (!fs::is_regular_file(path)) throw InputError(dir + ": no plan.json (not a sweep directory)");
  return ParsePlan(ReadText(path), path);
}

// ---------------------------------------------------------------------------------
// Execution.

nlohmann::json MakeRunRecord(const SweepPlan& plan, const SweepRun& run, const std::string& run_dir,
                             const ChildExit& exit, bool timed_out) {
  nlohmann::json record;
  record["run"] = run.index;
  record["scenario"] = plan.scenario_names[run.scenario];
  record["point"] = plan.points[run.point].name;
  record["seed"] = run.seed;
  if (exit.exited) {
    record["exit_code"] = exit.code;
  } else {
    record["signal"] = exit.signal;
  }
  record["timed_out"] = timed_out;
  std::vector<std::string> failures;
  nlohmann::json metrics;
  const std::string metrics_path = run_dir + "/metrics.json";
  if (fs::is_regular_file(metrics_path)) {
    try {
      metrics = ReadJsonFile(metrics_path);
    } catch (const InputError& e) {
      failures.push_back(e.what());
    }
  }
  if (metrics.is_object() && metrics.contains("failed")) {
    for (const auto& f : metrics["failed"]) failures.push_back(f.get<std::string>());
  }
  if (timed_out) {
    failures.push_back("timed out: killed after run_timeout_s");
  } else if (!metrics.is_object() || !ExitMatchesVerdict(exit, metrics.value("pass", false))) {
    failures.push_back("hexsim run ended with " + exit.Describe() + (metrics.is_object() ? "" : ", no metrics.json"));
  }
  record["pass"] = failures.empty();
  record["failures"] = failures;
  nlohmann::json values = nlohmann::json::object();
  for (const std::string& m : plan.metrics) {
    double v = NAN;
    values[m] = metrics.is_object() && LookupMetric(metrics, m, &v) ? nlohmann::json(v) : nlohmann::json();
  }
  record["metrics"] = values;
  nlohmann::json dispersed = nlohmann::json::object();
  if (metrics.is_object() && metrics.contains("dispersed")) Flatten(metrics["dispersed"], "", &dispersed);
  record["dispersed"] = dispersed;
  record["log_tail"] = failures.empty() ? "" : TailOfFile(run_dir + "/hexsim.stderr", 5);
  return record;
}

namespace {

// What is wrong with `r` as the record of `run` ("" when nothing): every field the
// merge reads, with its type.
std::string RecordProblem(const nlohmann::json& r, const SweepRun& run) {
  if (!r.is_object()) return "not an object";
  if (!r.contains("run") || !r["run"].is_number_unsigned() || r["run"].get<size_t>() != run.index) {
    return "not the record of run " + std::to_string(run.index);
  }
  if (!r.contains("seed") || !r["seed"].is_number_unsigned() || r["seed"].get<uint64_t>() != run.seed) {
    return "not the record of seed " + std::to_string(run.seed);
  }
  if (!r.contains("pass") || !r["pass"].is_boolean()) return "no pass";
  if (!r.contains("timed_out") || !r["timed_out"].is_boolean()) return "no timed_out";
  if (!(r.contains("exit_code") && r["exit_code"].is_number_integer()) &&
      !(r.contains("signal") && r["signal"].is_number_integer())) {
    return "no exit_code or signal";
  }
  if (!r.contains("failures") || !r["failures"].is_array()) return "no failures";
  for (const auto& f : r["failures"]) {
    if (!f.is_string()) return "a failure that is not text";
  }
  if (!r.contains("metrics") || !r["metrics"].is_object()) return "no metrics";
  for (const auto& [name, value] : r["metrics"].items()) {
    if (!value.is_null() && !value.is_number()) return "metric " + name + " is not a number";
  }
  if (!r.contains("dispersed") || !r["dispersed"].is_object()) return "no dispersed";
  return "";
}

// The record of a finished run in `path`, or null when there is none (or it is not
// this run's).
nlohmann::json FinishedRecord(const std::string& path, const SweepRun& run) {
  if (!fs::is_regular_file(path)) return nullptr;
  try {
    nlohmann::json record = ReadJsonFile(path);
    if (RecordProblem(record, run).empty()) return record;
  } catch (const InputError&) {
  }
  return nullptr;
}

}  // namespace

SweepCounts ExecuteSweep(const SweepPlan& plan, const std::string& dir, const SweepExecution& execution) {
  HEXSIM_CHECK(execution.shards >= 1 && execution.shard >= 0 && execution.shard < execution.shards);
  SweepCounts counts;
  std::vector<const SweepRun*> todo;
  for (const SweepRun& run : plan.runs) {
    if (run.index % static_cast<size_t>(execution.shards) != static_cast<size_t>(execution.shard)) continue;
    ++counts.runs;
    const std::string run_dir = dir + "/" + plan.RunDir(run);
    const nlohmann::json record = FinishedRecord(run_dir + "/record.json", run);
    if (!record.is_null()) {
      ++counts.skipped;
      counts.failed += record.value("pass", false) ? 0 : 1;
      continue;
    }
    // A partial run (killed sweep) starts again from an empty directory.
    std::error_code ignored;
    fs::remove_all(run_dir, ignored);
    todo.push_back(&run);
  }
  SweepProgress progress(plan.name, counts.runs, counts.skipped, execution.progress);
  RunProcessPool(
      todo.size(), execution.jobs, execution.run_timeout_s,
      [&](size_t i) {
        const SweepRun& run = *todo[i];
        const std::string run_dir = dir + "/" + plan.RunDir(run);
        fs::create_directories(run_dir);
        std::vector<std::string> argv = {execution.hexsim_path, "run", dir + "/" + plan.CaseFile(run),
                                         "--seed", std::to_string(run.seed), "--out", run_dir, "--quiet"};
        if (!execution.fsw_path.empty()) {
          argv.push_back("--fsw");
          argv.push_back(execution.fsw_path);
        }
        if (!execution.gs_key_path.empty()) {
          argv.push_back("--gs-key");
          argv.push_back(execution.gs_key_path);
        }
        if (execution.insecure_gs) argv.push_back("--insecure-gs");
        return std::make_unique<ChildProcess>(argv, run_dir + "/hexsim.stdout", run_dir + "/hexsim.stderr");
      },
      [&](size_t i, const PoolJobEnd& end) {
        const SweepRun& run = *todo[i];
        const std::string run_dir = dir + "/" + plan.RunDir(run);
        const nlohmann::json record = MakeRunRecord(plan, run, run_dir, end.exit, end.timed_out);
        WriteAtomically(run_dir + "/record.json", record.dump(1) + "\n");
        const bool failed = !record["pass"].get<bool>();
        counts.failed += failed ? 1 : 0;
        progress.RunEnded(failed);
      });
  progress.Finish();
  fs::create_directories(dir + "/shards");
  const nlohmann::json shard = {{"shard", execution.shard}, {"shards", execution.shards},
                                {"runs", counts.runs}, {"failed", counts.failed}};
  WriteAtomically(dir + "/shards/" + std::to_string(execution.shard) + "-of-" + std::to_string(execution.shards) + ".json",
                  shard.dump() + "\n");
  return counts;
}

// ---------------------------------------------------------------------------------
// Merging.

SweepVerdict MergeSweep(const std::string& dir) {
  const SweepPlan plan = ReadPlan(dir);
  SweepVerdict verdict;
  std::vector<nlohmann::json> records(plan.runs.size());
  for (const SweepRun& run : plan.runs) {
    const std::string path = dir + "/" + plan.RunDir(run) + "/record.json";
    if (!fs::is_regular_file(path)) {
      verdict.missing.push_back(run.index);
      continue;
    }
    records[run.index] = ReadJsonFile(path);
    const std::string problem = RecordProblem(records[run.index], run);
    if (!problem.empty()) {
      throw InputError(path + ": malformed run record (" + problem + "): remove it and run the sweep again");
    }
  }
  if (!verdict.missing.empty()) return verdict;
  verdict.complete = true;

  // runs.csv: one row per run; the grid's keys, every drawn parameter, the metrics.
  std::vector<std::string> grid_keys;
  for (const SweepPoint& p : plan.points) {
    for (const auto& kv : p.set) {
      if (std::find(grid_keys.begin(), grid_keys.end(), kv.first) == grid_keys.end()) grid_keys.push_back(kv.first);
    }
  }
  std::set<std::string> drawn_names;
  for (const nlohmann::json& r : records) {
    for (const auto& [name, value] : r["dispersed"].items()) drawn_names.insert(name);
  }
  std::ostringstream csv;
  csv << "run,scenario,point,seed";
  for (const std::string& k : grid_keys) csv << "," << k;
  for (const std::string& d : drawn_names) csv << ",dispersed." << d;
  for (const std::string& m : plan.metrics) csv << "," << m;
  csv << ",pass,exit\n";
  for (const SweepRun& run : plan.runs) {
    const nlohmann::json& r = records[run.index];
    csv << run.index << "," << plan.scenario_names[run.scenario] << "," << plan.points[run.point].name << "," << run.seed;
    for (const std::string& k : grid_keys) {
      std::string value;
      for (const auto& kv : plan.points[run.point].set) {
        if (kv.first == k) value = kv.second;
      }
      csv << "," << CsvField(value);
    }
    for (const std::string& d : drawn_names) csv << "," << CsvField(r["dispersed"].contains(d) ? r["dispersed"][d] : nlohmann::json());
    for (const std::string& m : plan.metrics) csv << "," << CsvField(r["metrics"].value(m, nlohmann::json()));
    csv << "," << (r.value("pass", false) ? 1 : 0) << "," << CsvField(ExitText(r)) << "\n";
  }

  // summary.json: per scenario and point.
  nlohmann::json groups = nlohmann::json::array();
  size_t total_passed = 0;
  bool all_accept = true;
  for (size_t s = 0; s < plan.scenario_names.size(); ++s) {
    for (size_t p = 0; p < plan.points.size(); ++p) {
      std::vector<const SweepRun*> runs;
      for (const SweepRun& run : plan.runs) {
        if (run.scenario == s && run.point == p) runs.push_back(&run);
      }
      size_t passed = 0;
      for (const SweepRun* run : runs) passed += records[run->index].value("pass", false) ? 1 : 0;
      total_passed += passed;
      const RateInterval rate = WilsonInterval95(passed, runs.size());
      nlohmann::json group;
      group["scenario"] = plan.scenario_names[s];
      group["point"] = plan.points[p].name;
      nlohmann::json set = nlohmann::json::object();
      for (const auto& [key, value] : plan.points[p].set) set[key] = value;
      group["set"] = set;
      group["case_file"] = plan.case_files[s * plan.points.size() + p];
      group["runs"] = runs.size();
      group["passed"] = passed;
      group["success_rate"] = rate.rate;
      group["success_rate_wilson_95"] = {rate.lo, rate.hi};
      const bool accept = plan.min_success_rate >= 0.0 ? !runs.empty() && rate.lo >= plan.min_success_rate
                                                       : passed == runs.size();
      all_accept = all_accept && accept;
      group["pass"] = accept;
      nlohmann::json metrics = nlohmann::json::object();
      for (const std::string& m : plan.metrics) {
        std::vector<double> values;
        for (const SweepRun* run : runs) values.push_back(NumberOr(records[run->index]["metrics"].value(m, nlohmann::json()), NAN));
        const SampleSummary sum = Summarize(values);
        metrics[m] = {{"n", sum.n},     {"mean", sum.mean}, {"std", sum.std}, {"min", sum.min},
                      {"p5", sum.p5},   {"p50", sum.p50},   {"p95", sum.p95}, {"p99", sum.p99},
                      {"max", sum.max}};
      }
      group["metrics"] = metrics;
      // The worst runs: failed ones first, then the largest worst_by (a missing value
      // counts as the worst), then run order.
      std::vector<const SweepRun*> ranked = runs;
      auto key = [&](const SweepRun* run) {
        const nlohmann::json& r = records[run->index];
        const double v = NumberOr(r["metrics"].value(plan.worst_by, nlohmann::json()), NAN);
        return std::make_pair(r.value("pass", false) ? 1 : 0, std::isnan(v) ? -INFINITY : -v);
      };
      std::stable_sort(ranked.begin(), ranked.end(),
                       [&](const SweepRun* a, const SweepRun* b) { return key(a) < key(b); });
      nlohmann::json worst = nlohmann::json::array();
      for (size_t k = 0; k < ranked.size() && k < static_cast<size_t>(plan.worst_count); ++k) {
        const SweepRun& run = *ranked[k];
        const nlohmann::json& r = records[run.index];
        worst.push_back({{"run", run.index},
                         {"seed", run.seed},
                         {"pass", r.value("pass", false)},
                         {plan.worst_by, r["metrics"].value(plan.worst_by, nlohmann::json())},
                         {"failures", r["failures"]},
                         {"exit", ExitText(r)},
                         {"run_dir", plan.RunDir(run)},
                         {"command", "hexsim run " + plan.CaseFile(run) + " --seed " + std::to_string(run.seed) +
                                         " --out repro/" + plan.scenario_names[run.scenario] + "_" +
                                         plan.points[run.point].name + "_seed_" + std::to_string(run.seed)}});
      }
      group["worst"] = worst;
      groups.push_back(group);
    }
  }
  const RateInterval overall = WilsonInterval95(total_passed, plan.runs.size());
  nlohmann::json summary;
  summary["sweep"] = plan.name;
  summary["runs"] = plan.runs.size();
  summary["passed"] = total_passed;
  summary["success_rate"] = overall.rate;
  summary["success_rate_wilson_95"] = {overall.lo, overall.hi};
  summary["acceptance"] = plan.min_success_rate >= 0.0
                              ? nlohmann::json{{"rule", "each group's 95 % Wilson lower bound >= min_success_rate"},
                                               {"min_success_rate", plan.min_success_rate}}
                              : nlohmann::json{{"rule", "every run passes"}};
  summary["pass"] = all_accept;
  summary["metrics"] = plan.metrics;
  summary["worst_by"] = plan.worst_by;
  summary["groups"] = groups;
  summary["commands_run_in"] = "the sweep directory";
  WriteAtomically(dir + "/runs.csv", csv.str());
  WriteAtomically(dir + "/summary.json", summary.dump(2) + "\n");
  verdict.pass = all_accept;
  verdict.summary = summary;
  return verdict;
}

}  // namespace hexsim::app
