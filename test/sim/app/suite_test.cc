// The scenario suite of `hexsim test` (sim/app/suite.cc): golden metrics (which
// metrics, the tolerance band, reading and writing), finding scenarios, and a tiny
// suite run through the real executable (table, JUnit XML, exit code, golden files).
#include "sim/app/suite.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "sim/app/child_process.h"
#include "test/sim/app/scratch_files.h"
#include "bridge/wire/check.h"
#include "test/timeout_scale.h"

namespace hexsim::app {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

using testing::ReadBytes;
using testing::WriteFile;

std::string Scratch() {
  static const std::string dir = scratch::Dir("hexsim_suite_test");
  return dir;
}

// A metrics.json as a run writes it (only the parts the golden logic reads).
json SampleMetrics() {
  json m;
  for (const char* s : {"n", "e", "d", "u"}) {
    m["estimation"][s] = {{"mean", 0.001}, {"std", 0.02}, {"rms", 0.02}, {"samples", 1000}};
  }
  for (const char* s : {"n", "e", "d", "psi"}) {
    m["tracking"][s] = {{"mean", -0.003}, {"std", 0.03}, {"rms", 0.03}, {"samples", 900}};
  }
  m["counts"] = {{"camera_fused", 250}, {"camera_gated", 3}, {"camera_stale", 0}};
  m["realtime_factor"] = 80.0;
  m["pass"] = true;
  return m;
}

GoldenFile Golden(double abs_tol, double rel_tol, json metrics) {
  GoldenFile g;
  g.abs_tolerance = abs_tol;
  g.rel_tolerance = rel_tol;
  g.metrics = std::move(metrics);
  return g;
}

// --- Golden metrics ----------------------------------------------------------

TEST(GoldenTest, RecordsMeanAndStdOfEveryErrorButNoCounts) {
  std::vector<std::string> paths = GoldenMetricPaths(SampleMetrics());
  std::sort(paths.begin(), paths.end());
  const std::vector<std::string> expected = {
      "estimation.d.mean", "estimation.d.std",
      "estimation.e.mean",     "estimation.e.std",     "estimation.n.mean", "estimation.n.std",
      "estimation.u.mean",     "estimation.u.std",     "tracking.d.mean",   "tracking.d.std",
      "tracking.e.mean",       "tracking.e.std",       "tracking.n.mean",   "tracking.n.std",
      "tracking.psi.mean",     "tracking.psi.std"};
  EXPECT_EQ(paths, expected);
}

TEST(GoldenTest, MakeGoldenTakesTheValuesAndKeepsThePreviousTolerances) {
  json previous_metrics = {{"estimation.n.std", 1.0}, {"gone.metric", 5.0}};
  const GoldenFile previous = Golden(0.002, 0.1, previous_metrics);
  const GoldenFile g = MakeGolden(SampleMetrics(), previous);
  EXPECT_DOUBLE_EQ(g.abs_tolerance, 0.002);
  EXPECT_DOUBLE_EQ(g.rel_tolerance, 0.1);
  EXPECT_DOUBLE_EQ(g.metrics.at("estimation.n.std").get<double>(), 0.02);
  EXPECT_DOUBLE_EQ(g.metrics.at("tracking.d.mean").get<double>(), -0.003);
  EXPECT_FALSE(g.metrics.contains("counts.camera_fused"));
  EXPECT_FALSE(g.metrics.contains("gone.metric")) << "stale metrics must not survive an update";
  EXPECT_EQ(g.metrics.size(), 16u);
  // Its own metrics are inside its band.
  EXPECT_TRUE(CompareWithGolden(SampleMetrics(), g).empty());
}

TEST(GoldenTest, BandIsAbsPlusRelTimesGolden) {
  // golden 0.04, abs 0.01, rel 0.25: band 0.02, so [0.02, 0.06] passes.
  const GoldenFile g = Golden(0.01, 0.25, {{"tracking.n.std", 0.04}});
  auto with = [](double v) {
    json m = SampleMetrics();
    m["tracking"]["n"]["std"] = v;
    return m;
  };
  EXPECT_TRUE(CompareWithGolden(with(0.04), g).empty());
  EXPECT_TRUE(CompareWithGolden(with(0.0599), g).empty());
  EXPECT_TRUE(CompareWithGolden(with(0.0201), g).empty());
  EXPECT_EQ(CompareWithGolden(with(0.0601), g).size(), 1u);
  EXPECT_EQ(CompareWithGolden(with(0.0199), g).size(), 1u);
}

TEST(GoldenTest, WorseTrackingIsCaughtAndNamed) {
  const GoldenFile g = MakeGolden(SampleMetrics(), GoldenFile{});
  json worse = SampleMetrics();
  worse["tracking"]["e"]["std"] = 0.06;  // twice the golden 0.03; band 0.0175
  const std::vector<std::string> failures = CompareWithGolden(worse, g);
  ASSERT_EQ(failures.size(), 1u);
  EXPECT_NE(failures[0].find("golden tracking.e.std = 0.06"), std::string::npos) << failures[0];
  EXPECT_NE(failures[0].find("golden 0.03"), std::string::npos) << failures[0];
}

TEST(GoldenTest, MissingOrNanMetricFails) {
  const GoldenFile g = MakeGolden(SampleMetrics(), GoldenFile{});
  json m = SampleMetrics();
  m["estimation"].erase("u");
  m["tracking"]["d"]["std"] = std::numeric_limits<double>::quiet_NaN();
  const std::vector<std::string> failures = CompareWithGolden(m, g);
  ASSERT_EQ(failures.size(), 3u);  // u.mean, u.std missing; d.std NaN
  EXPECT_NE(failures[0].find("missing from metrics"), std::string::npos) << failures[0];
  bool nan_named = false;
  for (const auto& f : failures) nan_named |= f.find("tracking.d.std") != std::string::npos;
  EXPECT_TRUE(nan_named);
}

TEST(GoldenTest, WriteThenReadRoundTrips) {
  const std::string path = Scratch() + "/round.golden.json";
  const GoldenFile g = MakeGolden(SampleMetrics(), Golden(0.005, 0.2, json::object()));
  WriteGolden(path, g);
  const GoldenFile back = ReadGolden(path);
  EXPECT_DOUBLE_EQ(back.abs_tolerance, 0.005);
  EXPECT_DOUBLE_EQ(back.rel_tolerance, 0.2);
  EXPECT_EQ(back.metrics, g.metrics);
}

std::string ReadGoldenError(const std::string& path) {
  try {
    ReadGolden(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(GoldenTest, ReadGoldenErrorsNameTheFile) {
  const std::string missing = Scratch() + "/nope.golden.json";
  EXPECT_NE(ReadGoldenError(missing).find(missing + ": cannot open"), std::string::npos);

  const std::string broken = WriteFile(Scratch() + "/broken.golden.json", "{\"tolerance\": {");
  EXPECT_NE(ReadGoldenError(broken).find(broken + ": malformed golden file"), std::string::npos)
      << ReadGoldenError(broken);

  const std::string no_tolerance =
      WriteFile(Scratch() + "/no_tol.golden.json", R"({"metrics": {"a.b": 1}})");
  EXPECT_NE(ReadGoldenError(no_tolerance).find(no_tolerance + ": malformed"), std::string::npos);

  const std::string text_tolerance = WriteFile(
      Scratch() + "/text_tol.golden.json", R"({"tolerance": {"abs": "x", "rel": 0.1}, "metrics": {}})");
  EXPECT_NE(ReadGoldenError(text_tolerance).find(text_tolerance), std::string::npos);
}

// ReadGolden accepts these today; CompareWithGolden then throws nlohmann's type_error
// out of RunSuite. Enable once ReadGolden checks that metrics is an object of numbers.
TEST(GoldenTest, ReadGoldenRejectsNonNumericMetrics) {
  // A golden metric that is not a number would otherwise throw out of
  // CompareWithGolden in the middle of a suite.
  const std::string text_metric = WriteFile(
      Scratch() + "/text_metric.golden.json",
      R"({"tolerance": {"abs": 0.01, "rel": 0.25}, "metrics": {"tracking.n.std": "small"}})");
  EXPECT_NE(ReadGoldenError(text_metric).find(text_metric), std::string::npos)
      << "ReadGolden accepted a non-numeric metric";
  const std::string list_metrics = WriteFile(
      Scratch() + "/list_metrics.golden.json",
      R"({"tolerance": {"abs": 0.01, "rel": 0.25}, "metrics": [1, 2]})");
  EXPECT_NE(ReadGoldenError(list_metrics).find(list_metrics), std::string::npos)
      << "ReadGolden accepted a list of metrics";
}

// --- Finding scenarios -------------------------------------------------------

TEST(FindScenariosTest, FindsYamlFilesRecursivelySortedAndSkipsGoldenFiles) {
  const std::string root = Scratch() + "/find";
  WriteFile(root + "/b.yaml", "name: b\n");
  WriteFile(root + "/b.golden.json", "{}");
  WriteFile(root + "/a/z.yaml", "name: z\n");
  WriteFile(root + "/a/notes.txt", "not a scenario");
  WriteFile(root + "/c.yml.bak", "");
  const std::string single = WriteFile(Scratch() + "/single.yaml", "name: s\n");
  const std::vector<std::string> found = FindScenarios({root, single});
  const std::vector<std::string> expected = {root + "/a/z.yaml", root + "/b.yaml", single};
  EXPECT_EQ(found, expected);
}

TEST(FindScenariosTest, MissingPathIsAnInputErrorNamingIt) {
  const std::string missing = Scratch() + "/no_such_folder";
  try {
    FindScenarios({missing});
    FAIL() << "no error for a missing path";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
}

TEST(FindScenariosTest, EveryRegressionScenarioHasAReadableGoldenFile) {
  const std::vector<std::string> found = FindScenarios({HEXSIM_SOURCE_DIR "/scenarios/regression"});
  EXPECT_GE(found.size(), 10u);
  for (const std::string& scenario : found) {
    SCOPED_TRACE(scenario);
    const std::string golden = fs::path(scenario).replace_extension(".golden.json").string();
    ASSERT_TRUE(fs::exists(golden)) << "run hexsim test scenarios/regression --update-golden";
    const GoldenFile g = ReadGolden(golden);
    // A statistical golden compares the few metrics its scenario names.
    EXPECT_GE(g.metrics.size(), g.seeds > 0 ? 3u : 10u);
  }
}

// --- Statistical goldens -----------------------------------------------------

// Runs whose tracking.n.std is `base` plus a fixed spread pattern (mean base, std
// about 0.1 base).
std::vector<json> SeedRuns(double base, int n) {
  std::vector<json> runs;
  for (int k = 0; k < n; ++k) {
    json m = SampleMetrics();
    m["tracking"]["n"]["std"] = base * (1.0 + 0.1 * std::sin(1.7 * k + 0.3));
    runs.push_back(m);
  }
  return runs;
}

TEST(StatisticalGoldenTest, StoresEachMetricsDistributionOfTheSeeds) {
  GoldenSettings settings;
  settings.seeds = 16;
  settings.first_seed = 5;
  settings.metrics = {"tracking.n.std", "estimation.n.std"};
  const GoldenFile g = MakeStatisticalGolden(SeedRuns(0.03, 16), settings, GoldenFile{});
  EXPECT_EQ(g.seeds, 16);
  EXPECT_EQ(g.first_seed, 5u);
  ASSERT_EQ(g.metrics.size(), 2u);
  EXPECT_EQ(g.metrics["tracking.n.std"]["n"].get<int>(), 16);
  EXPECT_NEAR(g.metrics["tracking.n.std"]["mean"].get<double>(), 0.03, 0.002);
  EXPECT_EQ(g.metrics["tracking.n.std"]["values"].size(), 16u);
  // Written and read back.
  const std::string path = Scratch() + "/statistical.golden.json";
  WriteGolden(path, g);
  const GoldenFile back = ReadGolden(path);
  EXPECT_EQ(back.seeds, 16);
  EXPECT_EQ(back.false_alarm_rate, 0.01);
  EXPECT_EQ(back.metrics, g.metrics);
}

TEST(StatisticalGoldenTest, AShiftedMeanIsAnAlarmNamingOldAndNewMeanAndP) {
  GoldenSettings settings;
  settings.seeds = 16;
  settings.metrics = {"tracking.n.std"};
  const GoldenFile g = MakeStatisticalGolden(SeedRuns(0.03, 16), settings, GoldenFile{});
  std::vector<std::string> report;
  // 20 % worse: far outside the seeds' spread.
  const std::vector<std::string> alarms = CompareWithStatisticalGolden(SeedRuns(0.036, 16), g, false, &report);
  ASSERT_EQ(alarms.size(), 1u);
  EXPECT_NE(alarms[0].find("golden tracking.n.std: mean 0.036"), std::string::npos) << alarms[0];
  EXPECT_NE(alarms[0].find("golden 0.03"), std::string::npos) << alarms[0];
  EXPECT_NE(alarms[0].find("p = "), std::string::npos) << alarms[0];
  EXPECT_NE(alarms[0].find("interval ["), std::string::npos) << alarms[0];
  // The same distribution (other seeds' pattern) raises none, and reports the metric.
  report.clear();
  std::vector<json> same = SeedRuns(0.03, 16);
  std::reverse(same.begin(), same.end());
  EXPECT_TRUE(CompareWithStatisticalGolden(same, g, false, &report).empty());
  ASSERT_EQ(report.size(), 1u);
  EXPECT_NE(report[0].find("p = 1"), std::string::npos) << report[0];
}

TEST(StatisticalGoldenTest, TheGoldensOwnSeedsArePairedSoASmallChangeIsSeen) {
  GoldenSettings settings;
  settings.seeds = 16;
  settings.metrics = {"tracking.n.std"};
  const GoldenFile g = MakeStatisticalGolden(SeedRuns(0.03, 16), settings, GoldenFile{});
  // 2 % worse on every seed: lost in the seeds' 10 % spread for Welch's test, plain in
  // the per-seed differences.
  std::vector<std::string> report;
  EXPECT_TRUE(CompareWithStatisticalGolden(SeedRuns(0.0306, 16), g, false, &report).empty());
  EXPECT_NE(report[0].find("Welch, p = "), std::string::npos) << report[0];
  report.clear();
  const std::vector<std::string> alarms = CompareWithStatisticalGolden(SeedRuns(0.0306, 16), g, true, &report);
  ASSERT_EQ(alarms.size(), 1u);
  EXPECT_NE(alarms[0].find("paired, p = "), std::string::npos) << alarms[0];
  // The same runs again: no difference at all.
  report.clear();
  EXPECT_TRUE(CompareWithStatisticalGolden(SeedRuns(0.03, 16), g, true, &report).empty());
  EXPECT_NE(report[0].find("paired, p = 1"), std::string::npos) << report[0];
}

TEST(StatisticalGoldenTest, SeedsThatLackAMetricAreAnAlarm) {
  GoldenSettings settings;
  settings.seeds = 4;
  settings.metrics = {"tracking.n.std"};
  const GoldenFile g = MakeStatisticalGolden(SeedRuns(0.03, 4), settings, GoldenFile{});
  std::vector<json> runs = SeedRuns(0.03, 4);
  for (json& m : runs) m["tracking"].erase("n");
  std::vector<std::string> report;
  const std::vector<std::string> alarms = CompareWithStatisticalGolden(runs, g, false, &report);
  ASSERT_EQ(alarms.size(), 1u);
  EXPECT_NE(alarms[0].find("0 of 4 seeds have it"), std::string::npos) << alarms[0];
}

TEST(StatisticalGoldenTest, MalformedStatisticalGoldenNamesFileAndMetric) {
  const std::string path = WriteFile(Scratch() + "/bad_statistical.golden.json",
                                     R"({"statistical": {"seeds": 4, "first_seed": 1, "false_alarm_rate": 0.01},
                                         "metrics": {"tracking.n.std": {"mean": 0.03, "std": 0.003, "n": 1}}})");
  try {
    ReadGolden(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": statistical golden metric 'tracking.n.std' needs n >= 2"),
              std::string::npos)
        << e.what();
  }
}

// --- A tiny suite through the real executable ------------------------------

// A short takeoff-and-hover flight; `expect` is inserted verbatim.
std::string TinyScenario(const std::string& name, const std::string& expect) {
  return "name: " + name + R"(
duration_s: 7
seed: 3
initial: {position_ned_m: [0.0, 0.0, 0.0], on_floor: true}
rc: {arm_s: 0.5, throttle_unit: 220}
fsw:
  flight:
    trajectory:
      - {type: takeoff, height_m: 0.8, max_climb_speed_m_s: 0.6}
      - {type: hover, duration_s: 3600.0}
      - {type: land, descent_speed_m_s: 0.3, touchdown_speed_m_s: 0.1, sink_m: 0.05}
metrics: {start_s: 4}
expect:
)" + expect;
}

struct SuiteRun {
  int code = -1;  ///< exit code, 128 + N for signal N, -1 when it did not end in time
  std::string out, err;
};

// Runs `hexsim test ARGS...` to its end. One still running at its deadline fails the
// test and is ended (SIGTERM, SIGKILL after 2 s) and reaped before its output is read.
SuiteRun RunHexsimTest(const std::string& tag, const std::vector<std::string>& args) {
  const std::string out = Scratch() + "/" + tag + ".stdout", err = Scratch() + "/" + tag + ".stderr";
  std::remove(out.c_str());
  std::remove(err.c_str());
  std::vector<std::string> argv = {HEXSIM_BIN_DIR "/hexsim", "test"};
  argv.insert(argv.end(), args.begin(), args.end());
  ChildProcess process(argv, out, err);
  const double deadline_s = 120.0 * HEXSIM_TIMEOUT_SCALE;
  SuiteRun run;
  ChildExit exit;
  if (process.Wait(deadline_s, &exit)) {
    run.code = exit.exited ? exit.code : 128 + exit.signal;
  } else {
    const ChildExit ended = process.Terminate(SIGTERM, 2.0);
    ADD_FAILURE() << "hexsim test (" << tag << ") still ran after " << deadline_s
                  << " s of wall time; ended it: " << ended.Describe();
  }
  run.out = ReadBytes(out);
  run.err = ReadBytes(err);
  return run;
}

TEST(SuiteRunTest, TableJUnitAndExitCodeOfAPassingAndAFailingScenario) {
  const std::string dir = Scratch() + "/tiny";
  WriteFile(dir + "/good.yaml", TinyScenario("good", "  estimation.n.std: {max: 0.5}\n"));
  WriteFile(dir + "/bad.yaml", TinyScenario("bad", "  estimation.n.std: {max: 0.000001}\n"));
  const std::string junit = Scratch() + "/tiny.xml";
  const SuiteRun run = RunHexsimTest("tiny", {dir, "--jobs", "2", "--out", Scratch() + "/tiny_runs",
                                              "--junit", junit});
  EXPECT_EQ(run.code, 1) << run.out << run.err;
  EXPECT_NE(run.out.find("1 passed, 1 failed"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("estimation.n.std = "), std::string::npos) << run.out;

  const std::string xml = ReadBytes(junit);
  EXPECT_EQ(xml.rfind("<?xml version=\"1.0\"", 0), 0u) << xml;
  EXPECT_NE(xml.find("<testsuite name=\"hexsim\" tests=\"2\" failures=\"1\">"), std::string::npos)
      << xml;
  // Sorted by file name: bad first, then good; only bad carries a failure.
  const size_t bad = xml.find("<testcase classname=\"hexsim.scenarios\" name=\"bad\"");
  const size_t good = xml.find("<testcase classname=\"hexsim.scenarios\" name=\"good\"");
  ASSERT_NE(bad, std::string::npos) << xml;
  ASSERT_NE(good, std::string::npos) << xml;
  EXPECT_LT(bad, good);
  const size_t failure = xml.find("<failure message=\"estimation.n.std = ");
  EXPECT_GT(failure, bad);
  EXPECT_LT(failure, good);
  EXPECT_EQ(xml.find("<failure", good), std::string::npos) << "the good case must not fail";
  EXPECT_NE(xml.find("</testsuite>"), std::string::npos);
}

TEST(SuiteRunTest, AJUnitFileThatCannotBeWrittenIsExitCodeFourNamingItAfterTheTable) {
  // GIVEN a passing scenario and a JUnit path on a full disk
  const std::string dir = Scratch() + "/junit_full";
  WriteFile(dir + "/good.yaml", TinyScenario("good", "  estimation.n.std: {max: 0.5}\n"));
  fs::create_directories(Scratch() + "/junit_full_xml");
  const std::string junit = Scratch() + "/junit_full_xml/junit.xml";
  fs::create_symlink("/dev/full", junit);
  // WHEN the suite runs
  const SuiteRun run = RunHexsimTest("junit_full", {dir, "--out", Scratch() + "/junit_full_runs", "--junit", junit});
  // THEN the table is printed, and the exit code and message say the file was not written
  EXPECT_NE(run.out.find("1 passed, 0 failed"), std::string::npos) << run.out;
  EXPECT_EQ(run.code, 4) << run.out << run.err;
  EXPECT_NE(run.err.find("hexsim test: cannot write " + junit + ": " + std::strerror(ENOSPC)), std::string::npos)
      << run.err;
}

TEST(SuiteRunTest, AGoldenFileThatCannotBeWrittenFailsItsScenarioAndIsExitCodeFour) {
  // GIVEN a passing scenario whose golden file is a link into a folder that is not there
  const std::string dir = Scratch() + "/golden_unwritable";
  WriteFile(dir + "/good.yaml", TinyScenario("good", "  estimation.n.std: {max: 0.5}\n"));
  fs::create_symlink(Scratch() + "/no_such_folder/good.golden.json", dir + "/good.golden.json");
  // WHEN the suite records its goldens
  const SuiteRun run =
      RunHexsimTest("golden_unwritable", {dir, "--out", Scratch() + "/golden_unwritable_runs", "--update-golden"});
  // THEN the scenario fails naming the file and the system's reason, and the exit code is 4
  EXPECT_NE(run.out.find("0 passed, 1 failed"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("cannot write " + dir + "/good.golden.json: No such file or directory"), std::string::npos)
      << run.out;
  EXPECT_EQ(run.code, 4) << run.out << run.err;
}

TEST(SuiteRunTest, ARunThatDidNotFlyFailsEvenWithAnEarlierRunsMetricsInItsFolder) {
  // GIVEN a scenario that passes, run once into a folder
  const std::string dir = Scratch() + "/stale";
  WriteFile(dir + "/good.yaml", TinyScenario("good", "  estimation.n.std: {max: 0.5}\n"));
  const std::string runs = Scratch() + "/stale_runs";
  ASSERT_EQ(RunHexsimTest("stale_first", {dir, "--out", runs}).code, 0);
  // WHEN it is run again into the same folder with a flight software that exits at once
  const std::string fsw = WriteFile(Scratch() + "/exit_one.sh", "#!/bin/sh\nexit 1\n");
  fs::permissions(fsw, fs::perms::owner_all);
  WriteFile(runs + "/0_good/left_by_hand.txt", "an earlier run's file\n");
  const std::string junit = Scratch() + "/stale.xml";
  const SuiteRun run = RunHexsimTest("stale_again", {dir, "--out", runs, "--fsw", fsw, "--junit", junit});
  // THEN the scenario fails in the table, in JUnit and in the exit code (the first run's
  // files are gone: each run starts from an empty directory)
  EXPECT_EQ(run.code, 1) << run.out << run.err;
  EXPECT_NE(run.out.find("0 passed, 1 failed"), std::string::npos) << run.out;
  EXPECT_NE(ReadBytes(junit).find("failures=\"1\""), std::string::npos) << ReadBytes(junit);
  EXPECT_NE(ReadBytes(junit).find("<failure message=\"no metrics.json"), std::string::npos) << ReadBytes(junit);
  EXPECT_FALSE(fs::exists(runs + "/0_good/left_by_hand.txt"));
}

TEST(SuiteRunTest, EachScenarioWithABadFswOverrideFailsNamingItsLineAndKey) {
  // GIVEN two scenarios whose fsw: sections (line 7) hexfsw would refuse
  const std::string dir = Scratch() + "/bad_fsw";
  auto with_fsw = [](const std::string& name, const std::string& line) {
    std::string text = TinyScenario(name, "  estimation.n.std: {max: 0.5}\n");
    return text.replace(text.find("fsw:\n"), 5, "fsw:\n" + line);
  };
  const std::string length =
      WriteFile(dir + "/length.yaml", with_fsw("length", "  estimator: {R_cam_var: [1, 2]}\n"));
  const std::string unknown = WriteFile(dir + "/unknown.yaml", with_fsw("unknown", "  estimatr: {}\n"));
  // WHEN the suite runs them
  const SuiteRun run = RunHexsimTest("bad_fsw", {dir, "--jobs", "2", "--out", Scratch() + "/bad_fsw_runs"});
  // THEN each fails with the scenario file's line, column and key path, and none flew
  EXPECT_EQ(run.code, 1) << run.out << run.err;
  EXPECT_NE(run.out.find("0 passed, 2 failed"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find(length + ":7:15: key 'fsw.estimator.R_cam_var': expected a list of 4 numbers, got a list of 2"),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find(unknown + ":7:3: key 'fsw.estimatr': unknown key"), std::string::npos) << run.out;
  EXPECT_FALSE(fs::exists(Scratch() + "/bad_fsw_runs/0_length/truth.csv"));
}

TEST(SuiteRunTest, UpdateGoldenWritesPassingScenariosOnlyAndAMovedMetricFails) {
  const std::string dir = Scratch() + "/golden";
  const std::string good = WriteFile(dir + "/good.yaml", TinyScenario("good", "  estimation.n.std: {max: 0.5}\n"));
  WriteFile(dir + "/bad.yaml", TinyScenario("bad", "  estimation.n.std: {max: 0.000001}\n"));
  const std::string runs = Scratch() + "/golden_runs";

  // 1. --update-golden writes good.golden.json, not bad's (it fails its expect).
  const SuiteRun update = RunHexsimTest("golden_update", {dir, "--jobs", "2", "--out", runs,
                                                          "--update-golden"});
  EXPECT_EQ(update.code, 1) << update.out;
  ASSERT_TRUE(fs::exists(dir + "/good.golden.json"));
  EXPECT_FALSE(fs::exists(dir + "/bad.golden.json"));
  GoldenFile golden = ReadGolden(dir + "/good.golden.json");
  EXPECT_GE(golden.metrics.size(), 16u);
  EXPECT_GT(golden.metrics.at("estimation.n.std").get<double>(), 0.0);

  // 2. The same flight again: deterministic, so it matches its golden file.
  const SuiteRun again = RunHexsimTest("golden_again", {good, "--out", runs + "_again"});
  EXPECT_EQ(again.code, 0) << again.out;

  // 3. A golden value far from what the flight does: the run fails, naming it.
  golden.metrics["tracking.d.std"] = golden.metrics["tracking.d.std"].get<double>() * 3.0 + 0.05;
  WriteGolden(dir + "/good.golden.json", golden);
  const SuiteRun moved = RunHexsimTest("golden_moved", {good, "--out", runs + "_moved"});
  EXPECT_EQ(moved.code, 1) << moved.out;
  EXPECT_NE(moved.out.find("golden tracking.d.std = "), std::string::npos) << moved.out;
}

// Today RunSuite lets ReadGolden's InputError escape: `hexsim test` aborts (SIGABRT,
// exit 134) and writes no JUnit file. Enable once RunSuite turns it into a failure of
// that scenario.
TEST(SuiteRunTest, MalformedGoldenFileFailsTheScenarioWithoutCrashingTheSuite) {
  const std::string dir = Scratch() + "/malformed";
  WriteFile(dir + "/good.yaml", TinyScenario("good", "  estimation.n.std: {max: 0.5}\n"));
  const std::string golden = WriteFile(dir + "/good.golden.json", "{\"tolerance\": ");
  const std::string junit = Scratch() + "/malformed.xml";
  const SuiteRun run = RunHexsimTest("malformed", {dir, "--out", Scratch() + "/malformed_runs",
                                                   "--junit", junit});
  EXPECT_EQ(run.code, 1) << "expected a failed suite, not a crash; stderr:\n" << run.err;
  EXPECT_NE((run.out + run.err).find(golden), std::string::npos) << run.out << run.err;
  EXPECT_NE(ReadBytes(junit).find("failures=\"1\""), std::string::npos)
      << "the JUnit file must still be written";
}

// --- Statistical goldens through the real executable ------------------------

// scenarios/regression/hover_seeds.yaml and its golden copied to `dir`, with `fsw_extra`
// (YAML lines) put at the top of its fsw: section.
std::string HoverSeedsCopy(const std::string& dir, const std::string& fsw_extra) {
  std::string text = ReadBytes(HEXSIM_SOURCE_DIR "/scenarios/regression/hover_seeds.yaml");
  const size_t at = text.find("\nfsw:\n");
  HEXSIM_CHECK(at != std::string::npos);
  text.insert(at + 6, fsw_extra);
  WriteFile(dir + "/hover_seeds.golden.json",
            ReadBytes(HEXSIM_SOURCE_DIR "/scenarios/regression/hover_seeds.golden.json"));
  return WriteFile(dir + "/hover_seeds.yaml", text);
}

// The mean of `metric` over the runs of a statistical scenario in `runs_dir`.
double MeanOverSeeds(const std::string& runs_dir, const std::string& metric) {
  double sum = 0.0;
  int n = 0;
  for (const auto& entry : fs::directory_iterator(runs_dir)) {
    std::ifstream in(entry.path() / "metrics.json");
    double v = NAN;
    if (in && LookupMetric(json::parse(in), metric, &v)) {
      sum += v;
      ++n;
    }
  }
  return n > 0 ? sum / n : NAN;
}

TEST(StatisticalGoldenRunTest, ATuningThatWorsensHoverTracking15PercentIsCaught) {
  // GIVEN the hover's golden distribution (24 seeds of the shipped tuning)
  // WHEN a stiffer position loop (LQR position weights x3) flies 24 fresh seeds
  const std::string dir = Scratch() + "/stiff";
  const std::string scenario = HoverSeedsCopy(dir, "  control: {lqr: {q_pos_per_m2: [12.0, 12.0, 18.0]}}\n");
  const SuiteRun run =
      RunHexsimTest("stiff", {scenario, "--jobs", "2", "--seed-base", "5001", "--out", Scratch() + "/stiff_runs"});
  // THEN its horizontal tracking std is 10-22 % worse than the golden's (measured: n +23 %,
  // e +13 %), and that fails
  const json golden = json::parse(ReadBytes(dir + "/hover_seeds.golden.json"));
  const std::string runs = Scratch() + "/stiff_runs/0_hover_seeds";
  const double worse_n = MeanOverSeeds(runs, "tracking.n.std") / golden["metrics"]["tracking.n.std"]["mean"].get<double>();
  const double worse_e = MeanOverSeeds(runs, "tracking.e.std") / golden["metrics"]["tracking.e.std"]["mean"].get<double>();
  std::printf("stiffer tuning: tracking n std x%.3f, e std x%.3f\n", worse_n, worse_e);
  EXPECT_GT(0.5 * (worse_n + worse_e), 1.10);
  EXPECT_LT(0.5 * (worse_n + worse_e), 1.22);
  EXPECT_EQ(run.code, 1) << run.out << run.err;
  EXPECT_NE(run.out.find("golden tracking.n.std: mean "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("p = "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("0 passed, 1 failed"), std::string::npos) << run.out;
}

TEST(StatisticalGoldenRunTest, TheUnchangedTuningOnTwentyFreshSeedBlocksRaisesAtMostOneAlarm) {
  const std::string dir = Scratch() + "/unchanged";
  const std::string scenario = HoverSeedsCopy(dir, "");
  int alarms = 0;
  for (int block = 0; block < 20; ++block) {
    const std::string seed_base = std::to_string(1001 + 24 * block);
    const SuiteRun run = RunHexsimTest("unchanged" + std::to_string(block),
                                       {scenario, "--jobs", "2", "--seed-base", seed_base, "--out",
                                        Scratch() + "/unchanged_runs"});
    ASSERT_TRUE(run.code == 0 || run.code == 1) << run.out << run.err;
    ASSERT_EQ(run.out.find("seed "), std::string::npos) << "a run failed its own bounds: " << run.out;
    if (run.code == 1) {
      ++alarms;
      std::printf("block from seed %s: %s\n", seed_base.c_str(), run.out.c_str());
    }
    fs::remove_all(Scratch() + "/unchanged_runs");
  }
  std::printf("20 fresh blocks of 24 seeds: %d alarms\n", alarms);
  EXPECT_LE(alarms, 1);
}

}  // namespace
}  // namespace hexsim::app
