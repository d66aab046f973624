#include "sim/app/report_command.h"

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "bridge/schema/yaml_schema.h"
#include "bridge/wire/check.h"
#include "bridge/wire/line_file.h"
#include "sim/app/paper.h"
#include "sim/app/paper_command.h"

namespace hexsim::app {

std::string DefaultReportScript() { return HEXSIM_SOURCE_DIR "/tools/flight_report.py"; }

CLI::App* SetupReport(CLI::App& app, ReportOptions* options) {
  CLI::App* cmd = app.add_subcommand("report", "Make report.html and plots from a run directory");
  cmd->add_option("run_dir", options->run_dir, "Run directory")->check(CLI::ExistingDirectory);
  cmd->add_option("--compare", options->compare, "Compare two run directories (A B)")
      ->expected(2)
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", options->out, "Output HTML file");
  cmd->add_option("--python", options->python, "Python interpreter with matplotlib")
      ->capture_default_str();
  cmd->add_option("--script", options->script, "Report script (default: tools/flight_report.py)");
  cmd->add_option("--paper-values", options->paper_values,
                  "The report's values (default: scenarios/paper/report.values.yaml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--paper-run", options->paper_run,
                  "Compare as this paper run (default: the run's scenario name)");
  cmd->callback([cmd, options] {
    if (options->run_dir.empty() == options->compare.empty()) {
      throw CLI::ValidationError("report", "give either RUN_DIR or --compare RUN_A RUN_B");
    }
  });
  return cmd;
}

namespace {

// The run's scenario name (its scenario.yaml `name:`), "" when it has none.
std::string RunScenarioName(const std::string& run_dir) {
  const std::string path = run_dir + "/scenario.yaml";
  if (!std::filesystem::exists(path)) return "";
  const YAML::Node root = schema::LoadYamlFile(path);
  return root.IsMap() && root["name"] && root["name"].IsScalar() ? root["name"].as<std::string>() : "";
}

// Writes RUN_DIR/paper_comparison.json when the run is a paper run; returns its path,
// or "" when the run is none. Throws InputError for unreadable values or metrics.
std::string WritePaperComparison(const ReportOptions& options) {
  const std::string values_path =
      options.paper_values.empty() ? DefaultPaperDir() + "/" + kReportValuesFile : options.paper_values;
  const std::string name = options.paper_run.empty() ? RunScenarioName(options.run_dir) : options.paper_run;
  if (name.empty() || !std::filesystem::exists(values_path)) return "";
  const ReportValues values = LoadReportValues(values_path);
  const std::string metrics_path = options.run_dir + "/metrics.json";
  nlohmann::json metrics;
  std::ifstream in(metrics_path);
  if (!in) return "";  // the tool reports the missing metrics
  try {
    metrics = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(metrics_path + ": " + e.what());
  }
  const nlohmann::json comparison = CompareRunWithReport(values, name, options.run_dir, metrics);
  if (comparison.is_null()) return "";
  const std::string out_path = options.run_dir + "/paper_comparison.json";
  wire::WriteWholeFile(out_path, comparison.dump(2) + "\n");
  return out_path;
}

}  // namespace

int RunReport(const ReportOptions& options) {
  std::vector<std::string> argv = {options.python,
                                   options.script.empty() ? DefaultReportScript() : options.script};
  if (!options.compare.empty()) {
    argv.push_back("--compare");
    argv.insert(argv.end(), options.compare.begin(), options.compare.end());
  } else {
    argv.push_back(options.run_dir);
    try {
      const std::string comparison = WritePaperComparison(options);
      if (!comparison.empty()) {
        argv.push_back("--paper");
        argv.push_back(comparison);
      }
    } catch (const OutputError& e) {
      std::cerr << "hexsim report: " << e.what() << "\n";
      return 4;
    } catch (const InputError& e) {
      std::cerr << "hexsim report: " << e.what() << "\n";
      return 2;
    }
  }
  if (!options.out.empty()) {
    argv.push_back("--out");
    argv.push_back(options.out);
  }
  // The tool writes its own messages; run it in the foreground with our stdio.
  if (::access(options.python.c_str(), X_OK) != 0) {
    std::cerr << "hexsim report: cannot run '" << options.python
              << "' (install python3-matplotlib, or pass --python)\n";
    return 2;
  }
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 2;
}

}  // namespace hexsim::app
