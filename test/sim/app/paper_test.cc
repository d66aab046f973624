// Tests of the report-values file, the comparison of a table and a finding with our
// seeds' metrics, and the generated page (sim/app/paper.h), on written files and
// metrics built in the test.
#include "sim/app/paper.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "bridge/wire/check.h"
#include "sim/app/scenario.h"
#include "test/sim/app/scratch_files.h"

namespace hexsim::app {
namespace {

namespace fs = std::filesystem;

std::string Write(const std::string& name, const std::string& text) {
  return testing::WriteFile(scratch::Dir("hexsim_paper_test") + "/" + name, text);
}

// The message of the InputError `load` throws ("" when it throws none).
template <class F>
std::string ErrorOf(F&& load) {
  try {
    load();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// metrics.json of one seed: estimation std of n e d u v w and a mean of n.
nlohmann::json Metrics(double n_std, double e_std, double d_std, double u = 0.1, double v = 0.2, double w = 0.3) {
  nlohmann::json m;
  m["estimation"]["n"] = {{"mean", 0.01}, {"std", n_std}, {"rms", n_std}};
  m["estimation"]["e"] = {{"mean", 0.0}, {"std", e_std}, {"rms", e_std}};
  m["estimation"]["d"] = {{"mean", 0.0}, {"std", d_std}, {"rms", d_std}};
  m["estimation"]["u"] = {{"mean", 0.0}, {"std", u}, {"rms", u}};
  m["estimation"]["v"] = {{"mean", 0.0}, {"std", v}, {"rms", v}};
  m["estimation"]["w"] = {{"mean", 0.0}, {"std", w}, {"rms", w}};
  return m;
}

TEST(PaperValuesTest, TheShippedFileLoadsWithEveryTableOfTheReport) {
  const ReportValues values = LoadReportValues(HEXSIM_SOURCE_DIR "/scenarios/paper/report.values.yaml");
  ASSERT_EQ(values.tables.size(), 3u);
  EXPECT_EQ(values.tables[0].name, "table1");
  EXPECT_EQ(values.tables[0].run, "table1_as_flown");
  ASSERT_EQ(values.tables[0].rows.size(), 9u);
  EXPECT_EQ(values.tables[0].rows[1].state, "e");
  EXPECT_DOUBLE_EQ(values.tables[0].rows[1].std, 0.0703);   // Table I, e
  EXPECT_EQ(values.tables[1].section, "tracking");
  EXPECT_DOUBLE_EQ(values.tables[1].rows[2].std, 0.6935);   // Table II, Down
  EXPECT_EQ(values.tables[2].run, "table3_offline_10hz");
  EXPECT_DOUBLE_EQ(values.tables[2].rows[5].std, 0.0068);   // Table III, psi
  EXPECT_GE(values.findings.size(), 8u);
  // Every run the values name is a scenario or a replay spec of the folder.
  for (const ReportTable& t : values.tables) {
    EXPECT_TRUE(fs::exists(HEXSIM_SOURCE_DIR "/scenarios/paper/" + t.run + ".yaml") ||
                fs::exists(HEXSIM_SOURCE_DIR "/scenarios/paper/" + t.run + ".replay.yaml"))
        << t.run;
  }
  for (const ReportFinding& f : values.findings) {
    for (const std::string& r : f.runs) {
      EXPECT_TRUE(fs::exists(HEXSIM_SOURCE_DIR "/scenarios/paper/" + r + ".yaml") ||
                  fs::exists(HEXSIM_SOURCE_DIR "/scenarios/paper/" + r + ".replay.yaml"))
          << f.name << ": " << r;
    }
  }
}

TEST(PaperValuesTest, BadValuesNameTheFileAndKey) {
  const std::string table =
      "tables:\n  t1:\n    title: T\n    run: a\n    section: estimation\n    rows:\n      n: {mean: 0, std: ";
  EXPECT_NE(ErrorOf([&] { LoadReportValues(Write("zero_std.values.yaml", table + "0}\n")); })
                .find("zero_std.values.yaml:7: key 'tables.t1.rows.n.std'"),
            std::string::npos)
      << ErrorOf([&] { LoadReportValues(Write("zero_std.values.yaml", table + "0}\n")); });
  EXPECT_NE(ErrorOf([&] { LoadReportValues(Write("typo.values.yaml", table + "1, stdd: 2}\n")); })
                .find("stdd"),
            std::string::npos);
  const std::string section = "tables:\n  t1:\n    title: T\n    run: a\n    section: control\n    rows: {}\n";
  EXPECT_NE(ErrorOf([&] { LoadReportValues(Write("section.values.yaml", section)); }).find("estimation or tracking"),
            std::string::npos);
  const std::string finding = "findings:\n  f:\n    claim: C\n    measure: position_std_ratio\n    runs: [a]\n    max: 1\n";
  EXPECT_NE(ErrorOf([&] { LoadReportValues(Write("runs.values.yaml", finding)); }).find("key 'findings.f.runs'"),
            std::string::npos);
  const std::string measure = "findings:\n  f:\n    claim: C\n    measure: luck\n    runs: [a]\n    max: 1\n";
  EXPECT_NE(ErrorOf([&] { LoadReportValues(Write("measure.values.yaml", measure)); }).find("findings.f.measure"),
            std::string::npos);
  const std::string unjudged = "findings:\n  f:\n    claim: C\n    measure: std_ratio_v_u\n    runs: [a]\n";
  EXPECT_NE(ErrorOf([&] { LoadReportValues(Write("unjudged.values.yaml", unjudged)); }).find("needs the report's value"),
            std::string::npos);
}

TEST(PaperValuesTest, ReplaySpecsAndDataFilesAreNoScenarios) {
  EXPECT_TRUE(IsScenarioCompanionFile("scenarios/paper/report.values.yaml"));
  EXPECT_TRUE(IsScenarioCompanionFile("scenarios/paper/table3_offline_10hz.replay.yaml"));
  EXPECT_TRUE(IsScenarioCompanionFile("scenarios/sweeps/hover_dispersed.sweep.yaml"));
  EXPECT_TRUE(IsScenarioCompanionFile("scenarios/tuning/lqr_detuned.tune.yaml"));
  EXPECT_FALSE(IsScenarioCompanionFile("scenarios/paper/table1_as_flown.yaml"));
  EXPECT_TRUE(IsReplaySpecFile("a/b.replay.yaml"));
  EXPECT_FALSE(IsReplaySpecFile("a/replay.yaml"));
  const ReplaySpec spec = LoadReplaySpec(HEXSIM_SOURCE_DIR "/scenarios/paper/table3_offline_10hz.replay.yaml");
  EXPECT_EQ(spec.name, "table3_offline_10hz");
  EXPECT_EQ(spec.of, "table1_as_flown");
  EXPECT_FALSE(spec.args.empty());
  EXPECT_NE(ErrorOf([&] { LoadReplaySpec(Write("x.replay.yaml", "name: x\n")); }).find("'of'"), std::string::npos);
}

TEST(PaperCompareTest, TableRowsGiveMeanAndSpreadOverSeedsAndTheRatio) {
  // GIVEN a table of two rows and three seeds whose n std is 0.03, 0.04, 0.05.
  ReportTable table;
  table.name = "t";
  table.run = "r";
  table.section = "estimation";
  table.rows = {{"n", "n", "m", 0.0, 0.02, ""}, {"e", "e", "m", 0.0, 0.2, ""}};
  PaperRuns runs;
  for (int k = 0; k < 3; ++k) runs["r"].push_back({static_cast<uint64_t>(k + 1), "", Metrics(0.03 + 0.01 * k, 0.05, 0.1), ""});
  // WHEN compared
  const TableResult t = CompareTable(table, runs);
  // THEN each row's std is the mean over seeds with their sample std as the spread, the
  // ratio ours / report's, and the factor-2 verdict.
  EXPECT_EQ(t.seeds, 3u);
  EXPECT_TRUE(t.gap.empty());
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0].std.n, 3u);
  EXPECT_NEAR(t.rows[0].std.mean, 0.04, 1e-12);
  EXPECT_NEAR(t.rows[0].std.std, 0.01, 1e-12);
  EXPECT_NEAR(t.rows[0].std_ratio, 2.0, 1e-12);
  EXPECT_TRUE(t.rows[0].within_factor_2);
  EXPECT_NEAR(t.rows[1].std_ratio, 0.25, 1e-12);
  EXPECT_FALSE(t.rows[1].within_factor_2);
  // AND a run that was not made, or made without metrics, is a gap, not a number.
  table.run = "missing";
  EXPECT_FALSE(CompareTable(table, runs).gap.empty());
  PaperRuns failed;
  failed["r"].push_back({1, "", nullptr, "no metrics.json (exit code 2)"});
  table.run = "r";
  const TableResult g = CompareTable(table, failed);
  EXPECT_NE(g.gap.find("exit code 2"), std::string::npos) << g.gap;
  EXPECT_TRUE(std::isnan(g.rows[0].std_ratio));
}

TEST(PaperCompareTest, FindingsHoldInsideTheirBoundsOrWithinTwiceTheReportsValue) {
  PaperRuns runs;
  runs["a"].push_back({1, "", Metrics(0.01, 0.01, 0.01, 0.1, 0.15, 0.3), ""});
  runs["a"].push_back({2, "", Metrics(0.01, 0.01, 0.01, 0.1, 0.25, 0.3), ""});
  runs["b"].push_back({1, "", Metrics(0.02, 0.02, 0.02), ""});
  runs["b"].push_back({2, "", Metrics(0.02, 0.02, 0.02), ""});
  ReportFinding ratio;
  ratio.measure = PaperMeasure::kPositionStdRatio;
  ratio.runs = {"a", "b"};
  ratio.max = 1.0;
  FindingResult r = EvaluateFinding(ratio, runs);
  EXPECT_EQ(r.ours.n, 2u);
  EXPECT_NEAR(r.ours.mean, 0.5, 1e-12);
  EXPECT_TRUE(r.holds);
  ratio.runs = {"b", "a"};
  EXPECT_FALSE(EvaluateFinding(ratio, runs).holds);
  // v over u: 1.5 and 2.5, mean 2; the report's 1.5627 is within a factor 2.
  ReportFinding vu;
  vu.measure = PaperMeasure::kStdRatioVU;
  vu.runs = {"a"};
  vu.value = 1.5627;
  r = EvaluateFinding(vu, runs);
  EXPECT_NEAR(r.ours.mean, 2.0, 1e-12);
  EXPECT_NEAR(r.ratio, 2.0 / 1.5627, 1e-12);
  EXPECT_TRUE(r.holds);
  vu.value = 0.9;
  EXPECT_FALSE(EvaluateFinding(vu, runs).holds);
  ReportFinding wuv;
  wuv.measure = PaperMeasure::kStdRatioWUV;
  wuv.runs = {"a"};
  wuv.min = 1.0;
  EXPECT_NEAR(EvaluateFinding(wuv, runs).ours.mean, (0.3 / 0.15 + 0.3 / 0.25) / 2.0, 1e-12);
  wuv.runs = {"nobody"};
  EXPECT_FALSE(EvaluateFinding(wuv, runs).gap.empty());
}

TEST(PaperCompareTest, ThePageShowsReportOursRatioAndVerdictAndTheGaps) {
  ReportTable table;
  table.name = "table1";
  table.title = "Estimation error";
  table.source = "Section IV, Table I";
  table.run = "r";
  table.section = "estimation";
  table.rows = {{"n", "n", "m", 0.0048, 0.0371, "Fig. 22"}};
  PaperRuns runs;
  runs["r"].push_back({1, "", Metrics(0.03, 0.05, 0.1), ""});
  runs["r"].push_back({2, "", Metrics(0.04, 0.05, 0.1), ""});
  ReportTable missing = table;
  missing.source = "Section IV, Table III";
  missing.run = "offline";
  ReportFinding f;
  f.name = "orders";
  f.claim = "a claim";
  f.measure = PaperMeasure::kStdRatioVU;
  f.runs = {"r"};
  f.min = 1.0;
  PaperPageInfo info;
  info.command = "hexsim paper --out page.md --seeds 2 --jobs 2";
  info.seeds = 2;
  info.sources["r"] = "scenarios/paper/r.yaml";
  const std::string page = RenderPaperPage({CompareTable(table, runs), CompareTable(missing, runs)},
                                           {EvaluateFinding(f, runs)}, info);
  EXPECT_NE(page.find("Generated by `hexsim paper --out page.md --seeds 2 --jobs 2`"), std::string::npos);
  EXPECT_NE(page.find("| n [m] (Fig. 22) | 0.0048 | 0.0371 | 0.01 +- 0 | 0.035 +- 0.007071 | 2 | 0.94 | agrees (within 2x) |"),
            std::string::npos)
      << page;
  EXPECT_NE(page.find("**Not measured:** run offline was not made"), std::string::npos) << page;
  EXPECT_NE(page.find("| **orders** (): a claim; `r` | (ordering) | 2 +- 0 | 2 | - | >= 1 | holds |"),
            std::string::npos)
      << page;
  EXPECT_NE(page.find("Findings: 1 of 1 hold."), std::string::npos);
}

TEST(PaperCompareTest, ARunOfAPaperScenarioGetsItsTablesAndSingleRunFindings) {
  ReportValues values;
  ReportTable table;
  table.name = "table1";
  table.run = "r";
  table.section = "estimation";
  table.rows = {{"n", "n", "m", 0.0, 0.02, ""}};
  values.tables = {table};
  ReportFinding one, two;
  one.name = "one";
  one.measure = PaperMeasure::kStdRatioVU;
  one.runs = {"r"};
  one.min = 1.0;
  two.name = "two";
  two.measure = PaperMeasure::kPositionStdRatio;
  two.runs = {"r", "other"};
  two.max = 1.0;
  values.findings = {one, two};
  const nlohmann::json c = CompareRunWithReport(values, "r", "", Metrics(0.03, 0.02, 0.02));
  ASSERT_FALSE(c.is_null());
  ASSERT_EQ(c["tables"].size(), 1u);
  EXPECT_NEAR(c["tables"][0]["rows"][0]["std_ratio"].get<double>(), 1.5, 1e-12);
  EXPECT_EQ(c["tables"][0]["rows"][0]["verdict"], "agrees (within 2x)");
  ASSERT_EQ(c["findings"].size(), 1u);  // "two" needs another run
  EXPECT_EQ(c["findings"][0]["name"], "one");
  EXPECT_EQ(c["findings"][0]["verdict"], "holds");
  EXPECT_TRUE(CompareRunWithReport(values, "hover", "", Metrics(0.03, 0.02, 0.02)).is_null());
}

}  // namespace
}  // namespace hexsim::app
