#include "bridge/wire/gs_signing.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <string>

#include "bridge/wire/check.h"
#include "test/scratch_dir.h"

namespace hexsim::wire::gs {
namespace {

using ::testing::HasSubstr;

SigningKey KeyOf(uint8_t fill) {
  SigningKey key;
  key.fill(fill);
  return key;
}

std::vector<uint8_t> Pose(uint32_t sequence, double north_m) {
  PoseMsg m;
  m.stamp_gs_us = 1000 * sequence;
  m.p_ned_m = {north_m, 0.5, -1.0};
  return Encode(Packet{sequence, m});
}

std::vector<uint8_t> Signed(Signer* signer, std::vector<uint8_t> packet, int64_t clock_us) {
  signer->Sign(&packet, clock_us);
  return packet;
}

void WriteBytes(const std::string& path, size_t size, mode_t mode) {
  std::ofstream(path, std::ios::binary) << std::string(size, 'k');
  ASSERT_EQ(::chmod(path.c_str(), mode), 0);
}

// GIVEN a pose signed by one end WHEN the other end checks it with the same key THEN it
// passes, decodes to the same pose, and the signature block sits after the CRC.
TEST(GsSigningTest, RoundTrip) {
  Signer signer(KeyOf(7), 3);
  Verifier verifier(KeyOf(7));
  const std::vector<uint8_t> plain = Pose(1, 2.0);
  const std::vector<uint8_t> bytes = Signed(&signer, plain, 123'450);
  ASSERT_EQ(bytes.size(), plain.size() + kSignatureSize);
  EXPECT_EQ(bytes[10], kFlagSigned);
  EXPECT_EQ(bytes[plain.size()], 3);  // link id
  EXPECT_EQ(SignatureTimestamp(bytes.data(), bytes.size()), 12'345U);  // 10 us units
  size_t size = 0;
  ASSERT_EQ(CheckHeader(bytes.data(), &size), DecodeStatus::kOk);
  EXPECT_EQ(size, bytes.size());
  Packet decoded;
  size_t consumed = 0;
  ASSERT_EQ(Decode(bytes.data(), bytes.size(), {}, &decoded, &consumed), DecodeStatus::kOk);
  EXPECT_EQ(consumed, bytes.size());
  EXPECT_EQ(std::get<PoseMsg>(decoded.body).p_ned_m[0], 2.0);
  EXPECT_EQ(verifier.Check(bytes.data(), bytes.size(), 0.0), DecodeStatus::kOk);
  EXPECT_EQ(verifier.last_timestamp(3), 12'345U);
}

// GIVEN a signed packet WHEN any one bit of it is flipped (header, payload, CRC, link
// id, timestamp, MAC) THEN the receiver rejects it: the CRC or the MAC catches it, and
// the receiver's state does not move.
TEST(GsSigningTest, EveryOneBitFlipIsRejected) {
  Signer signer(KeyOf(9), 1);
  const std::vector<uint8_t> good = Signed(&signer, Pose(5, 1.0), 1'000'000);
  int by_crc = 0, by_mac = 0, by_header = 0;
  for (size_t byte = 0; byte < good.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      std::vector<uint8_t> b = good;
      b[byte] ^= static_cast<uint8_t>(1U << bit);
      Verifier verifier(KeyOf(9));
      size_t size = 0;
      if (CheckHeader(b.data(), &size) != DecodeStatus::kOk || size != b.size()) {
        ++by_header;  // magic, version, type, length, flags
        continue;
      }
      Packet p;
      size_t consumed = 0;
      if (Decode(b.data(), b.size(), {}, &p, &consumed) == DecodeStatus::kBadCrc) {
        ++by_crc;
        continue;
      }
      // A flip the CRC does not see (after the CRC, or one the CRC would pass) must
      // fail the MAC.
      EXPECT_EQ(verifier.Check(b.data(), b.size(), 0.0), DecodeStatus::kBadMac)
          << "byte " << byte << " bit " << bit;
      EXPECT_EQ(verifier.last_timestamp(1), 0U);
      ++by_mac;
    }
  }
  EXPECT_EQ(by_header + by_crc + by_mac, static_cast<int>(8 * good.size()));
  EXPECT_EQ(by_mac, static_cast<int>(8 * kSignatureSize));  // the block is the MAC's alone
  EXPECT_GT(by_crc, 8 * 100);
}

// A packet whose CRC was recomputed after a change (an attacker who knows the format)
// still fails: the MAC covers header, payload and CRC.
TEST(GsSigningTest, AlteredPayloadWithAFixedCrcFailsTheMac) {
  Signer signer(KeyOf(9), 1);
  Verifier verifier(KeyOf(9));
  std::vector<uint8_t> b = Signed(&signer, Pose(5, 1.0), 1'000'000);
  b[12 + 16] ^= 0x40;  // north
  const size_t crc_at = b.size() - kSignatureSize - kCrcSize;
  const uint32_t crc = Crc32(b.data(), crc_at);
  for (int i = 0; i < 4; ++i) b[crc_at + i] = static_cast<uint8_t>(crc >> (8 * i));
  Packet p;
  size_t consumed = 0;
  ASSERT_EQ(Decode(b.data(), b.size(), {}, &p, &consumed), DecodeStatus::kOk);
  EXPECT_EQ(verifier.Check(b.data(), b.size(), 0.0), DecodeStatus::kBadMac);
}

TEST(GsSigningTest, WrongKeyIsABadMac) {
  Signer signer(KeyOf(1), 1);
  Verifier verifier(KeyOf(2));
  const std::vector<uint8_t> b = Signed(&signer, Pose(1, 0.0), 10);
  EXPECT_EQ(verifier.Check(b.data(), b.size(), 0.0), DecodeStatus::kBadMac);
  // Keys that differ in one bit are as different.
  SigningKey near = KeyOf(1);
  near[31] ^= 0x80;
  Verifier near_verifier(near);
  EXPECT_EQ(near_verifier.Check(b.data(), b.size(), 0.0), DecodeStatus::kBadMac);
}

TEST(GsSigningTest, UnsignedPacketIsUnsigned) {
  Verifier verifier(KeyOf(1));
  const std::vector<uint8_t> b = Pose(1, 0.0);
  EXPECT_EQ(verifier.Check(b.data(), b.size(), 0.0), DecodeStatus::kUnsigned);
}

// GIVEN packets already accepted WHEN one is sent again, or an older one THEN it is
// replayed; a newer one passes. Link ids keep their own timestamps.
TEST(GsSigningTest, ReplayedAndOlderPacketsAreRejectedPerLinkId) {
  Signer a(KeyOf(4), 1), b(KeyOf(4), 2);
  Verifier verifier(KeyOf(4));
  const std::vector<uint8_t> a1 = Signed(&a, Pose(1, 0.0), 1'000'000);
  const std::vector<uint8_t> a2 = Signed(&a, Pose(2, 0.0), 1'000'010);
  const std::vector<uint8_t> b1 = Signed(&b, Pose(1, 0.0), 1'000'000);
  EXPECT_EQ(verifier.Check(a1.data(), a1.size(), 0.0), DecodeStatus::kOk);
  EXPECT_EQ(verifier.Check(a1.data(), a1.size(), 0.0), DecodeStatus::kReplayed);
  EXPECT_EQ(verifier.Check(a2.data(), a2.size(), 0.0), DecodeStatus::kOk);
  EXPECT_EQ(verifier.Check(a1.data(), a1.size(), 0.0), DecodeStatus::kReplayed);
  EXPECT_EQ(verifier.Check(b1.data(), b1.size(), 0.0), DecodeStatus::kOk);  // its own link id
  EXPECT_EQ(verifier.Check(b1.data(), b1.size(), 0.0), DecodeStatus::kReplayed);
}

// Packets signed in the same 10 us unit (or with a clock that went back) get
// consecutive timestamps, so none of them is taken for a replay.
TEST(GsSigningTest, TimestampsStrictlyIncreaseWhateverTheClock) {
  Signer signer(KeyOf(4), 1);
  Verifier verifier(KeyOf(4));
  uint64_t last = 0;
  for (int64_t clock_us : {500, 500, 501, 509, 200, -7, 10'000}) {
    const std::vector<uint8_t> b = Signed(&signer, Pose(1, 0.0), clock_us);
    const uint64_t stamp = SignatureTimestamp(b.data(), b.size());
    EXPECT_GT(stamp, last);
    last = stamp;
    EXPECT_EQ(verifier.Check(b.data(), b.size(), 0.0), DecodeStatus::kOk) << clock_us;
  }
  EXPECT_EQ(last, 1000U);
}

// GIVEN a receiver that accepted a packet stamped 10 s at its time 0 WHEN 5 s of its
// time later a packet of another link id stamped 12.5 s arrives (2.5 s behind 15 s,
// beyond the 2 s window) THEN it is stale; one stamped 13.5 s passes.
TEST(GsSigningTest, PacketsOlderThanTheWindowAreStale) {
  Signer a(KeyOf(4), 1), b(KeyOf(4), 2), c(KeyOf(4), 3);
  Verifier verifier(KeyOf(4), VerifierParams{2.0});
  const std::vector<uint8_t> first = Signed(&a, Pose(1, 0.0), 10'000'000);
  EXPECT_EQ(verifier.Check(first.data(), first.size(), 100.0), DecodeStatus::kOk);
  const std::vector<uint8_t> old = Signed(&b, Pose(1, 0.0), 12'500'000);
  EXPECT_EQ(verifier.Check(old.data(), old.size(), 105.0), DecodeStatus::kStale);
  EXPECT_EQ(verifier.last_timestamp(2), 0U);
  const std::vector<uint8_t> fresh = Signed(&c, Pose(1, 0.0), 13'500'000);
  EXPECT_EQ(verifier.Check(fresh.data(), fresh.size(), 105.0), DecodeStatus::kOk);
  // A held-back packet of the same link id, newer than its last: stale too.
  const std::vector<uint8_t> held = Signed(&a, Pose(2, 0.0), 11'000'000);
  EXPECT_EQ(verifier.Check(held.data(), held.size(), 110.0), DecodeStatus::kStale);
  EXPECT_THROW(Verifier(KeyOf(1), VerifierParams{0.0}), InputError);
}

// A signed packet cut short is truncated on the wire; its header promises the block.
TEST(GsSigningTest, TruncatedSignedPacketIsTruncated) {
  Signer signer(KeyOf(4), 1);
  const std::vector<uint8_t> b = Signed(&signer, Pose(1, 0.0), 100);
  Packet p;
  size_t consumed = 0;
  for (size_t cut = 1; cut <= kSignatureSize; ++cut) {
    EXPECT_EQ(Decode(b.data(), b.size() - cut, {}, &p, &consumed), DecodeStatus::kTruncated);
  }
  Verifier verifier(KeyOf(4));
  EXPECT_EQ(verifier.Check(b.data(), kHeaderSize + kCrcSize, 0.0), DecodeStatus::kUnsigned);
}

TEST(GsSigningTest, SimulationKeysRepeatPerSeedAndDifferAcrossSeeds) {
  EXPECT_EQ(DeriveSimulationKey(1), DeriveSimulationKey(1));
  EXPECT_NE(DeriveSimulationKey(1), DeriveSimulationKey(2));
  EXPECT_NE(RandomKey(), RandomKey());
}

TEST(GsKeyFileTest, WrittenKeyReadsBackWithMode0600) {
  const std::string dir = scratch::NewDir("hexsim_gs_signing");
  const std::string path = dir + "/gs.key";
  const SigningKey key = RandomKey();
  WriteKeyFile(path, key, false);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600U);
  EXPECT_EQ(st.st_size, 32);
  EXPECT_EQ(ReadKeyFile(path), key);
}

TEST(GsKeyFileTest, AnExistingFileIsReplacedOnlyWhenAsked) {
  const std::string dir = scratch::NewDir("hexsim_gs_signing");
  const std::string path = dir + "/gs.key";
  WriteKeyFile(path, KeyOf(1), false);
  try {
    WriteKeyFile(path, KeyOf(2), false);
    FAIL() << "an existing key file was overwritten";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    EXPECT_THAT(e.what(), HasSubstr("exists"));
  }
  EXPECT_EQ(ReadKeyFile(path), KeyOf(1));
  ASSERT_EQ(::chmod(path.c_str(), 0644), 0);
  WriteKeyFile(path, KeyOf(2), true);
  EXPECT_EQ(ReadKeyFile(path), KeyOf(2));  // and mode 0600 again, or this would throw
}

// GIVEN key files readable by group or others, of the wrong size, or absent WHEN read
// THEN the error names the file and what is wrong (the mode in octal).
TEST(GsKeyFileTest, BadKeyFilesAreRefusedWithTheFileAndTheReason) {
  const std::string dir = scratch::NewDir("hexsim_gs_signing");
  const auto message_of = [](const std::string& path) -> std::string {
    try {
      ReadKeyFile(path);
    } catch (const InputError& e) {
      return e.what();
    }
    return "accepted";
  };
  for (mode_t mode : {0644, 0640, 0604, 0660, 0666}) {
    const std::string path = dir + "/open" + std::to_string(mode) + ".key";
    WriteBytes(path, 32, mode);
    const std::string message = message_of(path);
    EXPECT_THAT(message, HasSubstr(path));
    char octal[8];
    std::snprintf(octal, sizeof octal, "%04o", static_cast<unsigned>(mode));
    EXPECT_THAT(message, HasSubstr(std::string("mode ") + octal));
  }
  const std::string owner_only = dir + "/owner.key";
  WriteBytes(owner_only, 32, 0400);
  EXPECT_EQ(message_of(owner_only), "accepted");
  const std::string short_key = dir + "/short.key";
  WriteBytes(short_key, 31, 0600);
  EXPECT_THAT(message_of(short_key), HasSubstr("holds 31 bytes"));
  EXPECT_THAT(message_of(dir + "/absent.key"), HasSubstr("cannot open"));
  EXPECT_THAT(message_of(dir + "/"), HasSubstr("not a regular file"));
}

}  // namespace
}  // namespace hexsim::wire::gs
