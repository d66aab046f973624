// A run directory's logs as one MCAP file for Foxglove and PlotJuggler (docs/viewing_flights.md).
//
// Every message is JSON with a JSON Schema and is logged at its sim time in nanoseconds
// (hexfsw's times of a --realtime run mapped through fsw_clock.json, docs/run_outputs.md;
// a real flight's hexfsw logs keep hexfsw's clock). Channels, each where its file exists:
//   /tf/truth, /tf/estimate, /tf/reference  foxglove.FrameTransform, one per row of
//                     truth.csv, estimate.csv, control.csv: room_ned -> body_truth,
//                     body_estimate, reference (body frames FRD, reference yawed only)
//   /tf/room          foxglove.FrameTransform room -> room_ned (room: MuJoCo's world,
//                     x north, y west, z up, so a z-up viewer shows the flight upright)
//   /scene/room       foxglove.SceneUpdate: floor, flyable volume, MoCap cameras
//   /scene/vehicle    foxglove.SceneUpdate: the vehicle in body_truth and its ghost in
//                     body_estimate
//   /reference/path   foxglove.PosesInFrame: the reference around the current time
//   /trail            foxglove.PosesInFrame: the true path of the last seconds
//   /log/fsw, /log/sim foxglove.Log: events.log, sim_events.log, one per line
//   /truth/state, /truth/imu, /truth/motors, /truth/battery, /estimate/state,
//   /estimate/covariance, /estimate/innovation, /control/reference, /control/command,
//   /camera, /mocap   plain JSON, one per CSV row, the CSV's columns as fields
//   /tf/mocap         foxglove.FrameTransform room_ned -> body_mocap per mocap.csv row
//                     (a real flight's hexgs ground log, put on hexfsw's clock by the
//                     clock offset of the nearest camera fix)
// The periodic channels (/tf/room, /scene/*, /reference/path, /trail) repeat from the
// first to the last message time so that a viewer that seeks finds them; each channel's
// metadata names its source file or its period.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "sim/app/mcap_writer.h"

namespace hexsim::app {

/// Parameters of ExportRunToMcap.
struct McapExportParams {
  /// The file's chunking and compression.
  McapWriterParams writer;
  /// Room model for /scene/room and the vehicle's rotors ("" = models/mocap_room.xml).
  std::string room_model_path;
  /// Period of /tf/room, /scene/room and /scene/vehicle [s].
  double static_period_s = 1.0;
  /// Period of /reference/path [s], the span it shows before and after its time [s]
  /// and the spacing of its poses [s].
  double reference_period_s = 0.5;
  double reference_window_s = 10.0;
  double reference_spacing_s = 0.1;
  /// Period of /trail [s], how far back it reaches [s] and the spacing of its poses [s].
  double trail_period_s = 0.25;
  double trail_length_s = 10.0;
  double trail_spacing_s = 0.1;
  /// Export a file whose last line was cut short (a killed run) without that line
  /// instead of failing.
  bool allow_truncated = false;
};

/// What ExportRunToMcap wrote.
struct McapExportResult {
  McapWriteSummary written;                           ///< what the writer wrote
  std::map<std::string, uint64_t> messages_by_topic;  ///< every channel's message count
  std::vector<std::string> sources;  ///< the files read, in the order read
  std::vector<std::string> notices;  ///< dropped cut-short lines, clamped negative times
};

/// The default output of a run directory: RUN_DIR/flight.mcap.
std::string DefaultMcapPath(const std::string& run_dir);

/// Reads the logs of `run_dir` (truth.csv, estimate.csv, control.csv, camera.csv,
/// mocap.csv, events.log, sim_events.log, fsw_clock.json, scenario.yaml: those that
/// exist, at least one log) and writes `out_path` through a temporary file beside it,
/// renamed on success, so that a failure never leaves a partial MCAP. Throws InputError
/// naming the file and line of a corrupted or cut-short log, a missing column, a bad
/// room model, an output folder that does not exist, an output that is a folder or one
/// of the files read, or a period or spacing of `params` that is not > 0 or a span that is negative;
/// std::runtime_error naming `out_path` and the system's reason (a full disk, a file
/// size limit) when the output cannot be written.
McapExportResult ExportRunToMcap(const std::string& run_dir, const std::string& out_path,
                                 const McapExportParams& params);

}  // namespace hexsim::app
