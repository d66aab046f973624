// Tests of sim/app/sweep_command.cc: --shard texts (I/N and auto/N from the array task
// index of Slurm or Kubernetes), the sbatch array script, and --slurm without sbatch.
#include "sim/app/sweep_command.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "bridge/wire/check.h"
#include "test/scratch_dir.h"

namespace hexsim::app {
namespace {
namespace fs = std::filesystem;

// Sets (or, with nullopt, unsets) an environment variable for one test and puts the
// old value back at the end.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, std::optional<std::string> value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value) {
      ::setenv(name, value->c_str(), 1);
    } else {
      ::unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

// The message of the InputError that ParseShard(text) throws ("" when it does not).
std::string ShardError(const std::string& text) {
  int shard = -1, shards = -1;
  try {
    ParseShard(text, &shard, &shards);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ParseShard, ExplicitIndexOfCount) {
  int shard = -1, shards = -1;
  ParseShard("0/1", &shard, &shards);
  EXPECT_EQ(shard, 0);
  EXPECT_EQ(shards, 1);
  ParseShard("31/32", &shard, &shards);
  EXPECT_EQ(shard, 31);
  EXPECT_EQ(shards, 32);
}

TEST(ParseShard, AutoTakesSlurmArrayTaskIdFirst) {
  ScopedEnv slurm("SLURM_ARRAY_TASK_ID", "5");
  ScopedEnv k8s("JOB_COMPLETION_INDEX", "2");
  int shard = -1, shards = -1;
  ParseShard("auto/8", &shard, &shards);
  EXPECT_EQ(shard, 5);
  EXPECT_EQ(shards, 8);
}

TEST(ParseShard, AutoTakesJobCompletionIndexWithoutSlurm) {
  ScopedEnv slurm("SLURM_ARRAY_TASK_ID", std::nullopt);
  ScopedEnv k8s("JOB_COMPLETION_INDEX", "7");
  int shard = -1, shards = -1;
  ParseShard("auto/8", &shard, &shards);
  EXPECT_EQ(shard, 7);
  EXPECT_EQ(shards, 8);
}

TEST(ParseShard, AutoWithoutAnIndexNamesBothVariables) {
  ScopedEnv slurm("SLURM_ARRAY_TASK_ID", std::nullopt);
  ScopedEnv k8s("JOB_COMPLETION_INDEX", std::nullopt);
  EXPECT_EQ(ShardError("auto/4"), "--shard auto/4: neither SLURM_ARRAY_TASK_ID nor JOB_COMPLETION_INDEX is set");
}

TEST(ParseShard, AutoRejectsAnIndexThatIsNotANumberOrTooLarge) {
  {
    ScopedEnv slurm("SLURM_ARRAY_TASK_ID", "1-3");
    EXPECT_EQ(ShardError("auto/4"), "--shard auto/4: SLURM_ARRAY_TASK_ID=1-3 is not a task index");
  }
  {
    ScopedEnv slurm("SLURM_ARRAY_TASK_ID", std::nullopt);
    ScopedEnv k8s("JOB_COMPLETION_INDEX", "");
    EXPECT_EQ(ShardError("auto/4"), "--shard auto/4: JOB_COMPLETION_INDEX= is not a task index");
  }
  {
    ScopedEnv slurm("SLURM_ARRAY_TASK_ID", "4");
    EXPECT_EQ(ShardError("auto/4"), "--shard auto/4: shard 4 is not below 4");
  }
}

TEST(ParseShard, RejectsBadTextsAndAnIndexNotBelowTheCount) {
  for (const std::string text : {"", "3", "/4", "1/", "-1/4", "1/-4", "a/4", "auto", "1/4/2", " 1/4", "1.0/4",
                                 "1234567890/4"}) {
    EXPECT_EQ(ShardError(text), "--shard " + text + ": expected I/N or auto/N") << text;
  }
  EXPECT_EQ(ShardError("0/0"), "--shard 0/0: N must be >= 1");
  EXPECT_EQ(ShardError("4/4"), "--shard 4/4: shard 4 is not below 4");
  EXPECT_EQ(ShardError("9/4"), "--shard 9/4: shard 9 is not below 4");
}

TEST(SlurmScript, ArrayWithThrottlePartitionAndRunFlags) {
  const std::string script =
      SlurmScript("hover_dispersed", "/opt/hexsim/bin/hexsim", "/shared/s.sweep.yaml", "/shared/out", 8, 2, "batch",
                  {"--fsw", "/opt/hexsim/bin/hexfsw", "--gs-key", "/shared/gs.key", "--insecure-gs"});
  EXPECT_EQ(script,
            "#!/bin/bash\n"
            "# Sweep hover_dispersed: one array task per shard; written by hexsim sweep --slurm.\n"
            "# The sweep directory must be on a file system every node shares.\n"
            "#SBATCH --job-name=hexsim-hover_dispersed\n"
            "#SBATCH --array=0-7%2\n"
            "#SBATCH --ntasks=1\n"
            "#SBATCH --cpus-per-task=1\n"
            "#SBATCH --chdir=\"/shared/out\"\n"
            "#SBATCH --output=\"/shared/out/slurm/task_%a.out\"\n"
            "#SBATCH --partition=\"batch\"\n"
            "set -euo pipefail\n"
            "exec '/opt/hexsim/bin/hexsim' sweep '/shared/s.sweep.yaml' --out '/shared/out' --shard auto/8 --jobs 1"
            " --fsw '/opt/hexsim/bin/hexfsw' --gs-key '/shared/gs.key' --insecure-gs\n");
}

TEST(SlurmScript, WithoutThrottlePartitionOrFswAndWithQuotesInPaths) {
  const std::string script = SlurmScript("s", "/it's/hexsim", "/a b/s.yaml", "/out", 1, 0, "", {});
  EXPECT_NE(script.find("\n#SBATCH --array=0-0\n"), std::string::npos) << script;
  EXPECT_EQ(script.find("--partition"), std::string::npos) << script;
  EXPECT_EQ(script.find("--fsw"), std::string::npos) << script;
  EXPECT_NE(script.find("\nexec '/it'\\''s/hexsim' sweep '/a b/s.yaml' --out '/out' --shard auto/1 --jobs 1\n"),
            std::string::npos)
      << script;
}

TEST(SlurmScript, QuotesASweepDirectoryWithSpacesAndRejectsWhatSbatchCannotCarry) {
  const std::string script = SlurmScript("s", "/bin/hexsim", "/s.yaml", "/my sweeps/s", 2, 0, "", {});
  EXPECT_NE(script.find("\n#SBATCH --chdir=\"/my sweeps/s\"\n#SBATCH --output=\"/my sweeps/s/slurm/task_%a.out\"\n"),
            std::string::npos)
      << script;
  for (const std::string dir : {"/a\"b", "/a\\b", "/100%", "/a\nb"}) {
    try {
      SlurmScript("s", "/bin/hexsim", "/s.yaml", dir, 2, 0, "", {});
      ADD_FAILURE() << "no InputError for " << dir;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), "the sweep directory '" + dir +
                                           "' holds \", \\, % or a newline, which an #SBATCH line cannot carry");
    }
  }
  EXPECT_THROW(SlurmScript("s", "/bin/hexsim", "/s.yaml", "/out", 2, 0, "a\"b", {}), InputError);
}

TEST(RunSweepCommand, SlurmWithoutSbatchOnPathIsBadInputAfterWritingTheScript) {
  const fs::path dir = scratch::NewDir("sweep_command_no_sbatch");
  fs::create_directories(dir / "empty_bin");
  const std::string sweep = (dir / "s.sweep.yaml").string();
  std::ofstream(sweep) << "name: s\nscenarios: [" HEXSIM_SOURCE_DIR "/scenarios/regression/hover.yaml]\nruns: 2\n";
  ScopedEnv path("PATH", (dir / "empty_bin").string());
  SweepOptions options;
  options.sweep_path = sweep;
  options.out_dir = (dir / "out").string();
  options.slurm = true;
  options.hexsim_path = "/opt/hexsim/bin/hexsim";
  ::testing::internal::CaptureStderr();
  const int code = RunSweepCommand(options);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, kSweepBadInput);
  EXPECT_NE(err.find("hexsim sweep: cannot run sbatch: no sbatch on PATH (the script is " + options.out_dir +
                     "/slurm/sweep.sbatch)"),
            std::string::npos)
      << err;
  EXPECT_TRUE(fs::is_regular_file(dir / "out/slurm/sweep.sbatch"));
  EXPECT_FALSE(fs::exists(dir / "out/slurm/sbatch.out"));
}

