// `hexsim run --video` and `hexsim render` end to end: the video has the requested
// frames, and rendering does not change the flight.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "test/scratch_dir.h"

namespace {

namespace fs = std::filesystem;

int Shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

class RunVideoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = hexsim::scratch::NewDir("run_video");
  }
  std::string Hexsim(const std::string& args) {
    return std::string(HEXSIM_BIN_DIR "/hexsim ") + args + " >>" + dir_ + "/out.txt 2>&1";
  }
  std::string dir_;
};

TEST_F(RunVideoTest, VideoHasRequestedFramesAndDoesNotChangeTheFlight) {
  const std::string scenario = HEXSIM_SOURCE_DIR "/scenarios/demo.yaml";
  // GIVEN the same short flight with and without --video
  ASSERT_EQ(Shell(Hexsim("run " + scenario + " --out " + dir_ + "/plain --quiet --set duration_s=4 --set expect={}")), 0)
      << ReadFile(dir_ + "/out.txt");
  ASSERT_EQ(Shell(Hexsim("run " + scenario + " --out " + dir_ + "/video --quiet --set duration_s=4 --set expect={} "
                       "--video --size 160x120 --fps 10")),
            0)
      << ReadFile(dir_ + "/out.txt");
  // THEN the flights are byte-identical
  const std::string truth_plain = ReadFile(dir_ + "/plain/truth.csv");
  EXPECT_GT(truth_plain.size(), 1000u);
  EXPECT_EQ(truth_plain, ReadFile(dir_ + "/video/truth.csv"));
  EXPECT_EQ(ReadFile(dir_ + "/plain/estimate.csv"), ReadFile(dir_ + "/video/estimate.csv"));

  // AND the video has duration x fps frames (+-1), checked with ffprobe when present.
  const std::string video = dir_ + "/video/video.mp4";
  ASSERT_TRUE(fs::exists(video)) << ReadFile(dir_ + "/out.txt");
  EXPECT_GT(fs::file_size(video), 1000u);
  if (Shell("command -v ffprobe >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "ffprobe not installed: frame count not checked";
  }
  const std::string count_file = dir_ + "/frames.txt";
  ASSERT_EQ(Shell("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                "stream=nb_read_frames -of csv=p=0 " + video + " > " + count_file),
            0);
  const int frames = std::stoi(ReadFile(count_file));
  EXPECT_NEAR(frames, 40, 1);

  // AND `hexsim render` re-renders the finished run from its logs alone.
  ASSERT_EQ(Shell(Hexsim("render " + dir_ + "/plain --out " + dir_ + "/re.mp4 --size 160x120 --fps 5")), 0)
      << ReadFile(dir_ + "/out.txt");
  ASSERT_EQ(Shell("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                "stream=nb_read_frames -of csv=p=0 " + dir_ + "/re.mp4 > " + count_file),
            0);
  EXPECT_NEAR(std::stoi(ReadFile(count_file)), 20, 1);
}

TEST_F(RunVideoTest, UnwritableVideoPathIsAClearErrorAndLeavesNoFile) {
  ASSERT_EQ(Shell(Hexsim("run " HEXSIM_SOURCE_DIR "/scenarios/demo.yaml --out " + dir_ +
                       "/plain --quiet --set duration_s=1 --set expect={}")),
            0);
  EXPECT_EQ(Shell(Hexsim("render " + dir_ + "/plain --out /nonexistent/dir/v.mp4")), 2);
  EXPECT_NE(ReadFile(dir_ + "/out.txt").find("/nonexistent/dir/v.mp4"), std::string::npos)
      << ReadFile(dir_ + "/out.txt");
  EXPECT_FALSE(fs::exists("/nonexistent/dir/v.mp4"));
}

}  // namespace
