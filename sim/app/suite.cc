#include "sim/app/suite.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "sim/app/child_process.h"
#include "sim/app/metrics.h"
#include "sim/app/scenario.h"
#include "bridge/wire/check.h"
#include "sim/app/wall_clock.h"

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

// One scenario's run and verdict.
struct Case {
  std::string scenario;
  std::string name;
  std::string run_dir;
  std::unique_ptr<ChildProcess> process;
  ChildExit exit;
  nlohmann::json metrics;
  std::vector<std::string> failures;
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
    golden.abs_tolerance = j.at("tolerance").at("abs").get<double>();
    golden.rel_tolerance = j.at("tolerance").at("rel").get<double>();
    golden.metrics = j.at("metrics");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": malformed golden file: " + e.what());
  }
  if (!golden.metrics.is_object()) {
    throw InputError(path + ": 'metrics' must map metric paths to numbers");
  }
  for (const auto& [metric, value] : golden.metrics.items()) {
    if (!value.is_number()) {
      throw InputError(path + ": golden metric '" + metric + "' is not a number");
    }
  }
  return golden;
}

GoldenFile MakeGolden(const nlohmann::json& metrics, const GoldenFile& previous) {
  GoldenFile golden = previous;
  golden.metrics = nlohmann::json::object();
  for (const std::string& p : GoldenMetricPaths(metrics)) golden.metrics[p] = MetricOr(metrics, p);
  return golden;
}

void WriteGolden(const std::string& path, const GoldenFile& golden) {
  const nlohmann::json j = {
      {"tolerance", {{"abs", golden.abs_tolerance}, {"rel", golden.rel_tolerance}}},
      {"metrics", golden.metrics}};
  std::ofstream out(path);
  out << std::setw(2) << j << "\n";
  if (!out) throw std::runtime_error("cannot write golden file " + path);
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

std::vector<std::string> FindScenarios(const std::vector<std::string>& paths) {
  std::vector<std::string> found;
  for (const std::string& p : paths) {
    if (fs::is_regular_file(p)) {
      found.push_back(p);
    } else if (fs::is_directory(p)) {
      for (const auto& entry : fs::recursive_directory_iterator(p)) {
        if (entry.is_regular_file() && entry.path().extension() == ".yaml" && !IsSweepFile(entry.path().string())) {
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

int RunSuite(const SuiteOptions& options) {
  const std::vector<std::string> scenarios = FindScenarios(options.paths);
  if (scenarios.empty()) {
    std::cerr << "hexsim test: no scenario files found\n";
    return 1;
  }
  fs::create_directories(options.out_dir);
  std::vector<Case> cases(scenarios.size());
  for (size_t i = 0; i < scenarios.size(); ++i) {
    cases[i].scenario = scenarios[i];
    cases[i].name = fs::path(scenarios[i]).stem().string();
    // Runs of same-named scenarios in different folders must not collide.
    cases[i].run_dir = options.out_dir + "/" + std::to_string(i) + "_" + cases[i].name;
  }

  // Run up to `jobs` scenarios at once, each as its own hexsim process.
  size_t next = 0, done = 0;
  std::vector<size_t> running;
  std::vector<double> started(cases.size(), 0.0);
  while (done < cases.size()) {
    while (running.size() < static_cast<size_t>(std::max(1, options.jobs)) && next < cases.size()) {
      Case& c = cases[next];
      fs::create_directories(c.run_dir);
      // A metrics.json left by an earlier run in this folder must not be read as this
      // run's verdict.
      std::error_code ignored;
      fs::remove(c.run_dir + "/metrics.json", ignored);
      std::vector<std::string> argv = {options.hexsim_path, "run", c.scenario, "--out", c.run_dir};
      if (!options.fsw_path.empty()) {
        argv.push_back("--fsw");
        argv.push_back(options.fsw_path);
      }
      c.process = std::make_unique<ChildProcess>(argv, c.run_dir + "/hexsim.stdout",
                                                 c.run_dir + "/hexsim.stderr");
      started[next] = WallNow_s();
      running.push_back(next++);
    }
    for (auto it = running.begin(); it != running.end();) {
      Case& c = cases[*it];
      if (c.process->Poll(&c.exit)) {
        c.wall_s = WallNow_s() - started[*it];
        ++done;
        it = running.erase(it);
      } else {
        ++it;
      }
    }
    usleep(20000);
  }

  // Verdicts: run result, expect bounds (in metrics.json), golden bands.
  int failed = 0;
  std::printf("%-28s %-5s %9s %9s %9s %9s %8s\n", "scenario", "pass", "est_n_std", "est_u_std",
              "trk_n_std", "trk_d_std", "rtf");
  for (Case& c : cases) {
    std::ifstream in(c.run_dir + "/metrics.json");
    if (in) {
      try {
        c.metrics = nlohmann::json::parse(in);
      } catch (const nlohmann::json::exception& e) {
        c.failures.push_back(std::string("metrics.json unreadable: ") + e.what());
      }
    } else {
      c.failures.push_back("no metrics.json (hexsim run " + c.exit.Describe() + "): " +
                           TailOfFile(c.run_dir + "/hexsim.stderr", 3));
    }
    if (c.metrics.contains("failed")) {
      for (const auto& f : c.metrics["failed"]) c.failures.push_back(f.get<std::string>());
    }
    // The run's own verdict must agree: exit code 0 for a pass, 1 for failed bounds;
    // anything else (hexfsw lost, bad input, a crash) fails the scenario.
    if (!c.metrics.is_null()) {
      const int expected_code = c.metrics.value("pass", false) ? 0 : 1;
      if (!c.exit.exited || c.exit.code != expected_code) {
        c.failures.push_back("hexsim run ended with " + c.exit.Describe() + ": " +
                             TailOfFile(c.run_dir + "/hexsim.stderr", 3));
      }
    }
    const std::string golden_path = GoldenPathFor(c.scenario);
    // A broken golden file fails its scenario, never the whole suite.
    try {
      if (!c.metrics.is_null() && c.failures.empty() && options.update_golden) {
        GoldenFile previous;
        if (fs::exists(golden_path)) previous = ReadGolden(golden_path);
        WriteGolden(golden_path, MakeGolden(c.metrics, previous));
      } else if (!c.metrics.is_null() && fs::exists(golden_path)) {
        for (const auto& f : CompareWithGolden(c.metrics, ReadGolden(golden_path))) {
          c.failures.push_back(f);
        }
      }
    } catch (const std::exception& e) {
      c.failures.push_back(e.what());
    }
    const bool pass = c.failures.empty();
    failed += pass ? 0 : 1;
    std::printf("%-28s %-5s %9.4f %9.4f %9.4f %9.4f %8.1f\n", c.name.c_str(),
                pass ? "PASS" : "FAIL", MetricOr(c.metrics, "estimation.n.std"),
                MetricOr(c.metrics, "estimation.u.std"), MetricOr(c.metrics, "tracking.n.std"),
                MetricOr(c.metrics, "tracking.d.std"), MetricOr(c.metrics, "realtime_factor"));
    for (const auto& f : c.failures) std::printf("    %s\n", f.c_str());
  }
  std::printf("%zu passed, %d failed\n", cases.size() - failed, failed);

  // JUnit XML, one testcase per scenario.
  if (!options.junit_path.empty()) {
    std::ofstream xml(options.junit_path);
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
    if (!xml) std::cerr << "hexsim test: cannot write " << options.junit_path << "\n";
  }
  return failed == 0 ? 0 : 1;
}

}  // namespace hexsim::app
