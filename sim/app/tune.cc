#include "sim/app/tune.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "bridge/schema/yaml_schema.h"
#include "bridge/wire/check.h"
#include "fsw/config.h"
#include "sim/app/dispersion.h"
#include "sim/app/runner.h"
#include "sim/app/scenario.h"
#include "sim/app/statistics.h"
#include "sim/app/sweep.h"

namespace hexsim::app {
namespace fs = std::filesystem;
namespace {

using schema::YamlReader;

// One `parameters:` entry as written.
struct ParameterFields {
  std::string key;
  std::array<double, 2> range = {NAN, NAN};
  std::array<double, 2> scale = {NAN, NAN};
  bool log = false;
};

// One campaign (`evaluation:` or `validation:`) as written.
struct CampaignFields {
  std::vector<std::string> scenarios;
  long long runs = 0;
  std::array<double, 2> seeds = {-1.0, -1.0};
  YAML::Node dispersions;
  YAML::Node set;
  std::vector<ExpectBound> expect;
  double run_timeout_s = 600.0;
};

struct TuneFields {
  TuneSpec spec;
  std::string config;
  std::vector<ParameterFields> parameters;
  CampaignFields evaluation;
  CampaignFields validation;
};

template <class V>
void VisitCampaign(V& v, CampaignFields& c) {
  v.Strs("scenarios", c.scenarios);
  v.Int("runs", c.runs, 1, 1000000);
  v.Nums("seeds", c.seeds, 0, 9.0e15);
  v.Raw("dispersions", c.dispersions);
  v.Raw("set", c.set);
  VisitExpectBounds(v, c.expect);
  v.Num("run_timeout_s", c.run_timeout_s, 1, 1e7);
}

template <class V>
void VisitTune(V& v, TuneFields& f) {
  TuneSpec& s = f.spec;
  v.Required("name");
  v.Str("name", s.name);
  v.Str("description", s.description);
  v.Str("config", f.config);
  v.Raw("start", s.start);
  v.Required("parameters");
  v.KeyedList("parameters", f.parameters, &ParameterFields::key, [&](ParameterFields& p) {
    v.Nums("range", p.range, -1e300, 1e300);
    v.Nums("scale", p.scale, -1e300, 1e300);
    v.Bool("log", p.log);
  });
  v.Required("evaluation");
  v.Section("evaluation", [&] { VisitCampaign(v, f.evaluation); });
  v.Required("validation");
  v.Section("validation", [&] { VisitCampaign(v, f.validation); });
  v.Section("objective", [&] {
    v.Str("metric", s.metric);
    v.Str("statistic", s.statistic);
    v.Num("failure_penalty", s.failure_penalty, 0, 1e12);
  });
  v.Section("constraints", [&] {
    v.Num("min_success_rate", s.min_success_rate, 0, 1);
    v.Num("max_tilt_rad", s.max_tilt_rad, 0, 3.2);
    v.Num("penalty", s.constraint_penalty, 0, 1e12);
  });
  v.Section("sampler", [&] {
    v.Str("kind", s.sampler);
    v.Int("seed", s.sampler_seed, 0, 4294967295LL);
    v.Int("startup_trials", s.startup_trials, 0, 100000);
  });
  v.Int("trials", s.trials, 1, 100000);
  v.Bool("keep_trial_logs", s.keep_trial_logs);
}

bool IsSafeName(const std::string& name) {
  if (name.empty() || name == "." || name == "..") return false;
  for (char c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.') return false;
  }
  return true;
}

// "FILE:LINE: key 'PATH': PROBLEM", located at `node` (a node of the file as loaded).
InputError ErrorAtNode(const std::string& file, const YAML::Node& node, const std::string& path,
                       const std::string& problem) {
  const YAML::Mark mark = node ? node.Mark() : YAML::Mark::null_mark();
  const std::string where = mark.line >= 0 ? file + ":" + std::to_string(mark.line + 1) : file;
  return InputError(where + ": key '" + path + "': " + problem);
}

// A YAML value as one line of flow YAML.
std::string FlowText(const YAML::Node& node) {
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

// A YAML value as JSON: mappings and lists as such, scalars as booleans, numbers (when
// they read as one) or strings.
nlohmann::json YamlToJson(const YAML::Node& node) {
  if (!node || node.IsNull()) return nullptr;
  if (node.IsMap()) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& kv : node) out[kv.first.Scalar()] = YamlToJson(kv.second);
    return out;
  }
  if (node.IsSequence()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& element : node) out.push_back(YamlToJson(element));
    return out;
  }
  const std::string text = node.Scalar();
  if (node.Tag() != "!") {  // a quoted scalar stays a string
    if (text == "true") return true;
    if (text == "false") return false;
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (!text.empty() && end == text.c_str() + text.size() && std::isfinite(value)) return value;
  }
  return text;
}

