// Tests of fsw/gs_client.cc over real loopback TCP: pose stamps mapped to vehicle time
// by a fixed offset or by the time-sync estimate, duplicates flagged, and camera
// triggers sent at the configured rate and answered with the trigger's own time.
#include "fsw/gs_client.h"

#include <gtest/gtest.h>

#include <chrono>
#include <optional>
#include <thread>

#include "bridge/wire/clock.h"
#include "bridge/wire/gs_stream.h"
#include "bridge/wire/socket.h"
#include "test/scratch_dir.h"

namespace hexsim::fsw {
namespace {

namespace gs = wire::gs;

// The Ground Station's end of the link, connected to `client`.
class GroundStation {
 public:
  /// Connects to `client`; signs with `key` (as link 1) when given.
  explicit GroundStation(GsClient* client, const std::optional<gs::SigningKey>& key = std::nullopt)
      : client_(client) {
    channel_ = std::make_unique<gs::PacketChannel>(wire::ConnectLink(client->connect_url()));
    if (key) channel_->UseKey(*key, 1);
    EXPECT_TRUE(channel_->link().WaitConnected(2000));
    // Let the vehicle side accept.
    for (int i = 0; i < 100 && !client_->connected(); ++i) {
      std::vector<CameraMeasurement> none;
      client_->Drain(0.0, &none);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    EXPECT_TRUE(client_->connected());
  }

  void Send(const gs::Packet& packet) { EXPECT_TRUE(channel_->Send(packet)); }
  /// The signing clock of the packets sent next [s].
  void SetTime(double t_s) { channel_->SetTime(t_s); }
  uint64_t bytes_sent() const { return channel_->link().stats().bytes_sent; }

  // Packets the vehicle sent, waiting up to 1 s for at least `n`.
  std::vector<gs::Packet> Receive(size_t n) {
    std::vector<gs::Packet> packets;
    for (int i = 0; i < 200 && packets.size() < n; ++i) {
      channel_->Drain(&packets);
      if (packets.size() < n) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return packets;
  }

 private:
  GsClient* client_;
  std::unique_ptr<gs::PacketChannel> channel_;
};

// Drains the client at vehicle time `t_s` until `n` measurements arrived (1 s at most).
std::vector<CameraMeasurement> DrainAtLeast(GsClient* client, double t_s, size_t n) {
  std::vector<CameraMeasurement> out;
  for (int i = 0; i < 200 && out.size() < n; ++i) {
    client->Drain(t_s, &out);
    if (out.size() < n) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return out;
}

gs::Packet Pose(uint32_t seq, double stamp_gs_s, uint32_t trigger_seq = 0) {
  gs::PoseMsg pose;
  pose.stamp_gs_us = static_cast<int64_t>(stamp_gs_s * 1e6);
  pose.trigger_seq = trigger_seq;
  pose.p_ned_m = {1.5, -0.5, -0.5};
  pose.euler_rad = {0.01, -0.02, 0.3};
  return gs::Packet{seq, pose};
}

TEST(GsClientTest, FixedOffsetMapsStampsAndFlagsDuplicates) {
  CameraConfig camera;
  camera.clock_offset = CameraConfig::ClockOffset::kFixed;
  camera.fixed_offset_s = 0.25;
  GsClient client("tcp://127.0.0.1:0", camera);
  EXPECT_EQ(client.connect_url().rfind("tcp://127.0.0.1:", 0), 0u);
  GroundStation station(&client);
  station.Send(Pose(1, 5.0));
  station.Send(Pose(2, 5.1));
  station.Send(Pose(2, 5.1));  // repeated by the link
  const auto m = DrainAtLeast(&client, 5.2, 3);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_TRUE(m[0].has_time);
  EXPECT_NEAR(m[0].t_img_s, 4.75, 1e-9);  // vehicle = GS - offset
  EXPECT_NEAR(m[1].t_img_s, 4.85, 1e-9);
  EXPECT_DOUBLE_EQ(m[0].psi_rad, 0.3);
  EXPECT_DOUBLE_EQ(m[0].p_ned_m.x(), 1.5);
  EXPECT_FALSE(m[1].duplicate);
  EXPECT_TRUE(m[2].duplicate);
  EXPECT_EQ(client.counters().duplicates, 1u);
  // No time-sync requests in fixed mode.
  EXPECT_EQ(client.SendDue(5.2), 0);
}

// Lockstep (docs/lockstep.md rule 5): the simulator's byte count in the clock page
// decides whether Drain looks at the socket at all.
TEST(GsClientTest, TheLockstepByteCountSkipsTheSocketOnlyWhenEverythingSentWasReceived) {
  const std::string clock_path = scratch::Path("gs_client_test", "clock");
  wire::SimClockWriter writer(clock_path);
  wire::SimClockReader reader(clock_path);
  CameraConfig camera;
  camera.clock_offset = CameraConfig::ClockOffset::kFixed;
  GsClient client("tcp://127.0.0.1:0", camera);
  client.UseLockstepByteCount(&reader);
  GroundStation station(&client);  // accepted: no count kept yet, so Drain polls

  // A writer that keeps no count (it only publishes time): packets are read as usual.
  station.Send(Pose(1, 1.0));
  ASSERT_EQ(DrainAtLeast(&client, 1.0, 1).size(), 1u);

  // Count kept but not yet raised: the waiting packet is not looked for ...
  writer.PublishGsBytesSent(station.bytes_sent());
  station.Send(Pose(2, 2.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // it is in the socket
  std::vector<CameraMeasurement> out;
  client.Drain(2.0, &out);
  EXPECT_TRUE(out.empty());
  // ... and is read once the count says it was sent.
  writer.PublishGsBytesSent(station.bytes_sent());
  out = DrainAtLeast(&client, 2.0, 1);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].seq, 2u);
  std::remove(clock_path.c_str());
}

TEST(GsClientTest, TimeSyncEstimateMapsStampsOnceValid) {
  CameraConfig camera;  // estimate mode, push
  camera.time_sync_period_s = 0.5;
  camera.time_sync_min_exchanges = 8;
  GsClient client("tcp://127.0.0.1:0", camera);
  GroundStation station(&client);
  const double offset_s = 0.25;
  // Before any exchange a pose has no vehicle time.
  station.Send(Pose(1, 10.0));
  auto m = DrainAtLeast(&client, 1.0, 1);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_FALSE(m[0].has_time);
  // GIVEN 8 exchanges with a 10 ms symmetric one-way delay
  for (int k = 0; k < 8; ++k) {
    const double t1 = 2.0 + 0.5 * k;
    ASSERT_EQ(client.SendDue(t1), 1);
    const auto requests = station.Receive(1);
    ASSERT_EQ(requests.size(), 1u);
    const auto& request = std::get<gs::TimeSyncRequestMsg>(requests[0].body);
    EXPECT_EQ(request.t1_vehicle_us, static_cast<int64_t>(t1 * 1e6));
    gs::TimeSyncReplyMsg reply;
    reply.t1_vehicle_us = request.t1_vehicle_us;
    reply.t2_gs_us = static_cast<int64_t>((t1 + 0.01 + offset_s) * 1e6);
    reply.t3_gs_us = reply.t2_gs_us + 1000;
    station.Send(gs::Packet{requests[0].sequence, reply});
    std::vector<CameraMeasurement> none;
    for (int i = 0; i < 200 && client.counters().sync_replies < static_cast<uint64_t>(k + 1); ++i) {
      client.Drain(t1 + 0.021, &none);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  // THEN the offset is known and stamps map through it
  EXPECT_TRUE(client.has_clock_offset());
  // AND requests now follow the 0.5 s period (one per call only while not valid)
  EXPECT_EQ(client.SendDue(5.7), 0);
  EXPECT_EQ(client.SendDue(6.0), 1);
  EXPECT_NEAR(client.offset_s(6.0), offset_s, 1e-3);
  station.Send(Pose(2, 6.0 + offset_s));
  m = DrainAtLeast(&client, 6.3, 1);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_TRUE(m[0].has_time);
  EXPECT_NEAR(m[0].t_img_s, 6.0, 1e-3);
}

TEST(GsClientTest, TriggersAtTheConfiguredRateAndUsesTheTriggerTime) {
  CameraConfig camera;
  camera.mode = CameraConfig::Mode::kTrigger;
  camera.rate_hz = 10.0;
  camera.clock_offset = CameraConfig::ClockOffset::kFixed;
  camera.fixed_offset_s = -1.0;
  GsClient client("tcp://127.0.0.1:0", camera);
  GroundStation station(&client);
  // D frames every 20.5 ms for 1 s: about 10 triggers, on the 0.1 s grid on average.
  int sent = 0;
  for (int k = 0; k < 49; ++k) sent += client.SendDue(3.0 + k * 0.0205);
  EXPECT_EQ(sent, 10);
  const auto triggers = station.Receive(10);
  ASSERT_EQ(triggers.size(), 10u);
  const auto& first = std::get<gs::CameraTriggerMsg>(triggers[0].body);
  EXPECT_EQ(first.t_vehicle_us, 3000000);
  EXPECT_EQ(first.t_gs_us, 2000000);  // vehicle + fixed offset
  const auto& third = std::get<gs::CameraTriggerMsg>(triggers[2].body);
  // The answer carries the trigger's sequence: its picture time is the trigger's.
  station.Send(Pose(1, 1.2345, triggers[2].sequence));
  const auto m = DrainAtLeast(&client, 3.5, 1);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_TRUE(m[0].has_time);
  EXPECT_NEAR(m[0].t_img_s, third.t_vehicle_us * 1e-6, 1e-9);
}

// GIVEN a signed link WHEN the Ground Station answers hexfsw's time-sync requests and
// also sends replies to requests never made, a repeated reply and a reply whose t1 is not
// the request's THEN only the answers to outstanding requests reach the estimator; the
// others are counted as unsolicited.
TEST(GsClientTest, OnlyRepliesToOutstandingRequestsCount) {
  gs::SigningKey key;
  key.fill(5);
  CameraConfig camera;
  camera.time_sync_min_exchanges = 2;
  GsClient client("tcp://127.0.0.1:0", camera, GsLinkConfig{}, key);
  ASSERT_TRUE(client.keyed());
  GroundStation station(&client, key);
  station.SetTime(0.5);
  station.Send(Pose(1, 0.0));  // the Ground Station authenticates with its first pose
  ASSERT_EQ(DrainAtLeast(&client, 0.5, 1).size(), 1u);
  ASSERT_EQ(client.SendDue(1.0), 1);
  const auto requests = station.Receive(1);
  ASSERT_EQ(requests.size(), 1u);
  const auto& request = std::get<gs::TimeSyncRequestMsg>(requests[0].body);
  const auto reply_to = [&](uint32_t seq, int64_t t1_us) {
    gs::TimeSyncReplyMsg reply{t1_us, t1_us + 10'000, t1_us + 11'000};
    return gs::Packet{seq, reply};
  };
  station.SetTime(1.01);
  station.Send(reply_to(requests[0].sequence + 7, request.t1_vehicle_us));  // never asked
  station.Send(reply_to(requests[0].sequence, request.t1_vehicle_us + 1));  // wrong t1
  station.Send(reply_to(requests[0].sequence, request.t1_vehicle_us));      // the answer
  station.Send(reply_to(requests[0].sequence, request.t1_vehicle_us));      // again
  std::vector<CameraMeasurement> none;
  for (int i = 0; i < 200 && client.counters().sync_replies + client.counters().sync_unsolicited < 4; ++i) {
    client.Drain(1.02, &none);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  EXPECT_EQ(client.counters().sync_replies, 1u);
  EXPECT_EQ(client.counters().sync_unsolicited, 3u);
  EXPECT_EQ(client.decoder_stats().total_rejected(), 0u);
  // The report line names what was rejected since the last one.
  const std::optional<std::string> report = client.RejectReport(1.02);
  ASSERT_TRUE(report.has_value());
  EXPECT_NE(report->find("sync_unsolicited=3"), std::string::npos) << *report;
  EXPECT_FALSE(client.RejectReport(1.5).has_value());  // nothing new
}

// GIVEN a keyed client WHEN an unsigned Ground Station connects and pushes poses THEN
// none is delivered, each is counted as unsigned, and one report line says so.
TEST(GsClientTest, AKeyedClientDeliversNoUnsignedPose) {
  gs::SigningKey key;
  key.fill(5);
  GsClient client("tcp://127.0.0.1:0", CameraConfig{}, GsLinkConfig{}, key);
  GroundStation station(&client);
  station.Send(Pose(1, 0.0));
  std::vector<CameraMeasurement> out;
  for (int i = 0; i < 100 && client.decoder_stats().count(gs::DecodeStatus::kUnsigned) == 0; ++i) {
    client.Drain(0.1, &out);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(client.decoder_stats().count(gs::DecodeStatus::kUnsigned), 1u);
  EXPECT_EQ(client.link_stats().newcomers_dropped, 1u);
  const std::optional<std::string> report = client.RejectReport(0.1);
  ASSERT_TRUE(report.has_value());
  EXPECT_NE(report->find("unsigned=1"), std::string::npos) << *report;
  EXPECT_NE(report->find("newcomers_dropped=1"), std::string::npos) << *report;
}

}  // namespace
}  // namespace hexsim::fsw
