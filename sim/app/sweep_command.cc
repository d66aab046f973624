#include "sim/app/sweep_command.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>

#include "bridge/wire/check.h"
#include "bridge/wire/line_file.h"
#include "sim/app/child_process.h"
#include "sim/app/runner.h"
#include "sim/app/slurm_script.h"
#include "sim/app/sweep.h"

namespace hexsim::app {
namespace fs = std::filesystem;
namespace {

std::string DefaultSweepReportScript() { return HEXSIM_SOURCE_DIR "/tools/sweep_report.py"; }

// The first line of a file ("" when there is none).
std::string ReadFirstLine(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

// Runs a program to its end with its output in files; returns how it ended.
ChildExit RunToEnd(const std::vector<std::string>& argv, const std::string& stdout_path,
                   const std::string& stderr_path) {
  ChildProcess child(argv, stdout_path, stderr_path);
  ChildExit exit;
  while (!child.Wait(3600.0, &exit)) {
  }
  return exit;
}

// summary.html from the results, when the plotting tool can run; a failure is a
// warning (the results are written already).
void WriteHtml(const SweepOptions& options, const std::string& dir) {
  if (!options.html) return;
  const std::string script = DefaultSweepReportScript();
  if (::access(options.python.c_str(), X_OK) != 0 || !fs::exists(script)) {
    std::cerr << "hexsim sweep: no summary.html (cannot run " << options.python << " " << script << ")\n";
    return;
  }
  const ChildExit exit = RunToEnd({options.python, script, dir}, dir + "/summary_html.log", dir + "/summary_html.log");
  if (!exit.exited || exit.code != 0) {
    std::cerr << "hexsim sweep: summary.html not written (" << exit.Describe() << "): "
              << TailOfFile(dir + "/summary_html.log", 3) << "\n";
  }
}

// The results table and the worst runs, on stdout.
void PrintSummary(const nlohmann::json& summary, const std::string& dir) {
  const std::string by = summary["worst_by"].get<std::string>();
  std::printf("%-24s %-10s %6s %6s %7s %17s   %s: mean p95 max\n", "scenario", "point", "runs", "passed", "rate",
              "wilson95", by.c_str());
  for (const auto& g : summary["groups"]) {
    const auto& m = g["metrics"][by];
    auto number = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : NAN; };
    std::printf("%-24s %-10s %6zu %6zu %6.1f%% [%6.2f%%, %6.2f%%]   %.4g %.4g %.4g  %s\n",
                g["scenario"].get<std::string>().c_str(), g["point"].get<std::string>().c_str(),
                g["runs"].get<size_t>(), g["passed"].get<size_t>(), 100 * number(g["success_rate"]),
                100 * number(g["success_rate_wilson_95"][0]), 100 * number(g["success_rate_wilson_95"][1]),
                number(m["mean"]), number(m["p95"]), number(m["max"]), g["pass"].get<bool>() ? "PASS" : "FAIL");
    for (const auto& w : g["worst"]) {
      std::printf("    worst: seed %llu %s %s=%.4g  (in %s) %s\n", w["seed"].get<unsigned long long>(),
                  w["pass"].get<bool>() ? "pass" : "FAIL", by.c_str(), number(w[by]), dir.c_str(),
                  w["command"].get<std::string>().c_str());
    }
  }
  std::printf("%s: %zu runs, %zu passed; %s\n", summary["sweep"].get<std::string>().c_str(),
              summary["runs"].get<size_t>(), summary["passed"].get<size_t>(),
              summary["pass"].get<bool>() ? "PASS" : "FAIL");
}

int Merge(const SweepOptions& options, const std::string& dir) {
  const SweepVerdict verdict = MergeSweep(dir);
  if (!verdict.complete) {
    std::string list;
    for (size_t i = 0; i < verdict.missing.size() && i < 20; ++i) list += (i ? ", " : "") + std::to_string(verdict.missing[i]);
    if (verdict.missing.size() > 20) list += ", ...";
    std::cerr << "hexsim sweep: " << verdict.missing.size() << " runs have no result yet (runs " << list
              << "): run their shards, then hexsim sweep merge " << dir << "\n";
    return kSweepIncomplete;
  }
  WriteHtml(options, dir);
  PrintSummary(verdict.summary, dir);
  return verdict.pass ? kSweepPassed : kSweepRejected;
}

int RunSlurm(const SweepOptions& options, const SweepPlan& plan) {
  const std::string dir = fs::absolute(options.out_dir).lexically_normal().string();
  const int tasks = options.tasks > 0 ? options.tasks
                                      : static_cast<int>(std::min<size_t>(1000, std::max<size_t>(1, (plan.runs.size() + 15) / 16)));
  fs::create_directories(dir + "/slurm");
  const std::string script_path = dir + "/slurm/sweep.sbatch";
  {
    // The flags a local sweep passes on to its runs, for every array task's sweep.
    std::vector<std::string> run_flags;
    if (!options.fsw_path.empty()) run_flags.insert(run_flags.end(), {"--fsw", fs::absolute(options.fsw_path).string()});
    if (!options.gs_key_path.empty()) {
      run_flags.insert(run_flags.end(), {"--gs-key", fs::absolute(options.gs_key_path).string()});
    }
    if (options.insecure_gs) run_flags.push_back("--insecure-gs");
    wire::WriteWholeFile(script_path, SlurmScript(plan.name, options.hexsim_path,
                                                  fs::absolute(options.sweep_path).lexically_normal().string(), dir,
                                                  tasks, options.max_parallel, options.partition, run_flags));
  }
  if (options.dry_run) {
    std::printf("%s: %zu runs in %d array tasks: sbatch %s\n", plan.name.c_str(), plan.runs.size(), tasks,
                script_path.c_str());
    return kSweepPassed;
  }
  const std::string sbatch = FindOnPath("sbatch");
  if (sbatch.empty()) {
    std::cerr << "hexsim sweep: cannot run sbatch: no sbatch on PATH (the script is " << script_path << ")\n";
    return kSweepBadInput;
  }
  // Results of an earlier submission stay (they are skipped), their shard marks go.
  std::error_code ignored;
  fs::remove_all(dir + "/shards", ignored);
  fs::remove(dir + "/slurm/sbatch.out", ignored);
  fs::remove(dir + "/slurm/sbatch.err", ignored);
  std::printf("%s: submitting %zu runs as %d array tasks (sbatch --wait %s)\n", plan.name.c_str(), plan.runs.size(),
              tasks, script_path.c_str());
  std::fflush(stdout);
  ChildExit exit;
  try {
    exit = RunToEnd({sbatch, "--wait", script_path}, dir + "/slurm/sbatch.out", dir + "/slurm/sbatch.err");
  } catch (const std::runtime_error& e) {
    std::cerr << "hexsim sweep: cannot run sbatch: " << e.what() << "\n";
    return kSweepBadInput;
  }
  // A job Slurm refused (no such partition, a limit) has no task to wait for.
  if (ReadFirstLine(dir + "/slurm/sbatch.out").rfind("Submitted batch job", 0) != 0) {
    std::cerr << "hexsim sweep: sbatch did not submit " << script_path << " (" << exit.Describe()
              << "): " << TailOfFile(dir + "/slurm/sbatch.err", 3) << "\n";
    return kSweepBadInput;
  }
  std::string failed;
  int failed_count = 0;
  for (int task = 0; task < tasks; ++task) {
    if (!fs::exists(dir + "/shards/" + std::to_string(task) + "-of-" + std::to_string(tasks) + ".json")) {
      failed += (failed.empty() ? "" : ", ") + std::to_string(task);
      ++failed_count;
    }
  }
  if (failed_count > 0 || !exit.exited || exit.code != 0) {
    const std::string err = TailOfFile(dir + "/slurm/sbatch.err", 3);
    std::cerr << "hexsim sweep: sbatch --wait " << exit.Describe() << (err.empty() ? "" : ": " + err) << "\n";
    if (failed_count > 0) {
      std::cerr << "hexsim sweep: " << failed_count << " array tasks did not finish: " << failed
                << " (their output: " << dir << "/slurm/task_INDEX.out)\n";
    }
  }
  return Merge(options, options.out_dir);
}

}  // namespace

void ParseShard(const std::string& text, int* shard, int* shards) {
  static const std::regex kPattern(R"(^(auto|[0-9]{1,9})/([0-9]{1,9})$)");
  std::smatch match;
  if (!std::regex_match(text, match, kPattern)) throw InputError("--shard " + text + ": expected I/N or auto/N");
  const long n = std::stol(match[2]);
  if (n < 1) throw InputError("--shard " + text + ": N must be >= 1");
  long i = 0;
  if (match[1] == "auto") {
    const char* index = std::getenv("SLURM_ARRAY_TASK_ID");
    const char* name = "SLURM_ARRAY_TASK_ID";
    if (index == nullptr) {
      index = std::getenv("JOB_COMPLETION_INDEX");
      name = "JOB_COMPLETION_INDEX";
    }
    if (index == nullptr) {
      throw InputError("--shard " + text + ": neither SLURM_ARRAY_TASK_ID nor JOB_COMPLETION_INDEX is set");
    }
    const std::string value = index;
    if (value.empty() || value.size() > 9 || value.find_first_not_of("0123456789") != std::string::npos) {
      throw InputError("--shard " + text + ": " + name + "=" + value + " is not a task index");
    }
    i = std::stol(value);
  } else {
    i = std::stol(match[1]);
  }
  if (i >= n) throw InputError("--shard " + text + ": shard " + std::to_string(i) + " is not below " + std::to_string(n));
  *shard = static_cast<int>(i);
  *shards = static_cast<int>(n);
}

std::string SlurmScript(const std::string& sweep_name, const std::string& hexsim_path,
                        const std::string& sweep_path, const std::string& out_dir, int tasks,
                        int max_parallel, const std::string& partition,
                        const std::vector<std::string>& run_flags) {
  std::ostringstream s;
  s << SbatchArrayHead({"Sweep " + sweep_name + ": one array task per shard; written by hexsim sweep --slurm.\n"
                        "The sweep directory must be on a file system every node shares.",
                        "hexsim-" + sweep_name, tasks, max_parallel, out_dir, "the sweep directory",
                        "slurm/task_%a.out", partition});
  s << "exec " << ShellQuote(hexsim_path) << " sweep " << ShellQuote(sweep_path) << " --out " << ShellQuote(out_dir)
    << " --shard auto/" << tasks << " --jobs 1";
  for (const std::string& flag : run_flags) s << " " << (flag.rfind("--", 0) == 0 ? flag : ShellQuote(flag));
  s << "\n";
  return s.str();
}

CLI::App* SetupSweep(CLI::App& app, SweepOptions* options) {
  CLI::App* cmd = app.add_subcommand("sweep", "Monte Carlo sweep: many seeded, dispersed runs and their statistics");
  cmd->add_option("sweep", options->sweep_path, "Sweep file (YAML)")->check(CLI::ExistingFile);
  cmd->add_option("--out", options->out_dir, "Sweep directory");
  cmd->add_option("--jobs,-j", options->jobs, "Runs at once")->check(CLI::Range(1, 256))->capture_default_str();
  cmd->add_option("--shard", options->shard, "Run only shard I of N (I/N, or auto/N from the array task index)");
  cmd->add_option("--fsw", options->fsw_path, "hexfsw executable for every run")->check(CLI::ExistingFile);
  cmd->add_option("--gs-key", options->gs_key_path,
                  "Ground Station link key file for every run (default: each run's own, from its seed)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--insecure-gs", options->insecure_gs, "Fly every run's Ground Station link unsigned");

  cmd->add_flag("!--no-html", options->html, "Do not write summary.html");
  cmd->add_option("--python", options->python, "Python interpreter with matplotlib")->capture_default_str();
  cmd->add_flag("--slurm", options->slurm, "Run the shards as a Slurm array job (sbatch --wait), then merge");
  cmd->add_option("--partition", options->partition, "Slurm partition");
  cmd->add_option("--max-parallel", options->max_parallel, "Array tasks at once")->check(CLI::Range(1, 100000));
  cmd->add_option("--tasks", options->tasks, "Array tasks (shards); default one per 16 runs")
      ->check(CLI::Range(1, 100000));
  cmd->add_flag("--dry-run", options->dry_run, "With --slurm: only write the sbatch script");
  CLI::App* merge = cmd->add_subcommand("merge", "Combine the shards' results of a sweep directory");
  merge->add_option("dir", options->merge_dir, "Sweep directory")->required()->check(CLI::ExistingDirectory);
  merge->add_flag("!--no-html", options->html, "Do not write summary.html");
  merge->callback([options] { options->merge = true; });
  cmd->callback([cmd, options] {
    options->hexsim_path = SelfExecutablePath();
    if (options->merge) return;
    if (options->sweep_path.empty() || options->out_dir.empty()) {
      throw CLI::ValidationError("sweep", "give SWEEP.yaml and --out DIR (or: hexsim sweep merge DIR)");
    }
    if (options->slurm && !options->shard.empty()) {
      throw CLI::ValidationError("sweep", "--slurm makes its own shards; leave out --shard");
    }
    if (!options->slurm && (options->dry_run || !options->partition.empty() || options->max_parallel > 0 ||
                            options->tasks > 0)) {
      throw CLI::ValidationError("sweep", "--partition, --max-parallel, --tasks and --dry-run go with --slurm");
    }
  });
  return cmd;
}

int RunSweepCommand(const SweepOptions& options) {
  try {
    if (options.merge) return Merge(options, options.merge_dir);
    const SweepSpec spec = ReadSweep(options.sweep_path);
    const SweepPlan plan = PlanSweep(spec);
    WritePlan(plan, options.out_dir);
    if (options.slurm) return RunSlurm(options, plan);
    SweepExecution execution;
    execution.jobs = options.jobs;
    execution.hexsim_path = options.hexsim_path;
    execution.fsw_path = options.fsw_path;
    execution.gs_key_path = options.gs_key_path;
    execution.insecure_gs = options.insecure_gs;
    execution.run_timeout_s = spec.run_timeout_s;
    if (!options.shard.empty()) ParseShard(options.shard, &execution.shard, &execution.shards);
    const SweepCounts counts = ExecuteSweep(plan, options.out_dir, execution);
    if (counts.skipped > 0) {
      std::printf("%s: %zu of %zu runs were done already (kept)\n", plan.name.c_str(), counts.skipped, counts.runs);
    }
    if (!options.shard.empty()) {
      std::printf("%s: shard %d/%d: %zu runs, %zu failed\n", plan.name.c_str(), execution.shard, execution.shards,
                  counts.runs, counts.failed);
      return kSweepPassed;
    }
    return Merge(options, options.out_dir);
  } catch (const OutputError& e) {
    std::cerr << "hexsim sweep: " << e.what() << "\n";
    return kSweepCannotWrite;
  } catch (const InputError& e) {
    std::cerr << "hexsim sweep: " << e.what() << "\n";
    return kSweepBadInput;
  } catch (const std::exception& e) {
    std::cerr << "hexsim sweep: " << e.what() << "\n";
    return kSweepBadInput;
  }
}

}  // namespace hexsim::app
