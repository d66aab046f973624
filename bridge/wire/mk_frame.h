// MikroKopter serial framing: frame encoder and streaming decoder.
//
// Frame layout (stock FlightCtrl V0.84a, uart.c; wiki.mikrokopter.de/en/SerialProtocol):
//
//   '#'  address  command  payload...  crc1  crc2  '\r'
//
// - address: the character 'a' + numeric address (FlightCtrl = 1 -> 'b').
// - command: one letter; lower case for requests to a board, upper case for answers
//   (by convention, not a rule of the framing).
// - payload: every 3 data bytes a, b, c become 4 characters
//     '=' + (a >> 2), '=' + (((a & 3) << 4) | (b >> 4)),
//     '=' + (((b & 15) << 2) | (c >> 6)), '=' + (c & 63);
//   a short last group is padded with zero bytes, so a decoded payload is always a
//   multiple of 3 bytes long and may carry up to 2 padding bytes. Every payload
//   character lies in ['=', '=' + 63] = [0x3D, 0x7C], so neither '#' nor '\r' can
//   occur inside a frame.
// - crc: the sum of all bytes from '#' through the last payload character, mod 4096;
//   crc1 = '=' + crc / 64, crc2 = '=' + crc % 64.
// - a whole frame is at most 170 bytes.
//
// The decoder never throws on wire data and never allocates: it keeps one fixed
// buffer, resynchronises on '#', and counts every rejected frame by reason.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace hexsim::wire::mk {

/// Start-of-frame character.
inline constexpr uint8_t kFrameStart = '#';
/// End-of-frame character.
inline constexpr uint8_t kFrameEnd = '\r';
/// Offset of every payload and CRC character ('=').
inline constexpr uint8_t kCharOffset = '=';
/// The address character is 'a' + numeric address.
inline constexpr uint8_t kAddressBase = 'a';
/// Numeric address of the FlightCtrl board (address character 'b').
inline constexpr uint8_t kFcAddress = 1;
/// Numeric address of the NaviCtrl board (address character 'c').
inline constexpr uint8_t kNcAddress = 2;
/// Highest numeric address the framing accepts (address character 'z').
inline constexpr uint8_t kMaxAddress = 25;
/// Largest whole frame, '#' through '\r', in bytes (DESIGN.md, stock firmware limit).
inline constexpr size_t kMaxFrameBytes = 170;
/// Bytes of a frame that are not payload: '#', address, command, 2 CRC chars, '\r'.
inline constexpr size_t kFrameOverheadBytes = 6;
/// Largest decoded payload (including padding) that fits in kMaxFrameBytes: 123 bytes.
inline constexpr size_t kMaxPayloadBytes = (kMaxFrameBytes - kFrameOverheadBytes) / 4 * 3;

/// Returns the number of payload characters that `payload_bytes` data bytes encode to.
constexpr size_t EncodedPayloadChars(size_t payload_bytes) { return (payload_bytes + 2) / 3 * 4; }

/// Returns the whole frame size in bytes for a payload of `payload_bytes` data bytes.
constexpr size_t EncodedFrameSize(size_t payload_bytes) {
  return kFrameOverheadBytes + EncodedPayloadChars(payload_bytes);
}

/// Encodes one frame into `out` and returns the number of bytes written; never allocates.
/// Preconditions (checked, abort on violation since they are programmer errors):
/// address <= kMaxAddress, command is an ASCII letter, payload_size <= kMaxPayloadBytes,
/// payload != nullptr when payload_size > 0, capacity >= EncodedFrameSize(payload_size).
size_t EncodeFrame(uint8_t address, char command, const uint8_t* payload, size_t payload_size,
                   uint8_t* out, size_t capacity);

/// A complete encoded frame held by value in a fixed buffer (no heap allocation).
struct EncodedFrame {
  std::array<uint8_t, kMaxFrameBytes> bytes{};  ///< Frame bytes, '#' through '\r'.
  size_t size = 0;                              ///< Number of valid bytes in `bytes`.

  /// Returns a pointer to the first frame byte.
  const uint8_t* data() const { return bytes.data(); }
  /// Returns the frame as a std::string (for tests and logs; allocates).
  std::string str() const { return std::string(reinterpret_cast<const char*>(bytes.data()), size); }
};

/// Encodes one frame by value; same preconditions as the pointer overload (bar capacity).
EncodedFrame EncodeFrame(uint8_t address, char command, const uint8_t* payload,
                         size_t payload_size);

