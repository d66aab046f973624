#include "sim/app/truth_log.h"

#include <pthread.h>
#include <sched.h>

#include <cerrno>
#include <utility>

#include "bridge/wire/check.h"
#include "bridge/wire/csv_line.h"
#include "bridge/wire/line_file.h"
#include "sim/frames.h"

namespace hexsim::app {
namespace {

constexpr const char* kHeader =
    "t_s,n_m,e_m,d_m,phi_rad,theta_rad,psi_rad,u_m_s,v_m_s,w_m_s,p_rad_s,q_rad_s,"
    "r_rad_s,omega_1,omega_2,omega_3,omega_4,omega_5,omega_6,omega_des_1,omega_des_2,"
    "omega_des_3,omega_des_4,omega_des_5,omega_des_6,acc_x_m_s2,acc_y_m_s2,"
    "acc_z_m_s2,battery_V,battery_current_A,battery_soc\n";

// Column ranges of a row and their formats: time "%.6f", state, specific force and
// battery "%.9g", motor speeds "%.6g".
constexpr int kStateFirst = 1, kMotorFirst = 13, kForceFirst = 25;

}  // namespace

TruthLog::TruthLog(const std::string& path) : path_(path), out_(std::fopen(path.c_str(), "we")) {
  if (out_ == nullptr) throw OutputError(wire::WriteErrorText(path, errno));
  if (std::fputs(kHeader, out_) < 0) Fail(errno);
  writer_ = std::thread([this] { WriterLoop(); });
}

void TruthLog::Fail(int error) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (error_.empty()) error_ = wire::WriteErrorText(path_, error);
}

std::string TruthLog::Error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

TruthLog::~TruthLog() { Close(); }

void TruthLog::Write(const sim::TruthState& truth, const groundstation::CortexSample& ned) {
  if (out_ == nullptr) return;
  Row row;
  int c = 0;
  row[c++] = truth.t_s;
  for (const Eigen::Vector3d* v : {&ned.p_ned_m, &ned.euler_rad, &ned.v_frd_m_s, &ned.w_frd_rad_s}) {
    for (int i = 0; i < 3; ++i) row[c++] = (*v)[i];
  }
  for (double w : truth.omega) row[c++] = w;
  for (double w : truth.omega_des) row[c++] = w;
  // Specific force in body FRD.
  const Eigen::Vector3d f_imu_frd_m_s2 = sim::FrdFromFlu(truth.f_imu_flu_m_s2);
  for (int i = 0; i < 3; ++i) row[c++] = f_imu_frd_m_s2[i];
  row[c++] = truth.battery_V;
  row[c++] = truth.battery_current_A;
  row[c++] = truth.battery_soc;
  taken_.push_back(row);
}

void TruthLog::Flush() {
  if (out_ == nullptr || taken_.empty()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (handed_.empty()) {
      std::swap(handed_, taken_);
    } else {
      handed_.insert(handed_.end(), taken_.begin(), taken_.end());
    }
  }
  taken_.clear();
  wake_.notify_one();
}

void TruthLog::Close() {
  if (out_ == nullptr) return;
  Flush();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  wake_.notify_one();
  writer_.join();
  if (std::fclose(out_) != 0) Fail(errno);
  out_ = nullptr;
}

void TruthLog::WriterLoop() {
  // Lowest priority: the thread takes only time no process of the loop wants, so that
  // formatting a second of rows never delays hexsim or hexfsw (on two cores it did, by
  // a few hundred microseconds once per simulated second). Best effort: when the
  // policy cannot be set the thread runs at normal priority.
  sched_param idle{};
  pthread_setschedparam(pthread_self(), SCHED_IDLE, &idle);
  wire::CsvLine line;
  std::vector<Row> rows;
  bool failed = !Error().empty();  // after a failure nothing more is written
  for (;;) {
    bool closing = false;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return closing_ || !handed_.empty(); });
      std::swap(rows, handed_);
      closing = closing_;
    }
    for (size_t i = 0; i < rows.size() && !failed; ++i) {
      const Row& row = rows[i];
      line.Fixed(row[0], 6);
      for (int c = kStateFirst; c < kMotorFirst; ++c) line.General(row[c], 9);
      for (int c = kMotorFirst; c < kForceFirst; ++c) line.General(row[c], 6);
      for (int c = kForceFirst; c < kColumns; ++c) line.General(row[c], 9);
      if (!line.WriteTo(out_)) {
        Fail(errno);
        failed = true;
      }
    }
    rows.clear();
    if (!failed && std::fflush(out_) != 0) {
      Fail(errno);
      failed = true;
    }
    if (closing) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (handed_.empty()) return;
    }
  }
}

}  // namespace hexsim::app
