#include "bridge/wire/inputs_log.h"

#include <cstring>

#include "bridge/wire/check.h"

namespace hexsim::wire {
namespace {

void PutU8(std::vector<uint8_t>* out, uint8_t value) { out->push_back(value); }

void PutU16(std::vector<uint8_t>* out, uint16_t value) {
  for (int i = 0; i < 2; ++i) out->push_back(static_cast<uint8_t>(value >> (8 * i)));
}

void PutU32(std::vector<uint8_t>* out, uint32_t value) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<uint8_t>(value >> (8 * i)));
}

void PutU64(std::vector<uint8_t>* out, uint64_t value) {
  for (int i = 0; i < 8; ++i) out->push_back(static_cast<uint8_t>(value >> (8 * i)));
}

void PutBytes(std::vector<uint8_t>* out, const uint8_t* data, size_t size) {
  out->insert(out->end(), data, data + size);
}

// The payload size each fixed-size type must have; 0 for the variable ones.
bool PayloadSizeValid(InputRecordType type, uint32_t size) {
  switch (type) {
    case InputRecordType::kClock: return size == 0;
    case InputRecordType::kSerialRx: return true;
    case InputRecordType::kSerialRxFailed: return size == 5;
    case InputRecordType::kSerialTxFailed: return size == 13;
    case InputRecordType::kGsWake: return size == 1;
    case InputRecordType::kGsReceive: return size >= 3;
    case InputRecordType::kGsTxFailed: return size == 9;
    case InputRecordType::kStop: return size == 4;
  }
  return false;
}

}  // namespace

uint16_t ReadU16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }

uint32_t ReadU32(const uint8_t* p) {
  uint32_t value = 0;
  for (int i = 3; i >= 0; --i) value = (value << 8) | p[i];
  return value;
}

uint64_t ReadU64(const uint8_t* p) {
  uint64_t value = 0;
  for (int i = 7; i >= 0; --i) value = (value << 8) | p[i];
  return value;
}

const char* ToString(InputRecordType type) {
  switch (type) {
    case InputRecordType::kClock: return "clock";
    case InputRecordType::kSerialRx: return "serial_rx";
    case InputRecordType::kSerialRxFailed: return "serial_rx_failed";
    case InputRecordType::kSerialTxFailed: return "serial_tx_failed";
    case InputRecordType::kGsWake: return "gs_wake";
    case InputRecordType::kGsReceive: return "gs_receive";
    case InputRecordType::kGsTxFailed: return "gs_tx_failed";
    case InputRecordType::kStop: return "stop";
  }
  return "unknown";
}

std::vector<uint8_t> EncodeInputsHeader(const std::vector<InputHeaderEntry>& entries) {
  std::vector<uint8_t> out(kInputsLogMagic, kInputsLogMagic + sizeof(kInputsLogMagic));
  PutU32(&out, kInputsLogVersion);
  PutU32(&out, static_cast<uint32_t>(entries.size()));
  for (const auto& [name, value] : entries) {
    HEXSIM_CHECK(name.size() <= 0xffff);
    PutU16(&out, static_cast<uint16_t>(name.size()));
    PutBytes(&out, reinterpret_cast<const uint8_t*>(name.data()), name.size());
    PutU32(&out, static_cast<uint32_t>(value.size()));
    PutBytes(&out, reinterpret_cast<const uint8_t*>(value.data()), value.size());
  }
  return out;
}

void AppendInputRecord(InputRecordType type, int64_t t_us, const uint8_t* payload, size_t size,
                       std::vector<uint8_t>* out) {
  HEXSIM_CHECK(size <= kMaxInputPayloadBytes);
  PutU8(out, static_cast<uint8_t>(type));
  PutU64(out, static_cast<uint64_t>(t_us));
  PutU32(out, static_cast<uint32_t>(size));
  PutBytes(out, payload, size);
}

void AppendGsReceivePayload(const GsReceiveRecord& record, std::vector<uint8_t>* out) {
  PutU8(out, static_cast<uint8_t>((record.connected ? 1 : 0) | (record.has_verdicts ? 2 : 0)));
  if (record.has_verdicts) {
    HEXSIM_CHECK(record.verdicts.counts.size() <= 0xff);
    PutU8(out, static_cast<uint8_t>(record.verdicts.counts.size()));
    for (uint64_t count : record.verdicts.counts) PutU64(out, count);
  }
  HEXSIM_CHECK(record.packets.size() <= 0xffff);
  PutU16(out, static_cast<uint16_t>(record.packets.size()));
  for (const std::vector<uint8_t>& packet : record.packets) {
    HEXSIM_CHECK(packet.size() <= 0xffff);
    PutU16(out, static_cast<uint16_t>(packet.size()));
    PutBytes(out, packet.data(), packet.size());
  }
}

