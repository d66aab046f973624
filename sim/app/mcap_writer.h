// An MCAP file writer (MCAP format version 0, https://mcap.dev/spec), written from the
// public specification: chunked, zstd-compressed (libzstd) or uncompressed, with message
// indexes, a summary section (schemas, channels, statistics, metadata and chunk
// indexes) and summary offsets, so that a viewer seeks without reading the whole file.
//
// File layout as written:
//   magic, Header,
//   data section: Schema and Channel records (as added), Metadata records (as added),
//                 per chunk: Chunk, then one Message Index per channel in the chunk,
//   Data End (CRC-32 of every byte before it, magic included),
//   summary section: Schemas, Channels, Statistics, Metadata Indexes, Chunk Indexes,
//   summary offset section: one Summary Offset per group above,
//   Footer (summary CRC-32: the summary and summary offset sections and the Footer's
//           opcode, length and first two fields), magic.
// All integers are little-endian. CRC-32 is the ISO-HDLC one (zlib's, reflected
// polynomial 0xEDB88320); a chunk's CRC covers its uncompressed records.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace hexsim::app {

/// Parameters of an McapWriter.
struct McapWriterParams {
  /// A chunk is closed once its uncompressed records reach this size [bytes].
  uint64_t chunk_size_bytes = 4u << 20;
  /// "zstd" or "" (uncompressed chunks).
  std::string compression = "zstd";
  /// zstd compression level (1 fastest .. 19 smallest).
  int zstd_level = 3;
  /// The Header's profile ("" for none: the channels say their encodings).
  std::string profile;
  /// The Header's library: who wrote the file.
  std::string library = "hexsim";
};

/// What an McapWriter wrote, returned by Close().
struct McapWriteSummary {
  uint64_t file_size_bytes = 0;           ///< every byte written, both magics included
  uint64_t message_count = 0;             ///< Message records, all channels
  uint32_t chunk_count = 0;               ///< Chunk records
  uint16_t schema_count = 0;              ///< Schema records (ids 1 .. schema_count)
  uint32_t channel_count = 0;             ///< Channel records (ids 0 .. channel_count - 1)
  uint64_t uncompressed_chunk_bytes = 0;  ///< the chunks' records before compression
  uint64_t message_start_time_ns = 0;     ///< earliest log time (0 without messages) [ns]
  uint64_t message_end_time_ns = 0;       ///< latest log time (0 without messages) [ns]
};

/// CRC-32 (ISO-HDLC, as zlib and the MCAP specification use) of `size` bytes at `data`,
/// continuing from `crc` (0 to start).
uint32_t Crc32(const void* data, size_t size, uint32_t crc = 0);

/// Writes one MCAP file to an open stream. Add schemas and channels, then messages in
/// any order (in log-time order gives chunks that do not overlap in time, which
/// viewers read fastest), then Close(). Throws std::runtime_error when the stream
/// cannot be written (its message gives the system's reason, such as "No space left on
/// device") or compression fails; a writer that threw, or that is destroyed
/// before Close(), leaves an incomplete file that the caller must discard.
class McapWriter {
 public:
  /// Writes the magic and the Header to `out` (an open binary stream, positioned at
  /// its start; not owned, not closed). Throws std::invalid_argument when
  /// `params.compression` is neither "zstd" nor "" or chunk_size_bytes is 0.
  McapWriter(std::FILE* out, const McapWriterParams& params);
  /// Not copyable: a copy would write the same file's records twice.
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Adds a Schema (`encoding` such as "jsonschema", `data` its text) and returns its
  /// id (1, 2, ...). Written into the data section now and into the summary.
  uint16_t AddSchema(const std::string& name, const std::string& encoding,
                     const std::string& data);
  /// Adds a Channel on `topic` whose messages have `message_encoding` (such as "json")
  /// and follow schema `schema_id` (0: none), and returns its id (0, 1, ...). Throws
  /// std::invalid_argument when `schema_id` was not returned by AddSchema.
  uint16_t AddChannel(uint16_t schema_id, const std::string& topic,
                      const std::string& message_encoding,
                      const std::map<std::string, std::string>& metadata = {});
  /// Adds a Metadata record `name` with `values`, indexed in the summary.
  void AddMetadata(const std::string& name, const std::map<std::string, std::string>& values);
  /// Adds one message of `channel_id` logged at `log_time_ns` and published at
  /// `publish_time_ns`; its sequence number counts the channel's messages from 0.
  /// Throws std::invalid_argument for an unknown channel.
  void WriteMessage(uint16_t channel_id, uint64_t log_time_ns, uint64_t publish_time_ns,
                    const std::string& data);
  /// Writes the last chunk, Data End, the summary, the summary offsets, the Footer and
  /// the closing magic, flushes the stream and returns what was written. Throws
  /// std::logic_error when called twice.
  McapWriteSummary Close();

 private:
  struct ChunkIndexEntry {
    uint64_t start_time_ns = 0;
    uint64_t end_time_ns = 0;
    uint64_t chunk_offset = 0;
    uint64_t chunk_length = 0;
    std::map<uint16_t, uint64_t> message_index_offsets;
    uint64_t message_index_length = 0;
    uint64_t compressed_size = 0;
    uint64_t uncompressed_size = 0;
  };
  struct MetadataIndexEntry {
    uint64_t offset = 0;
    uint64_t length = 0;
    std::string name;
  };

  void WriteBytes(const std::string& bytes);
  void WriteChunk();

  std::FILE* out_;
  McapWriterParams params_;
  bool closed_ = false;
  uint64_t position_ = 0;      ///< bytes written so far
  uint32_t data_crc_ = 0;      ///< CRC-32 of every byte written so far
  bool in_summary_ = false;    ///< past Data End: bytes go into summary_crc_ too
  uint32_t summary_crc_ = 0;   ///< CRC-32 of every byte from the summary's start
  std::vector<std::string> schema_records_;   ///< serialised, for the summary
  std::vector<std::string> channel_records_;  ///< serialised, for the summary
  std::vector<uint64_t> channel_message_counts_;
  std::vector<ChunkIndexEntry> chunk_indexes_;
  std::vector<MetadataIndexEntry> metadata_indexes_;
  uint64_t message_count_ = 0;
  uint64_t start_time_ns_ = 0;
  uint64_t end_time_ns_ = 0;
  uint64_t uncompressed_chunk_bytes_ = 0;
  // The open chunk: its records, its time span and per channel (log time, offset).
  std::string chunk_records_;
  uint64_t chunk_start_ns_ = 0;
  uint64_t chunk_end_ns_ = 0;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_message_index_;
};

}  // namespace hexsim::app