// The numbers of a configuration value as ParamLister writes it: "4.0" or "[4.0, 4.0, 6.0]".
std::vector<double> ParseNumbers(const std::string& text) {
  const YAML::Node node = YAML::Load(text);
  std::vector<double> out;
  if (node.IsSequence()) {
    for (const auto& element : node) out.push_back(element.as<double>());
  } else {
    out.push_back(node.as<double>());
  }
  return out;
}

// Resolves one campaign: seeds, scenario paths, dispersion laws; `fallback` fills what
// a validation campaign leaves out.
TuneCampaign ResolveCampaign(const CampaignFields& c, const std::string& section, const YamlReader& reader,
                             const std::string& file, const YAML::Node& root, const TuneCampaign* fallback) {
  TuneCampaign out;
  const bool has_runs = reader.Given(section + ".runs"), has_seeds = reader.Given(section + ".seeds");
  if (has_runs == has_seeds) {
    throw reader.ErrorFor(section + (has_runs ? ".seeds" : ".runs"), "give runs: N or seeds: [first, last], one of them");
  }
  if (has_runs) {
    out.first_seed = 1;
    out.last_seed = static_cast<uint64_t>(c.runs);
  } else {
    if (c.seeds[0] != std::floor(c.seeds[0]) || c.seeds[1] != std::floor(c.seeds[1]) || c.seeds[0] > c.seeds[1]) {
      throw reader.ErrorFor(section + ".seeds", "must be whole numbers [first, last] with first <= last");
    }
    out.first_seed = static_cast<uint64_t>(c.seeds[0]);
    out.last_seed = static_cast<uint64_t>(c.seeds[1]);
  }
  if (c.scenarios.empty()) {
    if (fallback == nullptr) throw reader.ErrorFor(section, "scenarios: must name at least one scenario file");
    out.scenarios = fallback->scenarios;
  } else {
    const fs::path folder = fs::absolute(file).parent_path();
    for (const std::string& scenario : c.scenarios) {
      fs::path path = scenario;
      if (path.is_relative()) path = folder / path;
      const std::string resolved = path.lexically_normal().string();
      if (!fs::is_regular_file(resolved)) throw reader.ErrorFor(section + ".scenarios", resolved + ": no such scenario file");
      out.scenarios.push_back(resolved);
    }
  }
  const bool has_dispersions = reader.Given(section + ".dispersions");
  if (has_dispersions) ReadDispersions(root[section]["dispersions"], file);
  out.dispersions = has_dispersions || fallback == nullptr ? c.dispersions : fallback->dispersions;
  out.set = reader.Given(section + ".set") || fallback == nullptr ? c.set : fallback->set;
  out.expect = reader.Given(section + ".expect") || fallback == nullptr ? c.expect : fallback->expect;
  out.run_timeout_s = reader.Given(section + ".run_timeout_s") || fallback == nullptr ? c.run_timeout_s
                                                                                     : fallback->run_timeout_s;
  return out;
}

