#include "bridge/wire/gs_stream.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>

#include "bridge/wire/check.h"
#include "bridge/wire/gs_signing.h"

namespace hexsim::wire::gs {
namespace {

Packet PoseAt(uint32_t seq, double n) {
  Packet p;
  p.sequence = seq;
  PoseMsg m;
  m.stamp_gs_us = 1000 * seq;
  m.p_ned_m = {n, -0.5, -1.0};
  m.euler_rad = {0.01, -0.02, 1.0};
  p.body = m;
  return p;
}

Packet RandomValidPacket(std::mt19937_64& rng, uint32_t seq) {
  std::uniform_real_distribution<double> u(-1, 1);
  Packet p;
  p.sequence = seq;
  switch (rng() % 4) {
    case 0: {
      PoseMsg m;
      m.stamp_gs_us = static_cast<int64_t>(rng() >> 20);
      m.trigger_seq = static_cast<uint32_t>(rng() % 3);
      m.p_ned_m = {10 * u(rng), 10 * u(rng), 10 * u(rng)};
      m.euler_rad = {3 * u(rng), 1.5 * u(rng), 3 * u(rng)};
      m.v_frd_m_s = {u(rng), u(rng), u(rng)};
      m.w_frd_rad_s = {u(rng), u(rng), u(rng)};
      p.body = m;
      break;
    }
    case 1: p.body = CameraTriggerMsg{static_cast<int64_t>(rng() >> 8), kUnknownTime}; break;
    case 2: p.body = TimeSyncRequestMsg{static_cast<int64_t>(rng() >> 8)}; break;
    default: {
      const int64_t t2 = static_cast<int64_t>(rng() >> 8);
      p.body = TimeSyncReplyMsg{static_cast<int64_t>(rng() >> 8), t2, t2 + 500};
    }
  }
  return p;
}

std::vector<uint8_t> Bytes(const std::vector<Packet>& packets) {
  std::vector<uint8_t> out;
  for (const Packet& p : packets) AppendEncoded(p, &out);
  return out;
}

TEST(GsStreamTest, EverySplitPointDecodesTheSamePackets) {
  const std::vector<Packet> sent = {PoseAt(1, 0.5), PoseAt(2, 0.6), PoseAt(3, 0.7)};
  const std::vector<uint8_t> bytes = Bytes(sent);
  for (size_t split = 0; split <= bytes.size(); ++split) {
    PacketDecoder decoder;
    std::vector<Packet> got;
    decoder.Feed(bytes.data(), split, &got);
    decoder.Feed(bytes.data() + split, bytes.size() - split, &got);
    ASSERT_EQ(got.size(), 3U) << "split " << split;
    EXPECT_EQ(Bytes(got), bytes);
    EXPECT_EQ(decoder.stats().total_rejected(), 0U);
    EXPECT_EQ(decoder.pending_bytes(), 0U);
  }
}

TEST(GsStreamTest, ByteByByteFeedingWorks) {
  const std::vector<uint8_t> bytes = Bytes({PoseAt(1, 0.5), PoseAt(2, 0.6)});
  PacketDecoder decoder;
  std::vector<Packet> got;
  for (uint8_t b : bytes) decoder.Feed(&b, 1, &got);
  EXPECT_EQ(got.size(), 2U);
}

// GIVEN a packet cut short on the stream WHEN the next packet follows THEN the cut
// one is counted as truncated and the next is recovered.
TEST(GsStreamTest, TruncatedPacketIsCountedAndTheStreamResyncs) {
  std::vector<uint8_t> bytes = Encode(PoseAt(1, 0.5));
  bytes.resize(70);
  const std::vector<uint8_t> next = Bytes({PoseAt(2, 0.6), PoseAt(3, 0.7)});
  bytes.insert(bytes.end(), next.begin(), next.end());
  PacketDecoder decoder;
  std::vector<Packet> got;
  decoder.Feed(bytes.data(), bytes.size(), &got);
  ASSERT_EQ(got.size(), 2U);
  EXPECT_EQ(got[0].sequence, 2U);
  EXPECT_EQ(decoder.stats().count(DecodeStatus::kTruncated), 1U);
  EXPECT_EQ(decoder.stats().count(DecodeStatus::kBadCrc), 0U);
}

TEST(GsStreamTest, EndOfStreamCountsThePartialPacket) {
  const std::vector<uint8_t> bytes = Encode(PoseAt(1, 0.5));
  PacketDecoder decoder;
  std::vector<Packet> got;
  decoder.Feed(bytes.data(), 40, &got);
  EXPECT_EQ(decoder.pending_bytes(), 40U);
  decoder.EndOfStream();
  EXPECT_EQ(decoder.pending_bytes(), 0U);
  EXPECT_EQ(decoder.stats().count(DecodeStatus::kTruncated), 1U);
  decoder.Feed(bytes.data(), bytes.size(), &got);
  EXPECT_EQ(got.size(), 1U);
}

TEST(GsStreamTest, ValuesThatFailTheLimitsAreCountedByReason) {
  Packet nan_pose = PoseAt(1, std::numeric_limits<double>::quiet_NaN());
  Packet far_pose = PoseAt(2, 2000.0);
  const std::vector<uint8_t> bytes = Bytes({nan_pose, far_pose, PoseAt(3, 1.0)});
  PacketDecoder decoder;
  std::vector<Packet> got;
  decoder.Feed(bytes.data(), bytes.size(), &got);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].sequence, 3U);
  EXPECT_EQ(decoder.stats().count(DecodeStatus::kNonFinite), 1U);
  EXPECT_EQ(decoder.stats().count(DecodeStatus::kOutOfRange), 1U);
}

