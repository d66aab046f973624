#include "sim/render/video_bench.h"

#include <mujoco/mujoco.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <cmath>
#include <filesystem>
#include <memory>

#include "bridge/wire/constants.h"
#include "sim/model_params.h"

namespace hexsim::render {

namespace {

// A figure eight at about 1 m/s, 1.2 m above the floor, and its reference path.
Eigen::Vector3d FigureEight(double t_s) {
  const double w = 2.0 * kPi / 8.0;
  return Eigen::Vector3d(1.2 * std::sin(w * t_s), 0.6 * std::sin(2.0 * w * t_s), 1.2);
}

// The scripted frame k at `fps`: pose along the figure eight, banked into the turn,
// an estimate a few centimetres off, hover motor speeds.
FrameInput ScriptedFrame(int k, double fps, const std::vector<Eigen::Vector3d>* reference, Trail* trail,
                         PropSpinner* spinner) {
  const double t = k / fps;
  FrameInput in;
  in.t_s = t;
  in.vehicle.p_world_m = FigureEight(t);
  const Eigen::Vector3d v = (FigureEight(t + 0.01) - FigureEight(t - 0.01)) / 0.02;
  in.vehicle.q_world_flu = Eigen::AngleAxisd(std::atan2(v.y(), v.x()), Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY());
  VehiclePose estimate = in.vehicle;
  estimate.p_world_m += Eigen::Vector3d(0.05 * std::sin(3.0 * t), 0.04 * std::cos(2.0 * t), 0.02);
  in.estimate = estimate;
  sim::RotorArray omega;
  omega.fill(139.0);
  spinner->Advance(omega, 1.0 / fps);
  in.prop_angle_rad = spinner->angles_rad();
  trail->Add(t, in.vehicle.p_world_m);
  in.trail = &trail->points();
  in.reference_world_m = reference;
  in.reference_now_world_m = FigureEight(t);
  in.overlay.track_error_m = 0.03;
  in.overlay.estimate_error_m = (estimate.p_world_m - in.vehicle.p_world_m).norm();
  in.overlay.camera_age_s = std::fmod(t, 0.1);
  return in;
}

double Seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// CPU seconds used by terminated, waited-for children (the ffmpeg encoder).
double ChildCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_CHILDREN, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec + 1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

}  // namespace

VideoBenchResult RunVideoBench(const VideoBenchOptions& options) {
  const std::string model_path = options.model_path.empty() ? sim::DefaultRoomModelPath() : options.model_path;
  char error[1000] = "";
  mjModel* model = mj_loadXML(model_path.c_str(), nullptr, error, sizeof(error));
  if (model == nullptr) throw RenderError("cannot load model '" + model_path + "': " + error);
  std::unique_ptr<mjModel, void (*)(mjModel*)> model_owner(model, mj_deleteModel);

  const RecordingOptions& rec = options.recording;
  std::vector<Eigen::Vector3d> reference;
  for (int k = 0; k <= 400; ++k) reference.push_back(FigureEight(k * 8.0 / 400.0));
  Renderer renderer(model, rec.render);

  VideoBenchResult result;
  result.frames = options.frames;

  // Phase 1: render and read back only.
  {
    Trail trail(rec.render.trail_length_s, rec.trail_spacing_m);
    PropSpinner spinner(rec.prop_rad_s_per_unit);
    std::vector<uint8_t> rgb;
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    for (int k = 0; k < options.frames; ++k) {
      renderer.Render(ScriptedFrame(k, rec.fps, &reference, &trail, &spinner), &rgb);
    }
    result.render_fps = options.frames / Seconds(start, std::chrono::steady_clock::now());
    result.render_cpu_ms_per_frame =
        1000.0 * static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC / options.frames;
  }

  // Phase 2: render and encode through the writer thread, until the file is complete.
  {
    VideoParams video;
    video.path = rec.output_path.empty()
                     ? (std::filesystem::temp_directory_path() /
                        ("hexsim_video_bench_" + std::to_string(::getpid()) + ".mp4"))
                           .string()
                     : rec.output_path;
    video.width_px = rec.render.width_px;
    video.height_px = rec.render.height_px;
    video.fps = rec.fps;
    video.ffmpeg = rec.ffmpeg;
    video.crf = rec.crf;
    video.preset = rec.preset;
    Trail trail(rec.render.trail_length_s, rec.trail_spacing_m);
    PropSpinner spinner(rec.prop_rad_s_per_unit);
    const double child_cpu_start = ChildCpuSeconds();
    const auto start = std::chrono::steady_clock::now();
    VideoWriter writer(video);
    for (int k = 0; k < options.frames; ++k) {
      std::vector<uint8_t> frame = writer.AcquireFrameBuffer();
      renderer.Render(ScriptedFrame(k, rec.fps, &reference, &trail, &spinner), &frame);
      writer.Write(std::move(frame));
    }
    writer.Close();
    result.render_encode_fps = options.frames / Seconds(start, std::chrono::steady_clock::now());
    result.encoder_cpu_ms_per_frame = 1000.0 * (ChildCpuSeconds() - child_cpu_start) / options.frames;
    result.output_path = writer.output_path();
    result.format = writer.format();
    if (!options.keep_video) {
      std::error_code ec;
      std::filesystem::remove_all(result.output_path, ec);
    }
  }
  result.realtime_factor = result.render_encode_fps / rec.fps;
  return result;
}

}  // namespace hexsim::render
