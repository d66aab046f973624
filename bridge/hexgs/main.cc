// hexgs: the Ground Station relay for real flights. It reads MoCap poses from a UDP
// pose stream (or replays a recorded pose CSV), turns them into NED, and sends hexfsw
// the same Ground Station packets as the simulator's emulator, through the same
// Ground Station stage, over the link URL hexfsw listens on; it answers time-sync
// requests and camera triggers and reconnects after a drop. CLOCK_MONOTONIC is its
// clock and therefore the Ground Station clock. See docs/hardware.md.
//
// With --gs-key the link is signed (bridge/wire/gs_signing.h): every packet leaves
// stamped with the wall clock (CLOCK_REALTIME) counted from 2015-01-01, so the stamps
// keep increasing across a restart of hexgs, and only vehicle packets signed with the
// key are answered; each new connection starts the vehicle's replay state afresh, so
// that a rebooted vehicle (whose clock starts again) is heard. `hexgs keygen FILE`
// makes a key.
#include <time.h>
#include <poll.h>
#include <sys/stat.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bridge/groundstation/mocap_csv.h"
#include "bridge/hexgs/hexgs_config.h"
#include "bridge/hexgs/mocap_pose.h"
#include "bridge/hexgs/relay.h"
#include "bridge/wire/check.h"
#include "bridge/wire/clock.h"
#include "bridge/wire/gs_signing.h"
#include "bridge/wire/socket.h"

namespace {

using hexsim::hexgs::MocapPose;

volatile std::sig_atomic_t g_stop = 0;
void OnStopSignal(int) { g_stop = 1; }

// Exit codes: 0 clean stop, 2 bad input (flag, config, replay file), 3 cannot open a
// socket or log, 4 stopped cleanly but a log could not be written to its end.
constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitStartup = 3;
constexpr int kExitLogWrite = 4;
// Longest poll wait, so reconnects and status lines are never late by more.
constexpr double kMaxWaitS = 0.01;
// A bad datagram's message is printed for the first few and then every this many.
constexpr uint64_t kBadReportEvery = 100;

struct Options {
  std::string gs_url;
  std::string mocap_url = "udp://0.0.0.0:5010";
  std::string replay_path;
  std::string config_path;
  std::string log_dir;
  std::string record_path;
  double status_interval_s = 1.0;
  double duration_s = 0.0;
  double retry_interval_s = 0.5;
  std::string gs_key_path;  ///< --gs-key: sign the link with this key file
  int link_id = 1;          ///< --link-id: this Ground Station's signing link id
};

// The signing clock: CLOCK_REALTIME in us since MAVLink's signing epoch, 2015-01-01.
int64_t WallSigningClockUs() {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000 -
         hexsim::wire::gs::kSigningEpochUnixUs;
}

double MonotonicS() { return hexsim::wire::MonotonicClock().NowUs() * 1e-6; }

class Hexgs {
 public:
  Hexgs(const Options& o, const hexsim::hexgs::RelayParams& params) : o_(o), relay_(params) {}

  /// Signs the link with `key`.
  void UseKey(const hexsim::wire::gs::SigningKey& key) {
    key_ = key;
    signer_ = std::make_unique<hexsim::wire::gs::Signer>(key, static_cast<uint8_t>(o_.link_id));
    relay_.RequireSignatures(key);
  }

  int Run();

 private:
  double Now() const { return MonotonicS() + shift_s_; }
  void ReadMocap(double t_s);
  void FeedReplay(double t_s);
  void ServiceLink(double t_s);
  void SendDue(double t_s);
  void PrintStatus(double t_s, const char* prefix);
  void FlushLogs();

