#include "sim/render/recording.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "sim/model_params.h"
#include "sim/world.h"
#include "test/scratch_dir.h"

namespace hexsim::render {
namespace {

namespace fs = std::filesystem;

bool InPath(const std::string& program) {
  return std::system(("command -v " + program + " >/dev/null 2>&1").c_str()) == 0;
}

std::string Capture(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return out;
  char buffer[256];
  while (fgets(buffer, sizeof(buffer), pipe) != nullptr) out += buffer;
  pclose(pipe);
  return out;
}

// Frames in an MP4 as ffprobe counts them, or -1 without ffprobe.
int ProbeFrames(const std::string& path) {
  if (!InPath("ffprobe")) return -1;
  const std::string out = Capture("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                                  "stream=nb_read_frames -of default=nw=1:nk=1 '" + path + "'");
  return out.empty() ? -2 : std::stoi(out);
}

class RecordingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch::NewDir("hexsim_recording_test");
  }

  // A synthetic run: 2 s of flight north at 0.5 m/s, 1 m up, truth at 200 Hz,
  // estimate at 40 Hz (0.3 m east of the truth), control at 40 Hz; the estimate and
  // control times are `fsw_time_at_sim_zero_s` later, as hexfsw logs them in real time.
  void WriteRun(bool with_estimate = true, bool with_control = true,
                double fsw_time_at_sim_zero_s = 0.0) {
    std::ofstream truth(dir_ / "truth.csv");
    truth << "t_s,n_m,e_m,d_m,phi_rad,theta_rad,psi_rad,u_m_s,v_m_s,w_m_s,p_rad_s,q_rad_s,r_rad_s";
    for (int i = 1; i <= 6; ++i) truth << ",omega_" << i;
    for (int i = 1; i <= 6; ++i) truth << ",omega_des_" << i;
    truth << ",acc_x_m_s2,acc_y_m_s2,acc_z_m_s2\n";
    for (int k = 0; k <= 400; ++k) {
      const double t = k * 0.005;
      truth << t << "," << (-0.5 + 0.5 * t) << ",0,-1,0,-0.05,0.1,0.5,0,0,0,0,0";
      for (int i = 0; i < 12; ++i) truth << ",139";
      truth << ",-0.3,0,-9.81\n";
    }
    if (with_estimate) {
      std::ofstream est(dir_ / "estimate.csv");
      est.precision(12);
      est << "t_s,n_m,e_m,d_m,u_m_s,v_m_s,w_m_s,phi_rad,theta_rad,psi_rad,bx_rad_s,by_rad_s,bz_rad_s";
      for (const char* s : {"n", "e", "d", "u", "v", "w", "phi", "theta", "psi", "bx", "by", "bz"}) est << ",P_" << s;
      est << ",innov_acc_x,innov_acc_y,cam_age_s\n";
      for (int k = 0; k <= 80; ++k) {
        const double t = k * 0.025;
        est << fsw_time_at_sim_zero_s + t << "," << (-0.5 + 0.5 * t) << ",0.3,-1,0.5,0,0,0,-0.05,0.1,0,0,0";
        for (int i = 0; i < 12; ++i) est << ",0.01";
        est << ",0,0," << (k < 4 ? -1.0 : 0.025 * (k % 4)) << "\n";
      }
    }
    if (with_control) {
      std::ofstream ctl(dir_ / "control.csv");
      ctl.precision(12);
      ctl << "t_s,ref_n_m,ref_e_m,ref_d_m,ref_vn_m_s,ref_ve_m_s,ref_vd_m_s,ref_psi_rad,thrust_N,"
             "phi_cmd_rad,theta_cmd_rad,r_cmd_rad_s,nick,roll,yaw,gas,frame,mode\n";
      for (int k = 0; k <= 80; ++k) {
        const double t = k * 0.025;
        ctl << fsw_time_at_sim_zero_s + t << "," << (-0.5 + 0.5 * t) << ",0,-1.1,0.5,0,0,0.1,19.6,0,0,0,0,0,0,139," << k + 1 << ",track\n";
      }
    }
  }

