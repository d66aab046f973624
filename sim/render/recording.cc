#include "sim/render/recording.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "bridge/wire/check.h"
#include "sim/frames.h"
#include "sim/model_params.h"
#include "sim/render/run_log.h"

namespace hexsim::render {

namespace fs = std::filesystem;

namespace {

VideoParams MakeVideoParams(const RecordingOptions& o, const std::string& path) {
  VideoParams v;
  v.path = path;
  v.width_px = o.render.width_px;
  v.height_px = o.render.height_px;
  v.fps = o.fps;
  v.ffmpeg = o.ffmpeg;
  v.crf = o.crf;
  v.preset = o.preset;
  return v;
}

// The latest row index with t[row] <= t_s, advancing `row` monotonically; -1 before
// the first row.
long LatestRow(const std::vector<double>& t, double t_s, long row) {
  while (row + 1 < static_cast<long>(t.size()) && t[static_cast<size_t>(row + 1)] <= t_s + 1e-9) ++row;
  return row;
}

// The active fault texts at t_s, comma separated.
std::string ActiveFaults(const std::vector<FaultInterval>& faults, double t_s) {
  std::string text;
  for (const FaultInterval& f : faults) {
    if (t_s >= f.start_s && t_s < f.end_s) text += (text.empty() ? "" : ", ") + f.text;
  }
  return text;
}

// Reads an optional log; a missing or unreadable file becomes a notice.
std::optional<CsvColumns> ReadOptional(const fs::path& path, const std::vector<std::string>& names,
                                       const std::string& without, std::vector<std::string>* notices) {
  if (!fs::exists(path)) {
    notices->push_back("'" + path.string() + "' not found; " + without);
    return std::nullopt;
  }
  try {
    CsvColumns table = ReadCsvColumns(path.string(), names);
    if (table.dropped_truncated_last_line) {
      notices->push_back("'" + path.string() + "': cut-short last line ignored");
    }
    return table;
  } catch (const RenderError& e) {
    notices->push_back(std::string(e.what()) + "; " + without);
    return std::nullopt;
  }
}

}  // namespace

// ------------------------------------------------------------------------ RenderRun

RecordingResult RenderRun(const RenderRunOptions& options) {
  RecordingResult result;
  const fs::path dir(options.run_dir);

  // truth.csv is required: the true pose and motor speeds.
  std::vector<std::string> truth_names = {"t_s", "n_m", "e_m", "d_m", "phi_rad", "theta_rad", "psi_rad"};
  for (int i = 1; i <= sim::kNumRotors; ++i) truth_names.push_back("omega_" + std::to_string(i));
  const CsvColumns truth = ReadCsvColumns((dir / "truth.csv").string(), truth_names);
  if (truth.dropped_truncated_last_line) {
    result.notices.push_back("'" + truth.path + "': cut-short last line ignored");
  }
  if (truth.rows() == 0) throw RenderError("'" + truth.path + "' has no data rows");
  const std::vector<double>& t_truth = truth.values[0];
  for (size_t r = 1; r < t_truth.size(); ++r) {
    if (t_truth[r] < t_truth[r - 1]) {
      throw RenderError("'" + truth.path + "' line " + std::to_string(r + 2) + ": time goes backwards");
    }
  }
  std::vector<VehiclePose> truth_pose(truth.rows());
  for (size_t r = 0; r < truth.rows(); ++r) {
    truth_pose[r] = PoseFromNed(truth.values[1][r], truth.values[2][r], truth.values[3][r],
                                truth.values[4][r], truth.values[5][r], truth.values[6][r]);
  }

  // Optional logs: the estimate (ghost) and the reference, hexfsw's, put on sim time.
  auto estimate = ReadOptional(dir / "estimate.csv",
                               {"t_s", "n_m", "e_m", "d_m", "phi_rad", "theta_rad", "psi_rad", "cam_age_s"},
                               "no estimate ghost", &result.notices);
  auto control = ReadOptional(dir / "control.csv", {"t_s", "ref_n_m", "ref_e_m", "ref_d_m"},
                              "no reference path", &result.notices);
  for (std::optional<CsvColumns>* log : {&estimate, &control}) {
    if (!log->has_value()) continue;
    for (double& t : (*log)->values[0]) t -= options.fsw_time_at_sim_zero_s;
  }
  std::vector<Eigen::Vector3d> reference;
  if (control) {
    for (size_t r = 0; r < control->rows(); ++r) {
      const Eigen::Vector3d p = sim::WorldFromNed({control->values[1][r], control->values[2][r], control->values[3][r]});
      if (reference.empty() || (reference.back() - p).norm() >= options.recording.trail_spacing_m ||
          r + 1 == control->rows()) {
        reference.push_back(p);
      }
    }
  }

  // The model to draw.
  const std::string model_path = options.model_path.empty() ? sim::DefaultRoomModelPath() : options.model_path;
  char error[1000] = "";
  mjModel* model = mj_loadXML(model_path.c_str(), nullptr, error, sizeof(error));
  if (model == nullptr) throw RenderError("cannot load model '" + model_path + "': " + error);
  std::unique_ptr<mjModel, void (*)(mjModel*)> model_owner(model, mj_deleteModel);

  const std::string out_path = options.recording.output_path.empty() ? (dir / "video.mp4").string()
                                                                      : options.recording.output_path;
  Renderer renderer(model, options.recording.render);
  VideoWriter writer(MakeVideoParams(options.recording, out_path));
  if (!writer.notice().empty()) result.notices.push_back(writer.notice());

  // One frame per 1/fps of sim time from the first to the last truth row.
  const double fps = options.recording.fps;
  const double t0 = t_truth.front();
  const long frame_count = static_cast<long>(std::floor((t_truth.back() - t0) * fps + 1e-6)) + 1;
  PropSpinner spinner(options.recording.prop_rad_s_per_unit);
  Trail trail(options.recording.render.trail_length_s, options.recording.trail_spacing_m);
  long truth_row = 0;
  long trail_row = -1;
  long estimate_row = -1;
  long control_row = -1;
  for (long k = 0; k < frame_count; ++k) {
    const double t = t0 + static_cast<double>(k) / fps;
    FrameInput in;
    in.t_s = t;

    // Truth, interpolated between the rows around t.
    truth_row = std::max(0L, LatestRow(t_truth, t, truth_row));
    const size_t a = static_cast<size_t>(truth_row);
    const size_t b = std::min(a + 1, truth.rows() - 1);
    const double span = t_truth[b] - t_truth[a];
    const double w = span > 0.0 ? std::clamp((t - t_truth[a]) / span, 0.0, 1.0) : 0.0;
    in.vehicle.p_world_m = (1.0 - w) * truth_pose[a].p_world_m + w * truth_pose[b].p_world_m;
    in.vehicle.q_world_flu = truth_pose[a].q_world_flu.slerp(w, truth_pose[b].q_world_flu);
    sim::RotorArray omega{};
    for (int i = 0; i < sim::kNumRotors; ++i) {
      omega[i] = (1.0 - w) * truth.values[7 + i][a] + w * truth.values[7 + i][b];
    }
    if (k > 0) spinner.Advance(omega, 1.0 / fps);
    in.prop_angle_rad = spinner.angles_rad();

    // Trail: every truth row up to t, then the current point.
    for (; trail_row < truth_row; ++trail_row) {
      trail.Add(t_truth[static_cast<size_t>(trail_row + 1)], truth_pose[static_cast<size_t>(trail_row + 1)].p_world_m);
    }
    trail.Add(t, in.vehicle.p_world_m);
    in.trail = &trail.points();

    // Estimate: the latest row at or before t.
    if (estimate) {
      estimate_row = LatestRow(estimate->values[0], t, estimate_row);
      if (estimate_row >= 0) {
        const size_t r = static_cast<size_t>(estimate_row);
        const auto& v = estimate->values;
        in.estimate = PoseFromNed(v[1][r], v[2][r], v[3][r], v[4][r], v[5][r], v[6][r]);
        in.overlay.estimate_error_m = (in.estimate->p_world_m - in.vehicle.p_world_m).norm();
        // The row may lie up to LatestRow's 1e-9 s after t: an age is never below 0.
        in.overlay.camera_age_s = v[7][r] >= 0.0 ? std::max(0.0, v[7][r] + (t - v[0][r])) : -1.0;
      }
    }

    // Reference: the whole path, and the latest commanded point.
    if (control) {
      in.reference_world_m = &reference;
      control_row = LatestRow(control->values[0], t, control_row);
      if (control_row >= 0) {
        const size_t r = static_cast<size_t>(control_row);
        in.reference_now_world_m = sim::WorldFromNed({control->values[1][r], control->values[2][r], control->values[3][r]});
        in.overlay.track_error_m = (in.vehicle.p_world_m - *in.reference_now_world_m).norm();
      }
    }
    in.overlay.fault = ActiveFaults(options.faults, t);

    std::vector<uint8_t> frame = writer.AcquireFrameBuffer();
    renderer.Render(in, &frame);
    writer.Write(std::move(frame));
  }
  writer.Close();

  result.output_path = writer.output_path();
  result.format = writer.format();
  result.frames = static_cast<int>(frame_count);
  result.duration_s = static_cast<double>(frame_count) / fps;
  return result;
}

// --------------------------------------------------------------------- LiveRecorder

LiveRecorder::LiveRecorder(const sim::World& world, const RecordingOptions& options)
    : options_(options),
      spinner_(options.prop_rad_s_per_unit),
      trail_(options.render.trail_length_s, options.trail_spacing_m) {
  if (!(options_.fps > 0.0)) throw VideoError("video frame rate " + std::to_string(options_.fps) + " is not positive");
  renderer_ = std::make_unique<Renderer>(world.visual_model(), options_.render);
  writer_ = std::make_unique<VideoWriter>(MakeVideoParams(options_, options_.output_path));
  t0_s_ = world.time_s();
  last_t_s_ = t0_s_;
}

LiveRecorder::~LiveRecorder() = default;

void LiveRecorder::OnStep(const sim::World& world, const LiveExtras& extras) {
  HEXSIM_CHECK(!finished_);
  const double t = world.time_s();
  const sim::TruthState truth = world.Truth();

  // Propeller angles and the trail follow every step.
  if (t > last_t_s_) spinner_.Advance(truth.omega, t - last_t_s_);
  last_t_s_ = std::max(last_t_s_, t);
  trail_.Add(t, truth.p_world_m);
  if (extras.reference_world_m &&
      (reference_world_m_.empty() ||
       (reference_world_m_.back() - *extras.reference_world_m).norm() >= options_.trail_spacing_m)) {
    reference_world_m_.push_back(*extras.reference_world_m);
  }

  // A frame when sim time has reached the next frame instant.
  auto frame_time = [&](int k) { return t0_s_ + static_cast<double>(k) / options_.fps; };
  if (t + 1e-9 < frame_time(frames_)) return;

  FrameInput in;
  in.t_s = t;
  in.vehicle.p_world_m = truth.p_world_m;
  in.vehicle.q_world_flu = truth.q_world_flu;
  in.prop_angle_rad = spinner_.angles_rad();
  in.trail = &trail_.points();
  in.estimate = extras.estimate;
  if (in.estimate) in.overlay.estimate_error_m = (in.estimate->p_world_m - truth.p_world_m).norm();
  if (!reference_world_m_.empty()) in.reference_world_m = &reference_world_m_;
  if (extras.reference_world_m) {
    in.reference_now_world_m = *extras.reference_world_m;
    in.overlay.track_error_m = (truth.p_world_m - *extras.reference_world_m).norm();
  }
  in.overlay.camera_age_s = extras.camera_age_s;
  in.overlay.fault = extras.active_fault;

  std::vector<uint8_t> frame = writer_->AcquireFrameBuffer();
  renderer_->Render(in, &frame);
  ++frames_;
  // A step longer than a frame period: repeat the frame for the instants it covers.
  while (t + 1e-9 >= frame_time(frames_)) {
    std::vector<uint8_t> copy = writer_->AcquireFrameBuffer();
    copy = frame;
    writer_->Write(std::move(copy));
    ++frames_;
  }
  writer_->Write(std::move(frame));
}

RecordingResult LiveRecorder::Finish() {
  HEXSIM_CHECK(!finished_);
  finished_ = true;
  writer_->Close();
  RecordingResult result;
  result.output_path = writer_->output_path();
  result.format = writer_->format();
  result.frames = frames_;
  result.duration_s = static_cast<double>(frames_) / options_.fps;
  if (!writer_->notice().empty()) result.notices.push_back(writer_->notice());
  return result;
}

}  // namespace hexsim::render
