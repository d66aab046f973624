// libFuzzer target for hexgs's pose CSV replay reader (ReadPoseCsv).
//
// The input is the file. Invariants: the reader returns poses or throws
// std::runtime_error naming the file (nothing else escapes); returned poses are
// finite, with unit quaternions and times that do not go backwards, and written back
// by PoseCsvWriter they read back the same.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "bridge/hexgs/mocap_pose.h"
#include "test/fuzz/fuzz_check.h"

namespace {

namespace hexgs = hexsim::hexgs;

void Check(bool ok, const char* what) { hexsim::fuzz::Check(ok, "pose_csv_fuzz", what); }

bool Identical(const hexgs::MocapPose& a, const hexgs::MocapPose& b) {
  if (a.sequence != b.sequence || a.tracked != b.tracked || a.t_source_s != b.t_source_s) return false;
  if (!a.tracked) return true;
  return a.p_mocap_m == b.p_mocap_m && a.q_mocap_body.coeffs() == b.q_mocap_body.coeffs();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static hexsim::fuzz::ScratchFile input("pose_csv_fuzz_in");
  static hexsim::fuzz::ScratchFile output("pose_csv_fuzz_out");
  input.Write(data, size);
  std::vector<hexgs::MocapPose> poses;
  try {
    poses = hexgs::ReadPoseCsv(input.path());
  } catch (const std::runtime_error& e) {
    Check(std::string(e.what()).rfind(input.path(), 0) == 0, "the error names the file");
    return 0;
  }
  for (size_t i = 0; i < poses.size(); ++i) {
    Check(std::isfinite(poses[i].t_source_s), "time finite");
    Check(i == 0 || poses[i].t_source_s >= poses[i - 1].t_source_s, "times do not go backwards");
    if (poses[i].tracked) {
      Check(poses[i].p_mocap_m.allFinite(), "position finite");
      Check(std::fabs(poses[i].q_mocap_body.norm() - 1.0) <= 1e-3, "unit quaternion");
    }
  }
  {
    hexgs::PoseCsvWriter writer(output.path());
    for (const hexgs::MocapPose& pose : poses) writer.Write(pose);
  }
  const std::vector<hexgs::MocapPose> again = hexgs::ReadPoseCsv(output.path());
  Check(again.size() == poses.size(), "written poses read back");
  for (size_t i = 0; i < poses.size(); ++i) Check(Identical(poses[i], again[i]), "written pose reads back the same");
  return 0;
}