  RenderRunOptions Options(int fps = 15) const {
    RenderRunOptions o;
    o.run_dir = dir_.string();
    o.recording.fps = fps;
    o.recording.render.width_px = 320;
    o.recording.render.height_px = 240;
    o.recording.render.view = ParseView("room:2");
    o.faults.push_back({1.0, 1.5, "motor 3 failed"});
    return o;
  }
  fs::path dir_;
};

TEST_F(RecordingTest, RenderRunWritesOneFramePerFramePeriodOfTheLog) {
  if (!InPath("ffmpeg")) GTEST_SKIP() << "ffmpeg is not installed; see the PNG fallback test";
  WriteRun();
  const RecordingResult r = RenderRun(Options(15));
  // 2 s at 15 fps: frames at 0, 1/15, ..., 2 s.
  EXPECT_EQ(r.frames, 31);
  EXPECT_NEAR(r.duration_s, 2.0, 1.0 / 15.0 + 1e-9);
  EXPECT_EQ(r.format, VideoFormat::kMp4);
  EXPECT_EQ(r.output_path, (dir_ / "video.mp4").string());
  EXPECT_TRUE(r.notices.empty()) << r.notices.front();
  EXPECT_FALSE(fs::exists(dir_ / "video.mp4.part"));
  const int probed = ProbeFrames(r.output_path);
  if (probed == -1) GTEST_SKIP() << "ffprobe is not installed; frame count of the file not checked";
  EXPECT_EQ(probed, 31);
}

TEST_F(RecordingTest, RenderRunFallsBackToPngsAndReportsMissingLogs) {
  WriteRun(/*with_estimate=*/false, /*with_control=*/false);
  RenderRunOptions o = Options(10);
  o.recording.ffmpeg = (dir_ / "no-ffmpeg-here").string();
  const RecordingResult r = RenderRun(o);
  EXPECT_EQ(r.format, VideoFormat::kPngSequence);
  EXPECT_EQ(r.frames, 21);
  size_t pngs = 0;
  for (const auto& e : fs::directory_iterator(r.output_path)) pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, 21u);
  // Notices: the missing estimate and control logs and the PNG fallback.
  std::string all;
  for (const auto& n : r.notices) all += n + "\n";
  EXPECT_NE(all.find("estimate.csv"), std::string::npos) << all;
  EXPECT_NE(all.find("control.csv"), std::string::npos) << all;
  EXPECT_NE(all.find("ffmpeg not found"), std::string::npos) << all;
}

// The bytes of every file in `dir`, by name.
std::map<std::string, std::string> FileBytes(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::ifstream in(e.path(), std::ios::binary);
    files[e.path().filename().string()] =
        std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return files;
}

TEST_F(RecordingTest, RenderRunPutsTheFlightSoftwaresLogsOnSimTime) {
  // GIVEN the frames of a run whose hexfsw logged on sim time
  WriteRun();
  RenderRunOptions o = Options(10);
  o.recording.ffmpeg = "";  // PNG frames, compared byte by byte
  o.recording.output_path = (dir_ / "sim_clock.mp4").string();
  const RecordingResult sim_clock = RenderRun(o);
  // WHEN the same run is logged 8123.25 s later on hexfsw's clock, and rendered with
  // that offset
  const double fsw_time_at_sim_zero_s = 8123.25;
  WriteRun(true, true, fsw_time_at_sim_zero_s);
  o.fsw_time_at_sim_zero_s = fsw_time_at_sim_zero_s;
  o.recording.output_path = (dir_ / "monotonic.mp4").string();
  const RecordingResult monotonic = RenderRun(o);
  // THEN every frame (ghost, reference, errors and camera age in the overlay) is the same
  ASSERT_EQ(sim_clock.frames, 21);
  ASSERT_EQ(monotonic.frames, 21);
  const auto expected = FileBytes(sim_clock.output_path);
  EXPECT_EQ(expected.size(), 21u);
  const auto got = FileBytes(monotonic.output_path);
  for (const auto& [name, bytes] : expected) EXPECT_TRUE(got.at(name) == bytes) << name;
  // ... and without the offset the estimate and reference are missing from the frames
  o.fsw_time_at_sim_zero_s = 0.0;
  o.recording.output_path = (dir_ / "unmapped.mp4").string();
  EXPECT_FALSE(FileBytes(RenderRun(o).output_path) == expected);
}

TEST_F(RecordingTest, RenderRunErrorsNameTheFileAndLeaveNoVideo) {
  // No truth.csv at all.
  try {
    RenderRun(Options());
    FAIL() << "no error without truth.csv";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("truth.csv"), std::string::npos) << e.what();
  }
  // A malformed value in the middle of truth.csv.
  WriteRun();
  {
    std::ofstream truth(dir_ / "truth.csv", std::ios::app);
    truth << "2.005,abc,0,-1,0,0,0,0,0,0,0,0,0,139,139,139,139,139,139,139,139,139,139,139,139,0,0,0\n";
    truth << "2.010,1,0,-1,0,0,0,0,0,0,0,0,0,139,139,139,139,139,139,139,139,139,139,139,139,0,0,0\n";
  }
  try {
    RenderRun(Options());
    FAIL() << "no error for a malformed truth.csv";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("truth.csv' line 403 column 'n_m'"), std::string::npos) << e.what();
  }
  // An unwritable output path.
  fs::remove(dir_ / "truth.csv");
  WriteRun();
  RenderRunOptions o = Options();
  o.recording.output_path = (dir_ / "no_such_dir" / "v.mp4").string();
  EXPECT_THROW(RenderRun(o), VideoError);
  EXPECT_FALSE(fs::exists(dir_ / "video.mp4"));
  EXPECT_FALSE(fs::exists(dir_ / "no_such_dir"));
}

