#include "sim/app/suite.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>

#include "bridge/wire/line_file.h"
#include "sim/app/child_process.h"
#include "sim/app/process_pool.h"
#include "sim/app/runner.h"
#include "sim/app/metrics.h"
#include "sim/app/scenario.h"
#include "sim/app/statistics.h"
#include "bridge/wire/check.h"

namespace hexsim::app {
namespace fs = std::filesystem;
namespace {

std::string GoldenPathFor(const std::string& scenario) {
  return fs::path(scenario).replace_extension(".golden.json").string();
}

std::string XmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// One scenario's runs (one, or its golden's seeds) and verdict.
struct Case {
  std::string scenario;
  std::string name;
  std::string run_dir;
  GoldenSettings golden;  ///< from the scenario file
  nlohmann::json metrics;  ///< of its one run (null for a statistical golden's seeds)
  std::vector<std::string> failures;
  std::vector<std::string> notes;  ///< the statistical comparison, metric by metric
  double wall_s = 0.0;
};

double MetricOr(const nlohmann::json& m, const std::string& path) {
  double v = NAN;
  LookupMetric(m, path, &v);
  return v;
}

}  // namespace

std::vector<std::string> GoldenMetricPaths(const nlohmann::json& metrics) {
  std::vector<std::string> paths;
  for (const char* section : {"estimation", "tracking"}) {
    if (!metrics.contains(section)) continue;
    for (const auto& [state, stats] : metrics[section].items()) {
      for (const char* stat : {"mean", "std"}) {
        if (stats.contains(stat)) paths.push_back(std::string(section) + "." + state + "." + stat);
      }
    }
  }
  return paths;
}

GoldenFile ReadGolden(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open golden file");
  GoldenFile golden;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.contains("statistical")) {
      const nlohmann::json& st = j.at("statistical");
      golden.seeds = st.at("seeds").get<int>();
      golden.first_seed = st.at("first_seed").get<uint64_t>();
      golden.false_alarm_rate = st.at("false_alarm_rate").get<double>();
    } else {
      golden.abs_tolerance = j.at("tolerance").at("abs").get<double>();
      golden.rel_tolerance = j.at("tolerance").at("rel").get<double>();
    }
    golden.metrics = j.at("metrics");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": malformed golden file: " + e.what());
  }
  if (!golden.metrics.is_object()) throw InputError(path + ": 'metrics' must map metric paths to values");
  for (const auto& [metric, value] : golden.metrics.items()) {
    if (golden.seeds == 0 && !value.is_number()) {
      throw InputError(path + ": golden metric '" + metric + "' is not a number");
    }
    if (golden.seeds > 0) {
      const bool ok = value.is_object() && value.contains("mean") && value["mean"].is_number() &&
                      value.contains("std") && value["std"].is_number() && value.contains("n") &&
                      value["n"].is_number_integer() && value["n"].get<long long>() >= 2;
      if (!ok) throw InputError(path + ": statistical golden metric '" + metric + "' needs n >= 2, mean and std");
    }
  }
  if (golden.seeds > 0 && !(golden.false_alarm_rate > 0.0 && golden.false_alarm_rate < 1.0)) {
    throw InputError(path + ": false_alarm_rate must be in (0, 1)");
  }
  return golden;
}

GoldenFile MakeGolden(const nlohmann::json& metrics, const GoldenFile& previous) {
  GoldenFile golden = previous;
  golden.seeds = 0;
  golden.metrics = nlohmann::json::object();
  for (const std::string& p : GoldenMetricPaths(metrics)) golden.metrics[p] = MetricOr(metrics, p);
  return golden;
}

GoldenFile MakeStatisticalGolden(const std::vector<nlohmann::json>& runs, const GoldenSettings& settings,
                                 const GoldenFile& previous) {
  HEXSIM_CHECK(!runs.empty());
  GoldenFile golden = previous;
  golden.seeds = settings.seeds;
  golden.first_seed = settings.first_seed;
  golden.false_alarm_rate = settings.false_alarm_rate;
  golden.metrics = nlohmann::json::object();
  for (const std::string& p : settings.metrics.empty() ? GoldenMetricPaths(runs.front()) : settings.metrics) {
    std::vector<double> values;
    for (const nlohmann::json& m : runs) values.push_back(MetricOr(m, p));
    const SampleSummary sum = Summarize(values);
    if (sum.n < 2 && settings.metrics.empty()) continue;  // a metric most seeds lack cannot be compared
    if (sum.n < 2) throw InputError("golden.metrics: " + p + " is missing from the runs' metrics");
    golden.metrics[p] = {{"n", sum.n}, {"mean", sum.mean}, {"std", sum.std}, {"values", values}};
  }
  return golden;
}

