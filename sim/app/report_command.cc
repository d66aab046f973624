#include "sim/app/report_command.h"

#include <sys/wait.h>
#include <unistd.h>

#include <iostream>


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
  cmd->callback([cmd, options] {
    if (options->run_dir.empty() == options->compare.empty()) {
      throw CLI::ValidationError("report", "give either RUN_DIR or --compare RUN_A RUN_B");
    }
  });
  return cmd;
}

int RunReport(const ReportOptions& options) {
  std::vector<std::string> argv = {options.python,
                                   options.script.empty() ? DefaultReportScript() : options.script};
  if (!options.compare.empty()) {
    argv.push_back("--compare");
    argv.insert(argv.end(), options.compare.begin(), options.compare.end());
  } else {
    argv.push_back(options.run_dir);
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
