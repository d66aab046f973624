// hexfsw's run logs in the --log directory: estimate.csv, control.csv, camera.csv and
// events.log, with the columns of docs/run_outputs.md, inputs.log (everything hexfsw
// received, fsw/inputs_log.h), plus the effective configuration (fsw.yaml). Times are
// vehicle seconds (the configured clock).
//
// Flushing: events.log is flushed after every line; the CSV files and inputs.log whenever
// `flush_period_s` of vehicle time has passed since their last flush (checked on every
// row), and by Flush() and Close(), so that every exit path leaves complete files and a
// crash of hexfsw (even SIGKILL) loses at most the last period: every row up to the
// last flush is in the files, and at most the last line is cut short (readers drop a
// last line without its newline). Every fsync_period_s, and at Close(), the files are
// also fsync'd, so that a power cut loses at most that much more.
//
// Write errors: every write, flush and fsync is checked. The first failure of a file
// (a full disk, an I/O error) gives one events.log line naming the file, the error
// and the time from which its rows are lost; that file is not written again (its last
// line may be cut short), the others and the flight go on. events.log reserves
// `events_reserve_bytes` on the file system at the start, so that its lines can still
// be written when the disk fills; a line it cannot take goes to stderr instead.
// lost() tells the caller that rows were lost (hexfsw's exit code then says so).
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <string>

#include "bridge/wire/csv_line.h"

namespace hexsim::fsw {

/// One row of estimate.csv: the filter output at an IMU frame.
struct EstimateRow {
  double t_s = 0.0;                ///< vehicle time of the IMU frame
  /// n e d [m], u v w [m/s], phi theta psi [rad], bx by bz [rad/s], thrust scale [1]
  std::array<double, 13> x{};
  std::array<double, 13> P_diag{}; ///< covariance diagonal, same order, SI squared
  double innov_acc_x = 0.0;        ///< last accelerometer innovation, body x [m/s^2]
  double innov_acc_y = 0.0;        ///< last accelerometer innovation, body y [m/s^2]
  double cam_age_s = -1.0;         ///< time since the last fused camera, -1 before any
};

/// One row of control.csv: the reference and the ExternControl command sent.
struct ControlRow {
  double t_s = 0.0;                        ///< vehicle time of the IMU frame answered
  std::array<double, 3> ref_p_ned_m{};     ///< reference position
  std::array<double, 3> ref_v_ned_m_s{};   ///< reference velocity
  double ref_psi_rad = 0.0;                ///< reference heading
  double thrust_N = 0.0;                   ///< commanded thrust
  double phi_cmd_rad = 0.0;                ///< commanded roll
  double theta_cmd_rad = 0.0;              ///< commanded pitch
  double r_cmd_rad_s = 0.0;                ///< commanded yaw rate
  int nick = 0;                            ///< ExternControl Nick
  int roll = 0;                            ///< ExternControl Roll
  int yaw = 0;                             ///< ExternControl Yaw
  int gas = 0;                             ///< ExternControl Gas
  int frame = 0;                           ///< ExternControl Frame counter
  std::string mode;                        ///< flight mode (wait, takeoff, hover, track, land, idle, failsafe)
};

/// One row of camera.csv: a camera packet received from the Ground Station.
struct CameraRow {
  double t_s = 0.0;         ///< vehicle time it was processed
  uint32_t seq = 0;         ///< packet sequence number
  double stamp_gs_s = 0.0;  ///< its stamp in the Ground Station clock
  double t_img_s = 0.0;     ///< the picture instant in vehicle time
  double delay_s = 0.0;     ///< t_s - t_img_s
  double n_m = 0.0, e_m = 0.0, d_m = 0.0, psi_rad = 0.0;  ///< the measurement
  std::string status;       ///< what became of it: fused, gated, stale, duplicate, ...
};

/// How the logs are written (the `log` section of hexfsw's configuration).
struct RunLogParams {
  double flush_period_s = 0.5;   ///< flush the CSV files at least this often (vehicle time)
  double fsync_period_s = 1.0;   ///< fsync every log file at least this often (vehicle time)
  /// Bytes of the file system taken for events.log at the start (fallocate, the file's
  /// size unchanged) so that its lines still fit when the disk fills; 0: none.
  int events_reserve_bytes = 65536;
};

/// Severity of an events.log line.
enum class EventLevel { kInfo, kWarn, kError };

/// The open log files of one run. Not copyable.
class RunLog {
 public:
  /// Creates `dir` (and its parents) when missing, creates the five files (truncating
  /// old ones), reserves events.log's space and writes the CSV headers. Throws
  /// std::runtime_error naming the directory or file and the system error on failure
  /// (also when the headers cannot be written). Precondition (checked, aborts):
  /// flush_period_s > 0 and fsync_period_s > 0. With `fsync` false the files are only
  /// flushed where they would be fsync'd (a replay's logs, which a power cut cannot
  /// lose: they can be made again); their content is the same.
  RunLog(const std::string& dir, const RunLogParams& params, bool fsync = true);
  /// Closes the files as Close() does, when it was not called.
  ~RunLog();
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;