// Plans one campaign as a sweep with the starting configuration as its one point, which
// loads every scenario with the settings and the laws applied: what a trial will fly is
// checked before the study starts.
void CheckCampaign(const TuneSpec& spec, const TuneCampaign& campaign, const std::string& section) {
  SweepSpec sweep;
  sweep.file = spec.file;
  sweep.name = spec.name;
  sweep.scenarios = campaign.scenarios;
  sweep.first_seed = campaign.first_seed;
  sweep.last_seed = campaign.last_seed;
  sweep.dispersions = campaign.dispersions;
  sweep.expect = campaign.expect;
  sweep.metrics = {spec.metric};
  sweep.worst_by = spec.metric;
  SweepPoint point{"start", {}};
  if (campaign.set.IsMap()) {
    for (const auto& kv : campaign.set) point.set.emplace_back(kv.first.Scalar(), FlowText(kv.second));
  }
  if (spec.start.IsMap()) {
    for (const auto& kv : spec.start) point.set.emplace_back("fsw." + kv.first.Scalar(), FlowText(kv.second));
  }
  sweep.points = {point};
  try {
    PlanSweep(sweep);
  } catch (const InputError& e) {
    throw InputError(spec.file + ": " + section + ": " + e.what());
  }
}

nlohmann::json CampaignJson(const TuneCampaign& c) {
  nlohmann::json expect = nlohmann::json::object();
  for (const ExpectBound& b : c.expect) {
    nlohmann::json bound = nlohmann::json::object();
    if (b.min > -1e300) bound["min"] = b.min;
    if (b.max < 1e300) bound["max"] = b.max;
    expect[b.metric] = bound;
  }
  return {{"scenarios", c.scenarios},
          {"seeds", {c.first_seed, c.last_seed}},
          {"dispersions", c.dispersions.IsMap() ? YamlToJson(c.dispersions) : nlohmann::json::object()},
          {"set", c.set.IsMap() ? YamlToJson(c.set) : nlohmann::json::object()},
          {"expect", expect},
          {"run_timeout_s", c.run_timeout_s}};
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

nlohmann::json TestJson(const TTestResult& r, size_t n) {
  return {{"n", n}, {"t", r.t}, {"dof", r.dof}, {"p_value", r.p_value}, {"diff_lo", r.diff_lo}, {"diff_hi", r.diff_hi}};
}

}  // namespace