TEST(GsStreamTest, DatagramsAreDecodedOneEach) {
  PacketDecoder decoder;
  std::vector<Packet> got;
  std::vector<uint8_t> d = Encode(PoseAt(1, 0.5));
  EXPECT_TRUE(decoder.FeedDatagram(d.data(), d.size(), &got));
  d.push_back(0xAA);  // trailing garbage is skipped, packet kept
  EXPECT_TRUE(decoder.FeedDatagram(d.data(), d.size(), &got));
  EXPECT_EQ(decoder.stats().skipped_bytes, 1U);
  d[20] ^= 0x40;
  EXPECT_FALSE(decoder.FeedDatagram(d.data(), d.size(), &got));
  EXPECT_FALSE(decoder.FeedDatagram(d.data(), 30, &got));
  EXPECT_EQ(got.size(), 2U);
  EXPECT_EQ(decoder.stats().count(DecodeStatus::kBadCrc), 1U);
  EXPECT_EQ(decoder.stats().count(DecodeStatus::kTruncated), 1U);
}

// GIVEN a long stream of valid packets mixed with random garbage, mutated copies,
// truncated copies and CRC-valid packets carrying bad values, fed in random chunks,
// THEN exactly the intact valid packets come out, in order, and nothing else.
TEST(GsStreamTest, FuzzedStreamYieldsExactlyTheIntactPackets) {
  std::mt19937_64 rng(20110601);
  std::vector<uint8_t> stream;
  std::vector<uint8_t> expected;
  std::map<uint32_t, std::vector<uint8_t>> originals;
  size_t expected_count = 0;
  uint32_t seq = 1;
  for (int i = 0; i < 20000; ++i) {
    const Packet p = RandomValidPacket(rng, seq++);
    std::vector<uint8_t> b = Encode(p);
    originals[p.sequence] = b;
    switch (rng() % 6) {
      case 0:
      case 1:  // intact
        expected.insert(expected.end(), b.begin(), b.end());
        ++expected_count;
        break;
      case 2: {  // 1..4 bytes changed
        const int flips = 1 + static_cast<int>(rng() % 4);
        for (int f = 0; f < flips; ++f) b[rng() % b.size()] ^= static_cast<uint8_t>(1 + rng() % 255);
        break;
      }
      case 3:  // cut short into the payload (a cut inside the CRC can be completed by
               // chance by the next byte, which rebuilds the intact packet)
        b.resize(rng() % (b.size() - kCrcSize));
        break;
      case 4: {  // random garbage, sometimes containing the magic
        b.resize(rng() % 300);
        for (auto& x : b) x = static_cast<uint8_t>(rng());
        if (b.size() > 2 && rng() % 2) {
          b[0] = kMagic0;
          b[1] = kMagic1;
        }
        break;
      }
      default: {  // valid CRC, invalid values
        Packet bad = PoseAt(seq, std::numeric_limits<double>::infinity());
        if (rng() % 2) bad = PoseAt(seq, 1e6);
        b = Encode(bad);
      }
    }
    stream.insert(stream.end(), b.begin(), b.end());
  }
  PacketDecoder decoder;
  std::vector<Packet> got;
  size_t pos = 0;
  while (pos < stream.size()) {
    const size_t chunk = std::min<size_t>(stream.size() - pos, 1 + rng() % 700);
    decoder.Feed(stream.data() + pos, chunk, &got);
    pos += chunk;
  }
  decoder.EndOfStream();
  EXPECT_EQ(got.size(), expected_count);
  EXPECT_TRUE(Bytes(got) == expected);
  // Whatever happens, an accepted packet is byte-identical to a valid one sent.
  for (const Packet& p : got) {
    ASSERT_EQ(originals.count(p.sequence), 1U);
    EXPECT_TRUE(Encode(p) == originals[p.sequence]);
  }
  EXPECT_EQ(decoder.stats().accepted, expected_count);
  EXPECT_GT(decoder.stats().count(DecodeStatus::kBadCrc), 1000U);
  EXPECT_GT(decoder.stats().count(DecodeStatus::kTruncated), 1000U);
  EXPECT_GT(decoder.stats().count(DecodeStatus::kNonFinite), 500U);
  EXPECT_GT(decoder.stats().count(DecodeStatus::kOutOfRange), 500U);
  EXPECT_GT(decoder.stats().skipped_bytes, 100000U);
}

