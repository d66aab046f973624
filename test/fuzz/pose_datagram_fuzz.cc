// libFuzzer target for hexgs's MoCap pose datagram parser and the relay's sequence and
// sample-time rules behind it.
//
// The input is cut at each '\n' into datagrams (the '\n' kept, as a bridge sends it).
// Invariants: a parsed pose is finite with a unit quaternion and survives
// FormatPoseDatagram -> ParsePoseDatagram bit for bit; a rejected one names its
// problem; the relay (both sample-time rules) counts every record once. Then the
// MoCap stream resumes, numbered on from the first record parsed, in order, 1 ms apart:
// whatever came before, the relay must take its frames again within the reorder window
// plus the source resync time (no datagram may make it drop the stream for good).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bridge/hexgs/mocap_pose.h"
#include "bridge/hexgs/relay.h"
#include "test/fuzz/fuzz_check.h"

namespace {

namespace hexgs = hexsim::hexgs;

void Check(bool ok, const char* what) { hexsim::fuzz::Check(ok, "pose_datagram_fuzz", what); }

bool Identical(const hexgs::MocapPose& a, const hexgs::MocapPose& b) {
  if (a.sequence != b.sequence || a.tracked != b.tracked || a.t_source_s != b.t_source_s) return false;
  if (!a.tracked) return true;
  return a.p_mocap_m == b.p_mocap_m && a.q_mocap_body.coeffs() == b.q_mocap_body.coeffs();
}

// Feeds `poses` (received 1 ms apart from t = 1 s), then the resumed stream; checks the
// counters and that the stream is taken again.
void CheckRelay(const std::vector<hexgs::MocapPose>& poses, hexgs::SampleTime sample_time) {
  hexgs::RelayParams params;
  params.sample_time = sample_time;
  params.source_resync_s = 0.02;  // short, to keep the resumed stream short
  hexgs::Relay relay(params);
  std::vector<uint8_t> packet;
  double t_s = 1.0;
  for (const hexgs::MocapPose& pose : poses) {
    relay.OnPose(pose, t_s);
    while (relay.PopDue(t_s, &packet)) {
    }
    t_s += 1e-3;
  }
  const hexgs::RelayStats& s = relay.stats();
  Check(s.poses + s.untracked + s.out_of_order == poses.size(), "every record counted once");

  // The stream resumes: numbered on from its first record, source time 1 ms apart.
  const uint64_t first = poses.front().sequence + poses.size();
  const uint64_t frames = params.sequence_reorder_frames + static_cast<uint64_t>(params.source_resync_s / 1e-3) + 5;
  uint64_t taken_at_end = 0;
  for (uint64_t k = 0; k < frames; ++k) {
    hexgs::MocapPose pose;
    pose.sequence = first + k;
    pose.t_source_s = 100.0 + 1e-3 * static_cast<double>(k);
    const bool taken = relay.OnPose(pose, t_s) != nullptr;
    if (k + 3 >= frames) taken_at_end += taken ? 1 : 0;
    while (relay.PopDue(t_s, &packet)) {
    }
    t_s += 1e-3;
  }
  Check(taken_at_end == 3, "the resumed stream is taken again");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<hexgs::MocapPose> poses;
  size_t start = 0;
  while (start < size) {
    size_t end = start;
    while (end < size && data[end] != '\n') ++end;
    if (end < size) ++end;  // keep the newline
    hexgs::MocapPose pose;
    std::string error;
    const char* text = reinterpret_cast<const char*>(data + start);
    if (hexgs::ParsePoseDatagram(text, end - start, &pose, &error)) {
      Check(std::isfinite(pose.t_source_s), "time finite");
      if (pose.tracked) {
        Check(pose.p_mocap_m.allFinite(), "position finite");
        Check(std::fabs(pose.q_mocap_body.norm() - 1.0) <= 1e-3, "unit quaternion");
      }
      const std::string again = hexgs::FormatPoseDatagram(pose);
      hexgs::MocapPose reparsed;
      Check(hexgs::ParsePoseDatagram(again.data(), again.size(), &reparsed, &error), "formatted pose parses");
      Check(Identical(pose, reparsed), "formatted pose parses to the same values");
      poses.push_back(pose);
    } else {
      Check(!error.empty(), "a rejected datagram says why");
    }
    start = end;
  }
  if (poses.empty()) return 0;
  CheckRelay(poses, hexgs::SampleTime::kReceive);
  CheckRelay(poses, hexgs::SampleTime::kSource);
  return 0;
}
