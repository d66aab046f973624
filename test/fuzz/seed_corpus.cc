// Writes the fuzz targets' seed corpus: a few small valid inputs per target, made with
// the real encoders and writers (so a change of a format shows as a changed seed),
// one folder per target under the folder given:
//   fuzz_seed_corpus test/fuzz/corpus
// The test fuzz_seed_corpus_current compares what it writes with the files in the tree.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "bridge/hexgs/mocap_pose.h"
#include "bridge/wire/gs_packet.h"
#include "bridge/wire/gs_signing.h"
#include "bridge/wire/inputs_log.h"
#include "bridge/wire/mk_frame.h"

namespace {

namespace fs = std::filesystem;
namespace gs = hexsim::wire::gs;
namespace mk = hexsim::wire::mk;
namespace hexgs = hexsim::hexgs;

using Bytes = std::vector<uint8_t>;

void WriteSeed(const fs::path& root, const std::string& target, const std::string& name, const Bytes& bytes) {
  fs::create_directories(root / target);
  std::ofstream out(root / target / name, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

void WriteSeed(const fs::path& root, const std::string& target, const std::string& name, const std::string& text) {
  WriteSeed(root, target, name, Bytes(text.begin(), text.end()));
}

void Append(Bytes* out, const Bytes& more) { out->insert(out->end(), more.begin(), more.end()); }

Bytes MkFrame(uint8_t address, char command, const Bytes& payload) {
  const mk::EncodedFrame f = mk::EncodeFrame(address, command, payload.data(), payload.size());
  return Bytes(f.data(), f.data() + f.size);
}

gs::PoseMsg Pose() {
  gs::PoseMsg p;
  p.stamp_gs_us = 12'345'678;
  p.p_ned_m = {0.5, -1.25, -1.0};
  p.euler_rad = {0.01, -0.02, 1.5};
  p.v_frd_m_s = {0.1, 0.0, -0.05};
  p.w_frd_rad_s = {0.0, 0.02, -0.1};
  return p;
}

// The little-endian bytes of an int64.
Bytes Int64(int64_t value) {
  Bytes bytes(8);
  for (int i = 0; i < 8; ++i) bytes[static_cast<size_t>(i)] = static_cast<uint8_t>(static_cast<uint64_t>(value) >> (8 * i));
  return bytes;
}

hexgs::MocapPose Mocap(uint64_t sequence, double t_s, bool tracked) {
  hexgs::MocapPose p;
  p.sequence = sequence;
  p.t_source_s = t_s;
  p.tracked = tracked;
  p.p_mocap_m = {1.5, -0.25, 0.75};
  p.q_mocap_body = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  return p;
}

void MkSeeds(const fs::path& root) {
  // First byte: the chunk size the target cuts the rest into, less one.
  Bytes one = {0xff};
  Append(&one, MkFrame(mk::kFcAddress, 'D', Bytes(66, 0x11)));
  WriteSeed(root, "mk_decoder", "debug_frame", one);
  Bytes stream = {6};
  Append(&stream, MkFrame(mk::kFcAddress, 'V', {0, 84, 1}));
  stream.push_back('x');
  Append(&stream, MkFrame(2, 'b', {1, 2, 3, 4, 5, 6}));
  Append(&stream, MkFrame(mk::kFcAddress, 'c', {}));
  WriteSeed(root, "mk_decoder", "frames_and_garbage", stream);
}

void GsSeeds(const fs::path& root) {
  const Bytes pose = gs::Encode(gs::Packet{7, Pose()});
  const Bytes trigger = gs::Encode(gs::Packet{8, gs::CameraTriggerMsg{2'000'000, 2'150'000}});
  const Bytes request = gs::Encode(gs::Packet{9, gs::TimeSyncRequestMsg{3'000'000}});
  const Bytes reply = gs::Encode(gs::Packet{10, gs::TimeSyncReplyMsg{3'000'000, 3'150'020, 3'150'100}});
  // gs_packet: a mode byte (1: the target rewrites the CRC), then one packet.
  for (const auto& [name, packet] : {std::pair<const char*, const Bytes&>{"pose", pose},
                                     {"camera_trigger", trigger},
                                     {"time_sync_request", request},
                                     {"time_sync_reply", reply}}) {
    Bytes seed = {1};
    Append(&seed, packet);
    WriteSeed(root, "gs_packet", name, seed);
  }

  // gs_stream: chunks of 9 bytes, CRCs rewritten, then packets and garbage.
  Bytes stream = {17};
  Append(&stream, pose);
  Append(&stream, {'H', 'G', 0x00});  // garbage with a false magic
  Append(&stream, reply);
  Append(&stream, trigger);
  Append(&stream, Bytes(pose.begin(), pose.begin() + 40));  // cut short
  Append(&stream, request);
  WriteSeed(root, "gs_stream", "mixed", stream);

  // gs_signed: mode 1 (the target signs the packets it finds), nothing flipped; mode 3
  // with a flip in the second packet; mode 0, a stream signed here with the target's
  // key and stamps (so that mutations start from valid signatures).
  Bytes packets;
  for (const Bytes* packet : {&pose, &reply, &trigger, &request}) Append(&packets, *packet);
  Bytes to_sign = {1, 0};
  Append(&to_sign, packets);
  WriteSeed(root, "gs_signed", "signed_by_target", to_sign);
  Bytes flipped = {3 | 4 | (2 << 5), 1};
  Append(&flipped, packets);
  WriteSeed(root, "gs_signed", "one_byte_flipped", flipped);
  gs::SigningKey key{};
  for (size_t i = 0; i < key.size(); ++i) key[i] = static_cast<uint8_t>(1 + 7 * i);
  gs::Signer signer(key, 3);
  Bytes presigned = {0};
  int64_t clock_us = 99'000'000;
  for (const Bytes* packet : {&pose, &reply, &trigger, &request}) {
    Bytes one = *packet;
    signer.Sign(&one, clock_us += 10'000);
    Append(&presigned, one);
  }
  WriteSeed(root, "gs_signed", "presigned", presigned);

  // time_sync: records t1 t2 t3 t4 [us]: 0.2 s apart, 2 ms round trips, the Ground
  // Station clock 0.25 s ahead.
  Bytes exchanges;
  for (int64_t k = 1; k <= 10; ++k) {
    const int64_t t1_us = 1'000'000 + 200'000 * k;
    const int64_t t2_us = t1_us + 1'000 + 250'000;
    for (int64_t t_us : {t1_us, t2_us, t2_us + 10, t1_us + 2'010}) Append(&exchanges, Int64(t_us));
  }
  WriteSeed(root, "time_sync", "steady_exchanges", exchanges);
}

// inputs_log: a short record of every type, as hexfsw writes one (a D frame read, the
// clock, a receive with a pose and the verdict counters, failures, the stop).
void InputsLogSeeds(const fs::path& root) {
  namespace wire = hexsim::wire;
  Bytes file = wire::EncodeInputsHeader({{"hexfsw_version", "0.1.0"}, {"config", "log: {flush_period_s: 0.5}\n"},
                                          {"gs_read", "lockstep"}, {"t0_us", "0"}});
  const Bytes debug = MkFrame(mk::kFcAddress, 'D', Bytes(66, 7));
  wire::AppendInputRecord(wire::InputRecordType::kClock, 0, nullptr, 0, &file);
  wire::AppendInputRecord(wire::InputRecordType::kSerialRx, 22'000, debug.data(), debug.size(), &file);
  wire::GsReceiveRecord receive;
  receive.connected = true;
  receive.has_verdicts = true;
  receive.verdicts.counts.assign(16, 0);
  receive.verdicts.counts[9] = 2;
  receive.packets = {gs::Encode(gs::Packet{3, Pose()})};
  Bytes payload;
  wire::AppendGsReceivePayload(receive, &payload);
  wire::AppendInputRecord(wire::InputRecordType::kGsReceive, 22'000, payload.data(), payload.size(), &file);
  const Bytes wake = {1};
  wire::AppendInputRecord(wire::InputRecordType::kGsWake, 22'000, wake.data(), wake.size(), &file);
  const Bytes tx_failed = {5, 0, 0, 0, 0, 0, 0, 0, 1};
  wire::AppendInputRecord(wire::InputRecordType::kGsTxFailed, 22'000, tx_failed.data(), tx_failed.size(), &file);
  const Bytes rx_failed = {2, 5, 0, 0, 0};
  wire::AppendInputRecord(wire::InputRecordType::kSerialRxFailed, 44'000, rx_failed.data(), rx_failed.size(), &file);
  const Bytes stop = {15, 0, 0, 0};
  wire::AppendInputRecord(wire::InputRecordType::kStop, 44'000, stop.data(), stop.size(), &file);
  WriteSeed(root, "inputs_log", "short_flight", file);
}

void HexgsSeeds(const fs::path& root) {
  WriteSeed(root, "pose_datagram", "tracked", hexgs::FormatPoseDatagram(Mocap(41, 12.5, true)));
  WriteSeed(root, "pose_datagram", "stream",
            hexgs::FormatPoseDatagram(Mocap(41, 12.5, true)) + hexgs::FormatPoseDatagram(Mocap(42, 12.505, false)) +
                hexgs::FormatPoseDatagram(Mocap(44, 12.515, true)));
  fs::create_directories(root / "pose_csv");
  {
    hexgs::PoseCsvWriter writer((root / "pose_csv" / "three_rows").string());
    writer.Write(Mocap(1, 0.0, true));
    writer.Write(Mocap(2, 0.005, false));
    writer.Write(Mocap(3, 0.01, true));
  }
  WriteSeed(root, "hexgs_config", "room", R"(mocap:
  world_axes: {north: +x, east: +z, down: -y}
  body_axes: {forward: +x, right: +z, down: -y}
  ned_origin_m: [1.0, 2.0, 0.0]
  sample_time: source
  latency_s: 0.004
  reorder_window_frames: 50
ground_station:
  mode: trigger
  sampling: {rate_hz: 25}
  link: {downlink: {mean_s: 0.19, std_s: 0.06}, drop_probability: 0.1}
  seed: 9
)");
}

void YamlSeeds(const fs::path& root) {
  WriteSeed(root, "fsw_config", "tuning", R"(estimator:
  max_delay_s: 0.5
  accel_model: traditional
  R_cam_var: [0.0004, 0.0004, 0.0004, 0.000289]
control:
  lqr: {q_pos_per_m2: [4.0, 4.0, 8.0], use_integrator: false}
flight:
  trajectory:
    - {type: takeoff, height_m: 1.0, max_climb_speed_m_s: 0.5}
    - {type: hover, duration_s: 5.0}
    - {type: land, descent_speed_m_s: 0.3, touchdown_speed_m_s: 0.1, sink_m: 0.05}
)");
  WriteSeed(root, "fsw_config", "empty", "{}\n");
  WriteSeed(root, "scenario", "hover", R"(name: hover
duration_s: 4
seed: 3
initial: {position_ned_m: [0.0, 0.0, 0.0], on_floor: true}
rc: {arm_s: 0.5, throttle_unit: 220}
fsw:
  flight:
    trajectory:
      - {type: takeoff, height_m: 1.0, max_climb_speed_m_s: 0.5}
      - {type: hover, duration_s: 3600.0}
faults: [{type: mocap_outage, t_s: 2, duration_s: 0.5}]
expect:
  counts.camera_fused: {min: 20}
)");
  WriteSeed(root, "scenario", "dispersed", R"(name: dispersed
duration_s: 10
vehicle: {inertia_scale: 1.1}
battery: {initial_soc: 0.9}
ground_station: {mode: push, link: {processing_delay_s: 0.1}}
dispersions:
  vehicle.mass_kg: {normal: {scale: 1.0, std: 0.05, truncate: [0.85, 1.15]}}
  vehicle.motor_thrust_scale: {normal: {mean: 1.0, std: 0.02}}
  ground_station.link.processing_delay_s: {normal: {mean: 0.1, std: 0.02, truncate: [0, 1]}}
  ground_station.mode: {choice: [push, trigger]}
)");
  WriteSeed(root, "csv_table", "truth", "t_s,n_m,e_m,mode\n0.0,0.5,-1,track\n0.01,0.51,-1.5,track\n0.02,0.52,-2,hold\n0.03,0.5");
  // runs.csv of a grid whose key takes lists: quoted commas, doubled quotes, an empty
  // quoted cell, a quoted newline, numbers beside them.
  WriteSeed(root, "csv_table", "runs_quoted",
            "run,point,fsw.control.lqr.q_pos_per_m2,description,tracking.n.std,pass,exit\n"
            "0,p0,\"[4, 4, 6]\",\"a \"\"quoted\"\", described hover\",0.012,1,0\n"
            "1,p1,\"[8, 8, 12]\",\"\",0.0305,0,signal 9\n"
            "2,p1,\"[8, 8, 12]\",\"two\nlines\",nan,0,timeout\n");
  WriteSeed(root, "csv_table", "quote_never_closed", "s,x\n\"a,b\",1\n\"c,2\n3,4\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_seed_corpus OUTDIR\n");
    return 2;
  }
  const fs::path root = argv[1];
  MkSeeds(root);
  GsSeeds(root);
  InputsLogSeeds(root);
  HexgsSeeds(root);
  YamlSeeds(root);
  return 0;
}
