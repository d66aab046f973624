// libFuzzer target for the MikroKopter frame decoder and message decoder.
//
// The first input byte picks how the rest is cut into chunks, so the fuzzer explores
// split points as well as contents. Invariants checked on every accepted frame:
// the payload size is a multiple of 3 within bounds, re-encoding the frame decodes
// to the same frame, and message decoding never fails for a reason other than an
// unknown command or a short payload. Any violation aborts.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "bridge/wire/mk_frame.h"
#include "bridge/wire/mk_messages.h"

namespace {

using hexsim::wire::mk::DecodeStatus;
using hexsim::wire::mk::Frame;
using hexsim::wire::mk::FrameDecoder;

void Check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "mk_decoder_fuzz: invariant violated: %s\n", what);
    std::abort();
  }
}

void CheckFrame(const Frame& f) {
  namespace mk = hexsim::wire::mk;
  Check(f.payload_size % 3 == 0, "payload size is a multiple of 3");
  Check(f.payload_size <= mk::kMaxPayloadBytes, "payload size within bounds");
  Check(f.wire_size == mk::EncodedFrameSize(f.payload_size), "wire size matches payload");
  Check(f.address <= mk::kMaxAddress, "address within bounds");

  // Re-encode and decode again: the same frame must come out.
  const mk::EncodedFrame again = mk::EncodeFrame(f.address, f.command, f.payload.data(), f.payload_size);
  FrameDecoder redecoder;
  const size_t used = redecoder.Push(again.data(), again.size);
  Check(used == again.size && redecoder.has_frame(), "re-encoded frame decodes");
  const Frame& g = redecoder.frame();
  Check(g.address == f.address && g.command == f.command && g.payload_size == f.payload_size &&
            std::memcmp(g.payload.data(), f.payload.data(), f.payload_size) == 0,
        "re-encoded frame is identical");

  mk::Message msg;
  const DecodeStatus status = mk::Decode(f, &msg);
  Check(status == DecodeStatus::kOk || status == DecodeStatus::kUnknownCommand ||
            status == DecodeStatus::kPayloadTooShort,
        "decode status is defined");
  if (status == DecodeStatus::kOk) Check(mk::CommandOf(msg) == f.command, "command preserved");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const size_t chunk = 1 + data[0];
  ++data;
  --size;
  FrameDecoder decoder;
  FrameDecoder filtered(hexsim::wire::mk::FrameDecoderParams{hexsim::wire::mk::kFcAddress});
  uint64_t accepted = 0;
  for (size_t at = 0; at < size; at += chunk) {
    const size_t n = size - at < chunk ? size - at : chunk;
    decoder.Feed(data + at, n, [&](const Frame& f) {
      CheckFrame(f);
      ++accepted;
    });
    filtered.Feed(data + at, n, [&](const Frame& f) { Check(f.address == 1, "address filter"); });
  }
  Check(decoder.stats().frames_ok == accepted, "frames_ok counts accepted frames");
  Check(filtered.stats().frames_ok + filtered.stats().other_address == accepted,
        "filter splits accepted frames");
  return 0;
}