TEST(RunSweepCommand, ASlurmScriptThatCannotBeWrittenIsExitCodeFourNamingIt) {
  // GIVEN a sweep whose Slurm script would go onto a full disk
  const fs::path dir = scratch::NewDir("sweep_command_full");
  const std::string sweep = (dir / "s.sweep.yaml").string();
  std::ofstream(sweep) << "name: s\nscenarios: [" HEXSIM_SOURCE_DIR "/scenarios/regression/hover.yaml]\nruns: 2\n";
  fs::create_directories(dir / "out/slurm");
  fs::create_symlink("/dev/full", dir / "out/slurm/sweep.sbatch");
  SweepOptions options;
  options.sweep_path = sweep;
  options.out_dir = (dir / "out").string();
  options.slurm = true;
  options.dry_run = true;
  options.hexsim_path = "/opt/hexsim/bin/hexsim";
  // WHEN it is planned for Slurm
  ::testing::internal::CaptureStderr();
  const int code = RunSweepCommand(options);
  const std::string err = ::testing::internal::GetCapturedStderr();
  // THEN the exit code is 4, naming the script and the system's reason
  EXPECT_EQ(code, kSweepCannotWrite);
  EXPECT_NE(err.find("hexsim sweep: cannot write " + options.out_dir + "/slurm/sweep.sbatch: No space left on device"),
            std::string::npos)
      << err;
}

}  // namespace
}  // namespace hexsim::app
