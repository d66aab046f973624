// hexfsw's run logs in the --log directory: estimate.csv, control.csv, camera.csv and
// events.log, with the columns of docs/run_outputs.md, plus the effective
// configuration (fsw.yaml). Times are vehicle seconds (the configured clock).
//
// Flushing: events.log is flushed after every line; the CSV files whenever
// `flush_period_s` of vehicle time has passed since their last flush (checked on every
// row), and by Flush() and the destructor, so that every exit path leaves complete
// files and a crash loses at most the last period.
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

/// Severity of an events.log line.
enum class EventLevel { kInfo, kWarn, kError };

/// The open log files of one run. Not copyable.
class RunLog {
 public:
  /// Creates `dir` (and its parents) when missing, creates the four files (truncating
  /// old ones) and writes the CSV headers. Throws std::runtime_error naming the
  /// directory or file and the system error on failure. Precondition (checked, aborts):
  /// flush_period_s > 0.
  RunLog(const std::string& dir, double flush_period_s);
  /// Flushes and closes every file.
  ~RunLog();
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;

  /// Appends a row to estimate.csv.
  void Estimate(const EstimateRow& row);
  /// Appends a row to control.csv.
  void Control(const ControlRow& row);
  /// Appends a row to camera.csv.
  void Camera(const CameraRow& row);
  /// Appends "t_s LEVEL source: message" to events.log and flushes it; also echoes the
  /// line to `echo` when set (e.g. stderr for warnings).
  void Event(double t_s, EventLevel level, const std::string& source, const std::string& message);
  /// Writes `text` to the file `name` in the log directory (e.g. the effective config).
  /// Throws std::runtime_error naming the file on failure.
  void WriteFile(const std::string& name, const std::string& text) const;
  /// Flushes every file now.
  void Flush();

  /// Where Event() echoes lines of `min_level` and above (nullptr: nowhere).
  void SetEcho(std::FILE* echo, EventLevel min_level);

  /// The log directory.
  const std::string& dir() const { return dir_; }

  /// The header lines (without newline) of the three CSV files.
  static const char* EstimateHeader();
  static const char* ControlHeader();
  static const char* CameraHeader();

 private:
  std::FILE* Open(const std::string& name);
  void MaybeFlush(double t_s);

  std::string dir_;
  double flush_period_s_;
  double last_flush_t_s_ = 0.0;
  bool flushed_once_ = false;
  std::FILE* estimate_ = nullptr;
  std::FILE* control_ = nullptr;
  std::FILE* camera_ = nullptr;
  std::FILE* events_ = nullptr;
  std::FILE* echo_ = nullptr;
  EventLevel echo_level_ = EventLevel::kWarn;
  wire::CsvLine line_;  // the row being formatted
};

}  // namespace hexsim::fsw
