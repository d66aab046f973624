#include "sim/render/video_writer.h"
#include "test/scratch_dir.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace hexsim::render {
namespace {

namespace fs = std::filesystem;

// True when `program` is an executable in PATH.
bool InPath(const std::string& program) {
  const std::string command = "command -v " + program + " >/dev/null 2>&1";
  return std::system(command.c_str()) == 0;
}

// Runs a command and returns its standard output.
std::string Capture(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return out;
  char buffer[256];
  while (fgets(buffer, sizeof(buffer), pipe) != nullptr) out += buffer;
  pclose(pipe);
  return out;
}

std::vector<std::string> DirectoryNames(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

class VideoWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch::NewDir("hexsim_video_test");
  }

  VideoParams Params(const std::string& name) const {
    VideoParams p;
    p.path = (dir_ / name).string();
    p.width_px = 160;
    p.height_px = 120;
    p.fps = 30.0;
    return p;
  }
  // A moving colour gradient, so the encoder has something to encode.
  static void Fill(std::vector<uint8_t>* rgb, int w, int h, int k) {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        uint8_t* p = rgb->data() + 3 * (size_t(y) * size_t(w) + size_t(x));
        p[0] = uint8_t(x + 4 * k);
        p[1] = uint8_t(y * 2);
        p[2] = uint8_t(128 + k);
      }
  }
  static void WriteFrames(VideoWriter* writer, const VideoParams& p, int n) {
    for (int k = 0; k < n; ++k) {
      std::vector<uint8_t> frame = writer->AcquireFrameBuffer();
      Fill(&frame, p.width_px, p.height_px, k);
      writer->Write(std::move(frame));
    }
  }
  fs::path dir_;
};

TEST_F(VideoWriterTest, Mp4HasTheRequestedFrameCountAndDuration) {
  if (!InPath("ffmpeg")) GTEST_SKIP() << "ffmpeg is not installed; MP4 output not tested";
  const VideoParams p = Params("video.mp4");
  VideoWriter writer(p);
  EXPECT_EQ(writer.format(), VideoFormat::kMp4);
  EXPECT_TRUE(writer.notice().empty());
  WriteFrames(&writer, p, 45);  // 1.5 s at 30 fps
  // Until Close() only the temporary file exists.
  EXPECT_FALSE(fs::exists(p.path));
  writer.Close();
  EXPECT_EQ(DirectoryNames(dir_), std::vector<std::string>{"video.mp4"});
  EXPECT_GT(fs::file_size(p.path), 1000u);

  if (!InPath("ffprobe")) {
    GTEST_SKIP() << "ffprobe is not installed; frame count and duration not checked";
  }
  const std::string probe = Capture(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=codec_name,pix_fmt,width,height,nb_read_frames:format=duration -of default=nw=1 '" +
      p.path + "'");
  EXPECT_NE(probe.find("codec_name=h264"), std::string::npos) << probe;
  EXPECT_NE(probe.find("pix_fmt=yuv420p"), std::string::npos) << probe;
  EXPECT_NE(probe.find("width=160"), std::string::npos) << probe;
  EXPECT_NE(probe.find("nb_read_frames=45"), std::string::npos) << probe;
  const size_t at = probe.find("duration=");
  ASSERT_NE(at, std::string::npos) << probe;
  EXPECT_NEAR(std::stod(probe.substr(at + 9)), 1.5, 1.0 / 30.0 + 1e-6) << probe;
}

TEST_F(VideoWriterTest, MissingFfmpegFallsBackToPngFramesWithANotice) {
  VideoParams p = Params("video.mp4");
  p.ffmpeg = (dir_ / "no-such-ffmpeg").string();
  VideoWriter writer(p);
  EXPECT_EQ(writer.format(), VideoFormat::kPngSequence);
  EXPECT_NE(writer.notice().find("ffmpeg not found"), std::string::npos) << writer.notice();
  EXPECT_NE(writer.notice().find("no-such-ffmpeg"), std::string::npos) << writer.notice();
  WriteFrames(&writer, p, 5);
  writer.Close();
  EXPECT_EQ(writer.output_path(), (dir_ / "video_frames").string());
  EXPECT_EQ(DirectoryNames(dir_), std::vector<std::string>{"video_frames"});
  const std::vector<std::string> frames = DirectoryNames(dir_ / "video_frames");
  ASSERT_EQ(frames.size(), 5u);
  EXPECT_EQ(frames.front(), "frame_000000.png");
  EXPECT_EQ(frames.back(), "frame_000004.png");
  // Each is a complete PNG: signature at the start, IEND chunk at the end.
  std::ifstream in(dir_ / "video_frames" / "frame_000004.png", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  EXPECT_EQ(bytes.substr(bytes.size() - 8, 4), "IEND");

  // A second video of the same name replaces the frame directory.
  VideoWriter again(p);
  WriteFrames(&again, p, 2);
  again.Close();
  EXPECT_EQ(DirectoryNames(dir_ / "video_frames").size(), 2u);
}

TEST_F(VideoWriterTest, UnwritablePathsGiveAClearMessageAndLeaveNothing) {
  std::ofstream(dir_ / "plain_file") << "x";
  for (const std::string& path : {(dir_ / "missing_dir" / "v.mp4").string(),
                                  (dir_ / "plain_file" / "v.mp4").string(), dir_.string()}) {
    VideoParams p = Params("unused.mp4");
    p.path = path;
    try {
      VideoWriter writer(p);
      FAIL() << "no error for " << path;
    } catch (const VideoError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(DirectoryNames(dir_), std::vector<std::string>{"plain_file"});
}

TEST_F(VideoWriterTest, FailingEncoderIsReportedAndLeavesNoFile) {
  // GIVEN an "encoder" that exits at once without reading (false(1))
  if (!InPath("false")) GTEST_SKIP() << "no 'false' program";
  VideoParams p = Params("video.mp4");
  p.ffmpeg = "false";
  std::string message;
  try {
    VideoWriter writer(p);
    WriteFrames(&writer, p, 60);
    writer.Close();
  } catch (const VideoError& e) {
    message = e.what();
  }
  // THEN the error names the video, and no partial file remains
  EXPECT_NE(message.find("video.mp4"), std::string::npos) << message;
  EXPECT_TRUE(DirectoryNames(dir_).empty());
}

TEST_F(VideoWriterTest, AbandonedOrEmptyVideosLeaveNoFile) {
  const VideoParams p = Params("video.mp4");
  {
    VideoWriter writer(p);
    WriteFrames(&writer, p, 10);
  }  // destroyed without Close()
  EXPECT_TRUE(DirectoryNames(dir_).empty());

  VideoWriter empty(p);
  try {
    empty.Close();
    FAIL() << "no error for a video without frames";
  } catch (const VideoError& e) {
    EXPECT_NE(std::string(e.what()).find("no frames"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(DirectoryNames(dir_).empty());
}

TEST_F(VideoWriterTest, BadParametersAreRejected) {
  VideoParams p = Params("v.mp4");
  p.fps = 0.0;
  EXPECT_THROW(VideoWriter{p}, VideoError);
  p = Params("v.mp4");
  p.width_px = -4;
  EXPECT_THROW(VideoWriter{p}, VideoError);
  if (InPath("ffmpeg")) {
    p = Params("v.mp4");
    p.width_px = 161;  // yuv420p needs even sizes
    EXPECT_THROW(VideoWriter{p}, VideoError);
  }
  EXPECT_TRUE(DirectoryNames(dir_).empty());
}

}  // namespace
}  // namespace hexsim::render