  Options o_;
  hexsim::hexgs::Relay relay_;
  std::optional<hexsim::wire::gs::SigningKey> key_;
  std::unique_ptr<hexsim::wire::gs::Signer> signer_;
  std::unique_ptr<hexsim::wire::PacketLink> gs_;
  std::unique_ptr<hexsim::wire::PacketLink> mocap_;
  std::unique_ptr<hexsim::groundstation::MocapCsvWriter> log_;  // mocap.csv: the samples used
  std::unique_ptr<hexsim::hexgs::PoseCsvWriter> record_;
  std::vector<MocapPose> replay_;
  size_t replay_next_ = 0;
  bool replay_started_ = false;
  double shift_s_ = 0.0;  // relay time minus CLOCK_MONOTONIC (non-zero only in replay)
  bool was_connected_ = false;
  bool log_failure_reported_ = false;     // mocap.csv
  bool record_failure_reported_ = false;  // --record
  uint64_t bad_datagrams_ = 0;
  uint64_t packets_sent_ = 0;
  uint64_t send_failures_ = 0;
  uint64_t poses_at_last_status_ = 0;
  double last_status_s_ = 0.0;
};

void Hexgs::ReadMocap(double t_s) {
  char buffer[hexsim::hexgs::kMaxPoseDatagramSize + 1];
  for (;;) {
    const size_t n = mocap_->Receive(reinterpret_cast<uint8_t*>(buffer), sizeof buffer);
    if (n == 0) return;
    MocapPose pose;
    std::string error;
    if (!hexsim::hexgs::ParsePoseDatagram(buffer, n, &pose, &error)) {
      if (bad_datagrams_++ % kBadReportEvery == 0) {
        std::fprintf(stderr, "hexgs: bad MoCap datagram (%llu so far): %s\n",
                     static_cast<unsigned long long>(bad_datagrams_), error.c_str());
      }
      continue;
    }
    if (record_) record_->Write(pose);
    if (const auto* s = relay_.OnPose(pose, t_s); s != nullptr && log_) log_->Write(*s, pose.sequence);
  }
}

// Replay: relay time runs at the file's own times from the first connection on, so
// each record is fed at exactly its recorded time.
void Hexgs::FeedReplay(double t_s) {
  while (replay_next_ < replay_.size() && replay_[replay_next_].t_source_s <= t_s) {
    const MocapPose& pose = replay_[replay_next_++];
    if (const auto* s = relay_.OnPose(pose, pose.t_source_s); s != nullptr && log_) log_->Write(*s, pose.sequence);
  }
}

void Hexgs::ServiceLink(double t_s) {
  // Reconnect pacing runs on CLOCK_MONOTONIC, which never jumps (relay time does once
  // when a replay starts).
  gs_->Service(MonotonicS());
  uint8_t buffer[4096];
  for (;;) {
    const size_t n = gs_->Receive(buffer, sizeof buffer);
    if (n == 0) break;
    relay_.OnVehicleBytes(buffer, n, t_s);
  }
  const bool connected = gs_->connected();
  // A new connection: the vehicle may have restarted with its clock; its replay state
  // starts afresh (nobody else can write into a connection hexgs made).
  if (connected && !was_connected_ && key_) relay_.RequireSignatures(*key_);
  if (connected != was_connected_) {
    std::fprintf(stderr, connected ? "hexgs: link up to %s\n" : "hexgs: link down to %s, reconnecting\n",
                 o_.gs_url.c_str());
    was_connected_ = connected;
  }
}

void Hexgs::SendDue(double t_s) {
  std::vector<uint8_t> packet;
  while (relay_.PopDue(t_s, &packet)) {
    if (signer_) signer_->Sign(&packet, WallSigningClockUs());
    if (gs_->Send(packet.data(), packet.size())) {
      ++packets_sent_;
    } else {
      ++send_failures_;
    }
  }
}

void Hexgs::PrintStatus(double t_s, const char* prefix) {
  const hexsim::hexgs::RelayStats& r = relay_.stats();
  const hexsim::groundstation::GroundStationStats& g = relay_.stage().stats();
  const double dt = std::max(1e-9, t_s - last_status_s_);
  std::fprintf(stderr,
               "hexgs%s: t=%.1f link=%s reconnects=%llu mocap=%.1f Hz poses=%llu untracked=%llu gaps=%llu "
               "out_of_order=%llu restarts=%llu resyncs=%llu bad=%llu sent=%llu send_failures=%llu time_sync=%llu "
               "triggers=%llu uplink_rejected=%llu signed=%s\n",
               prefix, t_s, gs_->connected() ? "up" : "down",
               static_cast<unsigned long long>(gs_->stats().connects > 0 ? gs_->stats().connects - 1 : 0),
               static_cast<double>(r.poses - poses_at_last_status_) / dt, static_cast<unsigned long long>(r.poses),
               static_cast<unsigned long long>(r.untracked), static_cast<unsigned long long>(r.sequence_gaps),
               static_cast<unsigned long long>(r.out_of_order), static_cast<unsigned long long>(r.sequence_restarts),
               static_cast<unsigned long long>(r.source_resyncs), static_cast<unsigned long long>(bad_datagrams_),
               static_cast<unsigned long long>(packets_sent_), static_cast<unsigned long long>(send_failures_),
               static_cast<unsigned long long>(g.time_sync_requests), static_cast<unsigned long long>(g.triggers),
               static_cast<unsigned long long>(relay_.stage().uplink_decoder_stats().total_rejected()),
               signer_ ? "yes" : "no");
  poses_at_last_status_ = r.poses;
  last_status_s_ = t_s;
}

// Hands the logs' rows to the system. A log that cannot be written (a full disk, a
// removed stick) is reported once and left behind: relaying goes on, for the vehicle
// flies on these packets, and the exit code says so at the end.
void Hexgs::FlushLogs() {
  const auto check = [](const std::string& error, bool* reported) {
    if (error.empty() || *reported) return;
    std::fprintf(stderr, "hexgs: %s; relaying goes on without this log\n", error.c_str());
    *reported = true;
  };
  if (log_) {
    log_->Flush();
    check(log_->error(), &log_failure_reported_);
  }
  if (record_) {
    record_->Flush();
    check(record_->error(), &record_failure_reported_);
  }
}

int Hexgs::Run() {
  // Input, link and logs; any failure here is reported with its path or URL.
  try {
    if (!o_.replay_path.empty()) replay_ = hexsim::hexgs::ReadPoseCsv(o_.replay_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexgs: --replay %s\n", e.what());
    return kExitBadInput;
  }
  try {
    if (o_.replay_path.empty()) mocap_ = hexsim::wire::ListenLink(o_.mocap_url);
    hexsim::wire::ConnectParams connect;
    connect.retry_interval_s = o_.retry_interval_s;
    gs_ = hexsim::wire::ConnectLink(o_.gs_url, connect);
    if (!o_.log_dir.empty()) {
      ::mkdir(o_.log_dir.c_str(), 0755);
      log_ = std::make_unique<hexsim::groundstation::MocapCsvWriter>(o_.log_dir + "/mocap.csv");
    }
    if (!o_.record_path.empty()) record_ = std::make_unique<hexsim::hexgs::PoseCsvWriter>(o_.record_path);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "hexgs: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexgs: %s\n", e.what());
    return kExitStartup;
  }
  if (mocap_) std::printf("mocap listening on %s\n", mocap_->local_url().c_str());
  std::printf("gs connecting to %s\n", o_.gs_url.c_str());
  std::fflush(stdout);

  g_stop = 0;
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
  std::signal(SIGPIPE, SIG_IGN);

  const double start_s = MonotonicS();
  last_status_s_ = start_s;
  double last_flush_s = start_s;
  while (!g_stop) {
    double t_s = Now();
    if (o_.duration_s > 0.0 && t_s - shift_s_ - start_s >= o_.duration_s) break;
    ServiceLink(t_s);
    if (!replay_.empty() && !replay_started_ && gs_->connected()) {
      // The replay starts with the first connection, at the file's first time.
      shift_s_ = replay_.front().t_source_s - MonotonicS();
      replay_started_ = true;
      last_status_s_ = t_s = Now();
    }
    if (mocap_) ReadMocap(t_s);
    if (replay_started_) FeedReplay(t_s);
    SendDue(t_s);
    if (replay_started_ && replay_next_ == replay_.size() && relay_.NextEventTime() == HUGE_VAL) {
      std::fprintf(stderr, "hexgs: replay of %s finished\n", o_.replay_path.c_str());
      break;
    }
    if (o_.status_interval_s > 0.0 && t_s - last_status_s_ >= o_.status_interval_s) PrintStatus(t_s, "");
    if (t_s - shift_s_ - last_flush_s >= 1.0) {
      FlushLogs();
      last_flush_s = t_s - shift_s_;
    }

    // Wait for a datagram, vehicle bytes or the next due event.
    double wait_s = kMaxWaitS;
    wait_s = std::min(wait_s, relay_.NextEventTime() - t_s);
    if (replay_started_ && replay_next_ < replay_.size()) {
      wait_s = std::min(wait_s, replay_[replay_next_].t_source_s - t_s);
    }
    pollfd fds[2];
    nfds_t nfds = 0;
    if (mocap_) fds[nfds++] = {mocap_->fd(), POLLIN, 0};
    if (gs_->fd() >= 0) fds[nfds++] = {gs_->fd(), POLLIN, 0};
    ::poll(fds, nfds, std::max(0, static_cast<int>(std::ceil(wait_s * 1000.0))));
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  FlushLogs();
  if (log_) log_->Close();
  if (record_) record_->Close();
  FlushLogs();  // reports what only the close found
  PrintStatus(Now(), " final");
  return log_failure_reported_ || record_failure_reported_ ? kExitLogWrite : kExitOk;
}

}  // namespace

// `hexgs keygen FILE [--force]`: 32 random bytes, a new file of mode 0600.
int Keygen(const std::string& path, bool force) {
  try {
    hexsim::wire::gs::WriteKeyFile(path, hexsim::wire::gs::RandomKey(), force);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexgs keygen: %s\n", e.what());
    return kExitBadInput;
  }
  std::printf("wrote a new 32-byte link key to %s (mode 0600); copy it to the vehicle as it is "
              "(scp -p) and give both hexgs and hexfsw --gs-key\n",
              path.c_str());
  return kExitOk;
}

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"hexgs: Ground Station relay, MoCap pose stream -> hexfsw Ground Station packets"};
  std::string keygen_path;
  bool keygen_force = false;
  CLI::App* keygen = app.add_subcommand("keygen", "Make a new link key file (32 random bytes, mode 0600)");
  keygen->add_option("file", keygen_path, "the key file to create")->required();
  keygen->add_flag("--force", keygen_force, "replace an existing file");
  app.add_option("--gs", o.gs_url, "hexfsw's Ground Station URL to connect to, tcp://VEHICLE:PORT or udp://... (required)");
  app.add_option("--gs-key", o.gs_key_path, "link key file (hexgs keygen): sign the link")
      ->check(CLI::ExistingFile);
  app.add_option("--link-id", o.link_id, "this Ground Station's signing link id")
      ->check(CLI::Range(1, 255))
      ->capture_default_str();
  CLI::Option* mocap =
      app.add_option("--mocap", o.mocap_url, "UDP URL to receive the MoCap pose stream on")->capture_default_str();
  CLI::Option* replay = app.add_option("--replay", o.replay_path, "replay a pose CSV in real time instead")
                            ->check(CLI::ExistingFile);
  mocap->excludes(replay);
  replay->excludes(mocap);
  app.add_option("--config", o.config_path, "configuration YAML (axis mapping, Ground Station stage)")
      ->check(CLI::ExistingFile);
  app.add_option("--log", o.log_dir, "write mocap.csv (the NED samples used) into this directory");
  app.add_option("--record", o.record_path, "record the received pose stream to this pose CSV");
  app.add_option("--status-interval", o.status_interval_s, "status line period [s]; 0 = only at exit")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--duration", o.duration_s, "stop after this long [s]; 0 = until Ctrl-C (or the replay's end)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--retry-interval", o.retry_interval_s, "reconnect attempt period [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }
  if (keygen->parsed()) return Keygen(keygen_path, keygen_force);
  if (o.gs_url.empty()) {
    std::fprintf(stderr, "hexgs: --gs is required (or the keygen subcommand)\n");
    return kExitBadInput;
  }
  hexsim::hexgs::RelayParams params;
  std::optional<hexsim::wire::gs::SigningKey> key;
  try {
    if (!o.gs_key_path.empty()) key = hexsim::wire::gs::ReadKeyFile(o.gs_key_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexgs: --gs-key: %s\n", e.what());
    return kExitBadInput;
  }
  if (!key) {
    std::fprintf(stderr, "hexgs: no --gs-key: the link is unsigned, and hexfsw accepts that only "
                         "on loopback or with --insecure-gs\n");
  }
  try {
    if (!o.config_path.empty()) params = hexsim::hexgs::LoadHexgsConfig(o.config_path);
    Hexgs hexgs(o, params);
    if (key) hexgs.UseKey(*key);
    return hexgs.Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexgs: %s\n", e.what());
    return kExitBadInput;
  }
}
