#include "sim/app/test_command.h"

#include "sim/app/runner.h"

namespace hexsim::app {

CLI::App* SetupTest(CLI::App& app, SuiteOptions* options) {
  CLI::App* cmd = app.add_subcommand("test", "Run a suite of scenarios against expect and golden");
  cmd->add_option("paths", options->paths, "Scenario files or folders")
      ->required()
      ->check(CLI::ExistingPath);
  cmd->add_option("--out", options->out_dir, "Where the runs go")->capture_default_str();
  cmd->add_option("--junit", options->junit_path, "Write JUnit XML here");
  cmd->add_flag("--update-golden", options->update_golden,
                "Rewrite the golden metrics of every passing scenario");
  cmd->add_option("--jobs,-j", options->jobs, "Scenarios run at once")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--fsw", options->fsw_path, "hexfsw executable")->check(CLI::ExistingFile);
  cmd->add_option("--gs-key", options->gs_key_path,
                  "Ground Station link key file for every run (default: each run's own, from its seed)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--insecure-gs", options->insecure_gs, "Fly every run's Ground Station link unsigned");

  cmd->add_option("--seed-base", options->seed_base,
                  "Statistical goldens fly their seeds from this one (a fresh block of seeds)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--verbose,-v", options->verbose, "Print every metric's comparison with a statistical golden");
  cmd->callback([options] { options->hexsim_path = SelfExecutablePath(); });
  return cmd;
}

}  // namespace hexsim::app
