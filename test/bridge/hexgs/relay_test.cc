// The relay against the emulator: a pose stream recorded from the simulated room (as
// `hexsim fc-emulator --mocap-record` writes it) and replayed through hexgs's relay
// gives byte-identical Ground Station packets to the emulator fed with the same world,
// in push and trigger mode, with and without corruption; plus the relay's own input
// rules (sample time, sequence gaps, order).
#include "bridge/hexgs/relay.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "bridge/groundstation/gs_emulator.h"
#include "bridge/wire/gs_packet.h"
#include "sim/model_params.h"
#include "sim/world.h"
#include "test/scratch_dir.h"

namespace hexsim::hexgs {
namespace {

namespace gs = wire::gs;

constexpr double kMocapRateHz = 200.0;

// A delivered packet with its delivery time.
struct Delivered {
  double t_s;
  std::vector<uint8_t> bytes;
};

std::string TempPath(const std::string& name) { return scratch::NewDir("hexgs_relay_test") + "/" + name; }

// The vehicle's uplink: a time-sync request every 0.5 s and a camera trigger every 0.1 s.
std::vector<uint8_t> VehicleBytesAt(int step, uint32_t* seq) {
  std::vector<uint8_t> bytes;
  const double t_s = step * 1e-3;
  if (step % 500 == 250) gs::AppendEncoded(gs::Packet{++*seq, gs::TimeSyncRequestMsg{step * 1000LL}}, &bytes);
  if (step % 100 == 37) {
    gs::AppendEncoded(gs::Packet{++*seq, gs::CameraTriggerMsg{static_cast<int64_t>((t_s - 0.01) * 1e6), 0}}, &bytes);
  }
  return bytes;
}

// Flies the room's vehicle with uneven motor setpoints (it climbs, tilts and turns)
// for `duration_s`: records the MoCap stream to `csv_path` and feeds the emulator,
// whose delivered packets are returned.
std::vector<Delivered> RecordAndEmulate(const groundstation::GroundStationParams& gs_params,
                                        const std::string& csv_path, double duration_s) {
  auto world = sim::World::Load(sim::DefaultRoomModelPath());
  world->ResetOnFloor(0.4, -0.2, 0.3);
  groundstation::GroundStationEmulatorParams params;
  params.ground_station = gs_params;
  groundstation::GroundStationEmulator emulator(params);
  PoseCsvWriter csv(csv_path);
  std::vector<Delivered> delivered;
  uint64_t sequence = 0;
  uint32_t uplink_seq = 0;
  const int steps = static_cast<int>(duration_s * 1000.0);
  const int mocap_every = static_cast<int>(1000.0 / kMocapRateHz);
  for (int k = 1; k <= steps; ++k) {
    world->SetMotorSetpoints({150, 152, 149, 151, 150, 153});
    world->Step();
    const double t_s = world->time_s();
    if (k % mocap_every == 0) {
      const sim::TruthState truth = world->Truth();
      MocapPose pose;
      pose.sequence = ++sequence;
      pose.t_source_s = truth.t_s;
      pose.p_mocap_m = truth.p_world_m;
      pose.q_mocap_body = truth.q_world_flu;
      csv.Write(pose);
      emulator.OnCortexTruth(truth);
    }
    const std::vector<uint8_t> up = VehicleBytesAt(k, &uplink_seq);
    if (!up.empty()) emulator.OnVehicleBytes(up.data(), up.size(), t_s);
    std::vector<uint8_t> packet;
    while (emulator.PopDue(t_s, &packet)) delivered.push_back({t_s, packet});
  }
  return delivered;
}

// Replays the CSV through the relay at the recorded times with the same uplink bytes.
std::vector<Delivered> Replay(const groundstation::GroundStationParams& gs_params, const std::string& csv_path,
                              double duration_s) {
  RelayParams params;
  params.ground_station = gs_params;
  Relay relay(params);
  const std::vector<MocapPose> poses = ReadPoseCsv(csv_path);
  size_t next = 0;
  std::vector<Delivered> delivered;
  uint32_t uplink_seq = 0;
  const int steps = static_cast<int>(duration_s * 1000.0);
  for (int k = 1; k <= steps; ++k) {
    const double t_s = k * 1e-3;
    while (next < poses.size() && poses[next].t_source_s <= t_s + 1e-12) {
      relay.OnPose(poses[next], poses[next].t_source_s);
      ++next;
    }
    const std::vector<uint8_t> up = VehicleBytesAt(k, &uplink_seq);
    if (!up.empty()) relay.OnVehicleBytes(up.data(), up.size(), t_s);
    std::vector<uint8_t> packet;
    while (relay.PopDue(t_s, &packet)) delivered.push_back({t_s, packet});
  }
  EXPECT_EQ(next, poses.size());
  return delivered;
}

void ExpectIdentical(const std::vector<Delivered>& emulated, const std::vector<Delivered>& relayed) {
  ASSERT_EQ(emulated.size(), relayed.size());
  for (size_t i = 0; i < emulated.size(); ++i) {
    EXPECT_EQ(emulated[i].t_s, relayed[i].t_s) << "packet " << i;
    ASSERT_EQ(emulated[i].bytes, relayed[i].bytes) << "packet " << i << " differs";
  }
}

size_t CountType(const std::vector<Delivered>& packets, gs::PacketType type) {
  size_t n = 0;
  for (const Delivered& d : packets) n += d.bytes[3] == static_cast<uint8_t>(type);
  return n;
}

TEST(RelayTest, ReplayedRecordingGivesTheEmulatorsPacketsByteForByteWithoutCorruption) {
  // GIVEN the hardware stage (no corruption) and a 3 s recording of the flying room vehicle
  const std::string csv = TempPath("poses.csv");
  const groundstation::GroundStationParams params = HardwareGroundStationParams();
  const std::vector<Delivered> emulated = RecordAndEmulate(params, csv, 3.0);
  // WHEN the recording is replayed through the relay
  const std::vector<Delivered> relayed = Replay(params, csv, 3.0);
  // THEN every packet (poses, time-sync replies) is identical and delivered at once
  EXPECT_GE(CountType(emulated, gs::PacketType::kPose), 29u);  // 10 Hz for 3 s
  EXPECT_EQ(CountType(emulated, gs::PacketType::kTimeSyncReply), 6u);
  ExpectIdentical(emulated, relayed);
  // AND the poses are not trivial: the vehicle moved and turned under uneven thrust
  std::vector<gs::PoseMsg> poses;
  for (const Delivered& d : emulated) {
    gs::Packet packet;
    size_t consumed = 0;
    ASSERT_EQ(gs::Decode(d.bytes.data(), d.bytes.size(), {}, &packet, &consumed), gs::DecodeStatus::kOk);
    if (const auto* pose = std::get_if<gs::PoseMsg>(&packet.body)) poses.push_back(*pose);
  }
  ASSERT_GE(poses.size(), 2u);
  const auto& first = poses.front();
  const auto& last = poses.back();
  EXPECT_GT(std::fabs(last.p_ned_m[2] - first.p_ned_m[2]), 0.05);
  EXPECT_NE(last.euler_rad[2], first.euler_rad[2]);
  EXPECT_NE(last.v_frd_m_s[2], 0.0);
}

TEST(RelayTest, ReplayMatchesTheEmulatorInTriggerModeWithCorruptionOn) {
  // GIVEN the report's corruption (noise, delays, drops) in trigger mode, same seed
  groundstation::GroundStationParams params;
  params.mode = groundstation::GroundStationMode::kTrigger;
  params.link.drop_probability = 0.1;
  params.seed = 42;
  const std::string csv = TempPath("poses.csv");
  const std::vector<Delivered> emulated = RecordAndEmulate(params, csv, 2.0);
  // WHEN replayed; THEN the same packets arrive at the same times
  const std::vector<Delivered> relayed = Replay(params, csv, 2.0);
  EXPECT_GE(CountType(emulated, gs::PacketType::kPose), 10u);
  ExpectIdentical(emulated, relayed);
}

TEST(RelayTest, HardwareStageHasNoCorruption) {
  const groundstation::GroundStationParams p = HardwareGroundStationParams();
  EXPECT_EQ(p.link.processing_delay_s, 0.0);
  EXPECT_EQ(p.link.downlink.mean_s, 0.0);
  EXPECT_EQ(p.link.uplink.std_s, 0.0);
  EXPECT_EQ(p.link.drop_probability, 0.0);
  EXPECT_EQ(p.noise.position_std_m, 0.0);
  EXPECT_EQ(p.noise.heading_std_rad, 0.0);
  EXPECT_EQ(p.clock.offset_s, 0.0);
  EXPECT_EQ(p.faults.keep_one_in_n, 1);
  EXPECT_EQ(p.link.turnaround_s, 0.0);
}

MocapPose PoseAt(uint64_t seq, double t_s, bool tracked = true) {
  MocapPose p;
  p.sequence = seq;
  p.t_source_s = t_s;
  p.tracked = tracked;
  p.p_mocap_m = {1.0, 2.0, 0.5};
  return p;
}

TEST(RelayTest, SampleTimeFromReceiptMinusLatency) {
  RelayParams params;
  params.latency_s = 0.004;
  Relay relay(params);
  const groundstation::CortexSample* s = relay.OnPose(PoseAt(1, 1234.0), 10.0);
  ASSERT_NE(s, nullptr);
  EXPECT_DOUBLE_EQ(s->t_s, 9.996);
  EXPECT_DOUBLE_EQ(s->p_ned_m.y(), -2.0);
  EXPECT_DOUBLE_EQ(s->p_ned_m.z(), -0.5);
}

TEST(RelayTest, SourceTimeKeepsFrameSpacingWithTheSmallestTransitOffset) {
  RelayParams params;
  params.sample_time = SampleTime::kSource;
  Relay relay(params);
  // Transit 0.003 s, then a faster one (0.001 s) lowers the offset for later frames.
  EXPECT_NEAR(relay.OnPose(PoseAt(1, 100.000), 5.003)->t_s, 5.003, 1e-9);
  EXPECT_NEAR(relay.OnPose(PoseAt(2, 100.005), 5.006)->t_s, 5.006, 1e-9);
  EXPECT_NEAR(relay.OnPose(PoseAt(3, 100.010), 5.019)->t_s, 5.011, 1e-9);
}

TEST(RelayTest, CountsGapsUntrackedAndOutOfOrderRecords) {
  Relay relay;
  EXPECT_NE(relay.OnPose(PoseAt(1, 0.0), 1.000), nullptr);
  EXPECT_NE(relay.OnPose(PoseAt(4, 0.0), 1.015), nullptr);          // frames 2, 3 lost
  EXPECT_EQ(relay.OnPose(PoseAt(3, 0.0), 1.016), nullptr);          // late duplicate
  EXPECT_EQ(relay.OnPose(PoseAt(5, 0.0, false), 1.020), nullptr);   // not tracked
  EXPECT_EQ(relay.OnPose(PoseAt(6, 0.0), 1.020), nullptr);          // same instant again
  EXPECT_EQ(relay.stats().poses, 2u);
  EXPECT_EQ(relay.stats().sequence_gaps, 2u);
  EXPECT_EQ(relay.stats().untracked, 1u);
  EXPECT_EQ(relay.stats().out_of_order, 2u);
}

TEST(RelayTest, OneHugeSequenceNumberCostsOneRestartNotTheStream) {
  // GIVEN a stream at frame 100
  Relay relay;
  ASSERT_NE(relay.OnPose(PoseAt(100, 0.0), 1.000), nullptr);
  // WHEN one datagram carries a sequence number near 2^64
  EXPECT_NE(relay.OnPose(PoseAt(UINT64_MAX - 3, 0.0), 1.005), nullptr);
  // THEN the stream's next frames are taken again (a restart each way); no frames are
  // counted lost across a restart
  EXPECT_NE(relay.OnPose(PoseAt(102, 0.0), 1.010), nullptr);
  EXPECT_NE(relay.OnPose(PoseAt(104, 0.0), 1.015), nullptr);
  EXPECT_EQ(relay.stats().poses, 4u);
  EXPECT_EQ(relay.stats().sequence_restarts, 2u);
  EXPECT_EQ(relay.stats().sequence_gaps, 1u);  // frame 103
  EXPECT_EQ(relay.stats().out_of_order, 0u);
}

TEST(RelayTest, TheMocapBridgeRestartingItsNumberingIsFollowed) {
  // GIVEN a stream far into its numbering, with the source clock
  RelayParams params;
  params.sample_time = SampleTime::kSource;
  Relay relay(params);
  for (uint64_t k = 0; k < 5; ++k) ASSERT_NE(relay.OnPose(PoseAt(50000 + k, 250.0 + 0.005 * k), 1.0 + 0.005 * k), nullptr);
  // WHEN the bridge restarts: numbering and clock from 0
  const groundstation::CortexSample* first = relay.OnPose(PoseAt(0, 0.0), 1.100);
  // THEN the first record after it is used at its arrival, and the stream goes on
  ASSERT_NE(first, nullptr);
  EXPECT_NEAR(first->t_s, 1.100, 1e-9);
  const groundstation::CortexSample* next = relay.OnPose(PoseAt(1, 0.005), 1.105);
  ASSERT_NE(next, nullptr);
  EXPECT_NEAR(next->t_s, 1.105, 1e-9);
  EXPECT_EQ(relay.stats().sequence_restarts, 1u);
  EXPECT_EQ(relay.stats().out_of_order, 0u);
  EXPECT_EQ(relay.stats().poses, 7u);
}

TEST(RelayTest, LateFramesWithinTheReorderWindowAreDroppedAndCounted) {
  RelayParams params;
  params.sequence_reorder_frames = 10;
  Relay relay(params);
  ASSERT_NE(relay.OnPose(PoseAt(100, 0.0), 1.000), nullptr);
  EXPECT_EQ(relay.OnPose(PoseAt(90, 0.0), 1.001), nullptr);   // 10 behind: late
  EXPECT_NE(relay.OnPose(PoseAt(89, 0.0), 1.002), nullptr);   // 11 behind: a restart
  EXPECT_EQ(relay.stats().out_of_order, 1u);
  EXPECT_EQ(relay.stats().sequence_restarts, 1u);
}

TEST(RelayTest, AForwardJumpWithinTheGapLimitCountsLostFrames) {
  RelayParams params;
  params.sequence_max_gap_frames = 1000;
  Relay relay(params);
  ASSERT_NE(relay.OnPose(PoseAt(1, 0.0), 1.000), nullptr);
  ASSERT_NE(relay.OnPose(PoseAt(1002, 0.0), 1.005), nullptr);  // 1000 lost: a gap
  ASSERT_NE(relay.OnPose(PoseAt(3004, 0.0), 1.010), nullptr);  // 2001 lost: a restart
  EXPECT_EQ(relay.stats().sequence_gaps, 1000u);
  EXPECT_EQ(relay.stats().sequence_restarts, 1u);
}

TEST(RelayTest, OneHugeSourceTimeCostsOneResyncNotTheStream) {
  // GIVEN the source clock; WHEN one record carries a time 1e9 s ahead
  RelayParams params;
  params.sample_time = SampleTime::kSource;
  Relay relay(params);
  ASSERT_NE(relay.OnPose(PoseAt(1, 10.000), 1.000), nullptr);
  ASSERT_NE(relay.OnPose(PoseAt(2, 1e9), 1.005), nullptr);
  // THEN the next records are still used, at their arrival times
  const groundstation::CortexSample* s = relay.OnPose(PoseAt(3, 10.010), 1.010);
  ASSERT_NE(s, nullptr);
  EXPECT_NEAR(s->t_s, 1.010, 1e-9);
  ASSERT_NE(relay.OnPose(PoseAt(4, 10.015), 1.015), nullptr);
  EXPECT_EQ(relay.stats().source_resyncs, 1u);
  EXPECT_EQ(relay.stats().out_of_order, 0u);
}

TEST(RelayTest, AHugeSourceTimeNeverPutsASampleAfterItsArrival) {
  // GIVEN the source clock; WHEN a record's time is so large that the offset rounds
  // (ulp 2 s at 1e16 s)
  RelayParams params;
  params.sample_time = SampleTime::kSource;
  Relay relay(params);
  ASSERT_NE(relay.OnPose(PoseAt(1, 5.0), 1.000), nullptr);
  const groundstation::CortexSample* wild = relay.OnPose(PoseAt(2, 9.887e15), 1.001);
  // THEN its sample time is at most its arrival, and the next frames are taken at once
  ASSERT_NE(wild, nullptr);
  EXPECT_LE(wild->t_s, 1.001);
  EXPECT_NE(relay.OnPose(PoseAt(3, 5.010), 1.010), nullptr);
  EXPECT_NE(relay.OnPose(PoseAt(4, 5.015), 1.015), nullptr);
  EXPECT_EQ(relay.stats().out_of_order, 0u);
}

TEST(RelayTest, RejectsNegativeLatency) {
  RelayParams params;
  params.latency_s = -0.1;
  EXPECT_THROW(Relay{params}, std::invalid_argument);
}

}  // namespace
}  // namespace hexsim::hexgs
