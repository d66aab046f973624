#include "sim/app/tune_command.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "bridge/wire/check.h"
#include "bridge/wire/line_file.h"
#include "sim/app/child_process.h"
#include "sim/app/runner.h"
#include "sim/app/slurm_script.h"
#include "sim/app/tune.h"
#include "sim/app/wall_clock.h"

namespace hexsim::app {
namespace fs = std::filesystem;
namespace {

std::string DriverScript() { return HEXSIM_SOURCE_DIR "/tools/tune_study.py"; }
std::string DefaultPythonPath() { return HEXSIM_PYTHON_DIR; }

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Prints the lines beginning with "trial " that the workers' logs gained since the last
// call (`offsets` remembers how far each was read).
void EchoTrialLines(const std::vector<std::string>& logs, std::vector<std::streamoff>* offsets) {
  for (size_t i = 0; i < logs.size(); ++i) {
    std::ifstream in(logs[i]);
    if (!in) continue;
    in.seekg((*offsets)[i]);
    std::string line;
    std::streamoff consumed = (*offsets)[i];
    while (std::getline(in, line)) {
      if (in.eof()) break;  // an unfinished line: read it whole next time
      consumed += static_cast<std::streamoff>(line.size() + 1);
      if (line.rfind("trial ", 0) == 0) std::printf("%s\n", line.c_str());
    }
    (*offsets)[i] = consumed;
  }
  std::fflush(stdout);
}

// Runs one driver step to its end, output appended to `log`; returns how it ended.
ChildExit RunStep(const TuneOptions& options, const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> argv = {options.python, DriverScript()};
  argv.insert(argv.end(), args.begin(), args.end());
  ChildProcess child(argv, log, log);
  ChildExit exit;
  while (!child.Wait(3600.0, &exit)) {
  }
  return exit;
}

// The local workers: `jobs` driver processes sharing the study's journal.
bool RunLocalWorkers(const TuneOptions& options, const std::string& dir) {
  std::vector<std::unique_ptr<ChildProcess>> workers;
  std::vector<std::string> logs;
  for (int i = 0; i < options.jobs; ++i) {
    logs.push_back(dir + "/workers/worker_" + std::to_string(i) + ".log");
    std::error_code ignored;
    fs::remove(logs.back(), ignored);
    workers.push_back(std::make_unique<ChildProcess>(
        std::vector<std::string>{options.python, DriverScript(), "worker", dir, "--worker", std::to_string(i)}, logs.back(), logs.back()));
  }
  std::vector<std::streamoff> offsets(logs.size(), 0);
  bool all_ok = true;
  std::vector<bool> ended(workers.size(), false);
  size_t running = workers.size();
  while (running > 0) {
    for (size_t i = 0; i < workers.size(); ++i) {
      ChildExit exit;
      if (ended[i] || !workers[i]->Wait(0.5, &exit)) continue;
      ended[i] = true;
      --running;
      if (!exit.exited || exit.code != 0) {
        all_ok = false;
        std::cerr << "hexsim tune: worker " << i << " ended with " << exit.Describe() << ": "
                  << TailOfFile(logs[i], 5) << "\n";
      }
    }
    EchoTrialLines(logs, &offsets);
  }
  EchoTrialLines(logs, &offsets);
  return all_ok;
}

// The Slurm workers: an array job, waited for with sbatch --wait.
int RunSlurmWorkers(const TuneOptions& options, const std::string& dir, const std::string& name,
                    const std::string& python_path) {
  const std::string script_path = dir + "/workers/tune.sbatch";
  wire::WriteWholeFile(script_path, TuneSlurmScript(name, options.python, DriverScript(), python_path, dir,
                                                     options.jobs, options.max_parallel, options.partition));
  if (options.dry_run) {
    std::printf("%s: %d workers as an array job: sbatch %s\n", name.c_str(), options.jobs, script_path.c_str());
    return 0;
  }
  const std::string sbatch = FindOnPath("sbatch");
  if (sbatch.empty()) {
    std::cerr << "hexsim tune: cannot run sbatch: no sbatch on PATH (the script is " << script_path << ")\n";
    return kTuneBadInput;
  }
  std::printf("%s: submitting %d workers as an array job (sbatch --wait %s)\n", name.c_str(), options.jobs,
              script_path.c_str());
  std::fflush(stdout);
  ChildProcess child({sbatch, "--wait", script_path}, dir + "/workers/sbatch.out", dir + "/workers/sbatch.err");
  ChildExit exit;
  while (!child.Wait(3600.0, &exit)) {
  }
  if (ReadText(dir + "/workers/sbatch.out").rfind("Submitted batch job", 0) != 0) {
    std::cerr << "hexsim tune: sbatch did not submit " << script_path << " (" << exit.Describe()
              << "): " << TailOfFile(dir + "/workers/sbatch.err", 3) << "\n";
    return kTuneBadInput;
  }
  if (!exit.exited || exit.code != 0) {
    std::cerr << "hexsim tune: sbatch --wait " << exit.Describe() << " (task output: " << dir
              << "/workers/slurm_INDEX.out); the trials that finished are kept\n";
  }
  return 0;
}

double NumberAt(const nlohmann::json& j, const std::vector<const char*>& path) {
  const nlohmann::json* node = &j;
  for (const char* key : path) {
    if (!node->is_object() || !node->contains(key)) return NAN;
    node = &(*node)[key];
  }
  return node->is_number() ? node->get<double>() : NAN;
}

// "best lower" / "best higher" (for the objective's metric: better / worse), or "".
std::string Verdict(const nlohmann::json& entry, bool objective) {
  if (entry.value("best_lower", false)) return objective ? "  best better" : "  best lower";
  if (entry.value("best_higher", false)) return objective ? "  best worse" : "  best higher";
  return "";
}

// The result lines: start and best objective, the validation's means and p-values.
void PrintResult(const nlohmann::json& best, const nlohmann::json& comparison, const std::string& metric,
                 const std::string& dir) {
  std::printf("study %s: %d trials (%d complete), %.1f trials/min with %d workers\n",
              best.value("study", std::string()).c_str(), best.value("trials", 0), best.value("complete", 0),
              NumberAt(best, {"trials_per_minute"}), best.value("workers", 0));
  std::printf("objective: start %.5g (trial %d), best %.5g (trial %d)\n", NumberAt(best, {"start_objective"}),
              best.value("start_trial", -1), NumberAt(best, {"best_objective"}), best.value("best_trial", -1));
  for (const auto& [m, entry] : comparison["metrics"].items()) {
    std::printf("validation %-24s start %.5g +- %.3g  best %.5g +- %.3g  (n %d, %d)  paired p = %.3g  Welch p = %.3g%s\n",
                m.c_str(), NumberAt(entry, {"start", "mean"}), NumberAt(entry, {"start", "std"}),
                NumberAt(entry, {"best", "mean"}), NumberAt(entry, {"best", "std"}),
                entry["start"].value("n", 0), entry["best"].value("n", 0), NumberAt(entry, {"paired", "p_value"}),
                NumberAt(entry, {"welch", "p_value"}),
                Verdict(entry, m == metric).c_str());
  }
  std::printf("validation success: start %g/%g, best %g/%g\n", NumberAt(comparison, {"points", "start", "passed"}),
              NumberAt(comparison, {"points", "start", "runs"}), NumberAt(comparison, {"points", "best", "passed"}),
              NumberAt(comparison, {"points", "best", "runs"}));
  std::printf("%s: best.yaml, trials.csv, report.html (objective %s)\n", dir.c_str(), metric.c_str());
}

}  // namespace

std::string TuneSlurmScript(const std::string& study_name, const std::string& python, const std::string& driver,
                            const std::string& python_path, const std::string& out_dir, int workers,
                            int max_parallel, const std::string& partition) {
  std::ostringstream s;
  s << SbatchArrayHead({"Study " + study_name + ": one Optuna worker per array task; written by hexsim tune --slurm.\n"
                        "The study directory (its journal) must be on a file system every node shares.",
                        "hexsim-tune-" + study_name, workers, max_parallel, out_dir, "the study directory",
                        "workers/slurm_%a.out", partition});
  s << "export PYTHONPATH=" << ShellQuote(python_path) << "${PYTHONPATH:+:$PYTHONPATH}\n"
    << "exec " << ShellQuote(python) << " " << ShellQuote(driver) << " worker " << ShellQuote(out_dir) << "\n";
  return s.str();
}

CLI::App* SetupTune(CLI::App& app, TuneOptions* options) {
  CLI::App* cmd = app.add_subcommand("tune", "Tune hexfsw's configuration: an Optuna study over Monte Carlo flights");
  cmd->add_option("tune", options->tune_path, "Tune file (YAML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", options->out_dir, "Study directory")->required();
  cmd->add_option("--trials", options->trials, "Trials of the study (default: the tune file's)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--jobs,-j", options->jobs, "Worker processes (array tasks with --slurm)")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  cmd->add_option("--validation-jobs", options->validation_jobs, "Runs at once in the validation (default: --jobs)")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--alpha", options->alpha, "Level of the validation's t tests")
      ->check(CLI::Range(1e-9, 0.5))
      ->capture_default_str();
  cmd->add_option("--python", options->python, "Python interpreter with optuna, pandas, matplotlib")
      ->capture_default_str();
  cmd->add_option("--python-path", options->python_path, "Folder holding the hexsim module (default: this build's)")
      ->check(CLI::ExistingDirectory);
  cmd->add_flag("--slurm", options->slurm, "Run the workers as a Slurm array job (sbatch --wait)");
  cmd->add_option("--partition", options->partition, "Slurm partition");
  cmd->add_option("--max-parallel", options->max_parallel, "Array tasks at once")->check(CLI::Range(1, 100000));
  cmd->add_flag("--dry-run", options->dry_run, "With --slurm: only write the study and the sbatch script");
  cmd->callback([options] {
    options->hexsim_path = SelfExecutablePath();
    if (!options->slurm && (options->dry_run || !options->partition.empty() || options->max_parallel > 0)) {
      throw CLI::ValidationError("tune", "--partition, --max-parallel and --dry-run go with --slurm");
    }
  });
  return cmd;
}

int RunTuneCommand(const TuneOptions& options) {
  std::string dir;
  try {
    TuneSpec spec = ReadTune(options.tune_path);
    if (options.trials > 0) spec.trials = options.trials;
    dir = fs::absolute(options.out_dir).lexically_normal().string();
    if (fs::exists(dir) && !fs::is_directory(dir)) throw InputError("--out " + options.out_dir + ": not a directory");
    fs::create_directories(dir + "/workers");

    // study.json: a directory holding another study is refused; the same study resumes
    // (with any number of trials).
    nlohmann::json study = StudyJson(spec);
    study["workers"] = options.jobs;
    study["validation_jobs"] = options.validation_jobs > 0 ? options.validation_jobs : options.jobs;
    const std::string study_path = dir + "/study.json";
    if (fs::exists(study_path)) {
      nlohmann::json old = nlohmann::json::parse(ReadText(study_path), nullptr, false);
      if (old.is_object()) {
        for (const char* volatile_key : {"trials", "workers", "validation_jobs"}) {
          old.erase(volatile_key);
        }
      }
      nlohmann::json now = study;
      for (const char* volatile_key : {"trials", "workers", "validation_jobs"}) now.erase(volatile_key);
      if (old != now) {
        throw InputError(study_path + ": the directory holds another study (or the tune file changed): give a new --out");
      }
    }
    wire::WriteWholeFile(study_path, study.dump(2) + "\n");

    // The driver runs on this build's module (or --python-path), found through PYTHONPATH.
    if (::access(options.python.c_str(), X_OK) != 0) throw InputError("--python " + options.python + ": not an executable");
    const std::string python_path = options.python_path.empty() ? DefaultPythonPath() : options.python_path;
    const char* old_path = std::getenv("PYTHONPATH");
    const std::string joined = python_path + (old_path != nullptr && *old_path != '\0' ? ":" + std::string(old_path) : "");
    ::setenv("PYTHONPATH", joined.c_str(), 1);

    if (options.slurm && options.dry_run) {
      RunSlurmWorkers(options, dir, spec.name, python_path);
      return kTuneDone;
    }

    // The study: created once, the start configuration its first trial.
    const std::string driver_log = dir + "/driver.log";
    const double start_s = WallNow_s();
    ChildExit exit = RunStep(options, {"init", dir}, driver_log);
    if (!exit.exited || exit.code != 0) {
      std::cerr << "hexsim tune: the study could not be created (" << exit.Describe() << "): "
                << TailOfFile(driver_log, 5) << "\n";
      return exit.exited && exit.code == kTuneBadInput ? kTuneBadInput : kTuneFailed;
    }
    std::printf("%s: %d trials of %zu runs each, %d %s\n", spec.name.c_str(), spec.trials,
                spec.evaluation.scenarios.size() * (spec.evaluation.last_seed - spec.evaluation.first_seed + 1),
                options.jobs, options.slurm ? "array tasks" : "workers");
    std::fflush(stdout);
    if (options.slurm) {
      const int code = RunSlurmWorkers(options, dir, spec.name, python_path);
      if (code != 0) return code;
    } else if (!RunLocalWorkers(options, dir)) {
      std::cerr << "hexsim tune: a worker failed; the trials that finished are kept in " << dir << "\n";
      return kTuneFailed;
    }
    const double study_s = WallNow_s() - start_s;

    // The best against the start on the fresh seeds, then the comparison and the page.
    exit = RunStep(options, {"finish", dir, "--study-seconds", std::to_string(study_s)}, driver_log);
    if (exit.exited && exit.code == kTuneNoFeasible) {
      std::cerr << "hexsim tune: no trial met the constraints: " << TailOfFile(driver_log, 3) << "\n";
      return kTuneNoFeasible;
    }
    if (!exit.exited || exit.code != 0) {
      std::cerr << "hexsim tune: the validation failed (" << exit.Describe() << "): " << TailOfFile(driver_log, 5) << "\n";
      return kTuneFailed;
    }
    const nlohmann::json best = nlohmann::json::parse(ReadText(dir + "/best.json"), nullptr, false);
    if (!best.is_object()) throw std::runtime_error(dir + "/best.json: not written");
    std::vector<std::string> compared = {spec.metric};
    for (const char* m : {"tracking.position.rms", "attitude.max_tilt_rad"}) {
      if (m != spec.metric) compared.push_back(m);
    }
    const nlohmann::json comparison = CompareValidation(dir + "/validation", compared, options.alpha);
    wire::WriteWholeFile(dir + "/comparison.json", comparison.dump(2) + "\n");
    exit = RunStep(options, {"report", dir}, driver_log);
    if (!exit.exited || exit.code != 0) {
      std::cerr << "hexsim tune: report.html not written (" << exit.Describe() << "): " << TailOfFile(driver_log, 5)
                << "\n";
      return kTuneFailed;
    }
    PrintResult(best, comparison, spec.metric, dir);
    return kTuneDone;
  } catch (const OutputError& e) {
    std::cerr << "hexsim tune: " << e.what() << "\n";
    return kTuneCannotWrite;
  } catch (const InputError& e) {
    std::cerr << "hexsim tune: " << e.what() << "\n";
    return kTuneBadInput;
  } catch (const std::exception& e) {
    std::cerr << "hexsim tune: " << e.what() << "\n";
    return kTuneFailed;
  }
}

}  // namespace hexsim::app
