// Monte Carlo sweeps (sim/app/sweep.cc): the sweep file, the plan, run records, the
// merge into runs.csv and summary.json, and real sweeps through the hexsim and hexfsw
// executables (jobs, shards, resuming, crashes and hangs).
#include "sim/app/sweep.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "bridge/wire/check.h"
#include "sim/app/child_process.h"
#include "sim/app/csv_table.h"
#include "test/sim/app/scratch_files.h"
#include "sim/app/scenario.h"
#include "test/timeout_scale.h"

namespace hexsim::app {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

using testing::ReadBytes;
using testing::WriteFile;

std::string Scratch() {
  static const std::string dir = scratch::Dir("hexsim_sweep_test");
  return dir;
}

// A short takeoff and hover (9 s).
const char kHover[] = R"(name: short_hover
duration_s: 9
seed: 2
rc: {arm_s: 0.5, throttle_unit: 220}
fsw:
  flight:
    trajectory:
      - {type: takeoff, height_m: 0.8, max_climb_speed_m_s: 0.6}
      - {type: hover, duration_s: 3600.0}
      - {type: land}
metrics: {start_s: 6}
expect:
  tracking.n.std: {max: 0.2}
)";

// A sweep file over the short hover in `dir`, with `extra` lines appended.
std::string SweepFile(const std::string& dir, const std::string& extra) {
  WriteFile(dir + "/short_hover.yaml", kHover);
  return WriteFile(dir + "/s.sweep.yaml", "name: t\nscenarios: [short_hover.yaml]\n" + extra);
}

