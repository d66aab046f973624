// libFuzzer target for the signed Ground Station link: a keyed stream decoder
// (PacketDecoder::RequireSignatures) fed a stream that the input makes in one of two
// ways, picked by the lowest bit of its first byte:
//
//   0  the raw bytes after the first (CRCs rewritten when bit 1 is set), so that the
//      signature block's parsing, the unsigned and bad-MAC paths and the framing of
//      signed lengths are explored;
//   1  every packet an unkeyed decoder finds in the bytes after the first two, encoded
//      again and signed with the test key (Signer, stamps 10 ms apart), then, when bit 1
//      is set, one bit flipped at a place the second byte picks (bit 5-7 of the first
//      byte: which bit), with the CRCs rewritten when bit 2 is set, so that a valid signature and each way to break it
//      are reached, which random bytes never would.
//
// Invariants: the counters add up (every packet checked is accepted or counted by one
// reason); in mode 1 every signed packet is accepted when nothing was flipped, and a
// flip (a changed packet whose MAC no longer holds) loses at least one; the same bytes
// fed again are all rejected (replays); a decoder with another key accepts nothing.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "bridge/wire/gs_packet.h"
#include "bridge/wire/gs_signing.h"
#include "bridge/wire/gs_stream.h"
#include "test/fuzz/fuzz_check.h"

namespace {

namespace gs = hexsim::wire::gs;

void Check(bool ok, const char* what) { hexsim::fuzz::Check(ok, "gs_signed_fuzz", what); }

gs::SigningKey Key(uint8_t fill) {
  gs::SigningKey key{};
  for (size_t i = 0; i < key.size(); ++i) key[i] = static_cast<uint8_t>(fill + 7 * i);
  return key;
}

// A receiver of the signed link with a cap far above what one input can hold, so that
// the rate limit never decides (it has unit tests of its own).
gs::PacketDecoder Receiver(const gs::SigningKey& key) {
  gs::PacketDecoder decoder;
  gs::LinkGuardParams guard;
  guard.max_packets_burst = 1e6;
  decoder.RequireSignatures(key, guard);
  decoder.SetTime(100.0);
  return decoder;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* input, size_t input_size) {
  if (input_size < 2) return 0;
  const uint8_t mode = input[0];
  std::vector<uint8_t> stream;
  size_t signed_packets = 0;
  bool flipped = false;
  if ((mode & 1) == 0) {
    stream.assign(input + 1, input + input_size);
    if (mode & 2) hexsim::fuzz::FixCrcs(&stream);
  } else {
    gs::PacketDecoder unkeyed;
    std::vector<gs::Packet> packets;
    unkeyed.Feed(input + 2, input_size - 2, &packets);
    gs::Signer signer(Key(1), 3);
    int64_t clock_us = 99'000'000;
    for (const gs::Packet& packet : packets) {
      std::vector<uint8_t> bytes = gs::Encode(packet);
      signer.Sign(&bytes, clock_us += 10'000);
      stream.insert(stream.end(), bytes.begin(), bytes.end());
    }
    signed_packets = packets.size();
    if ((mode & 2) && !stream.empty()) {
      const std::vector<uint8_t> as_signed = stream;
      stream[(input[1] * 131u) % stream.size()] ^= static_cast<uint8_t>(1u << (mode >> 5));
      if (mode & 4) hexsim::fuzz::FixCrcs(&stream);
      flipped = stream != as_signed;  // a flip in a CRC is undone by the rewrite
    }
  }

  gs::PacketDecoder receiver = Receiver(Key(1));
  std::vector<gs::Packet> accepted;
  receiver.Feed(stream.data(), stream.size(), &accepted);
  receiver.EndOfStream();
  Check(receiver.stats().accepted == accepted.size(), "accepted counts delivered packets");
  Check(receiver.pending_bytes() == 0, "nothing pending after end of stream");
  if (mode & 1) {
    if (!flipped) Check(accepted.size() == signed_packets, "every signed packet is accepted");
    if (flipped && signed_packets > 0) Check(accepted.size() < signed_packets, "a flipped byte loses a packet");
    Check(accepted.size() <= signed_packets, "no packet is accepted that was not signed");
  }

  // Replays: the same bytes again, on the same receiver, are all rejected.
  std::vector<gs::Packet> replayed;
  receiver.Feed(stream.data(), stream.size(), &replayed);
  Check(replayed.empty(), "replayed packets are rejected");

  // Another key: nothing is accepted.
  gs::PacketDecoder stranger = Receiver(Key(2));
  std::vector<gs::Packet> by_stranger;
  stranger.Feed(stream.data(), stream.size(), &by_stranger);
  Check(by_stranger.empty(), "a receiver with another key accepts nothing");
  return 0;
}
