// Throughput benchmark of flight-video rendering and encoding (render_bench and
// `hexsim bench --video`). Unlike the rest of the library it reads the wall clock:
// its output is a measurement, never a simulation input.
#pragma once

#include <string>

#include "sim/render/recording.h"

namespace hexsim::render {

/// Options of RunVideoBench.
struct VideoBenchOptions {
  RecordingOptions recording;  ///< size, view, fps, encoder; output_path empty: a temporary file
  int frames = 300;            ///< frames rendered in each phase (300 = 10 s of video at 30 fps)
  std::string model_path;      ///< room model; empty: the shipped models/mocap_room.xml
  bool keep_video = false;     ///< keep the encoded file (else it is deleted afterwards)
};

/// Measured figures.
struct VideoBenchResult {
  int frames = 0;                  ///< frames per phase
  double render_fps = 0.0;         ///< render + readback only, frames per wall-clock second
  double render_encode_fps = 0.0;  ///< render + encode (writer thread), until the file is closed
  double realtime_factor = 0.0;    ///< render_encode_fps / video fps (2 = video made at twice real time)
  /// CPU time per frame (all threads of this process) of phase 1, a figure that does not
  /// depend on how busy the machine is [ms].
  double render_cpu_ms_per_frame = 0.0;
  /// CPU time per frame of the ffmpeg child in phase 2 (0 for PNG output) [ms].
  double encoder_cpu_ms_per_frame = 0.0;
  std::string output_path;         ///< the video (deleted unless keep_video)
  VideoFormat format = VideoFormat::kMp4;
};

/// Renders a scripted figure-eight flight (ghost, reference, trail and overlay all on)
/// twice: once without encoding, once through the VideoWriter, and times both. Throws
/// RenderError or VideoError as Renderer and VideoWriter do.
VideoBenchResult RunVideoBench(const VideoBenchOptions& options);

}  // namespace hexsim::render