std::string ReadError(const std::string& dir, const std::string& extra) {
  try {
    ReadSweep(SweepFile(dir, extra));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// --- Sweep files and plans --------------------------------------------------------

TEST(SweepFileTest, BadSweepFilesNameFileLineAndKey) {
  const std::string dir = Scratch() + "/bad";
  EXPECT_NE(ReadError(dir, "").find("give runs: N or seeds: [first, last]"), std::string::npos);
  EXPECT_NE(ReadError(dir, "runs: 3\nseeds: [1, 4]\n").find("one of them"), std::string::npos);
  EXPECT_NE(ReadError(dir, "seeds: [5, 4]\n").find("first <= last"), std::string::npos);
  EXPECT_NE(ReadError(dir, "runs: 3\ngrid: {duration_s: [5]}\npoints: {a: {}}\n").find("not both"),
            std::string::npos);
  EXPECT_NE(ReadError(dir, "runs: 3\ngrid: {duration_s: 5}\n").find("'duration_s' must be a non-empty list"),
            std::string::npos);
  EXPECT_NE(ReadError(dir, "runs: 3\nworst: {by: tracking.e.std}\nmetrics: [tracking.n.std]\n")
                .find("'tracking.e.std' must be one of metrics"),
            std::string::npos);
  EXPECT_NE(ReadError(dir, "runs: 3\nrunz: 4\n").find("runz"), std::string::npos);
  EXPECT_NE(ReadError(dir, "runs: 3\npoints: {a.b: {}}\n").find("'a.b' is not a point name"), std::string::npos);
  std::string wide = "runs: 3\ngrid:\n";
  for (int k = 0; k < 64; ++k) wide += "  k" + std::to_string(k) + ": [1, 2]\n";  // 2^64 points
  EXPECT_NE(ReadError(dir, wide).find("more than 100000 points"), std::string::npos);
  const std::string law = ReadError(dir, "runs: 3\ndispersions:\n  vehicle.k_F: {normal: {mean: 1}}\n");
  EXPECT_NE(law.find("s.sweep.yaml:5: dispersions.vehicle.k_F: normal needs std"), std::string::npos) << law;
  WriteFile(dir + "/s2.sweep.yaml", "name: t\nscenarios: [nowhere.yaml]\nruns: 2\n");
  try {
    ReadSweep(dir + "/s2.sweep.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nowhere.yaml: no such scenario file"), std::string::npos) << e.what();
  }
}

TEST(SweepPlanTest, AGridIsEveryCombinationAndEachCaseCarriesTheSweepsAdditions) {
  const std::string dir = Scratch() + "/plan";
  const SweepSpec spec = ReadSweep(SweepFile(dir, R"(seeds: [10, 12]
grid:
  duration_s: [8, 9]
  fsw.control.lqr.q_pos_per_m2: [[4, 4, 6], [8, 8, 12], [2, 2, 3]]
dispersions:
  vehicle.mass_kg: {normal: {scale: 1.0, std: 0.05}}
expect:
  modes.failsafe: {max: 0}
  tracking.n.std: {min: 0.001, max: 0.5}
)"));
  const SweepPlan plan = PlanSweep(spec);
  ASSERT_EQ(plan.points.size(), 6u);
  // The first key varies slowest.
  EXPECT_EQ(plan.points[0].set[0].second, "8");
  EXPECT_EQ(plan.points[2].set[0].second, "8");
  EXPECT_EQ(plan.points[3].set[0].second, "9");
  EXPECT_EQ(plan.points[1].set[1].second, "[8, 8, 12]");
  EXPECT_EQ(plan.points[5].name, "p5");
  ASSERT_EQ(plan.runs.size(), 18u);
  EXPECT_EQ(plan.runs[4].point, 1u);
  EXPECT_EQ(plan.runs[4].seed, 11u);
  EXPECT_EQ(plan.RunDir(plan.runs[4]), "runs/short_hover/p1/seed_11");
  EXPECT_EQ(plan.CaseFile(plan.runs[4]), "scenarios/short_hover.p1.yaml");
  // The case flies the point, the sweep's dispersions and its expect bound.
  const Scenario flown = LoadScenarioText(plan.case_texts[1], "case", {"seed=11"});
  EXPECT_EQ(flown.duration_s, 8.0);
  EXPECT_EQ(flown.dispersed.size(), 1u);
  bool has_failsafe_bound = false, has_own_bound = false;
  for (const ExpectBound& b : flown.expect) {
    has_failsafe_bound = has_failsafe_bound || (b.metric == "modes.failsafe" && b.max == 0.0);
    // The sweep's bound replaces the scenario's max 0.2.
    has_own_bound = has_own_bound || (b.metric == "tracking.n.std" && b.min == 0.001 && b.max == 0.5);
  }
  EXPECT_TRUE(has_failsafe_bound);
  EXPECT_TRUE(has_own_bound);
  // plan.json round trips, and holds no path of this machine.
  const std::string text = PlanJson(plan);
  EXPECT_EQ(PlanJson(ParsePlan(text, "plan.json")), text);
  EXPECT_EQ(text.find(Scratch()), std::string::npos);
}

// GIVEN every sweep file shipped in scenarios/ WHEN it is read and planned THEN it has
// runs, and every case it would fly (each scenario at each point) loads as a scenario:
// a key a point sets that no scenario has fails here, not part way through a sweep.
TEST(SweepPlanTest, EveryShippedSweepFilePlansAndEachOfItsCasesLoads) {
  int sweeps = 0;
  for (const auto& entry : fs::recursive_directory_iterator(HEXSIM_SOURCE_DIR "/scenarios")) {
    const std::string path = entry.path().string();
    if (path.size() < 11 || path.compare(path.size() - 11, 11, ".sweep.yaml") != 0) continue;
    SCOPED_TRACE(path);
    const SweepPlan plan = PlanSweep(ReadSweep(path));
    EXPECT_FALSE(plan.runs.empty());
    ASSERT_EQ(plan.case_texts.size(), plan.scenario_names.size() * plan.points.size());
    for (size_t i = 0; i < plan.case_texts.size(); ++i) {
      EXPECT_NO_THROW(LoadScenarioText(plan.case_texts[i], plan.case_files[i], {"seed=1"})) << plan.case_files[i];
    }
    ++sweeps;
  }
  EXPECT_GE(sweeps, 2);
}

TEST(SweepPlanTest, PointValuesWrittenInBlockStyleBecomeOneLineOfFlowYaml) {
  // GIVEN a point whose value is a block-style list (as a YAML emitter writes one)
  const std::string dir = Scratch() + "/block";
  const SweepSpec spec = ReadSweep(SweepFile(dir, R"(runs: 1
points:
  stiff:
    fsw.control.lqr.q_pos_per_m2:
      - 8
      - 8
      - 12
)"));
  // WHEN planned THEN the value is flow YAML and the case file loads with it
  const SweepPlan plan = PlanSweep(spec);
  ASSERT_EQ(plan.points.size(), 1u);
  EXPECT_EQ(plan.points[0].set[0].second, "[8, 8, 12]");
  const Scenario flown = LoadScenarioText(plan.case_texts[0], "case");
  EXPECT_EQ(flown.fsw["control"]["lqr"]["q_pos_per_m2"].size(), 3u);
}

// The message of the InputError that planning the sweep file `path` throws ("" when none).
std::string PlanError(const std::string& path) {
  try {
    PlanSweep(ReadSweep(path));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SweepPlanTest, ABadFswOverrideIsRefusedWhenPlannedNamingWhereItIsWritten) {
  // GIVEN a point that gives the estimator 2 camera variances where hexfsw takes 4
  const std::string dir = Scratch() + "/bad_fsw";
  const std::string point = PlanError(SweepFile(dir, "runs: 2\npoints:\n  short: {fsw.estimator.R_cam_var: [1, 2]}\n"));
  // THEN the plan is refused, naming the scenario, the point and the value it sets
  EXPECT_NE(point.find("s.sweep.yaml: scenario "), std::string::npos) << point;
  EXPECT_NE(point.find(" at point short: --set fsw.estimator.R_cam_var=[1, 2]: key 'fsw.estimator.R_cam_var': "
                       "expected a list of 4 numbers, got a list of 2"),
            std::string::npos)
      << point;
  // GIVEN a scenario whose own fsw: section has a key hexfsw does not know (line 11)
  std::string text = kHover;
  text.replace(text.find("metrics:"), 0, "  estimatr: {}\n");
  WriteFile(dir + "/typo.yaml", text);
  const std::string file = PlanError(WriteFile(dir + "/t.sweep.yaml", "name: t\nscenarios: [typo.yaml]\nruns: 2\n"));
  // THEN its file, line, column and key path are named
  EXPECT_NE(file.find("typo.yaml:11:3: key 'fsw.estimatr': unknown key"), std::string::npos) << file;
}

TEST(SweepPlanTest, ADirectoryOfAnotherSweepIsRefused) {
  const std::string dir = Scratch() + "/other";
  WritePlan(PlanSweep(ReadSweep(SweepFile(dir, "runs: 2\n"))), dir + "/out");
  WritePlan(PlanSweep(ReadSweep(SweepFile(dir, "runs: 2\n"))), dir + "/out");  // the same: fine
  try {
    WritePlan(PlanSweep(ReadSweep(SweepFile(dir, "runs: 3\n"))), dir + "/out");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("holds another sweep"), std::string::npos) << e.what();
  }
}

// --- Records and the merge ----------------------------------------------------------

// A plan of `runs` seeds of the short hover with metrics tracking.n.std and
// estimation.n.std, written to `dir`.
SweepPlan SmallPlan(const std::string& dir, int runs, const std::string& extra = "") {
  const SweepPlan plan = PlanSweep(ReadSweep(SweepFile(
      dir, "runs: " + std::to_string(runs) + "\nmetrics: [tracking.n.std, estimation.n.std]\n" + extra)));
  WritePlan(plan, dir + "/out");
  return plan;
}

// Writes the run directory of run `i` as a finished hexsim run would leave it.
void FakeRun(const SweepPlan& plan, const std::string& out, size_t i, double trk, bool pass, int code) {
  const std::string run_dir = out + "/" + plan.RunDir(plan.runs[i]);
  fs::create_directories(run_dir);
  json m;
  m["tracking"]["n"]["std"] = trk;
  m["estimation"]["n"]["std"] = 0.02;
  m["dispersed"]["vehicle"]["mass_kg"] = 1.9 + 0.01 * static_cast<double>(i);
  m["pass"] = pass;
  m["failed"] = pass ? json::array() : json::array({"tracking.n.std = 0.5 outside [-1e+300, 0.2]"});
  std::ofstream(run_dir + "/metrics.json") << m.dump();
  ChildExit exit;
  exit.exited = true;
  exit.code = code;
  std::ofstream(run_dir + "/record.json") << MakeRunRecord(plan, plan.runs[i], run_dir, exit, false).dump();
}

TEST(SweepRecordTest, ARunPassesOnlyWithPassingMetricsAndTheMatchingExitCode) {
  const std::string dir = Scratch() + "/record";
  const SweepPlan plan = SmallPlan(dir, 2);
  const std::string run_dir = dir + "/run";
  fs::create_directories(run_dir);
  std::ofstream(run_dir + "/metrics.json") << R"({"pass": true, "tracking": {"n": {"std": 0.03}},
      "dispersed": {"vehicle": {"motor_thrust_scale": {"2": 0.97}}}})";
  ChildExit ok;
  ok.exited = true;
  json r = MakeRunRecord(plan, plan.runs[1], run_dir, ok, false);
  EXPECT_TRUE(r["pass"].get<bool>());
  EXPECT_EQ(r["seed"].get<int>(), 2);
  EXPECT_EQ(r["metrics"]["tracking.n.std"].get<double>(), 0.03);
  EXPECT_TRUE(r["metrics"]["estimation.n.std"].is_null());
  EXPECT_EQ(r["dispersed"]["vehicle.motor_thrust_scale.2"].get<double>(), 0.97);
  // Passing metrics with hexfsw lost (exit 3) is a failed run.
  ChildExit lost = ok;
  lost.code = 3;
  r = MakeRunRecord(plan, plan.runs[1], run_dir, lost, false);
  EXPECT_FALSE(r["pass"].get<bool>());
  EXPECT_NE(r["failures"][0].get<std::string>().find("exit code 3"), std::string::npos);
  // A killed run.
  ChildExit killed;
  killed.signaled = true;
  killed.signal = SIGKILL;
  r = MakeRunRecord(plan, plan.runs[1], run_dir, killed, true);
  EXPECT_FALSE(r["pass"].get<bool>());
  EXPECT_EQ(r["signal"].get<int>(), SIGKILL);
  EXPECT_TRUE(r["timed_out"].get<bool>());
  // No metrics at all.
  fs::remove(run_dir + "/metrics.json");
  r = MakeRunRecord(plan, plan.runs[1], run_dir, ok, false);
  EXPECT_FALSE(r["pass"].get<bool>());
  EXPECT_NE(r["failures"][0].get<std::string>().find("no metrics.json"), std::string::npos);
}

TEST(SweepMergeTest, RunsCsvAndSummaryFromTheRecords) {
  const std::string dir = Scratch() + "/merge";
  const SweepPlan plan = SmallPlan(dir, 5, "acceptance: {min_success_rate: 0.5}\nworst: {count: 2}\n");
  const std::string out = dir + "/out";
  // Missing runs: no results, and the missing ones named.
  FakeRun(plan, out, 0, 0.03, true, 0);
  SweepVerdict v = MergeSweep(out);
  EXPECT_FALSE(v.complete);
  EXPECT_EQ(v.missing, (std::vector<size_t>{1, 2, 3, 4}));
  EXPECT_FALSE(fs::exists(out + "/runs.csv"));
  FakeRun(plan, out, 1, 0.05, true, 0);
  FakeRun(plan, out, 2, 0.5, false, 1);
  FakeRun(plan, out, 3, 0.04, true, 0);
  FakeRun(plan, out, 4, 0.07, true, 0);
  v = MergeSweep(out);
  ASSERT_TRUE(v.complete);
  const std::string csv = ReadBytes(out + "/runs.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "run,scenario,point,seed,dispersed.vehicle.mass_kg,tracking.n.std,estimation.n.std,pass,exit");
  EXPECT_NE(csv.find("\n2,short_hover,nominal,3,1.92,0.5,0.02,0,1\n"), std::string::npos) << csv;
  const json& g = v.summary["groups"][0];
  EXPECT_EQ(g["runs"].get<int>(), 5);
  EXPECT_EQ(g["passed"].get<int>(), 4);
  EXPECT_DOUBLE_EQ(g["success_rate"].get<double>(), 0.8);
  EXPECT_NEAR(g["success_rate_wilson_95"][0].get<double>(), 0.3755, 1e-4);
  EXPECT_FALSE(g["pass"].get<bool>());  // 0.38 < 0.5: five runs cannot show a 50 % rate
  EXPECT_FALSE(v.pass);
  EXPECT_DOUBLE_EQ(g["metrics"]["tracking.n.std"]["p50"].get<double>(), 0.05);
  EXPECT_EQ(g["metrics"]["tracking.n.std"]["n"].get<int>(), 5);
  // Worst: the failed run, then the largest tracking error.
  ASSERT_EQ(g["worst"].size(), 2u);
  EXPECT_EQ(g["worst"][0]["seed"].get<int>(), 3);
  EXPECT_EQ(g["worst"][1]["seed"].get<int>(), 5);
  EXPECT_EQ(g["worst"][1]["command"].get<std::string>(),
            "hexsim run scenarios/short_hover.nominal.yaml --seed 5 --out repro/short_hover_nominal_seed_5");
  EXPECT_EQ(ReadBytes(out + "/summary.json"), v.summary.dump(2) + "\n");
  // A malformed record is an error naming it.
  const std::string record = out + "/" + plan.RunDir(plan.runs[3]) + "/record.json";
  std::ofstream(record) << R"({"run": 3, "seed": 4})";
  try {
    MergeSweep(out);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(record + ": malformed run record (no pass)"), std::string::npos) << e.what();
  }
}

TEST(SweepMergeTest, RunsCsvOfListValuedGridKeysReadsBackCellForCell) {
  // GIVEN a grid whose values hold commas and quotes (runs.csv quotes those cells)
  const std::string dir = Scratch() + "/merge_quoted";
  const SweepPlan plan = SmallPlan(dir, 1,
                                   "grid:\n"
                                   "  fsw.control.lqr.q_pos_per_m2: [[4, 4, 6], [8, 8, 12]]\n"
                                   "  description: ['a \"quoted\", described hover', '']\n");
  const std::string out = dir + "/out";
  ASSERT_EQ(plan.runs.size(), 4u);
  std::vector<double> tracking;
  for (size_t i = 0; i < plan.runs.size(); ++i) {
    tracking.push_back(0.01 * static_cast<double>(i + 1));
    FakeRun(plan, out, i, tracking.back(), true, 0);
  }
  // WHEN the records are merged and runs.csv is read back
  ASSERT_TRUE(MergeSweep(out).complete);
  const std::string csv = ReadBytes(out + "/runs.csv");
  EXPECT_NE(csv.find(",\"[4, 4, 6]\",\"a \"\"quoted\"\", described hover\","), std::string::npos) << csv;
  const CsvTable table = CsvTable::Read(out + "/runs.csv");
  // THEN every cell is the value the grid gave, and the metrics stay numbers
  ASSERT_EQ(table.rows(), 4u);
  EXPECT_EQ(table.TextColumn("fsw.control.lqr.q_pos_per_m2"),
            (std::vector<std::string>{"[4, 4, 6]", "[4, 4, 6]", "[8, 8, 12]", "[8, 8, 12]"}));
  // (a point's value is its YAML text: the empty string is "", in runs.csv """""")
  EXPECT_NE(csv.find(",\"\"\"\"\"\","), std::string::npos) << csv;
  EXPECT_EQ(table.TextColumn("description"), (std::vector<std::string>{"a \"quoted\", described hover", "\"\"",
                                                                       "a \"quoted\", described hover", "\"\""}));
  EXPECT_EQ(table.Column("tracking.n.std"), tracking);  // written with round-trip digits
  EXPECT_EQ(table.Column("pass"), (std::vector<double>{1, 1, 1, 1}));
}

// --- Real sweeps -------------------------------------------------------------------

struct Command {
  int code = -1;
  std::string out, err;
};

// Runs hexsim with `args` to its end (or kills it after `kill_after_records` records
// appeared in `watch_dir`, when > 0).
Command Hexsim(const std::string& tag, const std::vector<std::string>& args, int kill_after_records = 0,
               const std::string& watch_dir = "") {
  const std::string out = Scratch() + "/" + tag + ".stdout", err = Scratch() + "/" + tag + ".stderr";
  fs::remove(out);
  fs::remove(err);
  std::vector<std::string> argv = {HEXSIM_BIN_DIR "/hexsim"};
  argv.insert(argv.end(), args.begin(), args.end());
  ChildProcess process(argv, out, err);
  ChildExit exit;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(180 * HEXSIM_TIMEOUT_SCALE);
  while (!process.Poll(&exit) && std::chrono::steady_clock::now() < deadline) {
    if (kill_after_records > 0) {
      int records = 0;
      if (fs::exists(watch_dir)) {
        for (const auto& e : fs::recursive_directory_iterator(watch_dir)) records += e.path().filename() == "record.json";
      }
      if (records >= kill_after_records) {
        exit = process.Terminate(SIGKILL, 1.0);
        break;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  Command c;
  c.code = exit.exited ? exit.code : 128 + exit.signal;
  c.out = ReadBytes(out);
  c.err = ReadBytes(err);
  return c;
}

TEST(SweepRunTest, JobsShardsAndAResumedSweepGiveTheSameBytes) {
  const std::string dir = Scratch() + "/real";
  const std::string sweep = SweepFile(dir, R"(runs: 6
dispersions:
  vehicle.mass_kg: {uniform: {scale: [0.95, 1.05]}}
  battery.initial_soc: {uniform: [0.8, 1.0]}
metrics: [tracking.n.std, estimation.n.std]
acceptance: {min_success_rate: 0.5}
)");
  const Command two = Hexsim("two", {"sweep", sweep, "--out", dir + "/two", "--jobs", "2", "--no-html"});
  ASSERT_EQ(two.code, 0) << two.out << two.err;
  EXPECT_NE(two.out.find("t: 6 runs, 6 passed; PASS"), std::string::npos) << two.out;
  const std::string csv = ReadBytes(dir + "/two/runs.csv"), summary = ReadBytes(dir + "/two/summary.json");
  // One at a time.
  ASSERT_EQ(Hexsim("one", {"sweep", sweep, "--out", dir + "/one", "--no-html"}).code, 0);
  EXPECT_EQ(ReadBytes(dir + "/one/runs.csv"), csv);
  EXPECT_EQ(ReadBytes(dir + "/one/summary.json"), summary);
  // Three shards, then the merge.
  for (const char* shard : {"2/3", "0/3", "1/3"}) {
    const Command c = Hexsim("shard", {"sweep", sweep, "--out", dir + "/shards", "--shard", shard});
    ASSERT_EQ(c.code, 0) << c.out << c.err;
  }
  ASSERT_EQ(Hexsim("merge", {"sweep", "merge", dir + "/shards", "--no-html"}).code, 0);
  EXPECT_EQ(ReadBytes(dir + "/shards/runs.csv"), csv);
  EXPECT_EQ(ReadBytes(dir + "/shards/summary.json"), summary);
  // Killed after two runs ended, then run again: the finished runs are kept.
  const Command killed = Hexsim("killed", {"sweep", sweep, "--out", dir + "/resumed", "--no-html"}, 2, dir + "/resumed");
  EXPECT_EQ(killed.code, 128 + SIGKILL);
  EXPECT_FALSE(fs::exists(dir + "/resumed/runs.csv"));
  const Command resumed = Hexsim("resumed", {"sweep", sweep, "--out", dir + "/resumed", "--jobs", "2", "--no-html"});
  ASSERT_EQ(resumed.code, 0) << resumed.out << resumed.err;
  EXPECT_NE(resumed.out.find(" of 6 runs were done already (kept)"), std::string::npos) << resumed.out;
  EXPECT_EQ(ReadBytes(dir + "/resumed/runs.csv"), csv);
  EXPECT_EQ(ReadBytes(dir + "/resumed/summary.json"), summary);
  // A merge of a directory with runs missing says which.
  for (const auto& e : fs::directory_iterator(dir + "/one/runs/short_hover/nominal")) {
    if (e.path().filename() == "seed_4") fs::remove(e.path() / "record.json");
  }
  const Command incomplete = Hexsim("incomplete", {"sweep", "merge", dir + "/one", "--no-html"});
  EXPECT_EQ(incomplete.code, 3);
  EXPECT_NE(incomplete.err.find("1 runs have no result yet (runs 3)"), std::string::npos) << incomplete.err;
}

TEST(SweepRunTest, CrashingAndHangingRunsAreFailedRunsThatNeverStopTheSweep) {
  const std::string dir = Scratch() + "/crash";
  const std::string sweep = SweepFile(dir, "runs: 3\nrun_timeout_s: 2\nmetrics: [tracking.n.std]\n");
  // hexfsw exits at once: every run fails with hexsim run's exit code 3 and its log tail.
  const std::string crash = WriteFile(dir + "/crash.sh", "#!/bin/sh\necho boom >&2\nexit 1\n");
  fs::permissions(crash, fs::perms::owner_all);
  const Command c = Hexsim("crash", {"sweep", sweep, "--out", dir + "/crashed", "--fsw", crash, "--no-html"});
  EXPECT_EQ(c.code, 1) << c.out << c.err;
  const std::string csv = ReadBytes(dir + "/crashed/runs.csv");
  EXPECT_NE(csv.find("\n2,short_hover,nominal,3,,0,3\n"), std::string::npos) << csv;
  const json record = json::parse(ReadBytes(dir + "/crashed/runs/short_hover/nominal/seed_1/record.json"));
  EXPECT_NE(record["log_tail"].get<std::string>().find("hexsim run:"), std::string::npos) << record.dump();
  // hexfsw that never answers: hexsim run would wait 10 s; the sweep's 2 s limit kills it.
  const std::string hang = WriteFile(dir + "/hang.sh", "#!/bin/sh\nexec sleep 60\n");
  fs::permissions(hang, fs::perms::owner_all);
  const Command h = Hexsim("hang", {"sweep", sweep, "--out", dir + "/hung", "--fsw", hang, "--jobs", "3", "--no-html"});
  EXPECT_EQ(h.code, 1) << h.out << h.err;
  const std::string hung = ReadBytes(dir + "/hung/runs.csv");
  EXPECT_NE(hung.find("\n0,short_hover,nominal,1,,0,timeout\n"), std::string::npos) << hung;
  EXPECT_NE(hung.find("\n2,short_hover,nominal,3,,0,timeout\n"), std::string::npos) << hung;
}

}  // namespace
}  // namespace hexsim::app
