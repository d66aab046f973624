#include "sim/app/export_command.h"

#include <cstdio>
#include <iostream>

#include "bridge/wire/check.h"

namespace hexsim::app {

CLI::App* SetupExport(CLI::App& app, ExportOptions* options) {
  CLI::App* cmd =
      app.add_subcommand("export", "Write a run's logs as one MCAP file (Foxglove, PlotJuggler)");
  cmd->add_option("run_dir", options->run_dir, "Run directory (or a real flight's log folder)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", options->out, "MCAP file (default RUN_DIR/flight.mcap)");
  cmd->add_option("--model", options->model_path, "Room model (default: models/mocap_room.xml)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--allow-truncated", options->allow_truncated,
                "Drop a log's cut-short last line (a killed run) instead of failing");
  cmd->add_option("--zstd-level", options->zstd_level, "zstd compression level")
      ->check(CLI::Range(1, 19))
      ->capture_default_str();
  return cmd;
}

int ExportRunDirectory(const std::string& run_dir, const std::string& out_path,
                       const McapExportParams& params) {
  const std::string out = out_path.empty() ? DefaultMcapPath(run_dir) : out_path;
  try {
    const McapExportResult result = ExportRunToMcap(run_dir, out, params);
    for (const std::string& notice : result.notices) std::cerr << "hexsim export: " << notice << "\n";
    const McapWriteSummary& w = result.written;
    std::printf("mcap: %s (%u channels, %llu messages, %u chunks, %.1f MB, %.1f s of log time)\n",
                out.c_str(), w.channel_count, static_cast<unsigned long long>(w.message_count),
                w.chunk_count, w.file_size_bytes / 1e6,
                (w.message_end_time_ns - w.message_start_time_ns) / 1e9);
    return 0;
  } catch (const InputError& e) {
    std::cerr << "hexsim export: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "hexsim export: " << e.what() << "\n";
    return 3;
  }
}

int RunExport(const ExportOptions& options) {
  McapExportParams params;
  params.room_model_path = options.model_path;
  params.allow_truncated = options.allow_truncated;
  params.writer.zstd_level = options.zstd_level;
  return ExportRunDirectory(options.run_dir, options.out, params);
}

}  // namespace hexsim::app