void WriteGolden(const std::string& path, const GoldenFile& golden) {
  nlohmann::json j;
  if (golden.seeds > 0) {
    j["statistical"] = {{"seeds", golden.seeds},
                        {"first_seed", golden.first_seed},
                        {"false_alarm_rate", golden.false_alarm_rate}};
  } else {
    j["tolerance"] = {{"abs", golden.abs_tolerance}, {"rel", golden.rel_tolerance}};
  }
  j["metrics"] = golden.metrics;
  wire::WriteWholeFile(path, j.dump(2) + "\n");
}

std::vector<std::string> CompareWithGolden(const nlohmann::json& metrics,
                                           const GoldenFile& golden) {
  std::vector<std::string> failures;
  for (const auto& [path, value] : golden.metrics.items()) {
    double now = 0.0;
    if (!LookupMetric(metrics, path, &now)) {
      failures.push_back("golden " + path + ": missing from metrics");
      continue;
    }
    const double g = value.get<double>();
    const double band = golden.abs_tolerance + golden.rel_tolerance * std::fabs(g);
    if (!(std::fabs(now - g) <= band)) {
      std::ostringstream text;
      text << "golden " << path << " = " << now << ", golden " << g << " +- " << band;
      failures.push_back(text.str());
    }
  }
  return failures;
}

std::vector<std::string> CompareWithStatisticalGolden(const std::vector<nlohmann::json>& runs,
                                                      const GoldenFile& golden, bool same_seeds,
                                                      std::vector<std::string>* report) {
  HEXSIM_CHECK(report != nullptr && golden.seeds > 0);
  std::vector<std::string> alarms;
  const double alpha = golden.false_alarm_rate / static_cast<double>(std::max<size_t>(1, golden.metrics.size()));
  for (const auto& [path, g] : golden.metrics.items()) {
    std::vector<double> values;
    for (const nlohmann::json& m : runs) values.push_back(MetricOr(m, path));
    const SampleSummary now = Summarize(values);
    std::ostringstream text;
    text << "golden " << path << ": ";
    if (now.n < 2) {
      text << now.n << " of " << runs.size() << " seeds have it";
      alarms.push_back(text.str());
      report->push_back(text.str());
      continue;
    }
    const double old_mean = g["mean"].get<double>(), old_std = g["std"].get<double>();
    const size_t old_n = g["n"].get<size_t>();
    // The golden's own seeds again: the paired test of the per-seed differences (the
    // seeds' common noise cancels); other seeds: Welch's test of two samples.
    std::vector<double> differences;
    const nlohmann::json& old_values = g.contains("values") ? g["values"] : nlohmann::json();
    const bool paired = same_seeds && now.n == values.size() && old_values.is_array() &&
                        old_values.size() == values.size() &&
                        std::all_of(old_values.begin(), old_values.end(),
                                    [](const nlohmann::json& v) { return v.is_number() && std::isfinite(v.get<double>()); });
    if (paired) {
      for (size_t k = 0; k < values.size(); ++k) differences.push_back(values[k] - old_values[k].get<double>());
    }
    const TTestResult w = paired ? PairedTTest(differences, alpha)
                                 : WelchTTest(old_mean, old_std, old_n, now.mean, now.std, now.n, alpha);
    text.precision(4);
    text << "mean " << now.mean << " (std " << now.std << ", " << now.n << " seeds), golden " << old_mean << " (std "
         << old_std << ", " << old_n << "): difference " << now.mean - old_mean << ", " << 100.0 * (1.0 - alpha)
         << " % interval [" << w.diff_lo << ", " << w.diff_hi << "], " << (paired ? "paired, " : "Welch, ")
         << "p = " << w.p_value;
    const bool alarm = w.p_value < alpha;
    if (alarm) {
      text << " < " << alpha;
      alarms.push_back(text.str());
    }
    report->push_back(text.str());
  }
  return alarms;
}

std::vector<std::string> FindScenarios(const std::vector<std::string>& paths) {
  std::vector<std::string> found;
  for (const std::string& p : paths) {
    if (fs::is_regular_file(p)) {
      found.push_back(p);
    } else if (fs::is_directory(p)) {
      for (const auto& entry : fs::recursive_directory_iterator(p)) {
        if (entry.is_regular_file() && entry.path().extension() == ".yaml" &&
            !IsScenarioCompanionFile(entry.path().string())) {
          found.push_back(entry.path().string());
        }
      }
    } else {
      throw InputError(p + ": no such scenario file or folder");
    }
  }
  std::sort(found.begin(), found.end());
  return found;
}