bool DecodeGsReceivePayload(const uint8_t* payload, size_t size, GsReceiveRecord* out, std::string* why) {
  const uint8_t* p = payload;
  const uint8_t* end = payload + size;
  auto need = [&](size_t bytes, const char* what) {
    if (static_cast<size_t>(end - p) >= bytes) return true;
    *why = std::string("the record ends inside its ") + what;
    return false;
  };
  if (!need(1, "flags")) return false;
  const uint8_t flags = *p++;
  if ((flags & ~3u) != 0) {
    *why = "flags " + std::to_string(flags) + " has unknown bits";
    return false;
  }
  out->connected = (flags & 1) != 0;
  out->has_verdicts = (flags & 2) != 0;
  out->verdicts.counts.clear();
  if (out->has_verdicts) {
    if (!need(1, "verdict count")) return false;
    const size_t n = *p++;
    if (!need(8 * n, "verdict counters")) return false;
    for (size_t i = 0; i < n; ++i, p += 8) out->verdicts.counts.push_back(ReadU64(p));
  }
  if (!need(2, "packet count")) return false;
  const size_t count = ReadU16(p);
  p += 2;
  out->packets.resize(count);
  for (size_t i = 0; i < count; ++i) {
    if (!need(2, "packet length")) return false;
    const size_t bytes = ReadU16(p);
    p += 2;
    if (!need(bytes, "packet")) return false;
    out->packets[i].assign(p, p + bytes);
    p += bytes;
  }
  if (p != end) {
    *why = std::to_string(end - p) + " bytes after the last packet";
    return false;
  }
  return true;
}

// ---- Reading ----

InputLogReader::InputLogReader(std::vector<uint8_t> bytes) : bytes_(std::move(bytes)) {
  const size_t n = bytes_.size();
  auto fail = [&](size_t offset, const std::string& why) {
    error_ = "byte " + std::to_string(offset) + ": " + why;
  };
  if (n < kInputsLogPreambleBytes) {
    fail(0, "the file is " + std::to_string(n) + " bytes, shorter than the " +
                std::to_string(kInputsLogPreambleBytes) + "-byte preamble of an inputs.log");
    return;
  }
  if (std::memcmp(bytes_.data(), kInputsLogMagic, sizeof(kInputsLogMagic)) != 0) {
    fail(0, "not an inputs.log (the magic \"HXINPUTS\" is missing)");
    return;
  }
  const uint32_t version = ReadU32(bytes_.data() + 8);
  if (version != kInputsLogVersion) {
    fail(8, "format version " + std::to_string(version) + ", this hexfsw reads version " +
                std::to_string(kInputsLogVersion));
    return;
  }
  const uint32_t count = ReadU32(bytes_.data() + 12);
  size_t pos = kInputsLogPreambleBytes;
  for (uint32_t i = 0; i < count; ++i) {
    if (n - pos < 2) {
      fail(pos, "the header ends inside entry " + std::to_string(i));
      return;
    }
    const uint16_t name_size = ReadU16(bytes_.data() + pos);
    if (n - pos - 2 < name_size + 4u) {
      fail(pos, "the header ends inside entry " + std::to_string(i));
      return;
    }
    std::string name(reinterpret_cast<const char*>(bytes_.data() + pos + 2), name_size);
    pos += 2 + name_size;
    const uint32_t value_size = ReadU32(bytes_.data() + pos);
    if (n - pos - 4 < value_size) {
      fail(pos, "the header ends inside the value of '" + name + "' (" + std::to_string(value_size) +
                    " bytes announced)");
      return;
    }
    std::string value(reinterpret_cast<const char*>(bytes_.data() + pos + 4), value_size);
    pos += 4 + value_size;
    header_.emplace_back(std::move(name), std::move(value));
  }
  pos_ = pos;
}

std::string InputLogReader::HeaderValue(const std::string& name) const {
  for (const auto& [key, value] : header_) {
    if (key == name) return value;
  }
  return "";
}

bool InputLogReader::ParseNext() {
  if (!ok() || truncated_) return false;
  const size_t n = bytes_.size();
  if (pos_ == n) return false;
  if (n - pos_ < kInputRecordHeaderBytes) {
    truncated_ = true;
    return false;
  }
  const uint8_t* p = bytes_.data() + pos_;
  const uint8_t type = p[0];
  const uint32_t size = ReadU32(p + 9);
  if (type < static_cast<uint8_t>(InputRecordType::kClock) ||
      type > static_cast<uint8_t>(InputRecordType::kStop)) {
    error_ = "byte " + std::to_string(pos_) + ": unknown record type " + std::to_string(type);
    return false;
  }
  const auto record_type = static_cast<InputRecordType>(type);
  if (size > kMaxInputPayloadBytes || !PayloadSizeValid(record_type, size)) {
    error_ = "byte " + std::to_string(pos_) + ": a " + ToString(record_type) + " record of " +
             std::to_string(size) + " payload bytes";
    return false;
  }
  if (n - pos_ - kInputRecordHeaderBytes < size) {
    truncated_ = true;
    return false;
  }
  next_.type = record_type;
  next_.t_us = static_cast<int64_t>(ReadU64(p + 1));
  next_.payload = p + kInputRecordHeaderBytes;
  next_.size = size;
  next_.offset = pos_;
  have_next_ = true;
  return true;
}

bool InputLogReader::Peek(InputRecord* record) {
  if (!have_next_ && !ParseNext()) return false;
  *record = next_;
  return true;
}

void InputLogReader::Consume() {
  HEXSIM_CHECK(have_next_);
  pos_ = next_.offset + kInputRecordHeaderBytes + next_.size;
  have_next_ = false;
}

}  // namespace hexsim::wire