TuneSpec ReadTune(const std::string& path) {
  const YAML::Node root = schema::LoadYamlFile(path);
  if (root.IsNull()) throw InputError(path + ": tune file is empty");
  TuneFields fields;
  const YamlReader reader =
      schema::ReadParams(root, path, {}, fields, [](YamlReader& v, TuneFields& f) { VisitTune(v, f); });
  TuneSpec spec = fields.spec;
  spec.file = path;
  if (!IsSafeName(spec.name)) throw reader.ErrorFor("name", "must be letters, digits, _ - . only");
  if (spec.statistic != "mean" && spec.statistic != "median" && spec.statistic != "p95" && spec.statistic != "max") {
    throw reader.ErrorFor("objective.statistic", "'" + spec.statistic + "' is not one of mean, median, p95, max");
  }
  if (spec.metric.empty()) throw reader.ErrorFor("objective.metric", "must name a metrics.json path");
  if (spec.sampler != "tpe" && spec.sampler != "cmaes") {
    throw reader.ErrorFor("sampler.kind", "'" + spec.sampler + "' is not one of tpe, cmaes");
  }

  // hexfsw's base configuration, then the starting one: the start keys applied as
  // overrides, which hexfsw's own reader checks.
  spec.config_path = fields.config.empty() ? DefaultFswConfigPath() : fields.config;
  if (!fields.config.empty() && fs::path(spec.config_path).is_relative()) {
    spec.config_path = (fs::absolute(path).parent_path() / spec.config_path).lexically_normal().string();
  }
  if (!fs::is_regular_file(spec.config_path)) throw reader.ErrorFor("config", spec.config_path + ": no such file");
  spec.config_path = fs::absolute(spec.config_path).lexically_normal().string();
  auto visit = [](auto& v, fsw::FswConfig& c) { fsw::VisitParams(v, c); };
  const std::vector<schema::ParamInfo> catalogue = schema::ListParams(fsw::FswConfig{}, visit);
  auto find_key = [&catalogue](const std::string& key) -> const schema::ParamInfo* {
    for (const schema::ParamInfo& info : catalogue) {
      if (info.path == key) return &info;
    }
    return nullptr;
  };
  std::vector<std::string> overrides;
  if (spec.start.IsMap()) {
    for (const auto& kv : spec.start) {
      const std::string key = kv.first.Scalar();
      const YAML::Node at = root["start"][key];
      if (find_key(key) == nullptr) throw ErrorAtNode(path, at, "start." + key, "not a key of hexfsw's configuration");
      try {
        fsw::LoadConfig(spec.config_path, {key + "=" + FlowText(kv.second)});
      } catch (const InputError& e) {
        throw ErrorAtNode(path, at, "start." + key, e.what());
      }
      overrides.push_back(key + "=" + FlowText(kv.second));
    }
  }
  fsw::FswConfig start_config;
  try {
    start_config = fsw::LoadConfig(spec.config_path, overrides);
  } catch (const InputError& e) {
    throw reader.ErrorFor("start", e.what());
  }
  const std::vector<schema::ParamInfo> start_values = schema::ListParams(start_config, visit);

  // The tuned keys: numbers of hexfsw's configuration, searched inside their ranges.
  if (fields.parameters.empty()) throw reader.ErrorFor("parameters", "must name at least one hexfsw key");
  for (const ParameterFields& p : fields.parameters) {
    const std::string where = "parameters." + p.key;
    const schema::ParamInfo* info = find_key(p.key);
    if (info == nullptr) throw reader.ErrorFor(where, "not a key of hexfsw's configuration");
    if (info->kind != "number" && info->kind != "integer" && info->kind != "numbers") {
      throw reader.ErrorFor(where, "a " + info->kind + " key cannot be tuned (numbers and integers only)");
    }
    TuneParameter t;
    t.key = p.key;
    t.integer = info->kind == "integer";
    for (const schema::ParamInfo& value : start_values) {
      if (value.path == p.key) t.start = ParseNumbers(value.default_text);
    }
    t.elements = info->kind == "numbers" ? t.start.size() : 0;
    const bool has_range = reader.Given(where + ".range"), has_scale = reader.Given(where + ".scale");
    if (has_range == has_scale) throw reader.ErrorFor(where, "give range: [lo, hi] or scale: [lo, hi], one of them");
    const std::array<double, 2> bounds = has_range ? p.range : p.scale;
    const std::string bounds_key = where + (has_range ? ".range" : ".scale");
    if (!(bounds[0] < bounds[1])) throw reader.ErrorFor(bounds_key, "must be [lo, hi] with lo < hi");
    t.mode = has_range ? "range" : "scale";
    t.lo = bounds[0];
    t.hi = bounds[1];
    t.log = reader.Given(where + ".log") ? p.log : !has_range;
    if (t.log && t.lo <= 0) throw reader.ErrorFor(bounds_key, "a log range must be above 0");
    if (has_scale) {
      if (t.integer) throw reader.ErrorFor(where, "an integer key takes range:, not scale:");
      if (t.lo <= 0) throw reader.ErrorFor(bounds_key, "a scale must be above 0");
      if (t.lo > 1 || t.hi < 1) throw reader.ErrorFor(bounds_key, "must hold 1, the start value");
    }
    if (t.integer && (t.lo != std::floor(t.lo) || t.hi != std::floor(t.hi))) {
      throw reader.ErrorFor(bounds_key, "an integer key's range must be whole numbers");
    }
    // The start is the study's first trial: a point of its search space.
    if (has_range) {
      for (double x : t.start) {
        if (x != t.start.front()) {
          throw reader.ErrorFor(where, "range: sets every element to one value, and the start's elements differ: give scale:");
        }
      }
      if (t.start.front() < t.lo || t.start.front() > t.hi) {
        throw reader.ErrorFor(bounds_key, "does not hold the start value " + schema::FormatDouble(t.start.front()));
      }
    }
    // Every value the study may try must be one hexfsw accepts.
    std::vector<double> extremes;
    for (double s : t.start) {
      if (has_scale && s == 0.0) throw reader.ErrorFor(where, "its start value is 0, which no scale moves: give range:");
      extremes.push_back(has_scale ? s * t.lo : t.lo);
      extremes.push_back(has_scale ? s * t.hi : t.hi);
    }
    for (double x : extremes) {
      if (x < info->lo || x > info->hi) {
        throw reader.ErrorFor(bounds_key, "reaches " + schema::FormatDouble(x) + ", outside the key's range [" +
                                              schema::FormatDouble(info->lo) + ", " + schema::FormatDouble(info->hi) + "]");
      }
    }
    spec.parameters.push_back(t);
  }

  spec.evaluation = ResolveCampaign(fields.evaluation, "evaluation", reader, path, root, nullptr);
  spec.validation = ResolveCampaign(fields.validation, "validation", reader, path, root, &spec.evaluation);
  if (spec.validation.first_seed <= spec.evaluation.last_seed && spec.evaluation.first_seed <= spec.validation.last_seed) {
    throw reader.ErrorFor(reader.Given("validation.seeds") ? "validation.seeds" : "validation.runs",
                          "the validation seeds must be fresh: they overlap the evaluation's seeds " +
                              std::to_string(spec.evaluation.first_seed) + ".." + std::to_string(spec.evaluation.last_seed));
  }
  if (spec.validation.last_seed - spec.validation.first_seed < 1) {
    throw reader.ErrorFor("validation", "needs at least two seeds for its t test");
  }
  CheckCampaign(spec, spec.evaluation, "evaluation");
  CheckCampaign(spec, spec.validation, "validation");
  return spec;
}