namespace {

// One run's own verdict: its metrics (null when it wrote none) and its failures, which
// include an exit code that disagrees with its metrics (0 for a pass, 1 for failed
// bounds; anything else: hexfsw lost, bad input, a crash).
std::vector<std::string> RunVerdict(const std::string& run_dir, const ChildExit& exit, nlohmann::json* metrics) {
  std::vector<std::string> failures;
  std::ifstream in(run_dir + "/metrics.json");
  if (in) {
    try {
      *metrics = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
      failures.push_back(std::string("metrics.json unreadable: ") + e.what());
    }
  } else {
    failures.push_back("no metrics.json (hexsim run " + exit.Describe() + "): " +
                       TailOfFile(run_dir + "/hexsim.stderr", 3));
  }
  if (metrics->contains("failed")) {
    for (const auto& f : (*metrics)["failed"]) failures.push_back(f.get<std::string>());
  }
  if (!metrics->is_null() && !ExitMatchesVerdict(exit, metrics->value("pass", false))) {
    failures.push_back("hexsim run ended with " + exit.Describe() + ": " + TailOfFile(run_dir + "/hexsim.stderr", 3));
  }
  return failures;
}

// The mean over runs of a metric (NaN when none has it).
double MeanOver(const std::vector<nlohmann::json>& runs, const std::string& path) {
  std::vector<double> values;
  for (const nlohmann::json& m : runs) values.push_back(MetricOr(m, path));
  return Summarize(values).mean;
}

}  // namespace

