// hexsim: the software-in-the-loop simulator's one command-line tool.
#include <CLI/CLI.hpp>
#include <iostream>

#include "sim/app/bench_command.h"
#include "sim/app/export_command.h"
#include "sim/app/fc_emulator_command.h"
#include "sim/app/gs_emulator_command.h"
#include "sim/app/paper_command.h"
#include "sim/app/render_command.h"
#include "sim/app/replay_command.h"
#include "sim/app/report_command.h"
#include "sim/app/run_command.h"
#include "sim/app/sweep_command.h"
#include "sim/app/test_command.h"
#include "sim/app/tune_command.h"

int main(int argc, char** argv) {
  using namespace hexsim::app;
  CLI::App app{"hexsim: software-in-the-loop simulator for the MikroKopter HexaKopter"};
  app.require_subcommand(1);

  RunOptions run;
  CLI::App* run_cmd = SetupRun(app, &run);
  SuiteOptions suite;
  CLI::App* test_cmd = SetupTest(app, &suite);
  ReportOptions report;
  CLI::App* report_cmd = SetupReport(app, &report);
  RenderOptions render;
  CLI::App* render_cmd = SetupRender(app, &render);
  BenchOptions bench;
  CLI::App* bench_cmd = SetupBench(app, &bench);
  FcEmulatorOptions fc_emulator;
  CLI::App* fc_emulator_cmd = SetupFcEmulator(app, &fc_emulator);
  GsEmulatorOptions gs_emulator;
  CLI::App* gs_emulator_cmd = SetupGsEmulator(app, &gs_emulator);
  SweepOptions sweep;
  CLI::App* sweep_cmd = SetupSweep(app, &sweep);
  ExportOptions export_options;
  CLI::App* export_cmd = SetupExport(app, &export_options);
  PaperOptions paper;
  CLI::App* paper_cmd = SetupPaper(app, &paper);
  ReplayOptions replay;
  CLI::App* replay_cmd = SetupReplay(app, &replay);
  TuneOptions tune;
  CLI::App* tune_cmd = SetupTune(app, &tune);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Bad flags are bad input: exit code 2, as for a bad scenario.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (*run_cmd) return RunRun(run);
  if (*test_cmd) return RunSuite(suite);
  if (*report_cmd) return RunReport(report);
  if (*render_cmd) return RunRender(render);
  if (*bench_cmd) return RunBench(bench);
  if (*fc_emulator_cmd) return RunFcEmulator(fc_emulator);
  if (*gs_emulator_cmd) return RunGsEmulator(gs_emulator);
  if (*sweep_cmd) return RunSweepCommand(sweep);
  if (*export_cmd) return RunExport(export_options);
  if (*paper_cmd) return RunPaper(paper);
  if (*replay_cmd) return RunReplay(replay);
  if (*tune_cmd) return RunTuneCommand(tune);
  return 2;
}
