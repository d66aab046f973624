#include "bridge/groundstation/mocap_csv.h"

namespace hexsim::groundstation {

const char* MocapCsvWriter::Header() { return "t_s,seq,n_m,e_m,d_m,phi_rad,theta_rad,psi_rad"; }

MocapCsvWriter::MocapCsvWriter(const std::string& path) : file_(path) { file_.Printf("%s\n", Header()); }

void MocapCsvWriter::Write(const CortexSample& s, uint64_t seq) {
  file_.Printf("%.6f,%llu,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", s.t_s, static_cast<unsigned long long>(seq),
               s.p_ned_m.x(), s.p_ned_m.y(), s.p_ned_m.z(), s.euler_rad.x(), s.euler_rad.y(), s.euler_rad.z());
}

}  // namespace hexsim::groundstation
