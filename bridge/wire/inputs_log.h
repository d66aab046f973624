// inputs.log: everything hexfsw received from outside, in the order it received it, so
// that `hexfsw --replay` can run the same code on it again (docs/inputs_log.md is the
// reader's specification; docs/replay.md the replay). The format, its encoder pieces and
// a reader; hexfsw writes it (fsw/inputs_log.h), `hexsim replay` rewrites its camera
// packets.
//
// Layout, little-endian throughout:
//   file   = magic "HXINPUTS" (8 bytes), u32 format version (1), header, record*
//   header = u32 entry count, then per entry: u16 name length, name, u32 value length,
//            value (UTF-8 text: the effective configuration, the version, the devices)
//   record = u8 type, i64 time [us, hexfsw's clock], u32 payload length, payload
// The record types and their payloads are those of InputRecordType. A record is written
// whole or not at all; a file cut short (a crash) ends with at most one partial record.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace hexsim::wire {

/// The first 8 bytes of every inputs.log.
constexpr char kInputsLogMagic[8] = {'H', 'X', 'I', 'N', 'P', 'U', 'T', 'S'};
/// The format version this code writes and reads.
constexpr uint32_t kInputsLogVersion = 1;
/// Bytes before the first header entry: magic, version, entry count.
constexpr size_t kInputsLogPreambleBytes = 16;
/// Bytes of a record before its payload: type, time, payload length.
constexpr size_t kInputRecordHeaderBytes = 13;
/// The largest payload a reader accepts (larger is corruption).
constexpr uint32_t kMaxInputPayloadBytes = 1u << 20;

/// What a record holds. Its time is the clock reading it was stamped with: the reading
/// itself for kClock and kSerialRx, the vehicle time of the call for kGsReceive, and the
/// newest reading before it for the other types (which read no clock).
enum class InputRecordType : uint8_t {
  /// A clock reading used other than to stamp serial bytes (the loop's timeouts, the
  /// stop, the start of the loop). Payload: none.
  kClock = 1,
  /// One read of the serial line: the bytes read (possibly none), stamped with the
  /// reading taken right after the read, the time of every frame in them.
  kSerialRx = 2,
  /// A read of the serial line that failed. Payload: u8 status (2: disconnected,
  /// 3: error), i32 errno.
  kSerialRxFailed = 3,
  /// A write to the serial line that failed. Payload: u64 ordinal of the write among all
  /// serial writes (0 = the first), u8 status (1: timed out, 2: disconnected, 3: error),
  /// i32 errno.
  kSerialTxFailed = 4,
  /// A wait that found the Ground Station link readable (packets read on arrival only).
  /// Payload: u8 1 when the serial line was readable too, else 0.
  kGsWake = 5,
  /// One receive from the Ground Station link (every Drain, also when nothing came).
  /// Payload: u8 flags (bit 0: connected afterwards; bit 1: the verdict counters follow),
  /// [u8 n, n x u64: the verdict counters, see InputVerdicts], u16 packet count, per
  /// packet u16 length and the packet, unsigned (its signature checked and removed).
  kGsReceive = 6,
  /// A packet the Ground Station link refused to send. Payload: u64 ordinal of the send
  /// among all sends (0 = the first), u8 1 when still connected afterwards, else 0.
  kGsTxFailed = 7,
  /// The stop signal as the loop saw it. Payload: i32 signal number.
  kStop = 8,
};

/// The name of a record type ("clock", "serial_rx", ...), "unknown" for another value.
const char* ToString(InputRecordType type);

/// The counters of rejected packets and refused peers the Ground Station link kept: the
/// outcome of the signature, rate and peer checks, which replay cannot redo without the
/// key. Order in a kGsReceive record: the rejected counts by wire::gs::DecodeStatus
/// (index 1 up to kCount - 1), then newcomers_dropped, connections_refused,
/// peer_replacements.
struct InputVerdicts {
  std::vector<uint64_t> counts;  ///< in the order above
  bool operator==(const InputVerdicts& other) const { return counts == other.counts; }
  bool operator!=(const InputVerdicts& other) const { return !(*this == other); }
};