nlohmann::json StudyJson(const TuneSpec& spec) {
  nlohmann::json parameters = nlohmann::json::array();
  for (const TuneParameter& p : spec.parameters) {
    parameters.push_back({{"key", p.key},
                          {"mode", p.mode},
                          {"lo", p.lo},
                          {"hi", p.hi},
                          {"log", p.log},
                          {"integer", p.integer},
                          {"elements", p.elements},
                          {"start", p.start}});
  }
  // The metrics every run reports: the objective's, the tilt of the constraint and the
  // tracking and estimation errors the report shows.
  std::vector<std::string> metrics = {spec.metric};
  for (const char* m : {"tracking.position.rms", "attitude.max_tilt_rad", "tracking.n.rms", "tracking.e.rms",
                        "tracking.d.rms", "estimation.n.std", "estimation.e.std", "estimation.d.std"}) {
    if (std::find(metrics.begin(), metrics.end(), m) == metrics.end()) metrics.push_back(m);
  }
  return {{"name", spec.name},
          {"description", spec.description},
          {"tune_file", fs::absolute(spec.file).lexically_normal().string()},
          {"config", spec.config_path},
          {"start", spec.start.IsMap() ? YamlToJson(spec.start) : nlohmann::json::object()},
          {"parameters", parameters},
          {"evaluation", CampaignJson(spec.evaluation)},
          {"validation", CampaignJson(spec.validation)},
          {"objective",
           {{"metric", spec.metric}, {"statistic", spec.statistic}, {"failure_penalty", spec.failure_penalty}}},
          {"constraints",
           {{"min_success_rate", spec.min_success_rate >= 0 ? nlohmann::json(spec.min_success_rate) : nlohmann::json()},
            {"max_tilt_rad", spec.max_tilt_rad >= 0 ? nlohmann::json(spec.max_tilt_rad) : nlohmann::json()},
            {"penalty", spec.constraint_penalty}}},
          {"sampler", {{"kind", spec.sampler}, {"seed", spec.sampler_seed}, {"startup_trials", spec.startup_trials}}},
          {"trials", spec.trials},
          {"keep_trial_logs", spec.keep_trial_logs},
          {"metrics", metrics}};
}