// Hover at omega_h in free air for `steps` steps, optionally recording.
std::vector<sim::TruthState> Fly(int steps, LiveRecorder* recorder, sim::World* world) {
  std::vector<sim::TruthState> states;
  const double omega_h = std::sqrt(world->params().mass_kg * 9.81 / (6.0 * world->params().k_F));
  sim::RotorArray setpoints;
  setpoints.fill(omega_h);
  setpoints[0] += 3.0;  // a slow drift, so the pose changes
  world->SetMotorSetpoints(setpoints);
  for (int k = 0; k < steps; ++k) {
    world->Step();
    if (recorder != nullptr) {
      LiveExtras extras;
      VehiclePose estimate{world->Truth().p_world_m + Eigen::Vector3d(0.0, 0.2, 0.0), world->Truth().q_world_flu};
      extras.estimate = estimate;
      extras.reference_world_m = Eigen::Vector3d(0.0, 0.0, 1.0);
      extras.camera_age_s = 0.05;
      recorder->OnStep(*world, extras);
    }
    states.push_back(world->Truth());
  }
  return states;
}

TEST_F(RecordingTest, LiveRecorderRendersInSimTimeAndDoesNotChangeThePhysics) {
  auto world_a = sim::World::Load(sim::DefaultRoomModelPath());
  auto world_b = sim::World::Load(sim::DefaultRoomModelPath());
  world_a->Reset(Eigen::Vector3d(0.0, 0.0, 1.0), 0.0, 139.0);
  world_b->Reset(Eigen::Vector3d(0.0, 0.0, 1.0), 0.0, 139.0);

  RecordingOptions o;
  o.render.width_px = 160;
  o.render.height_px = 120;
  o.render.view = ParseView("chase");
  o.fps = 20.0;
  o.output_path = (dir_ / "live.mp4").string();
  o.ffmpeg = InPath("ffmpeg") ? "ffmpeg" : "";
  LiveRecorder recorder(*world_a, o);

  // GIVEN 1.5 s at 1 kHz with and without the recorder
  const auto recorded = Fly(1500, &recorder, world_a.get());
  const auto plain = Fly(1500, nullptr, world_b.get());
  const RecordingResult r = recorder.Finish();

  // THEN the frames are those of the sim-time instants 0, 0.05, ..., 1.5 s
  EXPECT_EQ(r.frames, 31);
  EXPECT_EQ(recorder.frames(), 31);
  // AND the physics is bit-identical with and without recording
  ASSERT_EQ(recorded.size(), plain.size());
  for (size_t k = 0; k < plain.size(); ++k) {
    ASSERT_EQ(recorded[k].p_world_m, plain[k].p_world_m) << "step " << k;
    ASSERT_EQ(recorded[k].q_world_flu.coeffs(), plain[k].q_world_flu.coeffs()) << "step " << k;
    ASSERT_EQ(recorded[k].v_world_m_s, plain[k].v_world_m_s) << "step " << k;
    ASSERT_EQ(recorded[k].omega, plain[k].omega) << "step " << k;
  }
  if (r.format == VideoFormat::kMp4) {
    const int probed = ProbeFrames(r.output_path);
    if (probed != -1) {
      EXPECT_EQ(probed, 31);
    }
  }
}

TEST_F(RecordingTest, LiveRecorderRepeatsFramesWhenStepsAreLongerThanAFrame) {
  // GIVEN physics steps of 10 ms and a 250 fps video (2.5 frames per step)
  sim::WorldOptions wo;
  wo.timestep_s = 0.01;
  auto world = sim::World::Load(sim::DefaultRoomModelPath(), wo);
  world->ResetOnFloor(0.0, 0.0, 0.0);
  RecordingOptions o;
  o.render.width_px = 64;
  o.render.height_px = 48;
  o.render.overlays = false;
  o.fps = 250.0;
  o.output_path = (dir_ / "coarse.mp4").string();
  o.ffmpeg = "";  // PNG frames, no encoder needed
  LiveRecorder recorder(*world, o);
  recorder.OnStep(*world);
  for (int k = 0; k < 20; ++k) {
    world->Step();
    recorder.OnStep(*world);
  }
  const RecordingResult r = recorder.Finish();
  // THEN 0.2 s of sim time still gives 0.2 * 250 frames + the one at t0
  EXPECT_EQ(r.frames, 51);
  EXPECT_EQ(r.format, VideoFormat::kPngSequence);
}

}  // namespace
}  // namespace hexsim::render
