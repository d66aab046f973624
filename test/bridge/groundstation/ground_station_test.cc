#include "bridge/groundstation/ground_station.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "bridge/wire/constants.h"
#include "bridge/wire/gs_packet.h"
#include "bridge/wire/time_sync.h"

namespace hexsim::groundstation {
namespace {

using wire::gs::Packet;
using wire::gs::PoseMsg;

constexpr double kCortexPeriod = 0.005;  // 200 Hz
constexpr double kZ99 = 2.5758;          // two-sided 99% normal quantile

// Mean and std of N(mean, std) truncated to [0, inf).
std::pair<double, double> TruncatedMoments(double mean, double std) {
  const double a = -mean / std;
  const double pdf = std::exp(-0.5 * a * a) / std::sqrt(2 * kPi);
  const double z = 0.5 * std::erfc(a / std::sqrt(2.0));  // 1 - Phi(a)
  const double lambda = pdf / z;
  return {mean + std * lambda, std * std::sqrt(1 + a * lambda - lambda * lambda)};
}

CortexSample Hover(double t_s, double psi = 0.3) {
  CortexSample s;
  s.t_s = t_s;
  s.p_ned_m = {1.5, -0.5, -0.5};
  s.euler_rad = {0.0, 0.0, psi};
  return s;
}

Packet DecodeOk(const std::vector<uint8_t>& bytes) {
  Packet p;
  size_t consumed = 0;
  EXPECT_EQ(wire::gs::Decode(bytes.data(), bytes.size(), {}, &p, &consumed),
            wire::gs::DecodeStatus::kOk);
  return p;
}

struct Delivered {
  PacketInFlight flight;
  Packet packet;
};

// Runs `gs` on `sample_at` for `duration_s` of MoCap at 200 Hz, collecting every
// delivered packet with its timeline; `each_step` may talk to the station.
template <typename SampleFn, typename StepFn>
std::vector<Delivered> Drive(GroundStation& gs, double duration_s, SampleFn&& sample_at,
                           StepFn&& each_step) {
  std::vector<Delivered> out;
  const long steps = std::lround(duration_s / kCortexPeriod);
  for (long k = 0; k <= steps + 400; ++k) {  // + 2 s to let the last packets land
    const double t = k * kCortexPeriod;
    if (k <= steps) gs.OnCortexSample(sample_at(t));
    each_step(t);
    PacketInFlight f;
    while (gs.PopDueWithTimeline(t, &f)) out.push_back({f, DecodeOk(f.bytes)});
  }
  return out;
}

template <typename SampleFn>
std::vector<Delivered> Drive(GroundStation& gs, double duration_s, SampleFn&& sample_at) {
  return Drive(gs, duration_s, sample_at, [](double) {});
}

// Over 10,000 seeded samples the link delay's mean and std, the noise std
// and the drop rate match the configuration within the sample's 99% interval.
TEST(GroundStationTest, StatisticsOf10000SamplesMatchTheConfiguration) {
  GroundStationParams p;
  p.link.allow_reordering = true;  // each packet keeps its own drawn delay
  p.link.drop_probability = 0.1;
  p.seed = 2011;
  GroundStation gs(p);
  const std::vector<Delivered> got = Drive(gs, 999.95, [](double t) { return Hover(t); });
  ASSERT_EQ(gs.stats().samples, 10000U);
  ASSERT_EQ(gs.stats().packets_sent, 10000U);
  const double n = static_cast<double>(got.size());

  // Drop rate: binomial 99% interval.
  const double drop_rate = gs.stats().dropped_random / 10000.0;
  EXPECT_NEAR(drop_rate, 0.1, kZ99 * std::sqrt(0.1 * 0.9 / 10000.0));
  EXPECT_EQ(got.size() + gs.stats().dropped_random, 10000U);

  double sum_d = 0, sum_d2 = 0, s2_pos = 0, s2_psi = 0;
  for (const Delivered& d : got) {
    EXPECT_NEAR(d.flight.send_s - d.flight.created_s, 0.1, 1e-9);  // processing delay
    const double delay = d.flight.deliver_s - d.flight.send_s;
    EXPECT_GE(delay, 0.0);
    sum_d += delay;
    sum_d2 += delay * delay;
    const PoseMsg& m = std::get<PoseMsg>(d.packet.body);
    s2_pos += std::pow(m.p_ned_m[0] - 1.5, 2) + std::pow(m.p_ned_m[1] + 0.5, 2) +
              std::pow(m.p_ned_m[2] + 0.5, 2);
    s2_psi += std::pow(m.euler_rad[2] - 0.3, 2);
    EXPECT_EQ(m.euler_rad[0], 0.0);  // attitude noise off by default
  }
  const auto [mean, std] = TruncatedMoments(0.19, 0.06);
  const double d_mean = sum_d / n;
  const double d_std = std::sqrt(sum_d2 / n - d_mean * d_mean);
  EXPECT_NEAR(d_mean, mean, kZ99 * std / std::sqrt(n));
  EXPECT_NEAR(d_std, std, kZ99 * std / std::sqrt(2 * n));
  const double pos_std = std::sqrt(s2_pos / (3 * n));
  const double psi_std = std::sqrt(s2_psi / n);
  EXPECT_NEAR(pos_std, 0.02, kZ99 * 0.02 / std::sqrt(2 * 3 * n));
  EXPECT_NEAR(psi_std, 0.017, kZ99 * 0.017 / std::sqrt(2 * n));
}

TEST(GroundStationTest, SameSeedGivesByteIdenticalStreams) {
  auto stream = [](uint64_t seed) {
    GroundStationParams p;
    p.link.drop_probability = 0.05;
    p.link.outage_rate_hz = 0.05;
    p.seed = seed;
    GroundStation gs(p);
    std::vector<uint8_t> bytes;
    std::vector<double> times;
    const auto got = Drive(gs, 120.0, [](double t) { return Hover(t, std::sin(t)); });
    for (const Delivered& d : got) {
      bytes.insert(bytes.end(), d.flight.bytes.begin(), d.flight.bytes.end());
      times.push_back(d.flight.deliver_s);
    }
    return std::make_pair(bytes, times);
  };
  const auto a = stream(7), b = stream(7), c = stream(8);
  EXPECT_GT(a.first.size(), 100U * 128U);
  EXPECT_TRUE(a.first == b.first);
  EXPECT_TRUE(a.second == b.second);
  EXPECT_FALSE(a.first == c.first);
}

TEST(GroundStationTest, WithoutReorderingDeliveryIsInSendOrder) {
  GroundStationParams p;
  GroundStation gs(p);
  const auto got = Drive(gs, 60.0, [](double t) { return Hover(t); });
  ASSERT_EQ(got.size(), 601U);
  for (size_t i = 1; i < got.size(); ++i) {
    EXPECT_GE(got[i].flight.deliver_s, got[i - 1].flight.deliver_s);
    EXPECT_EQ(got[i].packet.sequence, got[i - 1].packet.sequence + 1);
  }
  // Allowed to reorder (UDP), some packets overtake others at 10 Hz with 60 ms jitter.
  p.link.allow_reordering = true;
  GroundStation udp(p);
  const auto got2 = Drive(udp, 60.0, [](double t) { return Hover(t); });
  int inversions = 0;
  for (size_t i = 1; i < got2.size(); ++i) {
    inversions += got2[i].packet.sequence < got2[i - 1].packet.sequence ? 1 : 0;
  }
  EXPECT_GT(inversions, 5);
}

TEST(GroundStationTest, StampsAreInTheGroundStationClock) {
  GroundStationParams p;
  p.clock.offset_s = 0.25;
  p.clock.drift_ppm = 40.0;
  p.sampling.phase_s = 0.05;
  GroundStation gs(p);
  const auto got = Drive(gs, 20.0, [](double t) { return Hover(t); });
  ASSERT_FALSE(got.empty());
  for (const Delivered& d : got) {
    const double t = d.flight.created_s;
    const int64_t expected = std::llround((t + 0.25 + 40e-6 * t) * 1e6);
    EXPECT_EQ(std::get<PoseMsg>(d.packet.body).stamp_gs_us, expected);
    EXPECT_EQ(std::get<PoseMsg>(d.packet.body).trigger_seq, 0U);
  }
  EXPECT_NEAR(got.front().flight.created_s, 0.05, 1e-9);
  // A clock step shows in later stamps.
  gs.StepClock(30.0, -1.0);
  EXPECT_EQ(gs.GsClockUs(31.0), std::llround((31.0 + 0.25 + 40e-6 * 31.0 - 1.0) * 1e6));
}

// The report's c_counter bug: 4 of every 5 poses never leave; the sequence numbers of
// those that do are contiguous (the loss is not visible on the link).
TEST(GroundStationTest, KeepOneInFiveReproducesTheCounterBug) {
  GroundStationParams p;
  p.faults.keep_one_in_n = 5;
  GroundStation gs(p);
  const auto got = Drive(gs, 99.95, [](double t) { return Hover(t); });
  EXPECT_EQ(gs.stats().poses_created, 1000U);
  EXPECT_EQ(gs.stats().poses_suppressed, 800U);
  ASSERT_EQ(got.size(), 200U);
  EXPECT_NEAR(got[0].flight.created_s, 0.4, 1e-9);  // the fifth sample is the first sent
  EXPECT_NEAR(got[1].flight.created_s - got[0].flight.created_s, 0.5, 1e-9);  // 2 Hz
  EXPECT_EQ(got.back().packet.sequence, 200U);
}

TEST(GroundStationTest, VarianceBugShrinksTheNoiseAsTheReportSays) {
  GroundStationParams p;
  p.faults.noise_std_as_variance = true;
  p.seed = 99;
  GroundStation gs(p);
  const auto got = Drive(gs, 999.95, [](double t) { return Hover(t); });
  ASSERT_EQ(got.size(), 10000U);
  double s2_pos = 0, s2_psi = 0;
  for (const Delivered& d : got) {
    const PoseMsg& m = std::get<PoseMsg>(d.packet.body);
    s2_pos += std::pow(m.p_ned_m[0] - 1.5, 2) + std::pow(m.p_ned_m[1] + 0.5, 2) +
              std::pow(m.p_ned_m[2] + 0.5, 2);
    s2_psi += std::pow(m.euler_rad[2] - 0.3, 2);
  }
  const double n = static_cast<double>(got.size());
  EXPECT_NEAR(std::sqrt(s2_pos / (3 * n)), 0.0004, kZ99 * 0.0004 / std::sqrt(6 * n));
  EXPECT_NEAR(std::sqrt(s2_psi / n), 0.017 * 0.017, kZ99 * 0.000289 / std::sqrt(2 * n));
}

TEST(GroundStationTest, OutagesLoseEverythingSentInside) {
  GroundStationParams p;
  GroundStation gs(p);
  gs.ScheduleOutage(10.05, 2.0);
  const auto got = Drive(gs, 30.0, [](double t) { return Hover(t); });
  for (const Delivered& d : got) {
    EXPECT_FALSE(d.flight.send_s >= 10.05 && d.flight.send_s < 12.05) << d.flight.send_s;
  }
  EXPECT_EQ(gs.stats().dropped_outage, 20U);
  EXPECT_EQ(got.size(), 301U - 20U);
}

TEST(GroundStationTest, RandomOutagesComeInBursts) {
  GroundStationParams p;
  p.link.outage_rate_hz = 0.1;
  p.link.outage_mean_s = 1.0;
  p.seed = 5;
  GroundStation gs(p);
  const auto got = Drive(gs, 2000.0, [](double t) { return Hover(t); });
  // Fraction of time in outage = mean / (mean + 1 / rate) = 1 / 11.
  const double lost = static_cast<double>(gs.stats().dropped_outage) / gs.stats().packets_sent;
  EXPECT_NEAR(lost, 1.0 / 11.0, 0.025);
  // Losses are bursty: the longest gap in delivered sequence numbers spans > 1 s.
  uint32_t longest = 0;
  for (size_t i = 1; i < got.size(); ++i) {
    longest = std::max(longest, got[i].packet.sequence - got[i - 1].packet.sequence);
  }
  EXPECT_GT(longest, 10U);
}

TEST(GroundStationTest, MissingMocapSamplesAreCountedNotInvented) {
  GroundStation gs;
  std::vector<Delivered> got;
  for (int k = 0; k <= 2000; ++k) {
    const double t = k * kCortexPeriod;
    if (t >= 3.0 && t < 4.0) continue;  // MoCap lost the vehicle
    gs.OnCortexSample(Hover(t));
    PacketInFlight f;
    while (gs.PopDueWithTimeline(t, &f)) got.push_back({f, DecodeOk(f.bytes)});
  }
  EXPECT_EQ(gs.stats().missed_samples, 10U);  // instants 3.0 .. 3.9 had no sample
  for (const Delivered& d : got) {
    EXPECT_FALSE(d.flight.created_s >= 3.0 && d.flight.created_s < 4.0);
  }
}

// Dirty-derivative velocities: a vehicle flying a straight line at constant speed
// with heading psi shows u, v, w of R^T v_ned; a constant yaw rate shows as r.
TEST(GroundStationTest, DerivedVelocitiesInBodyFrame) {
  GroundStationParams p;
  p.noise.position_std_m = 0.0;
  p.noise.heading_std_rad = 0.0;
  GroundStation gs(p);
  const Eigen::Vector3d v_ned(1.0, 0.5, -0.2);
  const double psi0 = 2.5, r = 0.4;
  const auto got = Drive(gs, 20.0, [&](double t) {
    CortexSample s = Hover(t);
    s.p_ned_m = v_ned * t;
    s.euler_rad = {0.0, 0.0, WrapPi(psi0 + r * t)};
    return s;
  });
  ASSERT_GT(got.size(), 150U);
  for (size_t i = 100; i < got.size(); ++i) {  // after 10 s the filter has settled
    const PoseMsg& m = std::get<PoseMsg>(got[i].packet.body);
    const double psi = m.euler_rad[2];
    // v_body = Rz(psi)^T v_ned, with a lag of the filter on the rotating frame: compare
    // to the NED velocity rotated back.
    const Eigen::Vector3d v_back(std::cos(psi) * m.v_frd_m_s[0] - std::sin(psi) * m.v_frd_m_s[1],
                                 std::sin(psi) * m.v_frd_m_s[0] + std::cos(psi) * m.v_frd_m_s[1],
                                 m.v_frd_m_s[2]);
    EXPECT_NEAR((v_back - v_ned).norm(), 0.0, 1e-6);
    EXPECT_NEAR(m.w_frd_rad_s[2], r, 1e-6);
    EXPECT_NEAR(m.w_frd_rad_s[0], 0.0, 1e-9);
  }
}

// In trigger mode the answer is the buffered sample nearest the trigger
// instant (vehicle clock, its offset applied) and carries the trigger's sequence.
TEST(GroundStationTest, TriggerModeAnswersWithTheNearestSample) {
  GroundStationParams p;
  p.mode = GroundStationMode::kTrigger;
  p.noise.position_std_m = 0.0;
  p.noise.heading_std_rad = 0.0;
  p.clock.offset_s = 0.25;
  p.vehicle_clock_offset_s = 100.0;  // vehicle clock = sim time + 100 s
  GroundStation gs(p);
  struct Trigger { double sent_s; double instant_s; uint32_t seq; };
  const std::vector<Trigger> triggers = {
      {3.010, 3.0012, 17},  // nearest 3.000 (1.2 ms) not 3.005 (3.8 ms)
      {3.010, 3.0038, 18},  // nearest 3.005
      {5.300, 5.1, 19},     // 0.2 s old: still buffered
      {7.000, 7.0, 20},     // sent at its instant
  };
  size_t next = 0;
  auto got = Drive(gs, 10.0, [](double t) {
    CortexSample s = Hover(t);
    s.p_ned_m = {t, 0, 0};  // position tells the sample's time
    return s;
  }, [&](double t) {
    while (next < triggers.size() && triggers[next].sent_s <= t + 1e-12) {
      Packet trig;
      trig.sequence = triggers[next].seq;
      trig.body = wire::gs::CameraTriggerMsg{
          std::llround((triggers[next].instant_s + 100.0) * 1e6), wire::gs::kUnknownTime};
      const std::vector<uint8_t> bytes = wire::gs::Encode(trig);
      gs.OnVehicleBytes(bytes.data(), bytes.size(), t);
      ++next;
    }
  });
  ASSERT_EQ(got.size(), 4U);
  EXPECT_EQ(gs.stats().triggers, 4U);
  // Triggers sent together may be answered in either order (their uplink delays differ).
  std::sort(got.begin(), got.end(), [](const Delivered& a, const Delivered& b) {
    return std::get<PoseMsg>(a.packet.body).trigger_seq < std::get<PoseMsg>(b.packet.body).trigger_seq;
  });
  const double expected_sample[] = {3.000, 3.005, 5.100, 7.000};
  for (size_t i = 0; i < got.size(); ++i) {
    const PoseMsg& m = std::get<PoseMsg>(got[i].packet.body);
    EXPECT_EQ(m.trigger_seq, triggers[i].seq);
    EXPECT_NEAR(m.p_ned_m[0], expected_sample[i], 1e-9);
    EXPECT_EQ(m.stamp_gs_us, std::llround((expected_sample[i] + 0.25) * 1e6));
    // Sent no earlier than the processing delay after the instant.
    EXPECT_GE(got[i].flight.send_s, triggers[i].instant_s + 0.1 - 1e-9);
  }
  // No pushed poses in trigger mode.
  EXPECT_EQ(gs.stats().poses_created, 4U);
}

TEST(GroundStationTest, TriggerOutsideTheBufferIsUnanswered) {
  GroundStationParams p;
  p.mode = GroundStationMode::kTrigger;
  GroundStation gs(p);
  for (int k = 0; k <= 1000; ++k) gs.OnCortexSample(Hover(k * kCortexPeriod));
  Packet trig;
  trig.sequence = 1;
  trig.body = wire::gs::CameraTriggerMsg{1'000'000, wire::gs::kUnknownTime};  // 1 s: gone
  std::vector<uint8_t> bytes = wire::gs::Encode(trig);
  gs.OnVehicleBytes(bytes.data(), bytes.size(), 5.0);
  EXPECT_EQ(gs.stats().triggers_unanswerable, 1U);
  // In push mode triggers are not answered either.
  GroundStation push;
  push.OnVehicleBytes(bytes.data(), bytes.size(), 0.0);
  EXPECT_EQ(push.stats().triggers_unanswerable, 1U);
}

// Time-sync exchanges through the emulator's service (default link delays,
// pushed poses sharing the link) let the vehicle recover a 250 ms offset within
// 5 ms after 300 exchanges, with its uncertainty reported.
TEST(GroundStationTest, TimeSyncServiceLetsTheVehicleRecoverTheOffset) {
  GroundStationParams p;
  p.clock.offset_s = 0.25;
  p.seed = 1;
  GroundStation gs(p);
  wire::gs::TimeSyncEstimator est;
  uint32_t seq = 0;
  int replies = 0;
  const long steps = std::lround(160.0 / kCortexPeriod);
  for (long k = 0; k <= steps && replies < 300; ++k) {
    const double t = k * kCortexPeriod;
    const int64_t t_us = std::llround(t * 1e6);  // vehicle clock = sim time
    gs.OnCortexSample(Hover(t));
    if (k % 100 == 0) {  // a request every 0.5 s
      Packet req;
      req.sequence = ++seq;
      req.body = wire::gs::TimeSyncRequestMsg{t_us};
      const std::vector<uint8_t> bytes = wire::gs::Encode(req);
      gs.OnVehicleBytes(bytes.data(), bytes.size(), t);
    }
    // Deliveries at their exact instants, as the lockstep runner makes them.
    std::vector<uint8_t> bytes;
    while (gs.NextEventTime() < (k + 1) * kCortexPeriod) {
      const double t_event = gs.NextEventTime();
      if (!gs.PopDue(t_event, &bytes)) continue;
      const Packet packet = DecodeOk(bytes);
      if (const auto* reply = std::get_if<wire::gs::TimeSyncReplyMsg>(&packet.body)) {
        EXPECT_TRUE(est.AddReply(*reply, std::llround(t_event * 1e6)));
        ++replies;
      }
    }
  }
  ASSERT_EQ(replies, 300);
  EXPECT_GE(gs.stats().time_sync_requests, 300U);
  const int64_t now_us = est.estimate().t_ref_vehicle_us;
  const double error = est.OffsetAt(now_us) - 0.25;
  EXPECT_LT(std::fabs(error), 0.005) << "error " << error;
  const double sigma = est.OffsetStdAt(now_us);
  EXPECT_GT(sigma, 0.0005);
  EXPECT_LT(sigma, 0.005);
  EXPECT_LT(std::fabs(error), 3.0 * sigma);
}

TEST(GroundStationTest, GarbageFromTheVehicleIsCountedAndIgnored) {
  GroundStation gs;
  std::mt19937_64 rng(3);
  std::vector<uint8_t> noise(100000);
  for (auto& b : noise) b = static_cast<uint8_t>(rng());
  gs.OnVehicleBytes(noise.data(), noise.size(), 0.0);
  Packet pose;
  pose.body = PoseMsg{};
  const std::vector<uint8_t> bytes = wire::gs::Encode(pose);  // wrong direction
  gs.OnVehicleBytes(bytes.data(), bytes.size(), 0.0);
  EXPECT_EQ(gs.stats().unexpected_packets, 1U);
  EXPECT_EQ(gs.stats().time_sync_requests, 0U);
  EXPECT_GT(gs.uplink_decoder_stats().skipped_bytes, 90000U);
  EXPECT_EQ(gs.NextEventTime(), std::numeric_limits<double>::infinity());
}

TEST(GroundStationTest, BadParametersNameTheField) {
  GroundStationParams p;
  p.link.uplink.std_s = -1.0;
  try {
    GroundStation gs(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("GroundStationParams.link.uplink.std_s"),
              std::string::npos);
  }
  p = GroundStationParams{};
  p.faults.keep_one_in_n = 0;
  EXPECT_THROW(GroundStation{p}, std::invalid_argument);
  p = GroundStationParams{};
  p.sampling.rate_hz = 0.0;
  EXPECT_THROW(GroundStation{p}, std::invalid_argument);
}

}  // namespace
}  // namespace hexsim::groundstation