TEST(GsStreamTest, RandomBytesYieldNothing) {
  std::mt19937_64 rng(7);
  std::vector<uint8_t> noise(4 << 20);
  for (auto& x : noise) x = static_cast<uint8_t>(rng());
  // Plant magic + plausible headers so the CRC path is exercised too.
  for (size_t i = 0; i + 12 < noise.size(); i += 997) {
    noise[i] = kMagic0;
    noise[i + 1] = kMagic1;
    noise[i + 2] = kVersion;
    noise[i + 3] = 1;
    noise[i + 8] = 112;
    noise[i + 9] = 0;
    noise[i + 10] = 0;
    noise[i + 11] = 0;
  }
  PacketDecoder decoder;
  std::vector<Packet> got;
  decoder.Feed(noise.data(), noise.size(), &got);
  EXPECT_TRUE(got.empty());
  EXPECT_GT(decoder.stats().count(DecodeStatus::kBadCrc) +
                decoder.stats().count(DecodeStatus::kTruncated),
            4000U);
  // Every datagram made of noise is rejected as well.
  for (size_t i = 0; i + 128 < noise.size(); i += 4099) {
    EXPECT_FALSE(decoder.FeedDatagram(noise.data() + i, 1 + (i % 200), &got));
  }
  EXPECT_TRUE(got.empty());
}

// GIVEN a keyed decoder WHEN a stream mixes valid signed poses with unsigned ones,
// poses signed with another key, a replay and a pose with one bit flipped after its
// CRC THEN exactly the valid poses come out, every other one is counted by its reason,
// and the stream stays in sync at every split point.
TEST(GsStreamTest, AKeyedDecoderDeliversOnlyValidSignedPackets) {
  SigningKey key, other;
  key.fill(1);
  other.fill(2);
  Signer signer(key, 1), stranger(other, 1);
  std::vector<uint8_t> stream;
  const auto put = [&](std::vector<uint8_t> bytes) { stream.insert(stream.end(), bytes.begin(), bytes.end()); };
  const auto signed_pose = [&](uint32_t seq, Signer* s) {
    std::vector<uint8_t> b = Encode(PoseAt(seq, 0.1 * seq));
    s->Sign(&b, 1'000'000 + 1000 * seq);
    return b;
  };
  const std::vector<uint8_t> first = signed_pose(1, &signer);
  put(first);
  put(Encode(PoseAt(2, 3.0)));         // unsigned
  put(signed_pose(3, &stranger));      // wrong key
  put(first);                          // replay
  std::vector<uint8_t> flipped = signed_pose(4, &signer);
  flipped.back() ^= 0x01;              // MAC
  put(flipped);
  put(signed_pose(5, &signer));
  for (size_t split = 1; split < stream.size(); split += 37) {
    PacketDecoder decoder;
    decoder.RequireSignatures(key);
    std::vector<Packet> out;
    decoder.Feed(stream.data(), split, &out);
    decoder.Feed(stream.data() + split, stream.size() - split, &out);
    ASSERT_EQ(out.size(), 2u) << "split " << split;
    EXPECT_EQ(out[0].sequence, 1u);
    EXPECT_EQ(out[1].sequence, 5u);
    const DecoderStats& st = decoder.stats();
    EXPECT_EQ(st.count(DecodeStatus::kUnsigned), 1u);
    EXPECT_EQ(st.count(DecodeStatus::kBadMac), 2u);
    EXPECT_EQ(st.count(DecodeStatus::kReplayed), 1u);
    EXPECT_EQ(st.total_rejected(), 4u);
    EXPECT_EQ(st.skipped_bytes, 0u);
  }
}

// GIVEN a keyed decoder with a burst of 10 and 100 packets per second WHEN 50 valid
// packets arrive at one instant THEN 10 are checked and delivered and 40 dropped as
// rate limited; 0.1 s later 10 more are allowed.
TEST(GsStreamTest, PacketsBeyondTheRateCapAreDroppedUnchecked) {
  SigningKey key;
  key.fill(1);
  Signer signer(key, 1);
  LinkGuardParams guard;
  guard.max_packets_per_s = 100;
  guard.max_packets_burst = 10;
  PacketDecoder decoder;
  decoder.RequireSignatures(key, guard);
  std::vector<uint8_t> stream;
  for (uint32_t seq = 1; seq <= 60; ++seq) {
    std::vector<uint8_t> b = Encode(PoseAt(seq, 0.0));
    signer.Sign(&b, 1000 * seq);
    stream.insert(stream.end(), b.begin(), b.end());
  }
  const size_t half = stream.size() * 50 / 60;
  std::vector<Packet> out;
  decoder.SetTime(1.0);
  decoder.Feed(stream.data(), half, &out);
  EXPECT_EQ(out.size(), 10u);
  EXPECT_EQ(decoder.stats().count(DecodeStatus::kRateLimited), 40u);
  decoder.SetTime(1.1);
  decoder.Feed(stream.data() + half, stream.size() - half, &out);
  EXPECT_EQ(out.size(), 20u);
  EXPECT_EQ(decoder.stats().count(DecodeStatus::kRateLimited), 40u);
  LinkGuardParams bad;
  bad.max_packets_per_s = 0;
  EXPECT_THROW(decoder.RequireSignatures(key, bad), InputError);
}

}  // namespace
}  // namespace hexsim::wire::gs
