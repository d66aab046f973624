#include "bridge/wire/mk_frame.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace hexsim::wire::mk {
namespace {

std::vector<uint8_t> Bytes(const std::string& s) { return std::vector<uint8_t>(s.begin(), s.end()); }

// Feeds `bytes` to `decoder` in one chunk and returns the accepted frames.
std::vector<Frame> DecodeAll(FrameDecoder& decoder, const std::vector<uint8_t>& bytes) {
  std::vector<Frame> frames;
  decoder.Feed(bytes.data(), bytes.size(), [&](const Frame& f) { frames.push_back(f); });
  return frames;
}

std::vector<uint8_t> PayloadOf(const Frame& f) {
  return std::vector<uint8_t>(f.payload.begin(), f.payload.begin() + f.payload_size);
}

// The five known-good frames of DESIGN.md ("Wire protocol facts").
struct KnownFrame {
  const char* wire;
  char command;
  std::vector<uint8_t> payload;  // data bytes before padding
};

const std::vector<KnownFrame>& KnownFrames() {
  static const std::vector<KnownFrame> frames = {
      {"#bv@x\r", 'v', {}},
      {"#bd?]==D|\r", 'd', {10}},
      {"#bB=M==DH\r", 'B', {1}},
      {"#bT@V\r", 'T', {}},
      // ExternControl Nick=5 Roll=-7 Gas=100 Frame=1 Config=1; "\\" is one 0x5C byte.
      {"#bb====>\\a=V====MA=Qe\r", 'b', {0, 0, 0, 5, 0xF9, 0, 100, 0, 0, 1, 1}},
  };
  return frames;
}

TEST(MkFrameTest, KnownGoodFramesEncodeExactly) {
  for (const KnownFrame& k : KnownFrames()) {
    const EncodedFrame f = EncodeFrame(kFcAddress, k.command, k.payload.data(), k.payload.size());
    EXPECT_EQ(f.str(), std::string(k.wire)) << "command " << k.command;
    EXPECT_EQ(f.size, EncodedFrameSize(k.payload.size()));
  }
  // The ExternControl example really contains a backslash.
  EXPECT_EQ(std::string(KnownFrames()[4].wire).find('\\'), 8u);
}

TEST(MkFrameTest, KnownGoodFramesDecodeExactly) {
  for (const KnownFrame& k : KnownFrames()) {
    FrameDecoder decoder;
    const std::vector<Frame> frames = DecodeAll(decoder, Bytes(k.wire));
    ASSERT_EQ(frames.size(), 1u) << k.wire;
    EXPECT_EQ(frames[0].address, kFcAddress);
    EXPECT_EQ(frames[0].command, k.command);
    EXPECT_EQ(frames[0].wire_size, std::string(k.wire).size());
    std::vector<uint8_t> padded = k.payload;
    while (padded.size() % 3 != 0) padded.push_back(0);
    EXPECT_EQ(PayloadOf(frames[0]), padded);
    EXPECT_EQ(decoder.stats().rejected(), 0u);
    EXPECT_EQ(decoder.stats().skipped_bytes, 0u);
  }
}

TEST(MkFrameTest, ChecksumIsSumMod4096) {
  const std::vector<uint8_t> b = Bytes("#bv");
  EXPECT_EQ(FrameChecksum(b.data(), b.size()), ('#' + 'b' + 'v') % 4096);
  std::vector<uint8_t> big(100, 0xFF);
  EXPECT_EQ(FrameChecksum(big.data(), big.size()), (100 * 255) % 4096);
}

TEST(MkFrameTest, EncodeIntoCallerBufferMatchesByValue) {
  std::vector<uint8_t> payload(66);
  for (size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<uint8_t>(i * 37);
  uint8_t buf[kMaxFrameBytes];
  const size_t n = EncodeFrame(kFcAddress, 'D', payload.data(), payload.size(), buf, sizeof buf);
  EXPECT_EQ(n, 94u);  // a D frame is always 94 bytes
  const EncodedFrame f = EncodeFrame(kFcAddress, 'D', payload.data(), payload.size());
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(buf), n), f.str());
}

TEST(MkFrameTest, LargestFrameIs170BytesAndDecodes) {
  std::vector<uint8_t> payload(kMaxPayloadBytes, 0xA5);
  const EncodedFrame f = EncodeFrame(3, 'X', payload.data(), payload.size());
  EXPECT_EQ(f.size, kMaxFrameBytes);
  FrameDecoder decoder;
  const std::vector<Frame> frames = DecodeAll(decoder, Bytes(f.str()));
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].address, 3);
  EXPECT_EQ(PayloadOf(frames[0]), payload);
}

TEST(MkFrameTest, EncodeWithTooLargePayloadAborts) {
  std::vector<uint8_t> payload(kMaxPayloadBytes + 1, 0);
  EXPECT_DEATH(EncodeFrame(kFcAddress, 'D', payload.data(), payload.size()),
               "check failed: .*payload fits in a 170-byte frame");
  EXPECT_DEATH(EncodeFrame(kFcAddress, '#', nullptr, 0), "check failed: .*frame command is a letter");
  uint8_t small[5];
  EXPECT_DEATH(EncodeFrame(kFcAddress, 'v', nullptr, 0, small, sizeof small),
               "check failed: .*output buffer too small");
}

