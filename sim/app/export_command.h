// `hexsim export RUN_DIR [--out FILE.mcap]`: a run's logs (a simulated run or a real
// flight's hexfsw logs) as one MCAP file for Foxglove and PlotJuggler (mcap_export.h,
// docs/viewing_flights.md). `hexsim run --mcap` uses the same path after its flight.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "sim/app/mcap_export.h"

namespace hexsim::app {

/// Options of `hexsim export`.
struct ExportOptions {
  std::string run_dir;           ///< the run directory or a real flight's log folder
  std::string out;               ///< default RUN_DIR/flight.mcap
  std::string model_path;        ///< room model; default models/mocap_room.xml
  bool allow_truncated = false;  ///< drop a log's cut-short last line instead of failing
  int zstd_level = McapWriterParams{}.zstd_level;  ///< zstd compression level (1 .. 19)
};

/// Adds the `export` subcommand to `app`; it fills `options` when parsed.
CLI::App* SetupExport(CLI::App& app, ExportOptions* options);
/// Exports `run_dir` to `out_path` ("" = RUN_DIR/flight.mcap) with `params`, prints the
/// notices and one line (the file, its channels, messages, chunks, size and span of log
/// time) and returns 0, 2 for bad input or 3 when the file cannot be written.
int ExportRunDirectory(const std::string& run_dir, const std::string& out_path,
                       const McapExportParams& params);
/// Exports `options.run_dir` and prints one line: the file, its channels, messages,
/// chunks and size. Returns 0, 2 for bad input (a corrupted or cut-short log, a
/// missing column: the message names the file and line) or 3 when the file cannot be
/// written; no partial file is left either way.
int RunExport(const ExportOptions& options);

}  // namespace hexsim::app