/// One header entry: name and text value.
using InputHeaderEntry = std::pair<std::string, std::string>;

/// The encoded header: magic, version and the entries in order.
std::vector<uint8_t> EncodeInputsHeader(const std::vector<InputHeaderEntry>& entries);

/// One record, decoded.
struct InputRecord {
  InputRecordType type = InputRecordType::kClock;
  int64_t t_us = 0;                ///< its time
  const uint8_t* payload = nullptr;  ///< into the reader's buffer
  uint32_t size = 0;               ///< payload bytes
  size_t offset = 0;               ///< byte offset of the record in the file
};

/// Appends one record (type, time, payload length, `size` payload bytes) to `*out`.
void AppendInputRecord(InputRecordType type, int64_t t_us, const uint8_t* payload, size_t size,
                       std::vector<uint8_t>* out);

/// The payload of a kGsReceive record, decoded.
struct GsReceiveRecord {
  bool connected = false;      ///< connected after the receive
  bool has_verdicts = false;   ///< the verdict counters changed (and follow)
  InputVerdicts verdicts;      ///< when has_verdicts
  std::vector<std::vector<uint8_t>> packets;  ///< each packet, unsigned, as received
};

/// Appends the payload of `record` to `*out`. Preconditions (checked, abort): at most
/// 255 verdict counters, 65535 packets, 65535 bytes per packet.
void AppendGsReceivePayload(const GsReceiveRecord& record, std::vector<uint8_t>* out);

/// Decodes a kGsReceive payload of `size` bytes; false (with `*why` saying what is
/// wrong) when it is malformed. Does not decode the packets.
bool DecodeGsReceivePayload(const uint8_t* payload, size_t size, GsReceiveRecord* out, std::string* why);

/// Reads an inputs.log held in memory. Never throws on the file's content: a problem
/// is reported by error() with its byte offset.
class InputLogReader {
 public:
  /// Parses the preamble and header of `bytes` (the whole file). ok() tells whether
  /// they were whole and valid; error() says what is wrong and where.
  explicit InputLogReader(std::vector<uint8_t> bytes);

  /// True when the preamble and header were valid and no record so far was corrupt.
  bool ok() const { return error_.empty(); }
  /// What is wrong ("byte 1234: ..."), empty when nothing is.
  const std::string& error() const { return error_; }
  /// The header entries, in file order.
  const std::vector<InputHeaderEntry>& header() const { return header_; }
  /// The value of header entry `name`, empty when absent.
  std::string HeaderValue(const std::string& name) const;

  /// The next record without consuming it; false at the end of the records or when
  /// the next one is corrupt or cut short (then ok() or truncated() says which).
  bool Peek(InputRecord* record);
  /// Consumes the record Peek returned.
  void Consume();
  /// True when the file ends inside a record: the bytes after the last whole record
  /// start at truncated_offset().
  bool truncated() const { return truncated_; }
  /// Byte offset of the partial record at the end (see truncated()).
  size_t truncated_offset() const { return pos_; }
  /// Byte offset of the next record.
  size_t offset() const { return pos_; }
  /// File size in bytes.
  size_t size() const { return bytes_.size(); }

 private:
  bool ParseNext();

  std::vector<uint8_t> bytes_;
  std::vector<InputHeaderEntry> header_;
  std::string error_;
  size_t pos_ = 0;
  bool truncated_ = false;
  bool have_next_ = false;
  InputRecord next_;
};

/// Reads a little-endian value at `p`.
uint16_t ReadU16(const uint8_t* p);
uint32_t ReadU32(const uint8_t* p);  ///< see ReadU16
uint64_t ReadU64(const uint8_t* p);  ///< see ReadU16

}  // namespace hexsim::wire
