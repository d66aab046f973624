// Tune files (sim/app/tune.h): what a good file resolves to, every bad one rejected with
// its file, line and key; the validation comparison on a sweep directory of records
// with known values; the Slurm script of the workers.
#include "sim/app/tune.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "bridge/wire/check.h"
#include "sim/app/sweep.h"
#include "sim/app/tune_command.h"
#include "test/sim/app/scratch_files.h"

namespace hexsim::app {
namespace {

using ::testing::HasSubstr;
using testing::WriteFile;

const std::string kScenario = HEXSIM_SOURCE_DIR "/scenarios/tuning/line_10s.yaml";

// A valid tune file with `extra` appended (later keys of the same name are errors,
// so each test adds what the base leaves out or writes its own).
std::string Base(const std::string& parameters = "  control.lqr.q_pos_per_m2: {scale: [0.5, 4]}\n") {
  return "name: t\n"
         "parameters:\n" + parameters +
         "evaluation:\n"
         "  scenarios: [" + kScenario + "]\n"
         "  seeds: [1, 2]\n"
         "validation:\n"
         "  seeds: [11, 14]\n";
}

std::string Write(const std::string& name, const std::string& text) {
  return WriteFile(scratch::Dir("tune_test") + "/" + name, text);
}

// The message ReadTune throws for `text`, "" when it reads it.
std::string ErrorOf(const std::string& text) {
  try {
    ReadTune(Write("bad.tune.yaml", text));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ReadTune, ShippedStudiesResolveAgainstTheConfiguration) {
  // GIVEN the detuned study WHEN it is read THEN its start is the detuned q_pos and
  // every scale starts at the start's value.
  const TuneSpec spec = ReadTune(HEXSIM_SOURCE_DIR "/scenarios/tuning/lqr_detuned.tune.yaml");
  ASSERT_EQ(spec.parameters.size(), 3u);
  EXPECT_EQ(spec.parameters[0].key, "control.lqr.q_pos_per_m2");
  EXPECT_EQ(spec.parameters[0].mode, "scale");
  EXPECT_TRUE(spec.parameters[0].log);
  EXPECT_EQ(spec.parameters[0].elements, 3u);
  EXPECT_EQ(spec.parameters[0].start, (std::vector<double>{0.2, 0.2, 0.3}));
  EXPECT_EQ(spec.parameters[1].start, (std::vector<double>{1.0, 1.0, 1.5}));  // default.yaml's q_vel
  EXPECT_EQ(spec.evaluation.first_seed, 1u);
  EXPECT_EQ(spec.evaluation.last_seed, 2u);
  EXPECT_EQ(spec.validation.first_seed, 101u);
  EXPECT_EQ(spec.validation.scenarios, spec.evaluation.scenarios);  // taken from evaluation
  EXPECT_EQ(spec.trials, 16);
  const nlohmann::json study = StudyJson(spec);
  EXPECT_EQ(study["start"]["control.lqr.q_pos_per_m2"], nlohmann::json({0.2, 0.2, 0.3}));
  EXPECT_EQ(study["metrics"][0], "tracking.position.rms");
  EXPECT_EQ(study["validation"]["seeds"], nlohmann::json({101, 110}));

  const TuneSpec shipped = ReadTune(HEXSIM_SOURCE_DIR "/scenarios/tuning/lqr_shipped.tune.yaml");
  EXPECT_EQ(shipped.parameters[0].start, (std::vector<double>{4.0, 4.0, 6.0}));
  EXPECT_TRUE(shipped.evaluation.dispersions.IsMap());
  EXPECT_TRUE(shipped.validation.dispersions.IsMap());
}

TEST(ReadTune, ARangeOnAScalarAndAnIntegerKey) {
  const TuneSpec spec = ReadTune(Write("ok.tune.yaml", Base("  control.lqr.q_psi_per_rad2: {range: [0.5, 8], log: true}\n")));
  ASSERT_EQ(spec.parameters.size(), 1u);
  EXPECT_EQ(spec.parameters[0].mode, "range");
  EXPECT_EQ(spec.parameters[0].elements, 0u);
  EXPECT_EQ(spec.parameters[0].start, (std::vector<double>{2.0}));
  EXPECT_TRUE(spec.parameters[0].log);
}

TEST(ReadTune, BadFilesNameFileLineAndKey) {
  // Unknown top-level key.
  EXPECT_THAT(ErrorOf(Base() + "trails: 4\n"), HasSubstr("bad.tune.yaml:9: key 'trails'"));
  // A key hexfsw does not have, at its line.
  EXPECT_THAT(ErrorOf(Base("  control.lqr.q_pos: {scale: [0.5, 2]}\n")),
              HasSubstr("bad.tune.yaml:3: key 'parameters.control.lqr.q_pos': not a key of hexfsw's configuration"));
  // Not a number.
  EXPECT_THAT(ErrorOf(Base("  control.lqr.use_integrator: {range: [0, 1]}\n")),
              HasSubstr("key 'parameters.control.lqr.use_integrator': a bool key cannot be tuned"));
  // Both or neither of range and scale.
  EXPECT_THAT(ErrorOf(Base("  control.lqr.q_psi_per_rad2: {log: true}\n")), HasSubstr("give range: [lo, hi] or scale"));
  // A scale that leaves the key's range (r_acc must stay above 1e-9) or misses the start.
  EXPECT_THAT(ErrorOf(Base("  control.lqr.r_acc_per_m2_s4: {range: [0, 2], log: false}\n")),
              HasSubstr("key 'parameters.control.lqr.r_acc_per_m2_s4.range': reaches 0.0, outside the key's range [1e-09, 1e+09]"));
  EXPECT_THAT(ErrorOf(Base("  control.lqr.q_pos_per_m2: {scale: [2, 4]}\n")), HasSubstr("must hold 1, the start value"));
  // A range on a list whose start elements differ cannot hold the start.
  EXPECT_THAT(ErrorOf(Base("  control.lqr.q_pos_per_m2: {range: [1, 10]}\n")), HasSubstr("give scale:"));
  // A log range through 0.
  EXPECT_THAT(ErrorOf(Base("  control.lqr.q_psi_per_rad2: {range: [0, 8], log: true}\n")),
              HasSubstr("a log range must be above 0"));
  // Start keys are checked by hexfsw's own reader, located in the tune file.
  EXPECT_THAT(ErrorOf(Base() + "start:\n  control.lqr.q_pos_per_m2: [1, 2]\n"),
              HasSubstr("bad.tune.yaml:10: key 'start.control.lqr.q_pos_per_m2'"));
  EXPECT_THAT(ErrorOf(Base() + "start:\n  control.nothing: 1\n"),
              HasSubstr("bad.tune.yaml:10: key 'start.control.nothing': not a key of hexfsw's configuration"));
  // Validation seeds must be fresh.
  EXPECT_THAT(ErrorOf("name: t\nparameters:\n  control.lqr.q_psi_per_rad2: {scale: [0.5, 2]}\n"
                      "evaluation:\n  scenarios: [" + kScenario + "]\n  seeds: [1, 4]\n"
                      "validation:\n  seeds: [3, 10]\n"),
              HasSubstr("bad.tune.yaml:8: key 'validation.seeds': the validation seeds must be fresh"));
  // A scenario that does not exist; an objective statistic that is not one.
  EXPECT_THAT(ErrorOf("name: t\nparameters:\n  control.lqr.q_psi_per_rad2: {scale: [0.5, 2]}\n"
                      "evaluation:\n  scenarios: [nowhere.yaml]\n  seeds: [1, 4]\nvalidation:\n  seeds: [5, 10]\n"),
              HasSubstr("nowhere.yaml: no such scenario file"));
  EXPECT_THAT(ErrorOf(Base() + "objective: {statistic: mode}\n"), HasSubstr("key 'objective.statistic'"));
  EXPECT_THAT(ErrorOf(Base() + "sampler: {kind: grid}\n"), HasSubstr("key 'sampler.kind'"));
  // The campaign's settings are checked by planning it: a scenario key that is not one.
  EXPECT_THAT(ErrorOf(Base() + "  set: {duratoin_s: 5}\n"), HasSubstr("duratoin_s"));
}

// A sweep directory with points start and best whose records hold the given metric values.
std::string WriteValidation(const std::vector<double>& start, const std::vector<double>& best,
                            const std::string& name) {
  SweepSpec spec;
  spec.file = kScenario;
  spec.name = name;
  spec.scenarios = {kScenario};
  spec.first_seed = 1;
  spec.last_seed = start.size();
  spec.points = {{"start", {}}, {"best", {}}};
  spec.metrics = {"tracking.position.rms"};
  spec.worst_by = "tracking.position.rms";
  const SweepPlan plan = PlanSweep(spec);
  const std::string dir = scratch::Dir("tune_test") + "/" + name;
  WritePlan(plan, dir);
  for (const SweepRun& run : plan.runs) {
    const double value = (run.point == 0 ? start : best)[run.seed - 1];
    nlohmann::json record = {{"run", run.index}, {"point", plan.points[run.point].name}, {"seed", run.seed},
                             {"pass", std::isfinite(value)},
                             {"metrics", {{"tracking.position.rms", std::isfinite(value) ? nlohmann::json(value)
                                                                                        : nlohmann::json()}}}};
    WriteFile(dir + "/" + plan.RunDir(run) + "/record.json", record.dump());
  }
  return dir;
}

TEST(CompareValidation, PairedTestOnTheSeedsBothFlew) {
  // GIVEN best = start - 0.1 +- a little on every seed WHEN compared THEN the paired
  // test sees the difference (its interval holds -0.1) and calls the best better.
  const std::vector<double> start = {0.30, 0.42, 0.35, 0.50, 0.38, 0.45};
  const std::vector<double> best = {0.21, 0.31, 0.26, 0.40, 0.27, 0.36};
  const nlohmann::json c = CompareValidation(WriteValidation(start, best, "better"), {"tracking.position.rms"}, 0.05);
  const nlohmann::json& m = c["metrics"]["tracking.position.rms"];
  EXPECT_NEAR(m["start"]["mean"].get<double>(), 0.4, 1e-12);
  EXPECT_NEAR(m["best"]["mean"].get<double>(), 0.30166666666666667, 1e-12);
  EXPECT_EQ(m["paired"]["n"], 6);
  EXPECT_LT(m["paired"]["p_value"].get<double>(), 1e-5);
  EXPECT_LT(m["paired"]["diff_lo"].get<double>(), -0.0983);
  EXPECT_GT(m["paired"]["diff_hi"].get<double>(), -0.1);
  EXPECT_LT(m["paired"]["diff_hi"].get<double>(), 0);
  // Welch's test of the same numbers is weaker: the seeds' spread is not cancelled.
  EXPECT_GT(m["welch"]["p_value"].get<double>(), m["paired"]["p_value"].get<double>());
  EXPECT_TRUE(m["best_lower"].get<bool>());
  EXPECT_FALSE(m["best_higher"].get<bool>());
  EXPECT_EQ(c["points"]["best"]["passed"], 6);
}

TEST(CompareValidation, ARunWithoutAValueIsLeftOutOfThePairsAndFails) {
  const std::vector<double> start = {0.30, 0.42, 0.35, 0.50};
  const std::vector<double> best = {0.31, NAN, 0.36, 0.49};
  const nlohmann::json c = CompareValidation(WriteValidation(start, best, "missing"), {"tracking.position.rms"}, 0.05);
  EXPECT_EQ(c["metrics"]["tracking.position.rms"]["paired"]["n"], 3);
  EXPECT_EQ(c["metrics"]["tracking.position.rms"]["best"]["n"], 3);
  EXPECT_FALSE(c["metrics"]["tracking.position.rms"]["best_lower"].get<bool>());
  EXPECT_EQ(c["points"]["best"]["passed"], 3);
  EXPECT_EQ(c["points"]["start"]["passed"], 4);
  // A metric no record has cannot be compared: the message names it.
  EXPECT_THROW(
      {
        try {
          CompareValidation(WriteValidation(start, best, "missing2"), {"attitude.max_tilt_rad"}, 0.05);
        } catch (const InputError& e) {
          EXPECT_THAT(e.what(), HasSubstr("attitude.max_tilt_rad has fewer than two paired values"));
          throw;
        }
      },
      InputError);
}

TEST(TuneSlurmScript, OneWorkerPerArrayTaskWithTheModuleOnPythonPath) {
  const std::string script = TuneSlurmScript("s", "/usr/bin/python3", "/src/tools/tune_study.py", "/build/python",
                                             "/shared/study", 4, 2, "batch");
  EXPECT_THAT(script, HasSubstr("#SBATCH --array=0-3%2\n"));
  EXPECT_THAT(script, HasSubstr("#SBATCH --chdir=\"/shared/study\"\n"));
  EXPECT_THAT(script, HasSubstr("#SBATCH --partition=\"batch\"\n"));
  EXPECT_THAT(script, HasSubstr("export PYTHONPATH='/build/python'${PYTHONPATH:+:$PYTHONPATH}\n"));
  EXPECT_THAT(script, HasSubstr("exec '/usr/bin/python3' '/src/tools/tune_study.py' worker '/shared/study'\n"));
  // A module folder with a quote is quoted for bash, a study directory with one refused
  EXPECT_THAT(TuneSlurmScript("s", "p", "d", "/a'b", "/shared", 1, 0, ""),
              HasSubstr("export PYTHONPATH='/a'\\''b'${PYTHONPATH:+:$PYTHONPATH}\n"));
  EXPECT_THROW(TuneSlurmScript("s", "p", "d", "/build/python", "/sha\"red", 1, 0, ""), InputError);
  EXPECT_THROW(TuneSlurmScript("s", "p", "d", "/a", "/sh%ared", 1, 0, ""), InputError);
}

TEST(RunTuneCommand, ASlurmScriptThatCannotBeWrittenIsExitCodeFourNamingIt) {
  // GIVEN a study whose sbatch script would go onto a full disk
  const std::string dir = scratch::NewDir("tune_test_full");
  std::filesystem::create_directories(dir + "/workers");
  std::filesystem::create_symlink("/dev/full", dir + "/workers/tune.sbatch");
  TuneOptions options;
  options.tune_path = Write("full.tune.yaml", Base());
  options.out_dir = dir;
  options.slurm = true;
  options.dry_run = true;
  // WHEN it is planned for Slurm
  ::testing::internal::CaptureStderr();
  const int code = RunTuneCommand(options);
  const std::string err = ::testing::internal::GetCapturedStderr();
  // THEN the exit code is 4, naming the script and the system's reason, after study.json
  EXPECT_EQ(code, kTuneCannotWrite) << err;
  EXPECT_THAT(err, HasSubstr("hexsim tune: cannot write " + dir + "/workers/tune.sbatch: No space left on device"));
  EXPECT_TRUE(std::filesystem::is_regular_file(dir + "/study.json"));
}

}  // namespace
}  // namespace hexsim::app