int RunSuite(const SuiteOptions& options) {
  const std::vector<std::string> scenarios = FindScenarios(options.paths);
  if (scenarios.empty()) {
    std::cerr << "hexsim test: no scenario files found\n";
    return 1;
  }
  fs::create_directories(options.out_dir);
  std::vector<Case> cases(scenarios.size());
  struct Job {
    size_t scenario;
    long long seed;  // -1: the scenario's own
    std::string run_dir;
    ChildExit exit;
  };
  std::vector<Job> jobs;
  for (size_t i = 0; i < scenarios.size(); ++i) {
    Case& c = cases[i];
    c.scenario = scenarios[i];
    c.name = fs::path(scenarios[i]).stem().string();
    // Runs of same-named scenarios in different folders must not collide.
    c.run_dir = options.out_dir + "/" + std::to_string(i) + "_" + c.name;
    // A statistical golden flies its seeds; a scenario that does not load flies once
    // and reports its error.
    try {
      c.golden = LoadScenario(c.scenario).golden;
    } catch (const std::exception&) {
    }
    if (c.golden.seeds > 0) {
      const uint64_t first = options.seed_base >= 0 ? static_cast<uint64_t>(options.seed_base) : c.golden.first_seed;
      for (int k = 0; k < c.golden.seeds; ++k) {
        const uint64_t seed = first + static_cast<uint64_t>(k);
        jobs.push_back({i, static_cast<long long>(seed), c.run_dir + "/seed_" + std::to_string(seed), {}});
      }
    } else {
      jobs.push_back({i, -1, c.run_dir, {}});
    }
  }

  // Run up to `jobs` runs at once, each as its own hexsim process, each in an empty run
  // directory (nothing an earlier run left can be read as this run's).
  RunProcessPool(
      jobs.size(), options.jobs, 0.0,
      [&](size_t j) {
        const Job& job = jobs[j];
        std::error_code ignored;
        fs::remove_all(job.run_dir, ignored);
        fs::create_directories(job.run_dir);
        std::vector<std::string> argv = {options.hexsim_path, "run", cases[job.scenario].scenario, "--out", job.run_dir};
        if (job.seed >= 0) {
          argv.push_back("--seed");
          argv.push_back(std::to_string(job.seed));
        }
        if (!options.fsw_path.empty()) {
          argv.push_back("--fsw");
          argv.push_back(options.fsw_path);
        }
        if (!options.gs_key_path.empty()) {
          argv.push_back("--gs-key");
          argv.push_back(options.gs_key_path);
        }
        if (options.insecure_gs) argv.push_back("--insecure-gs");
        return std::make_unique<ChildProcess>(argv, job.run_dir + "/hexsim.stdout", job.run_dir + "/hexsim.stderr");
      },
      [&](size_t j, const PoolJobEnd& end) {
        jobs[j].exit = end.exit;
        cases[jobs[j].scenario].wall_s += end.wall_s;
      });

  // Verdicts: each run's result and expect bounds (in metrics.json), then the golden:
  // bands around one run's metrics, or a two-sample test against a golden distribution.
  int failed = 0;
  bool golden_unwritten = false;  // exit code 4 at the end
  std::printf("%-28s %-5s %9s %9s %9s %9s %8s\n", "scenario", "pass", "est_n_std", "est_u_std",
              "trk_n_std", "trk_d_std", "rtf");
  for (size_t i = 0; i < cases.size(); ++i) {
    Case& c = cases[i];
    std::vector<nlohmann::json> runs;
    for (const Job& job : jobs) {
      if (job.scenario != i) continue;
      nlohmann::json metrics;
      for (const std::string& f : RunVerdict(job.run_dir, job.exit, &metrics)) {
        c.failures.push_back(job.seed >= 0 ? "seed " + std::to_string(job.seed) + ": " + f : f);
      }
      runs.push_back(metrics);
    }
    c.metrics = runs.size() == 1 ? runs.front() : nlohmann::json();
    const bool flew = std::all_of(runs.begin(), runs.end(), [](const nlohmann::json& m) { return !m.is_null(); });
    const std::string golden_path = GoldenPathFor(c.scenario);
    // A broken golden file fails its scenario, never the whole suite.
    try {
      if (flew && c.failures.empty() && options.update_golden) {
        GoldenFile previous;
        if (fs::exists(golden_path)) previous = ReadGolden(golden_path);
        WriteGolden(golden_path, c.golden.seeds > 0 ? MakeStatisticalGolden(runs, c.golden, previous)
                                                    : MakeGolden(runs.front(), previous));
      } else if (flew && fs::exists(golden_path)) {
        const GoldenFile golden = ReadGolden(golden_path);
        std::set<std::string> golden_metrics, scenario_metrics(c.golden.metrics.begin(), c.golden.metrics.end());
        for (const auto& [path, value] : golden.metrics.items()) golden_metrics.insert(path);
        const bool settings_differ = golden.seeds > 0 && c.golden.seeds > 0 &&
                                     (golden.seeds != c.golden.seeds || golden.first_seed != c.golden.first_seed ||
                                      golden.false_alarm_rate != c.golden.false_alarm_rate ||
                                      (!scenario_metrics.empty() && scenario_metrics != golden_metrics));
        if (settings_differ) {
          c.failures.push_back(golden_path + " was recorded with other golden: settings (seeds, first_seed, "
                               "false_alarm_rate or metrics) than the scenario's: rewrite it with --update-golden");
        } else if ((golden.seeds > 0) != (c.golden.seeds > 0)) {
          c.failures.push_back(golden_path + (golden.seeds > 0 ? " is statistical but the scenario flies one seed"
                                                               : " holds one run's metrics but the scenario has golden.seeds") +
                               ": rewrite it with --update-golden");
        } else {
          std::vector<std::string> report;
          const std::vector<std::string> alarms =
              golden.seeds > 0
                  ? CompareWithStatisticalGolden(runs, golden, options.seed_base < 0, &report)
                  : CompareWithGolden(runs.front(), golden);
          c.failures.insert(c.failures.end(), alarms.begin(), alarms.end());
          c.notes = report;
        }
      }
    } catch (const OutputError& e) {  // a golden file --update-golden could not write
      c.failures.push_back(e.what());
      golden_unwritten = true;
    } catch (const std::exception& e) {
      c.failures.push_back(e.what());
    }
    const bool pass = c.failures.empty();
    failed += pass ? 0 : 1;
    const std::string label = c.golden.seeds > 0 ? c.name + " (" + std::to_string(c.golden.seeds) + " seeds)" : c.name;
    std::printf("%-28s %-5s %9.4f %9.4f %9.4f %9.4f %8.1f\n", label.c_str(), pass ? "PASS" : "FAIL",
                MeanOver(runs, "estimation.n.std"), MeanOver(runs, "estimation.u.std"),
                MeanOver(runs, "tracking.n.std"), MeanOver(runs, "tracking.d.std"),
                MeanOver(runs, "realtime_factor"));
    for (const auto& f : c.failures) {
      if (!options.verbose || std::find(c.notes.begin(), c.notes.end(), f) == c.notes.end()) {
        std::printf("    %s\n", f.c_str());
      }
    }
    if (options.verbose) {
      for (const auto& n : c.notes) std::printf("    %s\n", n.c_str());
    }
  }
  std::printf("%zu passed, %d failed\n", cases.size() - failed, failed);

  // JUnit XML, one testcase per scenario.
  if (!options.junit_path.empty()) {
    std::ostringstream xml;
    xml << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuite name=\"hexsim\" tests=\""
        << cases.size() << "\" failures=\"" << failed << "\">\n";
    for (const Case& c : cases) {
      xml << "  <testcase classname=\"hexsim.scenarios\" name=\"" << XmlEscape(c.name)
          << "\" time=\"" << c.wall_s << "\">";
      if (!c.failures.empty()) {
        std::string text;
        for (const auto& f : c.failures) text += f + "\n";
        xml << "<failure message=\"" << XmlEscape(c.failures.front()) << "\">" << XmlEscape(text)
            << "</failure>";
      }
      xml << "</testcase>\n";
    }
    xml << "</testsuite>\n";
    try {
      wire::WriteWholeFile(options.junit_path, xml.str());
    } catch (const OutputError& e) {
      std::cerr << "hexsim test: " << e.what() << "\n";
      return 4;
    }
  }
  if (golden_unwritten) return 4;
  return failed == 0 ? 0 : 1;
}

}  // namespace hexsim::app
