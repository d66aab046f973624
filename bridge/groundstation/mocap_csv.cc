#include "bridge/groundstation/mocap_csv.h"

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace hexsim::groundstation {

const char* MocapCsvWriter::Header() { return "t_s,seq,n_m,e_m,d_m,phi_rad,theta_rad,psi_rad"; }

MocapCsvWriter::MocapCsvWriter(const std::string& path) : path_(path), out_(std::fopen(path.c_str(), "we")) {
  if (out_ == nullptr) throw std::runtime_error("cannot create " + path + ": " + std::strerror(errno));
  if (std::fprintf(out_, "%s\n", Header()) < 0) Fail(errno);
}

MocapCsvWriter::~MocapCsvWriter() { Close(); }

void MocapCsvWriter::Fail(int error) {
  if (error_.empty()) error_ = "cannot write " + path_ + ": " + std::strerror(error);
}

void MocapCsvWriter::Write(const CortexSample& s, uint64_t seq) {
  if (out_ == nullptr || !error_.empty()) return;
  if (std::fprintf(out_, "%.6f,%llu,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", s.t_s,
                   static_cast<unsigned long long>(seq), s.p_ned_m.x(), s.p_ned_m.y(), s.p_ned_m.z(),
                   s.euler_rad.x(), s.euler_rad.y(), s.euler_rad.z()) < 0) {
    Fail(errno);
  }
}

void MocapCsvWriter::Flush() {
  if (out_ != nullptr && error_.empty() && std::fflush(out_) != 0) Fail(errno);
}

void MocapCsvWriter::Close() {
  if (out_ == nullptr) return;
  Flush();
  if (std::fclose(out_) != 0) Fail(errno);
  out_ = nullptr;
}

}  // namespace hexsim::groundstation
