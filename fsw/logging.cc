#include "fsw/logging.h"

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <sys/stat.h>

#include "bridge/wire/check.h"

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

RunLog::RunLog(const std::string& dir, double flush_period_s)
    : dir_(dir), flush_period_s_(flush_period_s) {
  HEXSIM_CHECK(flush_period_s > 0.0);
  MakeDirectories(dir_);
  estimate_ = Open("estimate.csv");
  control_ = Open("control.csv");
  camera_ = Open("camera.csv");
  events_ = Open("events.log");
  std::fprintf(estimate_, "%s\n", EstimateHeader());
  std::fprintf(control_, "%s\n", ControlHeader());
  std::fprintf(camera_, "%s\n", CameraHeader());
  Flush();
}

RunLog::~RunLog() {
  for (std::FILE* file : {estimate_, control_, camera_, events_}) {
    if (file) std::fclose(file);
  }
}

std::FILE* RunLog::Open(const std::string& name) {
  const std::string path = dir_ + "/" + name;
  std::FILE* file = std::fopen(path.c_str(), "w");
  if (!file) throw std::runtime_error("log file " + path + ": " + std::strerror(errno));
  return file;
}

void RunLog::SetEcho(std::FILE* echo, EventLevel min_level) {
  echo_ = echo;
  echo_level_ = min_level;
}

// Flushes the CSV files when a flush period of vehicle time has passed.
void RunLog::MaybeFlush(double t_s) {
  if (!flushed_once_) {
    flushed_once_ = true;
    last_flush_t_s_ = t_s;
    return;
  }
  if (t_s - last_flush_t_s_ >= flush_period_s_ || t_s < last_flush_t_s_) {
    Flush();
    last_flush_t_s_ = t_s;
  }
}

void RunLog::Flush() {
  for (std::FILE* file : {estimate_, control_, camera_, events_}) {
    if (file) std::fflush(file);
  }
}

void RunLog::Estimate(const EstimateRow& row) {
  line_.Fixed(row.t_s, 6);
  for (double value : row.x) line_.General(value, 9);
  for (double value : row.P_diag) line_.General(value, 9);
  line_.General(row.innov_acc_x, 9).General(row.innov_acc_y, 9).Fixed(row.cam_age_s, 6);
  line_.WriteTo(estimate_);
  MaybeFlush(row.t_s);
}

void RunLog::Control(const ControlRow& row) {
  line_.Fixed(row.t_s, 6);
  for (double value : row.ref_p_ned_m) line_.General(value, 9);
  for (double value : row.ref_v_ned_m_s) line_.General(value, 9);
  for (double value : {row.ref_psi_rad, row.thrust_N, row.phi_cmd_rad, row.theta_cmd_rad,
                       row.r_cmd_rad_s}) {
    line_.General(value, 9);
  }
  for (int value : {row.nick, row.roll, row.yaw, row.gas, row.frame}) line_.Int(value);
  line_.Text(row.mode);
  line_.WriteTo(control_);
  MaybeFlush(row.t_s);
}

void RunLog::Camera(const CameraRow& row) {
  line_.Fixed(row.t_s, 6).Int(row.seq);
  for (double value : {row.stamp_gs_s, row.t_img_s, row.delay_s}) line_.Fixed(value, 6);
  for (double value : {row.n_m, row.e_m, row.d_m, row.psi_rad}) line_.General(value, 9);
  line_.Text(row.status);
  line_.WriteTo(camera_);
  MaybeFlush(row.t_s);
}

void RunLog::Event(double t_s, EventLevel level, const std::string& source,
                   const std::string& message) {
  std::fprintf(events_, "%.6f %s %s: %s\n", t_s, LevelName(level), source.c_str(), message.c_str());
  std::fflush(events_);
  if (echo_ && static_cast<int>(level) >= static_cast<int>(echo_level_)) {
    std::fprintf(echo_, "hexfsw: %.6f %s %s: %s\n", t_s, LevelName(level), source.c_str(),
                 message.c_str());
    std::fflush(echo_);
  }
}

void RunLog::WriteFile(const std::string& name, const std::string& text) const {
  const std::string path = dir_ + "/" + name;
  std::FILE* file = std::fopen(path.c_str(), "w");
  if (!file) throw std::runtime_error("log file " + path + ": " + std::strerror(errno));
  const size_t written = std::fwrite(text.data(), 1, text.size(), file);
  const bool ok = written == text.size() && std::fclose(file) == 0;
  if (!ok) throw std::runtime_error("log file " + path + ": write failed");
}

}  // namespace hexsim::fsw
