#include "bridge/groundstation/mocap_csv.h"

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace hexsim::groundstation {

const char* MocapCsvWriter::Header() { return "t_s,seq,n_m,e_m,d_m,phi_rad,theta_rad,psi_rad"; }

MocapCsvWriter::MocapCsvWriter(const std::string& path) : out_(std::fopen(path.c_str(), "we")) {
  if (out_ == nullptr) throw std::runtime_error("cannot create " + path + ": " + std::strerror(errno));
  std::fprintf(out_, "%s\n", Header());
}

MocapCsvWriter::~MocapCsvWriter() { std::fclose(out_); }

void MocapCsvWriter::Write(const CortexSample& s, uint64_t seq) {
  std::fprintf(out_, "%.6f,%llu,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", s.t_s, static_cast<unsigned long long>(seq),
               s.p_ned_m.x(), s.p_ned_m.y(), s.p_ned_m.z(), s.euler_rad.x(), s.euler_rad.y(), s.euler_rad.z());
}

void MocapCsvWriter::Flush() { std::fflush(out_); }

}  // namespace hexsim::groundstation