TEST(MkFrameTest, EveryByteSplitStillDecodes) {
  const std::string wire = KnownFrames()[4].wire;
  for (size_t split = 0; split <= wire.size(); ++split) {
    FrameDecoder decoder;
    std::vector<Frame> frames;
    const auto* p = reinterpret_cast<const uint8_t*>(wire.data());
    decoder.Feed(p, split, [&](const Frame& f) { frames.push_back(f); });
    decoder.Feed(p + split, wire.size() - split, [&](const Frame& f) { frames.push_back(f); });
    ASSERT_EQ(frames.size(), 1u) << "split at " << split;
    EXPECT_EQ(frames[0].command, 'b');
  }
}

TEST(MkFrameTest, GluedFramesAndGarbageBetween) {
  std::string stream = "xx\n";
  for (const KnownFrame& k : KnownFrames()) stream += std::string(k.wire) + "\x01\xff noise ";
  FrameDecoder decoder;
  const std::vector<Frame> frames = DecodeAll(decoder, Bytes(stream));
  ASSERT_EQ(frames.size(), KnownFrames().size());
  for (size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(frames[i].command, KnownFrames()[i].command);
  EXPECT_EQ(decoder.stats().frames_ok, KnownFrames().size());
  EXPECT_EQ(decoder.stats().rejected(), 0u);
  EXPECT_EQ(decoder.stats().skipped_bytes, 3u + KnownFrames().size() * 9u);
}

TEST(MkFrameTest, PushStopsAfterEachFrame) {
  const std::string two = std::string(KnownFrames()[0].wire) + KnownFrames()[2].wire;
  const std::vector<uint8_t> b = Bytes(two);
  FrameDecoder decoder;
  const size_t used = decoder.Push(b.data(), b.size());
  EXPECT_EQ(used, 6u);
  ASSERT_TRUE(decoder.has_frame());
  EXPECT_EQ(decoder.frame().command, 'v');
  const size_t rest = decoder.Push(b.data() + used, b.size() - used);
  EXPECT_EQ(rest, b.size() - used);
  ASSERT_TRUE(decoder.has_frame());
  EXPECT_EQ(decoder.frame().command, 'B');
  EXPECT_EQ(decoder.Push(nullptr, 0), 0u);
  EXPECT_FALSE(decoder.has_frame());
}

TEST(MkFrameTest, BadCrcIsCountedAndDropped) {
  std::string wire = KnownFrames()[1].wire;  // #bd?]==D|\r
  wire[4] = '^';                              // one payload char changed
  FrameDecoder decoder;
  EXPECT_TRUE(DecodeAll(decoder, Bytes(wire)).empty());
  EXPECT_EQ(decoder.stats().bad_crc, 1u);
  EXPECT_EQ(decoder.stats().rejected(), 1u);
}

TEST(MkFrameTest, BadCharIsCountedAndDecoderResyncs) {
  // A control byte inside a frame, an invalid address and an invalid command.
  const std::string stream = std::string("#bd?]\x01=D|\r") + "#{v@x\r" + "#b1@x\r" + KnownFrames()[0].wire;
  FrameDecoder decoder;
  const std::vector<Frame> frames = DecodeAll(decoder, Bytes(stream));
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].command, 'v');
  EXPECT_EQ(decoder.stats().bad_char, 3u);
  EXPECT_EQ(decoder.stats().rejected(), 3u);
}

TEST(MkFrameTest, TruncatedFramesAreCounted) {
  // Cut by a new '#', '\r' before the CRC, and a payload that is not whole groups.
  const std::string stream = std::string("#bd?]=") + "#b\r" + "#bd?]=D|\r" + KnownFrames()[3].wire;
  FrameDecoder decoder;
  const std::vector<Frame> frames = DecodeAll(decoder, Bytes(stream));
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].command, 'T');
  EXPECT_EQ(decoder.stats().truncated, 3u);
  EXPECT_EQ(decoder.stats().rejected(), 3u);
}

TEST(MkFrameTest, OverlongFrameIsCountedAndDecoderResyncs) {
  std::string stream = "#bD" + std::string(300, '=') + "\r";
  stream += KnownFrames()[2].wire;
  FrameDecoder decoder;
  const std::vector<Frame> frames = DecodeAll(decoder, Bytes(stream));
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].command, 'B');
  EXPECT_EQ(decoder.stats().overlong, 1u);
  EXPECT_EQ(decoder.stats().rejected(), 1u);
}

TEST(MkFrameTest, AddressFilterDropsOtherBoards) {
  const EncodedFrame to_nc = EncodeFrame(kNcAddress, 'v', nullptr, 0);
  const std::string stream = to_nc.str() + KnownFrames()[0].wire;
  FrameDecoder decoder(FrameDecoderParams{kFcAddress});
  const std::vector<Frame> frames = DecodeAll(decoder, Bytes(stream));
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].address, kFcAddress);
  EXPECT_EQ(decoder.stats().other_address, 1u);
  EXPECT_EQ(decoder.stats().rejected(), 0u);

  FrameDecoder any;
  EXPECT_EQ(DecodeAll(any, Bytes(stream)).size(), 2u);
}

