// Flight-video throughput: renders and encodes a scripted flight at 640x480, 30 fps
// (by default) and prints frames per second. Goal: >= 60 frames/s for render + encode
// on the 2-core reference machine, i.e. a flight video made at twice real time.
//
// Usage: render_bench [--size WxH] [--view chase|top|room:N] [--frames N] [--fps F]
//                     [--shadows] [--no-overlays] [--samples N] [--keep]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include "sim/render/video_bench.h"

int main(int argc, char** argv) try {
  hexsim::render::VideoBenchOptions options;
  options.recording.render.view = hexsim::render::ParseView("chase");
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--size" && has_value) {
      if (std::sscanf(argv[++i], "%dx%d", &options.recording.render.width_px,
                      &options.recording.render.height_px) != 2) {
        std::fprintf(stderr, "render_bench: --size wants WxH, got '%s'\n", argv[i]);
        return 2;
      }
    } else if (arg == "--view" && has_value) {
      options.recording.render.view = hexsim::render::ParseView(argv[++i]);
    } else if (arg == "--frames" && has_value) {
      options.frames = std::atoi(argv[++i]);
    } else if (arg == "--fps" && has_value) {
      options.recording.fps = std::atof(argv[++i]);
    } else if (arg == "--samples" && has_value) {
      options.recording.render.multisamples = std::atoi(argv[++i]);
    } else if (arg == "--no-overlays") {
      options.recording.render.overlays = false;
    } else if (arg == "--shadows") {
      options.recording.render.shadows = true;
    } else if (arg == "--keep") {
      options.keep_video = true;
    } else {
      std::fprintf(stderr, "render_bench: unknown argument '%s'\n", arg.c_str());
      return 2;
    }
  }
  const hexsim::render::VideoBenchResult r = hexsim::render::RunVideoBench(options);
  std::printf("render_bench size=%dx%d view=%s fps=%g frames=%d format=%s\n",
              options.recording.render.width_px, options.recording.render.height_px,
              hexsim::render::ViewName(options.recording.render.view).c_str(), options.recording.fps,
              r.frames, r.format == hexsim::render::VideoFormat::kMp4 ? "mp4" : "png");
  std::printf("render_fps=%.1f render_encode_fps=%.1f video_realtime_factor=%.2f (goal: render_encode_fps >= 60)\n",
              r.render_fps, r.render_encode_fps, r.realtime_factor);
  std::printf("render_cpu_ms_per_frame=%.1f encoder_cpu_ms_per_frame=%.1f (CPU time, independent of machine load)\n",
              r.render_cpu_ms_per_frame, r.encoder_cpu_ms_per_frame);
  if (options.keep_video) std::printf("video=%s\n", r.output_path.c_str());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "render_bench: %s\n", e.what());
  return 1;
}
