// Flight videos: re-rendering a finished run from its logs (RenderRun) and recording
// a running simulation frame by frame in sim time (LiveRecorder).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bridge/wire/constants.h"
#include "sim/render/renderer.h"
#include "sim/render/video_writer.h"
#include "sim/world.h"

namespace hexsim::render {

/// How a flight video looks and where it goes; the scenario's `render:` block and the
/// CLI's --video/--fps/--size/--view flags map onto it.
struct RecordingOptions {
  RenderParams render;              ///< size, view, overlays, quality
  double fps = 30.0;                ///< frames per second of sim time (and of the file)
  std::string output_path;          ///< the video file, e.g. "RUN_DIR/video.mp4"
  std::string ffmpeg = "ffmpeg";    ///< encoder program (PATH name or path); empty: PNG frames
  int crf = 23;                     ///< x264 quality (lower is better)
  std::string preset = "veryfast";  ///< x264 speed preset
  double prop_rad_s_per_unit = 5.0 * 2.0 * kPi / 230.0;  ///< drawn propeller rate, see PropSpinner
  double trail_spacing_m = 0.01;    ///< minimum distance between trail points
};

/// What was written.
struct RecordingResult {
  std::string output_path;             ///< the MP4 file, or the PNG frame directory
  VideoFormat format = VideoFormat::kMp4;
  int frames = 0;                      ///< frames written
  double duration_s = 0.0;             ///< frames / fps
  std::vector<std::string> notices;    ///< e.g. the PNG fallback, a cut-short log line
};

/// A fault to show in the overlay while start_s <= t < end_s.
struct FaultInterval {
  double start_s = 0.0;  ///< sim time the fault begins
  double end_s = 1e300;  ///< sim time it ends (default: never)
  std::string text;      ///< e.g. "motor 3 failed"
};

/// Options of RenderRun.
struct RenderRunOptions {
  std::string run_dir;      ///< directory with truth.csv and, optionally, estimate.csv and control.csv
  std::string model_path;   ///< room model to draw; empty: the shipped models/mocap_room.xml
  RecordingOptions recording;  ///< output_path empty: RUN_DIR/video.mp4
  std::vector<FaultInterval> faults;  ///< faults to show (from the run's scenario)
  /// hexfsw's log time at sim time 0, subtracted from the times of estimate.csv and
  /// control.csv (non-zero for a --realtime run, whose hexfsw logs on CLOCK_MONOTONIC).
  double fsw_time_at_sim_zero_s = 0.0;
};

/// Re-renders a finished run without re-simulating: frames at t0 + k / fps for every
/// instant from the first to the last row of truth.csv; the true pose and motor speeds
/// interpolated from truth.csv (NED, converted back to MuJoCo's world and body FLU by
/// sim/frames.h); the estimate (ghost, estimate error, camera age) from estimate.csv
/// and the reference path, point and tracking error from control.csv, each holding
/// its latest row at or before the frame time (their times less
/// fsw_time_at_sim_zero_s). A missing estimate.csv or control.csv
/// leaves that part out and says so in the notices.
/// Throws RenderError naming the file (and line and column) for a missing truth.csv,
/// a missing column or a malformed value, RenderError for an unloadable model or a bad
/// render set-up, and VideoError for an unwritable output (never leaving a partial file).
RecordingResult RenderRun(const RenderRunOptions& options);

/// Extra, non-physics information a running simulation can show; all optional.
struct LiveExtras {
  std::optional<VehiclePose> estimate;                 ///< latest EKF pose (ghost)
  std::optional<Eigen::Vector3d> reference_world_m;    ///< current reference position
  double camera_age_s = -1.0;                          ///< time since the last fused camera update
  std::string active_fault;                            ///< empty when none
};

/// Records a video of a running World in sim time. Call OnStep() after every physics
/// step (or at least at every frame instant); it integrates the drawn propeller angles
/// and the trail, and renders a frame whenever sim time reaches the next frame instant
/// t0 + k / fps (t0 = the World's time at construction), so a run of N s gives N * fps
/// frames (+1 for the frame at t0). A step longer than a frame period repeats the frame
/// so the video keeps its duration. The recorder reads the World only through its const
/// interface and renders from its own copy of the model: physics is unchanged by it.
class LiveRecorder {
 public:
  /// Sets up the renderer and the video writer. Throws RenderError (bad view or size
  /// for this model, OpenGL failure) or VideoError (unwritable output path).
  LiveRecorder(const sim::World& world, const RecordingOptions& options);
  /// Discards an unfinished video (no partial file is left) unless Finish() ran.
  ~LiveRecorder();
  LiveRecorder(const LiveRecorder&) = delete;
  LiveRecorder& operator=(const LiveRecorder&) = delete;

  /// Advances the recorder to the World's current time, rendering the frames that are
  /// due. Throws VideoError if the encoder has failed. Precondition (checked, aborts):
  /// Finish() has not been called.
  void OnStep(const sim::World& world, const LiveExtras& extras = {});

  /// Finishes the video and returns what was written; throws VideoError if it could not
  /// be completed (the partial output is removed). Called once (checked, aborts); no
  /// OnStep() may follow.
  RecordingResult Finish();

  /// Frames written so far.
  int frames() const { return frames_; }

 private:
  RecordingOptions options_;
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<VideoWriter> writer_;
  PropSpinner spinner_;
  Trail trail_;
  std::vector<Eigen::Vector3d> reference_world_m_;
  double t0_s_ = 0.0;
  double last_t_s_ = 0.0;
  int frames_ = 0;
  bool finished_ = false;
};

}  // namespace hexsim::render