nlohmann::json CompareValidation(const std::string& sweep_dir, const std::vector<std::string>& metrics,
                                 double alpha) {
  HEXSIM_CHECK(alpha > 0 && alpha < 1);
  const SweepPlan plan = ReadPlan(sweep_dir);
  // Each point's records by (scenario, seed), in run order.
  std::map<std::string, std::map<std::pair<size_t, uint64_t>, nlohmann::json>> records;
  for (const SweepRun& run : plan.runs) {
    const std::string path = sweep_dir + "/" + plan.RunDir(run) + "/record.json";
    records[plan.points[run.point].name][{run.scenario, run.seed}] = ReadJsonFile(path);
  }
  for (const char* point : {"start", "best"}) {
    if (records.count(point) == 0) throw InputError(sweep_dir + "/plan.json: no point '" + point + "'");
  }
  nlohmann::json out;
  out["alpha"] = alpha;
  for (const char* point : {"start", "best"}) {
    size_t passed = 0;
    for (const auto& [key, record] : records[point]) passed += record.value("pass", false) ? 1 : 0;
    const size_t runs = records[point].size();
    const RateInterval rate = WilsonInterval95(passed, runs);
    out["points"][point] = {{"runs", runs}, {"passed", passed}, {"success_rate", rate.rate},
                            {"success_rate_wilson_95", {rate.lo, rate.hi}}};
  }
  auto value_of = [](const nlohmann::json& record, const std::string& metric) {
    const nlohmann::json& m = record["metrics"];
    return m.contains(metric) && m[metric].is_number() ? m[metric].get<double>() : NAN;
  };
  for (const std::string& metric : metrics) {
    std::vector<double> start, best, differences;
    for (const auto& [key, record] : records["start"]) start.push_back(value_of(record, metric));
    for (const auto& [key, record] : records["best"]) {
      const double b = value_of(record, metric);
      best.push_back(b);
      const auto other = records["start"].find(key);
      if (other == records["start"].end()) continue;
      const double a = value_of(other->second, metric);
      if (std::isfinite(a) && std::isfinite(b)) differences.push_back(b - a);
    }
    const SampleSummary a = Summarize(start), b = Summarize(best);
    if (differences.size() < 2 || a.n < 2 || b.n < 2) {
      throw InputError(sweep_dir + ": metric " + metric + " has fewer than two paired values (start " +
                       std::to_string(a.n) + ", best " + std::to_string(b.n) + " runs have it)");
    }
    nlohmann::json entry;
    entry["start"] = {{"n", a.n}, {"mean", a.mean}, {"std", a.std}};
    entry["best"] = {{"n", b.n}, {"mean", b.mean}, {"std", b.std}};
    const TTestResult paired = PairedTTest(differences, alpha);
    entry["paired"] = TestJson(paired, differences.size());
    entry["welch"] = TestJson(WelchTTest(a.mean, a.std, a.n, b.mean, b.std, b.n, alpha), a.n + b.n);
    // Significantly lower or higher on the paired test (for the objective's metric,
    // lower is better).
    entry["best_lower"] = paired.p_value < alpha && paired.diff_hi < 0;
    entry["best_higher"] = paired.p_value < alpha && paired.diff_lo > 0;
    out["metrics"][metric] = entry;
  }
  return out;
}

}  // namespace hexsim::app
