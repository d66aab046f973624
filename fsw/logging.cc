#include "fsw/logging.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "bridge/wire/check.h"
#include "bridge/wire/log_text.h"

namespace hexsim::fsw {
namespace {

// Creates `dir` and its parents (mkdir -p); throws naming the first one that fails.
void MakeDirectories(const std::string& dir) {
  std::string path;
  size_t pos = 0;
  while (pos != std::string::npos) {
    pos = dir.find('/', pos + 1);
    path = dir.substr(0, pos);
    if (path.empty()) continue;
    if (::mkdir(path.c_str(), 0775) != 0 && errno != EEXIST) {
      throw std::runtime_error("log directory " + path + ": " + std::strerror(errno));
    }
  }
  struct stat info {};
  if (::stat(dir.c_str(), &info) != 0 || !S_ISDIR(info.st_mode)) {
    throw std::runtime_error("log directory " + dir + ": not a directory");
  }
}

const char* LevelName(EventLevel level) {
  switch (level) {
    case EventLevel::kInfo: return "INFO";
    case EventLevel::kWarn: return "WARN";
    case EventLevel::kError: return "ERROR";
  }
  return "?";
}

}  // namespace

const char* RunLog::EstimateHeader() {
  return "t_s,n_m,e_m,d_m,u_m_s,v_m_s,w_m_s,phi_rad,theta_rad,psi_rad,bx_rad_s,by_rad_s,"
         "bz_rad_s,thrust_scale,P_n,P_e,P_d,P_u,P_v,P_w,P_phi,P_theta,P_psi,P_bx,P_by,P_bz,"
         "P_thrust_scale,innov_acc_x,innov_acc_y,cam_age_s";
}

const char* RunLog::ControlHeader() {
  return "t_s,ref_n_m,ref_e_m,ref_d_m,ref_vn_m_s,ref_ve_m_s,ref_vd_m_s,ref_psi_rad,thrust_N,"
         "phi_cmd_rad,theta_cmd_rad,r_cmd_rad_s,nick,roll,yaw,gas,frame,mode";
}

const char* RunLog::CameraHeader() {
  return "t_s,seq,stamp_gs_s,t_img_s,delay_s,n_m,e_m,d_m,psi_rad,status";
}

RunLog::RunLog(const std::string& dir, const RunLogParams& params, bool fsync)
    : dir_(dir), params_(params), fsync_(fsync) {
  HEXSIM_CHECK(params.flush_period_s > 0.0 && params.fsync_period_s > 0.0);
  MakeDirectories(dir_);
  Open(&estimate_, "estimate.csv");
  Open(&control_, "control.csv");
  Open(&camera_, "camera.csv");
  Open(&inputs_, "inputs.log");
  Open(&events_, "events.log");
  // Room for events.log's lines when the disk fills: blocks taken beyond its end
  // (its size stays 0). A file system that cannot do it just has no reserve.
  if (params_.events_reserve_bytes > 0) {
    ::fallocate(::fileno(events_.fp), FALLOC_FL_KEEP_SIZE, 0, params_.events_reserve_bytes);
  }
  bool ok = true;
  for (auto [file, header] : {std::pair{&estimate_, EstimateHeader()}, std::pair{&control_, ControlHeader()},
                              std::pair{&camera_, CameraHeader()}}) {
    ok = ok && std::fprintf(file->fp, "%s\n", header) > 0 && std::fflush(file->fp) == 0;
  }
  if (!ok) {
    const std::string why = std::strerror(errno);
    for (File* file : {&estimate_, &control_, &camera_, &inputs_, &events_}) std::fclose(file->fp);
    closed_ = true;
    throw std::runtime_error("log directory " + dir_ + ": cannot write the CSV headers: " + why);
  }
}

RunLog::~RunLog() {
  if (!closed_) Close(last_t_s_);
}

void RunLog::Open(File* file, const std::string& name) {
  const std::string path = dir_ + "/" + name;
  file->name = name;
  file->fp = std::fopen(path.c_str(), "w");
  if (!file->fp) {
    const std::string why = std::strerror(errno);
    for (File* other : {&estimate_, &control_, &camera_, &inputs_, &events_}) {
      if (other != file && other->fp) std::fclose(other->fp);
    }
    closed_ = true;
    throw std::runtime_error("log file " + path + ": " + why);
  }
}

void RunLog::SetEcho(std::FILE* echo, EventLevel min_level) {
  echo_ = echo;
  echo_level_ = min_level;
}

void RunLog::EventToStderr(const std::string& line) const {
  std::fprintf(stderr, "hexfsw: %s", line.c_str());
  std::fflush(stderr);
}

// The first failure of a file: it is written no more, and one line says so.
void RunLog::Check(File* file, bool ok, double t_s, const char* what) {
  if (ok || file->failed) return;
  const std::string why = std::strerror(errno);
  file->failed = true;
  char stamp[32];
  std::snprintf(stamp, sizeof(stamp), "%.6f", t_s);
  const std::string text = std::string("cannot ") + what + " " + file->name + ": " + why +
                           "; its rows from t=" + stamp + " on are lost (the flight goes on)";
  if (file == &events_) {
    EventToStderr(std::string(stamp) + " ERROR log: " + text + "\n");
  } else {
    Event(t_s, EventLevel::kError, "log", text);
  }
}

// Flushes the CSV files when a flush period of vehicle time has passed, and fsyncs
// every file when an fsync period has.
void RunLog::MaybeFlush(double t_s) {
  last_t_s_ = t_s;
  if (!flushed_once_) {
    flushed_once_ = true;
    last_flush_t_s_ = last_sync_t_s_ = t_s;
    return;
  }
  if (t_s - last_flush_t_s_ >= params_.flush_period_s || t_s < last_flush_t_s_) {
    Flush();
    last_flush_t_s_ = t_s;
  }
  if (t_s - last_sync_t_s_ >= params_.fsync_period_s || t_s < last_sync_t_s_) {
    Sync(t_s);
    last_sync_t_s_ = t_s;
  }
}

void RunLog::Flush() {
  for (File* file : {&estimate_, &control_, &camera_, &inputs_, &events_}) {
    if (file->fp && !file->failed) Check(file, std::fflush(file->fp) == 0, last_t_s_, "flush");
  }
}

void RunLog::Sync(double t_s) {
  for (File* file : {&estimate_, &control_, &camera_, &inputs_, &events_}) {
    if (!file->fp || file->failed) continue;
    Check(file, std::fflush(file->fp) == 0 && (!fsync_ || ::fsync(::fileno(file->fp)) == 0), t_s, "fsync");
  }
}

bool RunLog::Close(double t_s) {
  if (closed_) return !lost();
  Sync(t_s);
  if (lost()) {
    std::string counts;
    for (const File* file : {&estimate_, &control_, &camera_, &inputs_, &events_}) {
      if (!file->failed) continue;
      counts += (counts.empty() ? "" : ", ") + file->name + " " + std::to_string(file->rows_lost);
    }
    Event(t_s, EventLevel::kError, "log", "rows lost since the write errors: " + counts);
    if (!events_.failed) {
      Check(&events_, std::fflush(events_.fp) == 0 && (!fsync_ || ::fsync(::fileno(events_.fp)) == 0), t_s,
            "fsync");
    }
  }
  // The CSV files first, events.log last (a failure to close is still reported there).
  for (File* file : {&estimate_, &control_, &camera_, &inputs_, &events_}) {
    const bool was_failed = file->failed;
    const bool ok = std::fclose(file->fp) == 0;
    file->fp = nullptr;
    if (!was_failed && !ok) {
      file->failed = true;
      EventToStderr("ERROR log: cannot close " + file->name + ": " + std::strerror(errno) + "\n");
    }
  }
  closed_ = true;
  return !lost();
}

bool RunLog::lost() const {
  return estimate_.failed || control_.failed || camera_.failed || inputs_.failed || events_.failed;
}

uint64_t RunLog::rows_lost(const std::string& name) const {
  for (const File* file : {&estimate_, &control_, &camera_, &inputs_, &events_}) {
    if (file->name == name) return file->rows_lost;
  }
  return 0;
}

// True when the file takes no more rows (it failed, or the log is closed): the row is
// counted lost instead of formatted.
bool RunLog::Skip(File* file) {
  if (!closed_ && !file->failed) return false;
  ++file->rows_lost;
  return true;
}

// Writes the formatted row to its file, checked.
void RunLog::WriteLine(File* file, double t_s) {
  Check(file, line_.WriteTo(file->fp), t_s, "write");
  if (file->failed) ++file->rows_lost;
}

void RunLog::Estimate(const EstimateRow& row) {
  if (Skip(&estimate_)) return;
  line_.Fixed(row.t_s, 6);
  for (double value : row.x) line_.General(value, 9);
  for (double value : row.P_diag) line_.General(value, 9);
  line_.General(row.innov_acc_x, 9).General(row.innov_acc_y, 9).Fixed(row.cam_age_s, 6);
  WriteLine(&estimate_, row.t_s);
  MaybeFlush(row.t_s);
}

void RunLog::Control(const ControlRow& row) {
  if (Skip(&control_)) return;
  line_.Fixed(row.t_s, 6);
  for (double value : row.ref_p_ned_m) line_.General(value, 9);
  for (double value : row.ref_v_ned_m_s) line_.General(value, 9);
  for (double value : {row.ref_psi_rad, row.thrust_N, row.phi_cmd_rad, row.theta_cmd_rad,
                       row.r_cmd_rad_s}) {
    line_.General(value, 9);
  }
  for (int value : {row.nick, row.roll, row.yaw, row.gas, row.frame}) line_.Int(value);
  line_.Text(row.mode);
  WriteLine(&control_, row.t_s);
  MaybeFlush(row.t_s);
}

void RunLog::Camera(const CameraRow& row) {
  if (Skip(&camera_)) return;
  line_.Fixed(row.t_s, 6).Int(row.seq);
  for (double value : {row.stamp_gs_s, row.t_img_s, row.delay_s}) line_.Fixed(value, 6);
  for (double value : {row.n_m, row.e_m, row.d_m, row.psi_rad}) line_.General(value, 9);
  line_.Text(row.status);
  WriteLine(&camera_, row.t_s);
  MaybeFlush(row.t_s);
}

void RunLog::Input(double t_s, const uint8_t* data, size_t size) {
  if (Skip(&inputs_)) return;
  Check(&inputs_, std::fwrite(data, 1, size, inputs_.fp) == size, t_s, "write");
  if (inputs_.failed) ++inputs_.rows_lost;
  MaybeFlush(t_s);
}

void RunLog::Event(double t_s, EventLevel level, const std::string& source,
                   const std::string& message) {
  char stamp[32];
  std::snprintf(stamp, sizeof(stamp), "%.6f", t_s);
  const std::string line =
      std::string(stamp) + " " + LevelName(level) + " " + wire::OneLine(source) + ": " + wire::OneLine(message) + "\n";
  const bool echo = echo_ && static_cast<int>(level) >= static_cast<int>(echo_level_);
  if (!Skip(&events_)) {
    Check(&events_,
          std::fwrite(line.data(), 1, line.size(), events_.fp) == line.size() && std::fflush(events_.fp) == 0,
          t_s, "write");
    // A line events.log did not take goes to stderr, unless it is echoed there anyway.
    if (events_.failed) {
      ++events_.rows_lost;
      if (!echo) EventToStderr(line);
    }
  } else if (!echo && level != EventLevel::kInfo) {
    EventToStderr(line);
  }
  if (echo) {
    std::fprintf(echo_, "hexfsw: %s", line.c_str());
    std::fflush(echo_);
  }
}

void RunLog::WriteFile(const std::string& name, const std::string& text) const {
  const std::string path = dir_ + "/" + name;
  std::FILE* file = std::fopen(path.c_str(), "w");
  if (!file) throw std::runtime_error("log file " + path + ": " + std::strerror(errno));
  const size_t written = std::fwrite(text.data(), 1, text.size(), file);
  const bool ok = (written == text.size()) & (std::fflush(file) == 0) & (::fsync(::fileno(file)) == 0) &
                  (std::fclose(file) == 0);
  if (!ok) throw std::runtime_error("log file " + path + ": write failed");
}

}  // namespace hexsim::fsw
