#include "bridge/wire/gs_packet.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <set>
#include <string>

#include "bridge/wire/constants.h"

namespace hexsim::wire::gs {
namespace {

PoseMsg RandomPose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> pos(-10, 10), ang(-kPi, kPi), half(-kPi / 2, kPi / 2),
      vel(-5, 5);
  PoseMsg m;
  m.stamp_gs_us = std::uniform_int_distribution<int64_t>(-1'000'000'000, 1'000'000'000'000)(rng);
  m.trigger_seq = static_cast<uint32_t>(rng());
  m.p_ned_m = {pos(rng), pos(rng), pos(rng)};
  m.euler_rad = {ang(rng), half(rng), ang(rng)};
  m.v_frd_m_s = {vel(rng), vel(rng), vel(rng)};
  m.w_frd_rad_s = {vel(rng), vel(rng), vel(rng)};
  return m;
}

Packet RandomPacket(std::mt19937_64& rng) {
  Packet p;
  p.sequence = static_cast<uint32_t>(rng());
  const auto i64 = [&] { return static_cast<int64_t>(rng() >> 8); };  // within max_abs_time_us
  switch (rng() % 4) {
    case 0: p.body = RandomPose(rng); break;
    case 1: p.body = CameraTriggerMsg{i64(), i64()}; break;
    case 2: p.body = TimeSyncRequestMsg{i64()}; break;
    default: {
      const int64_t t2 = i64();
      p.body = TimeSyncReplyMsg{i64(), t2, t2 + static_cast<int64_t>(rng() % 1000)};
    }
  }
  return p;
}

bool SamePacket(const Packet& a, const Packet& b) { return Encode(a) == Encode(b); }

TEST(GsPacketTest, Crc32CheckValue) {
  const char* text = "123456789";
  EXPECT_EQ(Crc32(reinterpret_cast<const uint8_t*>(text), 9), 0xCBF43926U);
}

TEST(GsPacketTest, SizesMatchTheDocumentedLayout) {
  EXPECT_EQ(PacketSize(PacketType::kPose), 128U);
  EXPECT_EQ(PacketSize(PacketType::kCameraTrigger), 32U);
  EXPECT_EQ(PacketSize(PacketType::kTimeSyncRequest), 24U);
  EXPECT_EQ(PacketSize(PacketType::kTimeSyncReply), 40U);
  EXPECT_EQ(kMaxPacketSize, 128U);
}

TEST(GsPacketDeathTest, EncodeIntoTooSmallABufferAbortsInEveryBuild) {
  // GIVEN a pose packet and a buffer one byte short of its size
  Packet p;
  p.body = PoseMsg{};
  std::vector<uint8_t> out(PacketSize(PacketType::kPose) - 1);
  // THEN encoding aborts instead of writing past the buffer
  EXPECT_DEATH(Encode(p, out.data(), out.size()), "check failed: .*output buffer too small");
  // AND the exact size is enough
  out.resize(PacketSize(PacketType::kPose));
  EXPECT_EQ(Encode(p, out.data(), out.size()), out.size());
}

// GIVEN a pose with distinctive values WHEN encoded THEN each field sits at its
// documented offset in little-endian order.
TEST(GsPacketTest, PoseBytesAreAtTheDocumentedOffsets) {
  Packet p;
  p.sequence = 0x04030201;
  PoseMsg m;
  m.stamp_gs_us = 0x1122334455667788LL;
  m.trigger_seq = 0xA1B2C3D4;
  m.p_ned_m = {1.0, -2.0, 0.5};
  m.euler_rad = {0.1, -0.2, 3.0};
  m.v_frd_m_s = {0.25, 0.0, -1.0};
  m.w_frd_rad_s = {0.01, 0.02, -0.03};
  p.body = m;
  const std::vector<uint8_t> b = Encode(p);
  ASSERT_EQ(b.size(), 128U);
  EXPECT_EQ(b[0], 'H');
  EXPECT_EQ(b[1], 'G');
  EXPECT_EQ(b[2], 2);
  EXPECT_EQ(b[3], 1);
  EXPECT_EQ(b[4], 0x01);
  EXPECT_EQ(b[7], 0x04);
  EXPECT_EQ(b[8], 112);
  EXPECT_EQ(b[9], 0);
  EXPECT_EQ(b[10], 0);
  EXPECT_EQ(b[11], 0);
  EXPECT_EQ(b[12], 0x88);  // stamp, least significant byte first
  EXPECT_EQ(b[19], 0x11);
  EXPECT_EQ(b[20], 0xD4);  // trigger_seq
  EXPECT_EQ(b[23], 0xA1);
  double d = 0;
  uint64_t bits = 0;
  for (int i = 7; i >= 0; --i) bits = (bits << 8) | b[12 + 16 + 8 * 1 + i];  // e
  std::memcpy(&d, &bits, 8);
  EXPECT_EQ(d, -2.0);
  bits = 0;
  for (int i = 7; i >= 0; --i) bits = (bits << 8) | b[12 + 40 + 16 + i];  // psi
  std::memcpy(&d, &bits, 8);
  EXPECT_EQ(d, 3.0);
  const uint32_t crc = Crc32(b.data(), 124);
  EXPECT_EQ(b[124], crc & 0xFF);
  EXPECT_EQ(b[127], crc >> 24);
}

TEST(GsPacketTest, RoundTripOfEveryTypeOverRandomValues) {
  std::mt19937_64 rng(42);
  int per_type[4] = {0, 0, 0, 0};
  for (int i = 0; i < 5000; ++i) {
    const Packet p = RandomPacket(rng);
    ++per_type[static_cast<int>(p.type()) - 1];
    const std::vector<uint8_t> bytes = Encode(p);
    ASSERT_EQ(bytes.size(), PacketSize(p.type()));
    Packet q;
    size_t consumed = 0;
    ASSERT_EQ(Decode(bytes.data(), bytes.size(), {}, &q, &consumed), DecodeStatus::kOk);
    EXPECT_EQ(consumed, bytes.size());
    EXPECT_EQ(q.sequence, p.sequence);
    EXPECT_EQ(q.type(), p.type());
    EXPECT_TRUE(SamePacket(p, q));
  }
  for (int n : per_type) EXPECT_GT(n, 1000);
}

TEST(GsPacketTest, EachHeaderFaultGetsItsStatus) {
  Packet p;
  p.sequence = 7;
  p.body = TimeSyncRequestMsg{123};
  const std::vector<uint8_t> good = Encode(p);
  Packet q;
  size_t consumed = 0;
  auto status_with = [&](size_t index, uint8_t value) {
    std::vector<uint8_t> b = good;
    b[index] = value;
    return Decode(b.data(), b.size(), {}, &q, &consumed);
  };
  EXPECT_EQ(status_with(0, 'X'), DecodeStatus::kBadMagic);
  EXPECT_EQ(status_with(1, 'X'), DecodeStatus::kBadMagic);
  EXPECT_EQ(status_with(2, 1), DecodeStatus::kBadVersion);  // version 1: no flags, no signature
  EXPECT_EQ(status_with(3, 9), DecodeStatus::kBadType);
  EXPECT_EQ(status_with(3, 0), DecodeStatus::kBadType);
  EXPECT_EQ(status_with(8, 9), DecodeStatus::kBadLength);
  EXPECT_EQ(status_with(10, 2), DecodeStatus::kBadLength);  // unknown flag
  EXPECT_EQ(status_with(11, 1), DecodeStatus::kBadLength);  // reserved byte
  // The signed flag makes the header claim a signature block that is not there.
  EXPECT_EQ(status_with(10, kFlagSigned), DecodeStatus::kTruncated);
  EXPECT_EQ(status_with(13, good[13] ^ 0x10), DecodeStatus::kBadCrc);
  EXPECT_EQ(status_with(good.size() - 1, good.back() ^ 1), DecodeStatus::kBadCrc);
  EXPECT_EQ(Decode(good.data(), good.size() - 1, {}, &q, &consumed), DecodeStatus::kTruncated);
  EXPECT_EQ(Decode(good.data(), 5, {}, &q, &consumed), DecodeStatus::kTruncated);
  EXPECT_EQ(Decode(good.data(), 0, {}, &q, &consumed), DecodeStatus::kTruncated);
}

// Values are checked after the CRC: a sender writing NaN or nonsense is rejected.
TEST(GsPacketTest, NonFiniteAndOutOfRangePosesAreRejected) {
  Packet q;
  size_t consumed = 0;
  auto status_of = [&](const PoseMsg& m) {
    Packet p;
    p.body = m;
    const std::vector<uint8_t> b = Encode(p);
    return Decode(b.data(), b.size(), {}, &q, &consumed);
  };
  PoseMsg ok;
  ok.euler_rad = {0.1, 0.2, -kPi};
  EXPECT_EQ(status_of(ok), DecodeStatus::kOk);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (int field = 0; field < 12; ++field) {
    for (double bad : {nan, inf, -inf}) {
      PoseMsg m = ok;
      std::array<double, 3>* groups[4] = {&m.p_ned_m, &m.euler_rad, &m.v_frd_m_s, &m.w_frd_rad_s};
      (*groups[field / 3])[field % 3] = bad;
      EXPECT_EQ(status_of(m), DecodeStatus::kNonFinite) << "field " << field;
    }
  }
  PoseMsg m = ok;
  m.p_ned_m[2] = -1000.5;
  EXPECT_EQ(status_of(m), DecodeStatus::kOutOfRange);
  m = ok;
  m.euler_rad[1] = 1.6;  // theta beyond pi/2
  EXPECT_EQ(status_of(m), DecodeStatus::kOutOfRange);
  m = ok;
  m.euler_rad[2] = 3.2;
  EXPECT_EQ(status_of(m), DecodeStatus::kOutOfRange);
  m = ok;
  m.v_frd_m_s[0] = 150;
  EXPECT_EQ(status_of(m), DecodeStatus::kOutOfRange);
  m = ok;
  m.w_frd_rad_s[2] = -101;
  EXPECT_EQ(status_of(m), DecodeStatus::kOutOfRange);

  Packet reply;
  reply.body = TimeSyncReplyMsg{1, 100, 99};  // t3 before t2
  const std::vector<uint8_t> b = Encode(reply);
  EXPECT_EQ(Decode(b.data(), b.size(), {}, &q, &consumed), DecodeStatus::kOutOfRange);
}

// Time fields from the network are range-checked before any arithmetic: the extremes
// of int64 are rejected as out of range (t3 >= t2 alone would let them through).
TEST(GsPacketTest, TimeFieldsBeyondTheLimitAreOutOfRange) {
  Packet q;
  size_t consumed = 0;
  const auto status_of = [&](const Packet& p) {
    const std::vector<uint8_t> b = Encode(p);
    return Decode(b.data(), b.size(), {}, &q, &consumed);
  };
  constexpr int64_t kMin = std::numeric_limits<int64_t>::min();
  constexpr int64_t kMax = std::numeric_limits<int64_t>::max();
  const int64_t limit = PacketLimits{}.max_abs_time_us;
  EXPECT_EQ(status_of({1, TimeSyncReplyMsg{0, kMin, kMax}}), DecodeStatus::kOutOfRange);
  EXPECT_EQ(status_of({1, TimeSyncReplyMsg{kMin, 0, 1}}), DecodeStatus::kOutOfRange);
  EXPECT_EQ(status_of({1, TimeSyncReplyMsg{0, -limit, limit}}), DecodeStatus::kOk);
  EXPECT_EQ(status_of({1, TimeSyncReplyMsg{0, 0, limit + 1}}), DecodeStatus::kOutOfRange);
  EXPECT_EQ(status_of({1, TimeSyncRequestMsg{kMax}}), DecodeStatus::kOutOfRange);
  EXPECT_EQ(status_of({1, CameraTriggerMsg{0, kUnknownTime}}), DecodeStatus::kOk);
  EXPECT_EQ(status_of({1, CameraTriggerMsg{0, kMin + 1}}), DecodeStatus::kOutOfRange);
  EXPECT_EQ(status_of({1, CameraTriggerMsg{kMin, 0}}), DecodeStatus::kOutOfRange);
  PoseMsg pose;
  pose.stamp_gs_us = kMin;
  EXPECT_EQ(status_of({1, pose}), DecodeStatus::kOutOfRange);
}

TEST(GsPacketTest, StatusNamesAreDistinct) {
  EXPECT_STREQ(ToString(DecodeStatus::kBadCrc), "bad_crc");
  EXPECT_STREQ(ToString(DecodeStatus::kNonFinite), "non_finite");
  EXPECT_STRNE(ToString(DecodeStatus::kTruncated), ToString(DecodeStatus::kOutOfRange));
  std::set<std::string> names;
  for (size_t i = 0; i < static_cast<size_t>(DecodeStatus::kCount); ++i) {
    names.insert(ToString(static_cast<DecodeStatus>(i)));
  }
  EXPECT_EQ(names.size(), static_cast<size_t>(DecodeStatus::kCount));
  EXPECT_EQ(names.count("unknown"), 0U);
}

}  // namespace
}  // namespace hexsim::wire::gs
