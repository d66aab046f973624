// gs_attacker: a hostile process on the Ground Station link during a flight, for the
// attack test (gs_attack_test.sh). It finds hexfsw's port in a run directory and, until
// the run writes metrics.json, every --period-ms of wall time opens a new connection
// and sends one attack in turn: a replay of a packet from the link's capture, a
// well-formed unsigned pose 3 m north of the latest captured one, or that pose signed
// with a key of its own; and it floods a connection of its own with --flood-per-s
// unsigned poses per second (reconnecting when hexfsw drops it). It prints what it
// sent as key=value counts. Wall clock only: it is a test tool, not library code.
#include <poll.h>
#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "bridge/wire/gs_packet.h"
#include "bridge/wire/gs_signing.h"
#include "bridge/wire/socket.h"

namespace {

namespace gs = hexsim::wire::gs;

double WallS() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

bool Exists(const std::string& path) { return std::ifstream(path).good(); }

// The packets of a captured byte stream (every packet whole; a partial tail is left).
std::vector<std::vector<uint8_t>> SplitCapture(const std::string& bytes) {
  std::vector<std::vector<uint8_t>> packets;
  size_t at = 0;
  while (at + gs::kHeaderSize <= bytes.size()) {
    size_t size = 0;
    const auto* p = reinterpret_cast<const uint8_t*>(bytes.data() + at);
    if (gs::CheckHeader(p, &size) != gs::DecodeStatus::kOk || at + size > bytes.size()) break;
    packets.emplace_back(p, p + size);
    at += size;
  }
  return packets;
}

}  // namespace

int main(int argc, char** argv) {
  std::string run_dir, capture_path;
  double period_ms = 50.0, flood_per_s = 10000.0, max_s = 120.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    if (flag == "--run-dir") run_dir = value;
    else if (flag == "--capture") capture_path = value;
    else if (flag == "--period-ms") period_ms = std::atof(value.c_str());
    else if (flag == "--flood-per-s") flood_per_s = std::atof(value.c_str());
    else if (flag == "--max-s") max_s = std::atof(value.c_str());
    else {
      std::fprintf(stderr, "gs_attacker: unknown flag %s\n", flag.c_str());
      return 2;
    }
  }
  if (run_dir.empty() || capture_path.empty()) {
    std::fprintf(stderr, "usage: gs_attacker --run-dir DIR --capture FILE [--period-ms 50] "
                         "[--flood-per-s 10000] [--max-s 120]\n");
    return 2;
  }
  const double start_s = WallS();
  // hexfsw's port, then enough of the capture to replay from.
  std::string url;
  std::vector<std::vector<uint8_t>> captured;
  const std::regex port_line(R"(gs listening on (tcp://[0-9.]+:[0-9]+))");
  while (WallS() - start_s < max_s) {
    std::smatch m;
    const std::string out = ReadAll(run_dir + "/hexfsw.stdout");
    if (url.empty() && std::regex_search(out, m, port_line)) url = m[1];
    captured = SplitCapture(ReadAll(capture_path));
    if (!url.empty() && captured.size() >= 40) break;
    ::poll(nullptr, 0, 5);
  }
  if (url.empty() || captured.size() < 40) {
    std::fprintf(stderr, "gs_attacker: no port or capture in %s\n", run_dir.c_str());
    return 3;
  }
  // The newest captured pose, moved 3 m north: the forged fix.
  gs::PoseMsg forged;
  uint32_t forged_seq = 0;
  for (const std::vector<uint8_t>& p : captured) {
    gs::Packet packet;
    size_t consumed = 0;
    if (gs::Decode(p.data(), p.size(), {}, &packet, &consumed) != gs::DecodeStatus::kOk) continue;
    if (const auto* pose = std::get_if<gs::PoseMsg>(&packet.body)) {
      forged = *pose;
      forged_seq = packet.sequence;
    }
  }
  forged.p_ned_m[0] += 3.0;
  const gs::SigningKey own_key = gs::RandomKey();
  gs::Signer wrong_signer(own_key, 1);

  uint64_t connections = 0, replays = 0, unsigned_poses = 0, wrong_key_poses = 0, flood_packets = 0,
           flood_connections = 0, refused_sends = 0;
  std::vector<std::unique_ptr<hexsim::wire::PacketLink>> open;  // the last few attack connections
  std::unique_ptr<hexsim::wire::PacketLink> flood;
  size_t replay_next = 0;
  int turn = 0;
  double next_attack_s = WallS(), next_flood_s = WallS();
  const double flood_slice_s = 0.005;
  while (!Exists(run_dir + "/metrics.json") && WallS() - start_s < max_s) {
    const double now_s = WallS();
    if (now_s >= next_attack_s) {
      next_attack_s += period_ms * 1e-3;
      auto link = hexsim::wire::ConnectLink(url);
      ++connections;
      if (link->WaitConnected(20)) {
        gs::PoseMsg pose = forged;
        pose.stamp_gs_us += 100'000 * connections;
        std::vector<uint8_t> bytes;
        switch (turn++ % 3) {
          case 0:  // a replay of a packet the link carried (not the newest few)
            bytes = captured[replay_next++ % (captured.size() - 5)];
            ++replays;
            break;
          case 1:
            bytes = gs::Encode(gs::Packet{++forged_seq, pose});
            ++unsigned_poses;
            break;
          default:
            bytes = gs::Encode(gs::Packet{++forged_seq, pose});
            wrong_signer.Sign(&bytes, static_cast<int64_t>(now_s * 1e6) + 3'600'000'000LL);
            ++wrong_key_poses;
        }
        if (!link->Send(bytes.data(), bytes.size())) ++refused_sends;
      }
      open.push_back(std::move(link));
      if (open.size() > 8) open.erase(open.begin());
    }
    if (now_s >= next_flood_s) {
      next_flood_s += flood_slice_s;
      if (!flood || !flood->connected()) {
        flood = hexsim::wire::ConnectLink(url);
        ++flood_connections;
        flood->WaitConnected(20);
      }
      const int burst = static_cast<int>(flood_per_s * flood_slice_s);
      for (int i = 0; i < burst; ++i) {
        gs::PoseMsg pose = forged;
        pose.stamp_gs_us += i;
        const std::vector<uint8_t> bytes = gs::Encode(gs::Packet{++forged_seq, pose});
        if (!flood->Send(bytes.data(), bytes.size())) break;
        ++flood_packets;
      }
      uint8_t sink[4096];
      while (flood->Receive(sink, sizeof sink) > 0) {
      }
    }
    ::poll(nullptr, 0, 1);
  }
  std::printf("connections=%llu replays=%llu unsigned=%llu wrong_key=%llu flood_packets=%llu "
              "flood_connections=%llu refused_sends=%llu attack_s=%.2f\n",
              static_cast<unsigned long long>(connections), static_cast<unsigned long long>(replays),
              static_cast<unsigned long long>(unsigned_poses),
              static_cast<unsigned long long>(wrong_key_poses),
              static_cast<unsigned long long>(flood_packets),
              static_cast<unsigned long long>(flood_connections),
              static_cast<unsigned long long>(refused_sends), WallS() - start_s);
  return 0;
}
