#include "sim/app/paper_command.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>

#include "bridge/wire/check.h"
#include "bridge/wire/line_file.h"
#include "sim/app/child_process.h"
#include "sim/app/paper.h"
#include "sim/app/process_pool.h"
#include "sim/app/runner.h"
#include "sim/app/scenario.h"
#include "sim/app/wall_clock.h"

namespace hexsim::app {
namespace fs = std::filesystem;
namespace {

// One run of the plan: a flight (`hexsim run SCENARIO --seed K`) or a replay of a
// flight's record (`hexsim replay RECORD ARGS`).
struct PaperJob {
  std::string name;
  uint64_t seed = 0;
  std::string dir;
  std::vector<std::string> argv;
};

// The paper folder's runs: scenario files and replay specs by run name, with the file
// each comes from (relative to the folder's parent's parent, i.e. "scenarios/paper/X").
struct PaperPlan {
  std::map<std::string, std::string> scenarios;  // name -> path
  std::map<std::string, ReplaySpec> replays;
  std::map<std::string, std::string> sources;    // name -> shown path
};

PaperPlan FindPaperRuns(const std::string& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir + ": no such paper folder");
  PaperPlan plan;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& file : files) {
    const std::string path = file.string();
    const std::string shown = "scenarios/" + fs::path(dir).filename().string() + "/" + file.filename().string();
    if (IsReplaySpecFile(path)) {
      ReplaySpec spec = LoadReplaySpec(path);
      plan.sources[spec.name] = shown;
      plan.replays[spec.name] = spec;
    } else if (!IsScenarioCompanionFile(path)) {
      const Scenario scenario = LoadScenario(path);
      plan.sources[scenario.name] = shown;
      plan.scenarios[scenario.name] = path;
    }
  }
  for (const auto& [name, spec] : plan.replays) {
    if (plan.scenarios.count(spec.of) == 0) {
      throw InputError(plan.sources[name] + ": of: '" + spec.of + "' is no scenario of " + dir);
    }
  }
  return plan;
}

// Reads one finished run's metrics.json; the failure text when it has none.
PaperRun ReadRun(const PaperJob& job, const PoolJobEnd& end) {
  PaperRun run;
  run.seed = job.seed;
  run.dir = job.dir;
  std::ifstream in(job.dir + "/metrics.json");
  if (!in) {
    const std::string tail = TailOfFile(job.dir + "/hexsim.stderr", 2);
    run.failure = "no metrics.json (" + end.exit.Describe() + (tail.empty() ? "" : ": " + tail) + ")";
    while (!run.failure.empty() && (run.failure.back() == '\n')) run.failure.pop_back();
    std::replace(run.failure.begin(), run.failure.end(), '\n', ' ');
    return run;
  }
  try {
    run.metrics = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    run.failure = std::string("metrics.json unreadable: ") + e.what();
  }
  return run;
}

// Runs `jobs` in the process pool and files each finished run under its name.
void RunJobs(const std::vector<PaperJob>& jobs, int parallel, PaperRuns* runs) {
  RunProcessPool(
      jobs.size(), parallel, 0.0,
      [&](size_t j) {
        const PaperJob& job = jobs[j];
        std::error_code ignored;
        fs::remove_all(job.dir, ignored);
        fs::create_directories(job.dir);
        return std::make_unique<ChildProcess>(job.argv, job.dir + "/hexsim.stdout", job.dir + "/hexsim.stderr");
      },
      [&](size_t j, const PoolJobEnd& end) {
        const PaperJob& job = jobs[j];
        PaperRun run = ReadRun(job, end);
        std::printf("  %-40s seed %-3llu %6.1f s  %s\n", job.name.c_str(),
                    static_cast<unsigned long long>(job.seed), end.wall_s,
                    run.failure.empty() ? "ok" : run.failure.c_str());
        std::fflush(stdout);
        std::vector<PaperRun>& seeds = (*runs)[job.name];
        seeds.push_back(std::move(run));
        std::sort(seeds.begin(), seeds.end(), [](const PaperRun& a, const PaperRun& b) { return a.seed < b.seed; });
      });
}

