#include "sim/app/mcap_writer.h"

#include <zstd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace hexsim::app {
namespace {

// Magic and record opcodes of the MCAP specification (https://mcap.dev/spec, "Magic"
// and "Records").
constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};
constexpr uint8_t kOpHeader = 0x01;
constexpr uint8_t kOpFooter = 0x02;
constexpr uint8_t kOpSchema = 0x03;
constexpr uint8_t kOpChannel = 0x04;
constexpr uint8_t kOpMessage = 0x05;
constexpr uint8_t kOpChunk = 0x06;
constexpr uint8_t kOpMessageIndex = 0x07;
constexpr uint8_t kOpChunkIndex = 0x08;
constexpr uint8_t kOpStatistics = 0x0B;
constexpr uint8_t kOpMetadata = 0x0C;
constexpr uint8_t kOpMetadataIndex = 0x0D;
constexpr uint8_t kOpSummaryOffset = 0x0E;
constexpr uint8_t kOpDataEnd = 0x0F;
// A record's opcode (1 byte) and content length (uint64).
constexpr uint64_t kRecordPrefixBytes = 9;

// The CRC-32 table of the reflected polynomial 0xEDB88320, one byte at a time.
std::array<uint32_t, 256> MakeCrcTable() {
  std::array<uint32_t, 256> table{};
  for (uint32_t n = 0; n < 256; ++n) {
    uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1u) != 0 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[n] = c;
  }
  return table;
}

