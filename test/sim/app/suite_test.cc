// The scenario suite of `hexsim test` (sim/app/suite.cc): golden metrics (which
// metrics, the tolerance band, reading and writing), finding scenarios, and a tiny
// suite run through the real executable (table, JUnit XML, exit code, golden files).
#include "sim/app/suite.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "sim/app/child_process.h"
#include "bridge/wire/check.h"

namespace hexsim::app {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

std::string Scratch() {
  static const std::string dir = [] {
    const std::string d =
        std::string(::testing::TempDir()) + "hexsim_suite_test_" + std::to_string(::getpid());
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

std::string WriteFile(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << text;
  return path;
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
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
    EXPECT_GE(g.metrics.size(), 10u);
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
  int code = -1;
  std::string out, err;
};

// Runs `hexsim test ARGS...` to its end.
SuiteRun RunHexsimTest(const std::string& tag, const std::vector<std::string>& args) {
  const std::string out = Scratch() + "/" + tag + ".stdout", err = Scratch() + "/" + tag + ".stderr";
  std::remove(out.c_str());
  std::remove(err.c_str());
  std::vector<std::string> argv = {HEXSIM_BIN_DIR "/hexsim", "test"};
  argv.insert(argv.end(), args.begin(), args.end());
  ChildProcess process(argv, out, err);
  ChildExit exit;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!process.Poll(&exit) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  SuiteRun run;
  run.code = exit.exited ? exit.code : 128 + exit.signal;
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

TEST(SuiteRunTest, ARunThatDidNotFlyFailsEvenWithAnEarlierRunsMetricsInItsFolder) {
  // GIVEN a scenario that passes, run once into a folder
  const std::string dir = Scratch() + "/stale";
  WriteFile(dir + "/good.yaml", TinyScenario("good", "  estimation.n.std: {max: 0.5}\n"));
  const std::string runs = Scratch() + "/stale_runs";
  ASSERT_EQ(RunHexsimTest("stale_first", {dir, "--out", runs}).code, 0);
  // WHEN it is run again into the same folder with a flight software that exits at once
  const std::string fsw = WriteFile(Scratch() + "/exit_one.sh", "#!/bin/sh\nexit 1\n");
  fs::permissions(fsw, fs::perms::owner_all);
  const SuiteRun run = RunHexsimTest("stale_again", {dir, "--out", runs, "--fsw", fsw});
  // THEN the scenario fails (the first run's metrics.json is not its verdict)
  EXPECT_EQ(run.code, 1) << run.out << run.err;
  EXPECT_NE(run.out.find("0 passed, 1 failed"), std::string::npos) << run.out;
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

}  // namespace
}  // namespace hexsim::app