nlohmann::json SummaryJson(const std::vector<TableResult>& tables, const std::vector<FindingResult>& findings) {
  auto stats = [](const SampleSummary& s) {
    return nlohmann::json{{"n", s.n},
                          {"mean", s.n ? nlohmann::json(s.mean) : nlohmann::json()},
                          {"spread", s.n > 1 ? nlohmann::json(s.std) : nlohmann::json(0.0)}};
  };
  nlohmann::json out = {{"tables", nlohmann::json::array()}, {"findings", nlohmann::json::array()}};
  for (const TableResult& t : tables) {
    nlohmann::json rows = nlohmann::json::object();
    for (const TableRowResult& r : t.rows) {
      rows[r.row.state] = {{"report_mean", r.row.mean}, {"report_std", r.row.std}, {"mean", stats(r.mean)},
                           {"std", stats(r.std)},
                           {"std_ratio", std::isfinite(r.std_ratio) ? nlohmann::json(r.std_ratio) : nlohmann::json()},
                           {"within_factor_2", r.within_factor_2}};
    }
    out["tables"].push_back({{"name", t.table.name}, {"run", t.table.run}, {"seeds", t.seeds}, {"gap", t.gap},
                             {"rows", rows}});
  }
  for (const FindingResult& f : findings) {
    out["findings"].push_back({{"name", f.finding.name}, {"ours", stats(f.ours)}, {"holds", f.holds},
                               {"gap", f.gap},
                               {"report", std::isfinite(f.finding.value) ? nlohmann::json(f.finding.value)
                                                                         : nlohmann::json()}});
  }
  return out;
}

}  // namespace

std::string DefaultPaperDir() { return HEXSIM_SOURCE_DIR "/scenarios/paper"; }

CLI::App* SetupPaper(CLI::App& app, PaperOptions* options) {
  CLI::App* cmd = app.add_subcommand(
      "paper", "Fly the report's experiments (scenarios/paper) and write the page of its tables beside ours");
  cmd->add_option("--out", options->out_path, "The page to write (Markdown), e.g. docs/paper_results.md")
      ->required();
  cmd->add_option("--seeds", options->seeds, "Seeds per run")->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option("--first-seed", options->first_seed, "The first seed")->capture_default_str();
  cmd->add_option("--jobs,-j", options->jobs, "Runs at once")->check(CLI::Range(1, 64))->capture_default_str();
  cmd->add_option("--runs", options->runs_dir, "Where the runs go (RUNS/NAME/seed_K)")->capture_default_str();
  cmd->add_option("--paper-dir", options->paper_dir, "The paper scenarios, replay specs and report values")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--run", options->only, "Only this run (and the flights its replay reads); repeatable");
  cmd->add_option("--fsw", options->fsw_path, "hexfsw executable for the flights and replays")->check(CLI::ExistingFile);
  cmd->callback([options] {
    options->hexsim_path = SelfExecutablePath();
    if (options->paper_dir.empty()) options->paper_dir = DefaultPaperDir();
    options->command = "hexsim paper --out " + options->out_path + " --seeds " + std::to_string(options->seeds) +
                       " --jobs " + std::to_string(options->jobs);
    if (options->first_seed != 1) options->command += " --first-seed " + std::to_string(options->first_seed);
    for (const std::string& name : options->only) options->command += " --run " + name;
  });
  return cmd;
}