// Little-endian serialisation of the specification's field types.
void PutU8(std::string* s, uint8_t v) { s->push_back(static_cast<char>(v)); }
void PutU16(std::string* s, uint16_t v) {
  for (int i = 0; i < 2; ++i) s->push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void PutU32(std::string* s, uint32_t v) {
  for (int i = 0; i < 4; ++i) s->push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void PutU64(std::string* s, uint64_t v) {
  for (int i = 0; i < 8; ++i) s->push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
uint32_t CheckedU32(size_t n) {
  if (n > std::numeric_limits<uint32_t>::max()) {
    throw std::runtime_error("MCAP field longer than 4 GiB");
  }
  return static_cast<uint32_t>(n);
}
// String and Bytes: uint32 length, then the bytes.
void PutString(std::string* s, const std::string& v) {
  PutU32(s, CheckedU32(v.size()));
  s->append(v);
}
// Map<string, string>: uint32 byte length of the entries, then key, value, ...
void PutStringMap(std::string* s, const std::map<std::string, std::string>& m) {
  std::string entries;
  for (const auto& [key, value] : m) {
    PutString(&entries, key);
    PutString(&entries, value);
  }
  PutU32(s, CheckedU32(entries.size()));
  s->append(entries);
}
// The error of a failed write to the stream: the reason the system gave.
std::runtime_error WriteError(const char* what) {
  return std::runtime_error(std::string("cannot ") + what + " the MCAP file: " + std::strerror(errno));
}
// One record: opcode, uint64 content length, content.
std::string Record(uint8_t opcode, const std::string& content) {
  std::string r;
  r.reserve(kRecordPrefixBytes + content.size());
  PutU8(&r, opcode);
  PutU64(&r, content.size());
  r.append(content);
  return r;
}

}  // namespace

uint32_t Crc32(const void* data, size_t size, uint32_t crc) {
  static const std::array<uint32_t, 256> table = MakeCrcTable();
  const auto* bytes = static_cast<const uint8_t*>(data);
  uint32_t c = ~crc;
  for (size_t i = 0; i < size; ++i) c = table[(c ^ bytes[i]) & 0xFFu] ^ (c >> 8);
  return ~c;
}

McapWriter::McapWriter(std::FILE* out, const McapWriterParams& params)
    : out_(out), params_(params) {
  if (params_.compression != "zstd" && !params_.compression.empty()) {
    throw std::invalid_argument("MCAP compression must be \"zstd\" or \"\", got \"" +
                                params_.compression + "\"");
  }
  if (params_.chunk_size_bytes == 0) throw std::invalid_argument("MCAP chunk size must be > 0");
  // Magic, then Header: profile, library.
  std::string header;
  PutString(&header, params_.profile);
  PutString(&header, params_.library);
  WriteBytes(std::string(kMagic, sizeof(kMagic)) + Record(kOpHeader, header));
}

uint16_t McapWriter::AddSchema(const std::string& name, const std::string& encoding,
                               const std::string& data) {
  if (schema_records_.size() >= std::numeric_limits<uint16_t>::max()) {
    throw std::invalid_argument("MCAP file has too many schemas");
  }
  // Schema: id (uint16, 0 is reserved for "no schema"), name, encoding, data.
  const auto id = static_cast<uint16_t>(schema_records_.size() + 1);
  std::string content;
  PutU16(&content, id);
  PutString(&content, name);
  PutString(&content, encoding);
  PutString(&content, data);
  schema_records_.push_back(Record(kOpSchema, content));
  WriteBytes(schema_records_.back());
  return id;
}

uint16_t McapWriter::AddChannel(uint16_t schema_id, const std::string& topic,
                                const std::string& message_encoding,
                                const std::map<std::string, std::string>& metadata) {
  if (schema_id > schema_records_.size()) {
    throw std::invalid_argument("MCAP channel " + topic + ": no schema " +
                                std::to_string(schema_id));
  }
  if (channel_records_.size() >= std::numeric_limits<uint16_t>::max()) {
    throw std::invalid_argument("MCAP file has too many channels");
  }
  // Channel: id, schema_id, topic, message_encoding, metadata.
  const auto id = static_cast<uint16_t>(channel_records_.size());
  std::string content;
  PutU16(&content, id);
  PutU16(&content, schema_id);
  PutString(&content, topic);
  PutString(&content, message_encoding);
  PutStringMap(&content, metadata);
  channel_records_.push_back(Record(kOpChannel, content));
  channel_message_counts_.push_back(0);
  WriteBytes(channel_records_.back());
  return id;
}

void McapWriter::AddMetadata(const std::string& name,
                             const std::map<std::string, std::string>& values) {
  // Metadata: name, metadata; indexed by offset, length and name.
  std::string content;
  PutString(&content, name);
  PutStringMap(&content, values);
  const std::string record = Record(kOpMetadata, content);
  metadata_indexes_.push_back({position_, record.size(), name});
  WriteBytes(record);
}

void McapWriter::WriteMessage(uint16_t channel_id, uint64_t log_time_ns,
                              uint64_t publish_time_ns, const std::string& data) {
  if (channel_id >= channel_records_.size()) {
    throw std::invalid_argument("MCAP message on unknown channel " + std::to_string(channel_id));
  }
  // Message: channel_id, sequence (uint32), log_time, publish_time, data (to the end).
  const uint64_t content_size = 2 + 4 + 8 + 8 + data.size();
  const uint64_t offset = chunk_records_.size();
  chunk_records_.reserve(offset + kRecordPrefixBytes + content_size);
  PutU8(&chunk_records_, kOpMessage);
  PutU64(&chunk_records_, content_size);
  PutU16(&chunk_records_, channel_id);
  PutU32(&chunk_records_, static_cast<uint32_t>(channel_message_counts_[channel_id]));
  PutU64(&chunk_records_, log_time_ns);
  PutU64(&chunk_records_, publish_time_ns);
  chunk_records_.append(data);
  chunk_message_index_[channel_id].emplace_back(log_time_ns, offset);

  // The time spans of the open chunk and of the file.
  if (offset == 0) {
    chunk_start_ns_ = chunk_end_ns_ = log_time_ns;
  } else {
    chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
    chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  }
  if (message_count_ == 0) {
    start_time_ns_ = end_time_ns_ = log_time_ns;
  } else {
    start_time_ns_ = std::min(start_time_ns_, log_time_ns);
    end_time_ns_ = std::max(end_time_ns_, log_time_ns);
  }
  ++message_count_;
  ++channel_message_counts_[channel_id];
  if (chunk_records_.size() >= params_.chunk_size_bytes) WriteChunk();
}

void McapWriter::WriteChunk() {
  if (chunk_records_.empty()) return;
  // The records compressed as one zstd frame, or stored as they are.
  std::string compressed;
  const std::string* body = &chunk_records_;
  if (params_.compression == "zstd") {
    compressed.resize(ZSTD_compressBound(chunk_records_.size()));
    const size_t n = ZSTD_compress(compressed.data(), compressed.size(), chunk_records_.data(),
                                   chunk_records_.size(), params_.zstd_level);
    if (ZSTD_isError(n) != 0) {
      throw std::runtime_error(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
    }
    compressed.resize(n);
    body = &compressed;
  }
  // Chunk: message_start_time, message_end_time, uncompressed_size, uncompressed_crc,
  // compression, records (uint64 length, then the bytes).
  std::string content;
  content.reserve(8 * 4 + 4 + 4 + params_.compression.size() + body->size());
  PutU64(&content, chunk_start_ns_);
  PutU64(&content, chunk_end_ns_);
  PutU64(&content, chunk_records_.size());
  PutU32(&content, Crc32(chunk_records_.data(), chunk_records_.size()));
  PutString(&content, params_.compression);
  PutU64(&content, body->size());
  content.append(*body);

  ChunkIndexEntry index;
  index.start_time_ns = chunk_start_ns_;
  index.end_time_ns = chunk_end_ns_;
  index.chunk_offset = position_;
  index.chunk_length = kRecordPrefixBytes + content.size();
  index.compressed_size = body->size();
  index.uncompressed_size = chunk_records_.size();
  WriteBytes(Record(kOpChunk, content));

  // One Message Index per channel of the chunk: channel_id, then (log_time, offset)
  // pairs as an array with a uint32 byte length; offsets into the uncompressed records.
  const uint64_t indexes_start = position_;
  for (const auto& [channel_id, entries] : chunk_message_index_) {
    std::string record_content;
    PutU16(&record_content, channel_id);
    PutU32(&record_content, CheckedU32(entries.size() * 16));
    for (const auto& [log_time_ns, offset] : entries) {
      PutU64(&record_content, log_time_ns);
      PutU64(&record_content, offset);
    }
    index.message_index_offsets[channel_id] = position_;
    WriteBytes(Record(kOpMessageIndex, record_content));
  }
  index.message_index_length = position_ - indexes_start;
  chunk_indexes_.push_back(std::move(index));
  uncompressed_chunk_bytes_ += chunk_records_.size();
  chunk_records_.clear();
  chunk_message_index_.clear();
}

McapWriteSummary McapWriter::Close() {
  if (closed_) throw std::logic_error("McapWriter::Close called twice");
  WriteChunk();

  // Data End: the CRC-32 of the data section (every byte so far, magic included).
  std::string data_end;
  PutU32(&data_end, data_crc_);
  WriteBytes(Record(kOpDataEnd, data_end));
  in_summary_ = true;

  // The summary section, one group of records after another, each group's place kept
  // for its Summary Offset record.
  const uint64_t summary_start = position_;
  std::vector<std::pair<uint8_t, std::pair<uint64_t, uint64_t>>> groups;
  auto write_group = [&](uint8_t opcode, const std::vector<std::string>& records) {
    if (records.empty()) return;
    const uint64_t start = position_;
    for (const std::string& r : records) WriteBytes(r);
    groups.push_back({opcode, {start, position_ - start}});
  };
  write_group(kOpSchema, schema_records_);
  write_group(kOpChannel, channel_records_);

  // Statistics: message_count, schema_count, channel_count, attachment_count,
  // metadata_count, chunk_count, message_start_time, message_end_time,
  // channel_message_counts (Map<uint16, uint64>).
  std::string stats;
  PutU64(&stats, message_count_);
  PutU16(&stats, static_cast<uint16_t>(schema_records_.size()));
  PutU32(&stats, static_cast<uint32_t>(channel_records_.size()));
  PutU32(&stats, 0);
  PutU32(&stats, static_cast<uint32_t>(metadata_indexes_.size()));
  PutU32(&stats, static_cast<uint32_t>(chunk_indexes_.size()));
  PutU64(&stats, start_time_ns_);
  PutU64(&stats, end_time_ns_);
  std::string counts;
  for (size_t id = 0; id < channel_message_counts_.size(); ++id) {
    PutU16(&counts, static_cast<uint16_t>(id));
    PutU64(&counts, channel_message_counts_[id]);
  }
  PutU32(&stats, CheckedU32(counts.size()));
  stats.append(counts);
  write_group(kOpStatistics, {Record(kOpStatistics, stats)});

  // Metadata Index: offset, length, name.
  std::vector<std::string> metadata_index_records;
  for (const MetadataIndexEntry& m : metadata_indexes_) {
    std::string content;
    PutU64(&content, m.offset);
    PutU64(&content, m.length);
    PutString(&content, m.name);
    metadata_index_records.push_back(Record(kOpMetadataIndex, content));
  }
  write_group(kOpMetadataIndex, metadata_index_records);

  // Chunk Index: message_start_time, message_end_time, chunk_start_offset,
  // chunk_length, message_index_offsets (Map<uint16, uint64>), message_index_length,
  // compression, compressed_size, uncompressed_size.
  std::vector<std::string> chunk_index_records;
  for (const ChunkIndexEntry& c : chunk_indexes_) {
    std::string content;
    PutU64(&content, c.start_time_ns);
    PutU64(&content, c.end_time_ns);
    PutU64(&content, c.chunk_offset);
    PutU64(&content, c.chunk_length);
    std::string offsets;
    for (const auto& [channel_id, offset] : c.message_index_offsets) {
      PutU16(&offsets, channel_id);
      PutU64(&offsets, offset);
    }
    PutU32(&content, CheckedU32(offsets.size()));
    content.append(offsets);
    PutU64(&content, c.message_index_length);
    PutString(&content, params_.compression);
    PutU64(&content, c.compressed_size);
    PutU64(&content, c.uncompressed_size);
    chunk_index_records.push_back(Record(kOpChunkIndex, content));
  }
  write_group(kOpChunkIndex, chunk_index_records);

  // Summary Offset section: group_opcode, group_start, group_length per group.
  const uint64_t summary_offset_start = position_;
  for (const auto& [opcode, span] : groups) {
    std::string content;
    PutU8(&content, opcode);
    PutU64(&content, span.first);
    PutU64(&content, span.second);
    WriteBytes(Record(kOpSummaryOffset, content));
  }

  // Footer: summary_start, summary_offset_start, summary_crc. The CRC covers the
  // summary and summary offset sections and the Footer up to its summary_crc field.
  std::string footer_head;
  PutU8(&footer_head, kOpFooter);
  PutU64(&footer_head, 8 + 8 + 4);
  PutU64(&footer_head, summary_start);
  PutU64(&footer_head, summary_offset_start);
  const uint32_t summary_crc = Crc32(footer_head.data(), footer_head.size(), summary_crc_);
  std::string footer = footer_head;
  PutU32(&footer, summary_crc);
  footer.append(kMagic, sizeof(kMagic));
  WriteBytes(footer);
  if (std::fflush(out_) != 0) throw WriteError("flush");
  closed_ = true;

  McapWriteSummary summary;
  summary.file_size_bytes = position_;
  summary.message_count = message_count_;
  summary.chunk_count = static_cast<uint32_t>(chunk_indexes_.size());
  summary.schema_count = static_cast<uint16_t>(schema_records_.size());
  summary.channel_count = static_cast<uint32_t>(channel_records_.size());
  summary.uncompressed_chunk_bytes = uncompressed_chunk_bytes_;
  summary.message_start_time_ns = start_time_ns_;
  summary.message_end_time_ns = end_time_ns_;
  return summary;
}

void McapWriter::WriteBytes(const std::string& bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), out_) != bytes.size()) throw WriteError("write");
  position_ += bytes.size();
  data_crc_ = Crc32(bytes.data(), bytes.size(), data_crc_);
  if (in_summary_) summary_crc_ = Crc32(bytes.data(), bytes.size(), summary_crc_);
}

}  // namespace hexsim::app
