#include "bridge/wire/mk_frame.h"

#include <cstring>

#include "bridge/wire/check.h"

namespace hexsim::wire::mk {
namespace {

inline bool IsLetter(uint8_t c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }
inline bool IsAddressChar(uint8_t c) { return c >= kAddressBase && c <= kAddressBase + kMaxAddress; }
inline bool IsPayloadChar(uint8_t c) { return c >= kCharOffset && c <= kCharOffset + 63; }

}  // namespace

uint16_t FrameChecksum(const uint8_t* data, size_t size) {
  uint32_t sum = 0;
  for (size_t i = 0; i < size; ++i) sum += data[i];
  return static_cast<uint16_t>(sum % 4096);
}

size_t EncodeFrame(uint8_t address, char command, const uint8_t* payload, size_t payload_size,
                   uint8_t* out, size_t capacity) {
  HEXSIM_CHECK_MSG(address <= kMaxAddress, "frame address <= 25");
  HEXSIM_CHECK_MSG(IsLetter(static_cast<uint8_t>(command)), "frame command is a letter");
  HEXSIM_CHECK_MSG(payload_size <= kMaxPayloadBytes, "payload fits in a 170-byte frame");
  HEXSIM_CHECK(payload_size == 0 || payload != nullptr);
  HEXSIM_CHECK_MSG(out != nullptr && capacity >= EncodedFrameSize(payload_size), "output buffer too small");

  // Header.
  uint8_t* p = out;
  *p++ = kFrameStart;
  *p++ = static_cast<uint8_t>(kAddressBase + address);
  *p++ = static_cast<uint8_t>(command);

  // Payload: 3 bytes -> 4 characters, the last group zero padded.
  for (size_t i = 0; i < payload_size; i += 3) {
    const uint8_t a = payload[i];
    const uint8_t b = i + 1 < payload_size ? payload[i + 1] : 0;
    const uint8_t c = i + 2 < payload_size ? payload[i + 2] : 0;
    p[0] = static_cast<uint8_t>(kCharOffset + (a >> 2));
    p[1] = static_cast<uint8_t>(kCharOffset + (((a & 0x03) << 4) | (b >> 4)));
    p[2] = static_cast<uint8_t>(kCharOffset + (((b & 0x0f) << 2) | (c >> 6)));
    p[3] = static_cast<uint8_t>(kCharOffset + (c & 0x3f));
    p += 4;
  }

  // Checksum over '#' .. last payload char, then the terminator.
  const uint16_t crc = FrameChecksum(out, static_cast<size_t>(p - out));
  *p++ = static_cast<uint8_t>(kCharOffset + crc / 64);
  *p++ = static_cast<uint8_t>(kCharOffset + crc % 64);
  *p++ = kFrameEnd;
  return static_cast<size_t>(p - out);
}

EncodedFrame EncodeFrame(uint8_t address, char command, const uint8_t* payload,
                         size_t payload_size) {
  EncodedFrame frame;
  frame.size = EncodeFrame(address, command, payload, payload_size, frame.bytes.data(),
                           frame.bytes.size());
  return frame;
}

FrameDecoder::FrameDecoder(const FrameDecoderParams& params) : params_(params) {}

void FrameDecoder::Reset() {
  len_ = 0;
  sum_ = 0;
  has_frame_ = false;
}

size_t FrameDecoder::Push(const uint8_t* data, size_t size) {
  has_frame_ = false;
  size_t i = 0;
  while (i < size) {
    // Hunting: skip to the next '#' in one scan.
    if (len_ == 0) {
      const void* hit = std::memchr(data + i, kFrameStart, size - i);
      if (hit == nullptr) {
        stats_.skipped_bytes += size - i;
        return size;
      }
      const size_t at = static_cast<size_t>(static_cast<const uint8_t*>(hit) - data);
      stats_.skipped_bytes += at - i;
      buf_[0] = kFrameStart;
      len_ = 1;
      sum_ = kFrameStart;
      i = at + 1;
      continue;
    }

    // Inside a frame: the common case is a payload character.
    const uint8_t c = data[i];
    if (len_ >= 3 && IsPayloadChar(c)) {
      if (len_ + 1 == kMaxFrameBytes) {
        // No room left for '\r' within 170 bytes: give up on this frame.
        ++stats_.overlong;
        len_ = 0;
        ++i;
        continue;
      }
      buf_[len_++] = c;
      sum_ += c;
      ++i;
      continue;
    }
    if (c == kFrameStart) {
      // A new frame starts before the old one ended; restart on this byte.
      ++stats_.truncated;
      len_ = 0;
      continue;
    }
    if (c == kFrameEnd) {
      ++i;
      if (FinishFrame()) {
        len_ = 0;
        return i;
      }
      len_ = 0;
      continue;
    }
    if (len_ == 1 && IsAddressChar(c)) {
      buf_[len_++] = c;
      sum_ += c;
      ++i;
      continue;
    }
    if (len_ == 2 && IsLetter(c)) {
      buf_[len_++] = c;
      sum_ += c;
      ++i;
      continue;
    }
    // Anything else is not allowed at this position.
    ++stats_.bad_char;
    len_ = 0;
    ++i;
  }
  return size;
}

bool FrameDecoder::FinishFrame() {
  // '#', address, command, >= 0 payload chars in groups of 4, 2 CRC chars.
  if (len_ < 5) {
    ++stats_.truncated;
    return false;
  }
  const size_t payload_chars = len_ - 5;
  if (payload_chars % 4 != 0) {
    ++stats_.truncated;
    return false;
  }

  // CRC covers '#' .. last payload char, i.e. all but the two CRC characters.
  const uint8_t crc1 = buf_[len_ - 2];
  const uint8_t crc2 = buf_[len_ - 1];
  const uint32_t crc = (sum_ - crc1 - crc2) % 4096;
  if (crc1 != kCharOffset + crc / 64 || crc2 != kCharOffset + crc % 64) {
    ++stats_.bad_crc;
    return false;
  }

  const uint8_t address = static_cast<uint8_t>(buf_[1] - kAddressBase);
  if (params_.accept_address && *params_.accept_address != address) {
    ++stats_.other_address;
    return false;
  }

  // Decode the payload: 4 characters -> 3 bytes.
  frame_.address = address;
  frame_.command = static_cast<char>(buf_[2]);
  const uint8_t* in = buf_.data() + 3;
  uint8_t* out = frame_.payload.data();
  for (size_t g = 0; g < payload_chars; g += 4) {
    const uint8_t a = static_cast<uint8_t>(in[g] - kCharOffset);
    const uint8_t b = static_cast<uint8_t>(in[g + 1] - kCharOffset);
    const uint8_t c = static_cast<uint8_t>(in[g + 2] - kCharOffset);
    const uint8_t d = static_cast<uint8_t>(in[g + 3] - kCharOffset);
    *out++ = static_cast<uint8_t>((a << 2) | (b >> 4));
    *out++ = static_cast<uint8_t>(((b & 0x0f) << 4) | (c >> 2));
    *out++ = static_cast<uint8_t>(((c & 0x03) << 6) | d);
  }
  frame_.payload_size = static_cast<uint8_t>(payload_chars / 4 * 3);
  frame_.wire_size = static_cast<uint8_t>(len_ + 1);
  ++stats_.frames_ok;
  has_frame_ = true;
  return true;
}

}  // namespace hexsim::wire::mk
