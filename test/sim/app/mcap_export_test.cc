// ExportRunToMcap on the CLI tests' 4 s hover (test/sim/app/CMakeLists.txt, cli_run):
// message counts against the logs, corrupted and cut-short logs (a clear error naming
// file and line, no file left behind), a failed write (the file and the reason, no file
// left behind), an output that would replace a log, negative spans, and the run
// directories the independent reader checks next (mcap_check_realtime,
// mcap_check_real_flight): the run as a real-time run would have logged it (hexfsw's
// times on its monotonic clock, fsw_clock.json) and as a real flight (hexfsw's logs and
// hexgs's mocap.csv).
#include "sim/app/mcap_export.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "bridge/wire/check.h"
#include "sim/app/csv_table.h"
#include "test/sim/app/scratch_files.h"

namespace hexsim::app {
namespace {

namespace fs = std::filesystem;
using testing::ReadBytes;
using testing::WriteFile;

const std::string kRunDir = HEXSIM_CLI_RUN_DIR;
const std::string kExportDirs = HEXSIM_MCAP_EXPORT_DIRS;
// hexfsw's monotonic clock at sim time 0 in the derived real-time run [s].
constexpr double kFswTimeAtSimZero_s = 12345.5;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

std::string Join(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  return text;
}

// A copy of the run directory's files.
std::string CopyRun(const std::string& to, const std::vector<std::string>& files) {
  fs::remove_all(to);
  fs::create_directories(to);
  for (const std::string& f : files) fs::copy_file(kRunDir + "/" + f, to + "/" + f);
  return to;
}

const std::vector<std::string> kSimFiles = {"truth.csv",  "estimate.csv",   "control.csv",
                                            "camera.csv", "events.log",     "sim_events.log",
                                            "scenario.yaml"};
const std::vector<std::string> kFswFiles = {"estimate.csv", "control.csv", "camera.csv",
                                            "events.log", "fsw.yaml"};

// Adds `offset_s` to the time columns (t_s, and t_img_s) of a CSV, or to the first
// field of a log line.
void ShiftTimes(const std::string& path, double offset_s) {
  std::vector<std::string> lines = Lines(ReadBytes(path));
  const bool csv = path.size() > 4 && path.substr(path.size() - 4) == ".csv";
  std::vector<size_t> columns = {0};
  if (csv) {
    std::istringstream header(lines.at(0));
    std::string name;
    for (size_t c = 0; std::getline(header, name, ','); ++c) {
      if (name == "t_img_s") columns.push_back(c);
    }
  }
  for (size_t i = csv ? 1 : 0; i < lines.size(); ++i) {
    const char separator = csv ? ',' : ' ';
    std::vector<std::string> cells;
    std::string rest = lines[i];
    size_t at = 0;
    while (true) {
      const size_t next = rest.find(separator, at);
      cells.push_back(rest.substr(at, next == std::string::npos ? next : next - at));
      if (next == std::string::npos || (!csv && cells.size() == 1)) {
        if (!csv && next != std::string::npos) cells.push_back(rest.substr(next + 1));
        break;
      }
      at = next + 1;
    }
    for (size_t c : columns) {
      char buffer[64];
      std::snprintf(buffer, sizeof(buffer), "%.9f", std::stod(cells.at(c)) + offset_s);
      cells[c] = buffer;
    }
    std::string line;
    for (size_t c = 0; c < cells.size(); ++c) line += (c ? std::string(1, separator) : "") + cells[c];
    lines[i] = line;
  }
  WriteFile(path, Join(lines));
}

size_t LogLines(const std::string& path) {
  size_t n = 0;
  for (const std::string& l : Lines(ReadBytes(path))) n += l.empty() ? 0 : 1;
  return n;
}

// No MCAP and no temporary beside where it would have been.
void ExpectNothingWritten(const std::string& dir) {
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    EXPECT_EQ(name.find(".mcap"), std::string::npos) << name;
  }
}

TEST(McapExport, CountsEveryRowAndLine) {
  const std::string out = scratch::Dir("mcap_export") + "/counts.mcap";
  const McapExportResult r = ExportRunToMcap(kRunDir, out, McapExportParams{});
  const size_t truth = CsvTable::Read(kRunDir + "/truth.csv").rows();
  const size_t estimate = CsvTable::Read(kRunDir + "/estimate.csv").rows();
  const size_t control = CsvTable::Read(kRunDir + "/control.csv").rows();
  const size_t camera = CsvTable::Read(kRunDir + "/camera.csv").rows();
  ASSERT_GT(truth, 700u);  // 4 s at 200 Hz
  EXPECT_EQ(r.messages_by_topic.at("/tf/truth"), truth);
  EXPECT_EQ(r.messages_by_topic.at("/truth/battery"), truth);
  EXPECT_EQ(r.messages_by_topic.at("/tf/estimate"), estimate);
  EXPECT_EQ(r.messages_by_topic.at("/estimate/covariance"), estimate);
  EXPECT_EQ(r.messages_by_topic.at("/control/command"), control);
  EXPECT_EQ(r.messages_by_topic.at("/camera"), camera);
  EXPECT_EQ(r.messages_by_topic.at("/log/fsw"), LogLines(kRunDir + "/events.log"));
  EXPECT_EQ(r.messages_by_topic.at("/log/sim"), LogLines(kRunDir + "/sim_events.log"));
  // 4 s of log time: 0, 1, .., 4 s once a second, 0, 0.25, .., 4 s for the trail.
  EXPECT_EQ(r.messages_by_topic.at("/scene/room"), 5u);
  EXPECT_EQ(r.messages_by_topic.at("/trail"), 17u);
  EXPECT_EQ(r.messages_by_topic.size(), 20u);
  uint64_t total = 0;
  for (const auto& [topic, n] : r.messages_by_topic) total += n;
  EXPECT_EQ(r.written.message_count, total);
  EXPECT_EQ(r.written.message_start_time_ns, 0u);
  EXPECT_GE(r.written.chunk_count, 1u);
  EXPECT_EQ(r.written.file_size_bytes, fs::file_size(out));
  EXPECT_TRUE(r.notices.empty());
  // JSON with a schema per field repeats every name and carries truth in six channels;
  // compressed, it stays within twice the CSVs it holds.
  uint64_t csv_bytes = 0;
  for (const char* f : {"truth.csv", "estimate.csv", "control.csv", "camera.csv"}) {
    csv_bytes += fs::file_size(kRunDir + "/" + f);
  }
  EXPECT_LT(r.written.file_size_bytes, 2 * csv_bytes);
  // The same logs give the same bytes.
  const std::string again = scratch::Dir("mcap_export") + "/counts_again.mcap";
  ExportRunToMcap(kRunDir, again, McapExportParams{});
  EXPECT_EQ(ReadBytes(again), ReadBytes(out));
}

TEST(McapExport, CorruptedCsvNamesFileAndLine) {
  const std::string dir = CopyRun(scratch::Dir("mcap_export") + "/corrupt", kSimFiles);
  // GIVEN estimate.csv whose line 10 lost a cell
  std::vector<std::string> lines = Lines(ReadBytes(dir + "/estimate.csv"));
  lines.at(9) = lines.at(9).substr(0, lines.at(9).rfind(','));
  WriteFile(dir + "/estimate.csv", Join(lines));
  // WHEN it is exported THEN the error names the file and line, and nothing is written
  try {
    ExportRunToMcap(dir, dir + "/flight.mcap", McapExportParams{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("estimate.csv:10: expected "), std::string::npos) << e.what();
  }
  ExpectNothingWritten(dir);

  // GIVEN truth.csv with a word where a number belongs on line 7
  CopyRun(dir, kSimFiles);
  lines = Lines(ReadBytes(dir + "/truth.csv"));
  lines.at(6) = "0.03,oops" + lines.at(6).substr(lines.at(6).find(',', lines.at(6).find(',') + 1));
  WriteFile(dir + "/truth.csv", Join(lines));
  try {
    ExportRunToMcap(dir, dir + "/flight.mcap", McapExportParams{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("truth.csv:7: column 'n_m': 'oops' is not a number"),
              std::string::npos)
        << e.what();
  }
  ExpectNothingWritten(dir);

  // GIVEN an events.log line that is not "t_s LEVEL source: message"
  CopyRun(dir, kSimFiles);
  lines = Lines(ReadBytes(dir + "/events.log"));
  lines.at(2) = "garbage";
  WriteFile(dir + "/events.log", Join(lines));
  try {
    ExportRunToMcap(dir, dir + "/flight.mcap", McapExportParams{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("events.log:3: not a line"), std::string::npos) << e.what();
  }
  ExpectNothingWritten(dir);
}

// Limits the size of the files this process writes to `bytes` (a full disk, as a
// writer sees it) for its lifetime; writes past it fail with EFBIG.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    previous_signal_ = std::signal(SIGXFSZ, SIG_IGN);
    ::getrlimit(RLIMIT_FSIZE, &previous_);
    rlimit limit = previous_;
    limit.rlim_cur = bytes;
    EXPECT_EQ(::setrlimit(RLIMIT_FSIZE, &limit), 0);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &previous_);
    std::signal(SIGXFSZ, previous_signal_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  rlimit previous_{};
  void (*previous_signal_)(int) = nullptr;
};

TEST(McapExport, WriteFailureNamesTheFileAndLeavesNothing) {
  const std::string dir = scratch::Dir("mcap_export") + "/write_failure";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string out = dir + "/flight.mcap";
  std::string message;
  {
    // GIVEN room for 64 kB of the export's 0.4 MB
    FileSizeLimit limit(64u << 10);
    // WHEN the run is exported
    try {
      ExportRunToMcap(kRunDir, out, McapExportParams{});
    } catch (const InputError& e) {
      message = std::string("bad input: ") + e.what();
    } catch (const std::runtime_error& e) {
      message = e.what();
    }
  }
  // THEN the error names the output and the system's reason, and nothing is left
  EXPECT_NE(message.find(out + ": "), std::string::npos) << message;
  EXPECT_NE(message.find(std::strerror(EFBIG)), std::string::npos) << message;
  ExpectNothingWritten(dir);
}

TEST(McapExport, NeverReplacesALogItReads) {
  const std::string dir = CopyRun(scratch::Dir("mcap_export") + "/out_is_input", kSimFiles);
  const std::string truth = ReadBytes(dir + "/truth.csv");
  // GIVEN an output path that is the run's truth.csv
  // WHEN exporting THEN bad input naming it, and truth.csv is as it was
  try {
    ExportRunToMcap(dir, dir + "/truth.csv", McapExportParams{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("truth.csv, a file the export reads"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(ReadBytes(dir + "/truth.csv"), truth);
  // GIVEN an output path that is a folder WHEN exporting THEN bad input naming it
  fs::create_directories(dir + "/sub");
  try {
    ExportRunToMcap(dir, dir + "/sub", McapExportParams{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sub: it is a folder"), std::string::npos) << e.what();
  }
  ExpectNothingWritten(dir);
}

TEST(McapExport, RejectsNegativeSpans) {
  const std::string dir = scratch::Dir("mcap_export") + "/negative_span";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // GIVEN a reference window or a trail reaching back a negative time
  for (const char* name : {"reference_window_s", "trail_length_s"}) {
    McapExportParams params;
    (std::string(name) == "reference_window_s" ? params.reference_window_s
                                               : params.trail_length_s) = -1.0;
    // WHEN exporting THEN the parameter is named and nothing is written
    try {
      ExportRunToMcap(kRunDir, dir + "/flight.mcap", params);
      ADD_FAILURE() << name << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
  ExpectNothingWritten(dir);
}

TEST(McapExport, CutShortLogFailsUnlessAllowed) {
  const std::string dir = CopyRun(scratch::Dir("mcap_export") + "/cut", kSimFiles);
  // GIVEN control.csv cut in the middle of its last line (a killed run)
  const std::string text = ReadBytes(dir + "/control.csv");
  const size_t rows = CsvTable::Read(dir + "/control.csv").rows();
  WriteFile(dir + "/control.csv", text.substr(0, text.size() - 20));
  try {
    ExportRunToMcap(dir, dir + "/flight.mcap", McapExportParams{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("control.csv:" + std::to_string(rows + 1) +
                                         ": the last line is cut short"),
              std::string::npos)
        << e.what();
  }
  ExpectNothingWritten(dir);
  // WHEN cut-short lines are allowed THEN the complete rows are exported, with a notice
  McapExportParams params;
  params.allow_truncated = true;
  const McapExportResult r = ExportRunToMcap(dir, dir + "/flight.mcap", params);
  EXPECT_EQ(r.messages_by_topic.at("/control/command"), rows - 1);
  ASSERT_EQ(r.notices.size(), 1u);
  EXPECT_NE(r.notices[0].find("control.csv: dropped the cut-short last line"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir + "/flight.mcap"));
}

TEST(McapExport, RealTimeRunMapsFswTimesToSimTime) {
  const McapExportResult lockstep =
      ExportRunToMcap(kRunDir, scratch::Dir("mcap_export") + "/lockstep.mcap", McapExportParams{});
  // GIVEN the run as a real-time run logs it: hexfsw's files on its monotonic clock
  const std::string dir = CopyRun(kExportDirs + "/realtime", kSimFiles);
  for (const char* f : {"estimate.csv", "control.csv", "camera.csv", "events.log"}) {
    ShiftTimes(dir + "/" + f, kFswTimeAtSimZero_s);
  }
  char clock[128];
  std::snprintf(clock, sizeof(clock),
                "{\"fsw_clock\": \"monotonic\", \"fsw_time_at_sim_zero_s\": %.9f}\n",
                kFswTimeAtSimZero_s);
  WriteFile(dir + "/fsw_clock.json", clock);
  // WHEN exported (in small chunks, so that the reader checks many) THEN the same
  // messages over the same span of sim time
  McapExportParams params;
  params.writer.chunk_size_bytes = 128u << 10;
  const McapExportResult r = ExportRunToMcap(dir, dir + "/flight.mcap", params);
  EXPECT_GT(r.written.chunk_count, 5u);
  EXPECT_EQ(r.messages_by_topic, lockstep.messages_by_topic);
  EXPECT_EQ(r.written.message_start_time_ns, lockstep.written.message_start_time_ns);
  EXPECT_NEAR(static_cast<double>(r.written.message_end_time_ns),
              static_cast<double>(lockstep.written.message_end_time_ns), 2.0);
}

TEST(McapExport, RealFlightExportsWhatExists) {
  // GIVEN a real flight's hexfsw logs (no truth, hexfsw's own clock) and the ground's
  // mocap.csv of hexgs on the Ground Station clock: one pose per camera packet here
  const std::string dir = CopyRun(kExportDirs + "/real_flight", kFswFiles);
  const CsvTable camera = CsvTable::Read(dir + "/camera.csv");
  std::string mocap = "t_s,seq,n_m,e_m,d_m,phi_rad,theta_rad,psi_rad\n";
  for (size_t i = 0; i < camera.rows(); ++i) {
    char row[256];
    std::snprintf(row, sizeof(row), "%.6f,%.0f,%.9g,%.9g,%.9g,0,0,%.9g\n",
                  camera.Column("stamp_gs_s")[i], camera.Column("seq")[i], camera.Column("n_m")[i],
                  camera.Column("e_m")[i], camera.Column("d_m")[i], camera.Column("psi_rad")[i]);
    mocap += row;
  }
  WriteFile(dir + "/mocap.csv", mocap);
  for (const char* f : {"estimate.csv", "control.csv", "camera.csv", "events.log"}) {
    ShiftTimes(dir + "/" + f, kFswTimeAtSimZero_s);
  }
  McapExportParams params;
  params.writer.chunk_size_bytes = 64u << 10;
  const McapExportResult r = ExportRunToMcap(dir, dir + "/flight.mcap", params);
  EXPECT_GT(r.written.chunk_count, 3u);
  EXPECT_EQ(r.messages_by_topic.count("/tf/truth"), 0u);
  EXPECT_EQ(r.messages_by_topic.count("/trail"), 0u);
  EXPECT_EQ(r.messages_by_topic.count("/log/sim"), 0u);
  EXPECT_EQ(r.messages_by_topic.at("/tf/estimate"), CsvTable::Read(dir + "/estimate.csv").rows());
  EXPECT_EQ(r.messages_by_topic.at("/mocap"), camera.rows());
  EXPECT_EQ(r.messages_by_topic.at("/tf/mocap"), camera.rows());
  EXPECT_EQ(r.messages_by_topic.size(), 15u);
  // hexfsw's clock kept: the first message at its first log time.
  EXPECT_GT(r.written.message_start_time_ns, static_cast<uint64_t>(kFswTimeAtSimZero_s * 1e9) - 1000000000u);
}

}  // namespace
}  // namespace hexsim::app