/// Computes the frame checksum (sum of bytes mod 4096) over [data, data + size).
uint16_t FrameChecksum(const uint8_t* data, size_t size);

/// One accepted frame: address, command and the decoded payload (with its padding).
struct Frame {
  uint8_t address = 0;   ///< Numeric address (the wire character minus 'a').
  char command = 0;      ///< Command letter.
  uint8_t payload_size = 0;  ///< Decoded payload bytes, a multiple of 3, <= kMaxPayloadBytes.
  std::array<uint8_t, kMaxPayloadBytes> payload{};  ///< Decoded payload bytes.
  uint8_t wire_size = 0;     ///< Bytes the frame took on the wire, '#' through '\r'.
};

/// Decoder settings.
struct FrameDecoderParams {
  /// When set, only frames with this numeric address are accepted; others are counted
  /// in FrameDecoderStats::other_address and dropped. Unset: every address is accepted.
  std::optional<uint8_t> accept_address;
};

/// Counters kept by FrameDecoder; every byte that is not part of an accepted frame is
/// accounted for either in a rejected frame or in skipped_bytes.
struct FrameDecoderStats {
  uint64_t frames_ok = 0;      ///< Frames accepted (right CRC, length and address).
  uint64_t bad_crc = 0;        ///< Complete frames whose checksum did not match.
  uint64_t overlong = 0;       ///< Frames that reached kMaxFrameBytes without '\r'.
  uint64_t bad_char = 0;       ///< Frames holding a byte not allowed at its position.
  uint64_t truncated = 0;      ///< Frames cut short: a new '#' before '\r', a '\r' before
                               ///< the CRC, or a payload not a whole number of 4-char groups.
  uint64_t other_address = 0;  ///< Valid frames dropped by the address filter.
  uint64_t skipped_bytes = 0;  ///< Bytes outside any frame (before a '#').

  /// Returns the number of frames rejected as corrupt (all reasons but other_address).
  uint64_t rejected() const { return bad_crc + overlong + bad_char + truncated; }
};

/// Streaming MikroKopter frame decoder: feed it bytes in arbitrary chunks, it returns
/// every valid frame once. Never throws and never allocates after construction.
///
/// Rules: bytes outside a frame are skipped until '#'; a '#' always starts a new frame
/// (the unfinished one counts as truncated); the address must be 'a'..'z', the command
/// a letter and every payload/CRC character in ['=', '|'] (else bad_char); 170 bytes
/// without '\r' is overlong; at '\r' the payload length and CRC are checked, then the
/// address filter. After a rejection the decoder hunts for the next '#'.
class FrameDecoder {
 public:
  /// Creates a decoder in the hunting state with zeroed counters.
  explicit FrameDecoder(const FrameDecoderParams& params = {});

  /// Consumes bytes from [data, data + size) up to and including the end of the next
  /// accepted frame, or all of them if none completes; returns the number consumed.
  /// After it returns, has_frame() tells whether frame() holds a newly accepted frame
  /// (valid until the next call of Push or Feed). `data` may be null when size is 0.
  size_t Push(const uint8_t* data, size_t size);

  /// Consumes all of [data, data + size) and calls on_frame(const Frame&) for every
  /// accepted frame, in order. The callback must not call back into this decoder.
  template <typename OnFrame>
  void Feed(const uint8_t* data, size_t size, OnFrame&& on_frame) {
    while (size > 0) {
      const size_t used = Push(data, size);
      data += used;
      size -= used;
      if (has_frame_) on_frame(static_cast<const Frame&>(frame_));
    }
  }

  /// True when the last Push ended on an accepted frame.
  bool has_frame() const { return has_frame_; }
  /// The last accepted frame; meaningful only while has_frame() is true.
  const Frame& frame() const { return frame_; }
  /// The counters since construction or the last ResetStats().
  const FrameDecoderStats& stats() const { return stats_; }
  /// Zeroes the counters; the parse state is kept.
  void ResetStats() { stats_ = {}; }
  /// Drops any partial frame (not counted) and returns to hunting for '#'.
  void Reset();

 private:
  // Called at '\r': checks length, CRC and address; fills frame_ when accepted.
  bool FinishFrame();

  FrameDecoderParams params_;
  FrameDecoderStats stats_;
  std::array<uint8_t, kMaxFrameBytes> buf_{};
  size_t len_ = 0;        // bytes of the current frame in buf_ (0 = hunting)
  uint32_t sum_ = 0;      // running sum of buf_[0..len_) for the CRC
  bool has_frame_ = false;
  Frame frame_;
};

}  // namespace hexsim::wire::mk