TEST(MkFrameTest, ResetDropsPartialFrameAndStatsReset) {
  FrameDecoder decoder;
  const std::vector<uint8_t> head = Bytes("#bd?]");
  decoder.Push(head.data(), head.size());
  decoder.Reset();
  const std::vector<uint8_t> tail = Bytes("==D|\r");
  EXPECT_TRUE(DecodeAll(decoder, tail).empty());
  EXPECT_EQ(decoder.stats().skipped_bytes, tail.size());
  decoder.ResetStats();
  EXPECT_EQ(decoder.stats().skipped_bytes, 0u);
}

// Seeded property: any payload of any size round-trips through encode and decode.
TEST(MkFrameTest, RandomPayloadsRoundTrip) {
  std::mt19937_64 rng(20110601);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<size_t> size(0, kMaxPayloadBytes);
  std::uniform_int_distribution<int> address(0, kMaxAddress);
  const std::string letters = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz";
  std::uniform_int_distribution<size_t> letter(0, letters.size() - 1);
  FrameDecoder decoder;
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<uint8_t> payload(size(rng));
    for (uint8_t& b : payload) b = static_cast<uint8_t>(byte(rng));
    const uint8_t addr = static_cast<uint8_t>(address(rng));
    const char command = letters[letter(rng)];
    const EncodedFrame f = EncodeFrame(addr, command, payload.data(), payload.size());
    // No '#' or '\r' inside the frame.
    for (size_t i = 1; i + 1 < f.size; ++i) {
      ASSERT_NE(f.bytes[i], '#');
      ASSERT_NE(f.bytes[i], '\r');
    }
    const std::vector<Frame> frames = DecodeAll(decoder, std::vector<uint8_t>(f.data(), f.data() + f.size));
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(frames[0].address, addr);
    EXPECT_EQ(frames[0].command, command);
    ASSERT_EQ(frames[0].payload_size % 3, 0);
    ASSERT_GE(frames[0].payload_size, payload.size());
    ASSERT_LT(frames[0].payload_size, payload.size() + 3);
    for (size_t i = 0; i < frames[0].payload_size; ++i) {
      EXPECT_EQ(frames[0].payload[i], i < payload.size() ? payload[i] : 0) << "byte " << i;
    }
  }
  EXPECT_EQ(decoder.stats().rejected(), 0u);
}

// 10 MB of random bytes with valid and single-byte-corrupted frames mixed in, fed in
// random chunks: every valid frame comes out, in order, and no corrupted one does.
TEST(MkFrameTest, TenMegabytesOfNoiseWithFramesSplitAtRandomPoints) {
  std::mt19937_64 rng(424242);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<size_t> gap(0, 600);
  std::uniform_int_distribution<size_t> psize(0, kMaxPayloadBytes);
  std::uniform_int_distribution<int> coin(0, 2);
  std::uniform_int_distribution<int> pchar(0, 63);

  std::vector<uint8_t> stream;
  stream.reserve(11u << 20);
  std::vector<std::vector<uint8_t>> expected;  // payloads of the valid frames, padded
  size_t corrupted = 0;
  while (stream.size() < (10u << 20)) {
    for (size_t n = gap(rng); n > 0; --n) stream.push_back(static_cast<uint8_t>(byte(rng)));
    std::vector<uint8_t> payload(psize(rng));
    for (uint8_t& b : payload) b = static_cast<uint8_t>(byte(rng));
    EncodedFrame f = EncodeFrame(kFcAddress, 'D', payload.data(), payload.size());
    if (coin(rng) == 0) {
      // Change one payload or CRC character to another valid character.
      std::uniform_int_distribution<size_t> pos(3, f.size - 2);
      const size_t at = pos(rng);
      uint8_t c;
      do {
        c = static_cast<uint8_t>(kCharOffset + pchar(rng));
      } while (c == f.bytes[at]);
      f.bytes[at] = c;
      ++corrupted;
    } else {
      while (payload.size() % 3 != 0) payload.push_back(0);
      expected.push_back(payload);
    }
    stream.insert(stream.end(), f.data(), f.data() + f.size);
  }

  FrameDecoder decoder(FrameDecoderParams{kFcAddress});
  std::vector<std::vector<uint8_t>> got;
  std::uniform_int_distribution<size_t> chunk(1, 4096);
  size_t at = 0;
  while (at < stream.size()) {
    const size_t n = std::min(chunk(rng), stream.size() - at);
    decoder.Feed(stream.data() + at, n, [&](const Frame& f) { got.push_back(PayloadOf(f)); });
    at += n;
  }
  ASSERT_EQ(got.size(), expected.size());
  for (size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], expected[i]) << "frame " << i;
  EXPECT_GE(decoder.stats().bad_crc, corrupted);
  EXPECT_GT(corrupted, 1000u);
  EXPECT_EQ(decoder.stats().frames_ok, expected.size());
}

}  // namespace
}  // namespace hexsim::wire::mk