  /// Appends a row to estimate.csv.
  void Estimate(const EstimateRow& row);
  /// Appends a row to control.csv.
  void Control(const ControlRow& row);
  /// Appends a row to camera.csv.
  void Camera(const CameraRow& row);
  /// Appends `size` bytes (one whole inputs.log record, or its header) to inputs.log;
  /// `t_s` is the record's time, for the flush rule. A record counts as a row.
  void Input(double t_s, const uint8_t* data, size_t size);
  /// Appends "t_s LEVEL source: message" to events.log and flushes it; also echoes the
  /// line to `echo` when set (e.g. stderr for warnings).
  void Event(double t_s, EventLevel level, const std::string& source, const std::string& message);
  /// Writes `text` to the file `name` in the log directory (e.g. the effective config).
  /// Throws std::runtime_error naming the file on failure.
  void WriteFile(const std::string& name, const std::string& text) const;
  /// Flushes every file now.
  void Flush();
  /// Flushes, fsyncs and closes every file, the CSV files first and events.log last;
  /// when rows were lost it first writes an events.log line (stderr when events.log
  /// failed) with the count per file. `t_s` stamps it. Returns !lost(). Nothing may be
  /// written after it.
  bool Close(double t_s);
  /// True when a write, flush or fsync of any log file failed: rows were lost.
  bool lost() const;
  /// Rows (lines, records) not written to `name` (estimate.csv, control.csv, camera.csv,
  /// events.log, inputs.log) since its first write error; 0 for another name.
  uint64_t rows_lost(const std::string& name) const;

  /// Where Event() echoes lines of `min_level` and above (nullptr: nowhere).
  void SetEcho(std::FILE* echo, EventLevel min_level);

  /// The log directory.
  const std::string& dir() const { return dir_; }

  /// The header lines (without newline) of the three CSV files.
  static const char* EstimateHeader();
  static const char* ControlHeader();
  static const char* CameraHeader();

 private:
  // One open file and what became of its writes.
  struct File {
    std::string name;
    std::FILE* fp = nullptr;
    bool failed = false;      // a write, flush or fsync failed; not written since
    uint64_t rows_lost = 0;   // lines not written since
  };
  void Open(File* file, const std::string& name);
  void MaybeFlush(double t_s);
  bool Skip(File* file);                    // true: the file takes no more rows
  void WriteLine(File* file, double t_s);   // line_ to the file, checked
  void Check(File* file, bool ok, double t_s, const char* what);
  void Sync(double t_s);                    // flush and fsync every file
  void EventToStderr(const std::string& line) const;

  std::string dir_;
  RunLogParams params_;
  bool fsync_ = true;
  double last_flush_t_s_ = 0.0;
  double last_sync_t_s_ = 0.0;
  double last_t_s_ = 0.0;  // the newest time written
  bool flushed_once_ = false;
  bool closed_ = false;
  File estimate_, control_, camera_, inputs_, events_;
  std::FILE* echo_ = nullptr;
  EventLevel echo_level_ = EventLevel::kWarn;
  wire::CsvLine line_;  // the row being formatted
};

}  // namespace hexsim::fsw
