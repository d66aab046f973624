// Tests of `hexsim render` (sim/app/render_command.cc): its options and their checks,
// and bad flags or a run directory without logs ending with exit code 2 and a message
// naming the flag or the file, before anything is rendered.
#include "sim/app/render_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "test/sim/app/parse_args.h"
#include "test/scratch_dir.h"

namespace hexsim::app {
namespace {

using ::testing::HasSubstr;
using testing::ParseSubcommand;

// An empty directory of its own.
std::string EmptyDir(const std::string& name) {
  const std::string dir = scratch::Path("render_command_test", name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Runs RenderRunDirectory on `dir` with `flags`; returns the exit code and stderr.
std::pair<int, std::string> Render(const std::string& dir, const VideoFlags& flags) {
  ::testing::internal::CaptureStderr();
  const int code = RenderRunDirectory(dir, "", RenderSettings{}, flags, {}, "");
  return {code, ::testing::internal::GetCapturedStderr()};
}

TEST(RenderCommandTest, ParsesRunDirAndVideoFlags) {
  const std::string dir = EmptyDir("parse");
  const std::string model = HEXSIM_SOURCE_DIR "/models/mocap_room.xml";
  RenderOptions o;
  const auto r = ParseSubcommand(
      SetupRender,
      {"render", dir, "--out", "v.mp4", "--model", model, "--fps", "12.5", "--size", "320x240", "--view", "room:3"},
      &o);
  ASSERT_EQ(r.exit_code, 0) << r.message;
  EXPECT_EQ(o.run_dir, dir);
  EXPECT_EQ(o.out, "v.mp4");
  EXPECT_EQ(o.model_path, model);
  EXPECT_DOUBLE_EQ(o.video.fps, 12.5);
  EXPECT_EQ(o.video.size, "320x240");
  EXPECT_EQ(o.video.view, "room:3");
  // Unset flags keep the scenario's render settings.
  RenderOptions d;
  ASSERT_EQ(ParseSubcommand(SetupRender, {"render", dir}, &d).exit_code, 0);
  EXPECT_EQ(d.out, "");
  EXPECT_EQ(d.video.fps, 0.0);
  EXPECT_EQ(d.video.size, "");
  EXPECT_EQ(d.video.view, "");
}

TEST(RenderCommandTest, ChecksNameTheOption) {
  const std::string dir = EmptyDir("checks");
  struct Case {
    std::vector<std::string> args;
    const char* message;
  };
  const Case cases[] = {
      {{"render"}, "run_dir is required"},
      {{"render", "/no/such/run"}, "/no/such/run"},
      {{"render", dir, "--fps", "0.5"}, "--fps"},
      {{"render", dir, "--fps", "121"}, "--fps"},
      {{"render", dir, "--model", "/no/such/room.xml"}, "--model"},
      {{"render", dir, "--no-such-flag"}, "--no-such-flag"},
  };
  for (const Case& c : cases) {
    RenderOptions o;
    const auto r = ParseSubcommand(SetupRender, c.args, &o);
    EXPECT_NE(r.exit_code, 0) << c.message;
    EXPECT_THAT(r.message, HasSubstr(c.message));
  }
}

TEST(RenderCommandTest, ASizeThatIsNotWxHIsExitCode2NamingIt) {
  const std::string dir = EmptyDir("size");
  for (const char* size : {"640", "640*480", "640x", "8x480", "640x8", "x480", "640x480junk"}) {
    VideoFlags flags;
    flags.size = size;
    const auto [code, err] = Render(dir, flags);
    EXPECT_EQ(code, 2) << size;
    EXPECT_THAT(err, HasSubstr(std::string("--size '") + size + "' is not WxH")) << size;
  }
}

TEST(RenderCommandTest, AnUnknownViewIsExitCode2NamingIt) {
  VideoFlags flags;
  flags.view = "sideways";
  const auto [code, err] = Render(EmptyDir("view"), flags);
  EXPECT_EQ(code, 2);
  EXPECT_THAT(err, HasSubstr("unknown view 'sideways'"));
}

TEST(RenderCommandTest, ARunDirectoryWithoutLogsIsExitCode2NamingTheFile) {
  const std::string dir = EmptyDir("no_logs");
  // RenderRunDirectory needs truth.csv ...
  const auto [code, err] = Render(dir, VideoFlags{});
  EXPECT_EQ(code, 2);
  EXPECT_THAT(err, HasSubstr("cannot render " + dir));
  EXPECT_THAT(err, HasSubstr("truth.csv"));
  // ... and `hexsim render` first the run's resolved scenario.
  RenderOptions o;
  o.run_dir = dir;
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(RunRender(o), 2);
  EXPECT_THAT(::testing::internal::GetCapturedStderr(), HasSubstr(dir + "/scenario.yaml"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/video.mp4"));
}

}  // namespace
}  // namespace hexsim::app