int RunPaper(const PaperOptions& options) {
  const double start_s = WallNow_s();
  PaperPlan plan;
  ReportValues values;
  try {
    plan = FindPaperRuns(options.paper_dir);
    values = LoadReportValues(options.paper_dir + "/" + kReportValuesFile);
    for (const std::string& name : options.only) {
      if (plan.scenarios.count(name) == 0 && plan.replays.count(name) == 0) {
        throw InputError("--run " + name + ": no such scenario or replay spec in " + options.paper_dir);
      }
    }
  } catch (const InputError& e) {
    std::cerr << "hexsim paper: " << e.what() << "\n";
    return kPaperBadInput;
  }

  // Which runs: all, or the ones asked for and the flights their replays read.
  std::set<std::string> wanted(options.only.begin(), options.only.end());
  for (const std::string& name : options.only) {
    if (plan.replays.count(name)) wanted.insert(plan.replays.at(name).of);
  }
  const auto in_plan = [&](const std::string& name) { return wanted.empty() || wanted.count(name) > 0; };

  std::vector<PaperJob> flights, replays;
  for (const auto& [name, path] : plan.scenarios) {
    if (!in_plan(name)) continue;
    for (int k = 0; k < options.seeds; ++k) {
      PaperJob job;
      job.name = name;
      job.seed = options.first_seed + static_cast<uint64_t>(k);
      job.dir = options.runs_dir + "/" + name + "/seed_" + std::to_string(job.seed);
      job.argv = {options.hexsim_path, "run", path, "--out", job.dir, "--seed", std::to_string(job.seed), "--quiet"};
      if (!options.fsw_path.empty()) {
        job.argv.push_back("--fsw");
        job.argv.push_back(options.fsw_path);
      }
      flights.push_back(job);
    }
  }
  for (const auto& [name, spec] : plan.replays) {
    if (!in_plan(name)) continue;
    for (int k = 0; k < options.seeds; ++k) {
      PaperJob job;
      job.name = name;
      job.seed = options.first_seed + static_cast<uint64_t>(k);
      job.dir = options.runs_dir + "/" + name + "/seed_" + std::to_string(job.seed);
      const std::string record = options.runs_dir + "/" + spec.of + "/seed_" + std::to_string(job.seed);
      job.argv = {options.hexsim_path, "replay", record, "--out", job.dir};
      job.argv.insert(job.argv.end(), spec.args.begin(), spec.args.end());
      if (!options.fsw_path.empty()) {
        job.argv.push_back("--fsw");
        job.argv.push_back(options.fsw_path);
      }
      replays.push_back(job);
    }
  }

  // Flights first, then the replays of their records.
  std::printf("hexsim paper: %zu flights, %zu replays, %d at once\n", flights.size(), replays.size(), options.jobs);
  std::fflush(stdout);
  PaperRuns runs;
  RunJobs(flights, options.jobs, &runs);
  RunJobs(replays, options.jobs, &runs);

  // The page and its figures.
  std::vector<TableResult> tables;
  std::vector<FindingResult> findings;
  try {
    for (const ReportTable& t : values.tables) {
      if (in_plan(t.run)) tables.push_back(CompareTable(t, runs));
    }
    for (const ReportFinding& f : values.findings) {
      if (std::all_of(f.runs.begin(), f.runs.end(), in_plan)) findings.push_back(EvaluateFinding(f, runs));
    }
  } catch (const InputError& e) {
    std::cerr << "hexsim paper: " << e.what() << "\n";
    return kPaperBadInput;
  }
  PaperPageInfo info;
  info.command = options.command;
  info.seeds = options.seeds;
  info.first_seed = options.first_seed;
  info.sources = plan.sources;
  const std::string page = RenderPaperPage(tables, findings, info);
  const std::string summary = SummaryJson(tables, findings).dump(2) + "\n";
  try {
    const fs::path out_path(options.out_path);
    if (out_path.has_parent_path()) fs::create_directories(out_path.parent_path());
    wire::WriteWholeFile(options.out_path, page);
    fs::create_directories(options.runs_dir);
    wire::WriteWholeFile(options.runs_dir + "/paper_results.json", summary);
  } catch (const OutputError& e) {
    std::cerr << "hexsim paper: " << e.what() << "\n";
    return kPaperCannotWrite;
  } catch (const fs::filesystem_error& e) {  // a folder that cannot be made
    std::cerr << "hexsim paper: cannot write " << options.out_path << ": " << e.code().message() << "\n";
    return kPaperCannotWrite;
  }

  // The side-by-side figures on the terminal too.
  bool gaps = false;
  for (const TableResult& t : tables) {
    std::printf("%s (%s, %zu seeds)%s\n", t.table.source.c_str(), t.table.run.c_str(), t.seeds,
                t.gap.empty() ? "" : ("  NOT MEASURED: " + t.gap).c_str());
    gaps = gaps || !t.gap.empty();
    for (const TableRowResult& r : t.rows) {
      if (r.std.n == 0) continue;
      std::printf("  %-6s report std %8.4f  ours %8.4f +- %7.4f  ratio %5.2f%s\n", r.row.label.c_str(), r.row.std,
                  r.std.mean, r.std.n > 1 ? r.std.std : 0.0, r.std_ratio, r.within_factor_2 ? "" : "  (beyond 2x)");
    }
  }
  for (const FindingResult& f : findings) {
    gaps = gaps || !f.gap.empty();
    std::printf("finding %-32s %s\n", f.finding.name.c_str(),
                !f.gap.empty() ? ("not measured: " + f.gap).c_str() : f.holds ? "holds" : "does not hold");
  }
  for (const auto& [name, seeds] : runs) {
    for (const PaperRun& r : seeds) gaps = gaps || !r.failure.empty();
  }
  std::printf("page: %s\nwall time: %.1f s\n", options.out_path.c_str(), WallNow_s() - start_s);
  return gaps ? kPaperGaps : kPaperComplete;
}

}  // namespace hexsim::app
