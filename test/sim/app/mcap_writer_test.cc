// McapWriter: files read back by a small reader written here from the specification
// (records, CRCs, chunk contents, message indexes, the summary and its offsets).
#include "sim/app/mcap_writer.h"

#include <gtest/gtest.h>
#include <zstd.h>

#include <cstdio>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace hexsim::app {
namespace {

// Little-endian reads from a byte string.
uint64_t Le(const std::string& s, size_t at, int bytes) {
  uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | static_cast<uint8_t>(s.at(at + i));
  return v;
}
std::string Str(const std::string& s, size_t* at) {
  const uint64_t n = Le(s, *at, 4);
  std::string v = s.substr(*at + 4, n);
  *at += 4 + n;
  return v;
}

struct ParsedRecord {
  uint8_t opcode = 0;
  uint64_t offset = 0;   ///< of the opcode
  std::string content;
};

// The records of `bytes` from `begin` to `end`.
std::vector<ParsedRecord> Records(const std::string& bytes, size_t begin, size_t end) {
  std::vector<ParsedRecord> records;
  size_t at = begin;
  while (at < end) {
    ParsedRecord r;
    r.opcode = static_cast<uint8_t>(bytes.at(at));
    r.offset = at;
    const uint64_t n = Le(bytes, at + 1, 8);
    r.content = bytes.substr(at + 9, n);
    records.push_back(r);
    at += 9 + n;
  }
  EXPECT_EQ(at, end);
  return records;
}

struct Sent {
  uint16_t channel;
  uint64_t log_time_ns;
  std::string data;
};

// Writes `messages` on three channels with `params`, returns the file's bytes.
std::string WriteFile(const McapWriterParams& params, const std::vector<Sent>& messages) {
  std::FILE* f = std::tmpfile();
  EXPECT_NE(f, nullptr);
  {
    McapWriter writer(f, params);
    const uint16_t s1 = writer.AddSchema("a.A", "jsonschema", "{\"type\":\"object\"}");
    const uint16_t s2 = writer.AddSchema("b.B", "jsonschema", "{}");
    EXPECT_EQ(s1, 1);
    EXPECT_EQ(s2, 2);
    EXPECT_EQ(writer.AddChannel(s1, "/a", "json", {{"k", "v"}}), 0);
    EXPECT_EQ(writer.AddChannel(s2, "/b", "json"), 1);
    EXPECT_EQ(writer.AddChannel(s1, "/c", "json"), 2);
    writer.AddMetadata("run", {{"name", "test"}});
    for (const Sent& m : messages) writer.WriteMessage(m.channel, m.log_time_ns, m.log_time_ns, m.data);
    const McapWriteSummary summary = writer.Close();
    EXPECT_EQ(summary.message_count, messages.size());
    EXPECT_EQ(summary.channel_count, 3u);
    EXPECT_EQ(summary.schema_count, 2);
  }
  std::string bytes;
  std::rewind(f);
  char buffer[4096];
  size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof(buffer), f)) > 0) bytes.append(buffer, n);
  std::fclose(f);
  return bytes;
}

std::vector<Sent> SeededMessages(int count) {
  std::mt19937 rng(20);
  std::uniform_int_distribution<int> channel(0, 2);
  std::uniform_int_distribution<int> length(0, 120);
  std::vector<Sent> messages;
  for (int i = 0; i < count; ++i) {
    Sent m{static_cast<uint16_t>(channel(rng)), 1000u * static_cast<uint64_t>(i), ""};
    m.data = "{\"i\":" + std::to_string(i) + ",\"pad\":\"" + std::string(length(rng), 'x') + "\"}";
    messages.push_back(m);
  }
  return messages;
}

// Reads `bytes` back and checks every structure the writer promises.
void CheckFile(const std::string& bytes, const std::vector<Sent>& sent, const std::string& compression) {
  const std::string magic("\x89MCAP0\r\n", 8);
  ASSERT_GE(bytes.size(), 16u + 9 + 20);
  EXPECT_EQ(bytes.substr(0, 8), magic);
  EXPECT_EQ(bytes.substr(bytes.size() - 8), magic);

  // Footer: the last record before the closing magic.
  const size_t footer_at = bytes.size() - 8 - 9 - 20;
  ASSERT_EQ(static_cast<uint8_t>(bytes[footer_at]), 0x02);
  EXPECT_EQ(Le(bytes, footer_at + 1, 8), 20u);
  const uint64_t summary_start = Le(bytes, footer_at + 9, 8);
  const uint64_t summary_offset_start = Le(bytes, footer_at + 17, 8);
  const uint32_t summary_crc = static_cast<uint32_t>(Le(bytes, footer_at + 25, 4));
  EXPECT_EQ(summary_crc,
            Crc32(bytes.data() + summary_start, footer_at + 25 - summary_start));

  // Data section: Header first, Data End last with the CRC of everything before it.
  const std::vector<ParsedRecord> data = Records(bytes, 8, summary_start);
  ASSERT_GE(data.size(), 3u);
  EXPECT_EQ(data.front().opcode, 0x01);
  const ParsedRecord& data_end = data.back();
  ASSERT_EQ(data_end.opcode, 0x0F);
  EXPECT_EQ(Le(data_end.content, 0, 4), Crc32(bytes.data(), data_end.offset));

  // Chunks: CRC, time span, messages and their message indexes.
  std::vector<Sent> received;
  std::map<uint64_t, const ParsedRecord*> by_offset;
  for (const ParsedRecord& r : data) by_offset[r.offset] = &r;
  for (size_t i = 0; i < data.size(); ++i) {
    if (data[i].opcode != 0x06) continue;
    const std::string& c = data[i].content;
    const uint64_t start_ns = Le(c, 0, 8), end_ns = Le(c, 8, 8), size = Le(c, 16, 8);
    const uint32_t crc = static_cast<uint32_t>(Le(c, 24, 4));
    size_t at = 28;
    EXPECT_EQ(Str(c, &at), compression);
    const uint64_t stored = Le(c, at, 8);
    std::string records = c.substr(at + 8, stored);
    EXPECT_EQ(at + 8 + stored, c.size());
    if (compression == "zstd") {
      std::string plain(size, '\0');
      ASSERT_EQ(ZSTD_decompress(plain.data(), plain.size(), records.data(), records.size()), size);
      records = plain;
    }
    ASSERT_EQ(records.size(), size);
    EXPECT_EQ(Crc32(records.data(), records.size()), crc);
    std::map<uint64_t, Sent> in_chunk;
    for (const ParsedRecord& m : Records(records, 0, records.size())) {
      ASSERT_EQ(m.opcode, 0x05);
      Sent s{static_cast<uint16_t>(Le(m.content, 0, 2)), Le(m.content, 6, 8), m.content.substr(22)};
      EXPECT_GE(s.log_time_ns, start_ns);
      EXPECT_LE(s.log_time_ns, end_ns);
      EXPECT_EQ(Le(m.content, 14, 8), s.log_time_ns);
      in_chunk[m.offset] = s;
      received.push_back(s);
    }
    // The message indexes right after the chunk name every message once.
    size_t indexed = 0;
    for (size_t j = i + 1; j < data.size() && data[j].opcode == 0x07; ++j) {
      const std::string& x = data[j].content;
      const auto channel = static_cast<uint16_t>(Le(x, 0, 2));
      const uint64_t length = Le(x, 2, 4);
      for (size_t e = 6; e < 6 + length; e += 16) {
        const Sent& m = in_chunk.at(Le(x, e + 8, 8));
        EXPECT_EQ(m.channel, channel);
        EXPECT_EQ(m.log_time_ns, Le(x, e, 8));
        ++indexed;
      }
    }
    EXPECT_EQ(indexed, in_chunk.size());
  }
  ASSERT_EQ(received.size(), sent.size());
  for (size_t i = 0; i < sent.size(); ++i) {
    EXPECT_EQ(received[i].channel, sent[i].channel);
    EXPECT_EQ(received[i].log_time_ns, sent[i].log_time_ns);
    EXPECT_EQ(received[i].data, sent[i].data);
  }

  // Summary: every group where its Summary Offset says, chunk indexes pointing at
  // chunks and message indexes, statistics that count what was sent.
  const std::vector<ParsedRecord> summary = Records(bytes, summary_start, summary_offset_start);
  const std::vector<ParsedRecord> offsets = Records(bytes, summary_offset_start, footer_at);
  std::map<uint8_t, int> group_records;
  for (const ParsedRecord& o : offsets) {
    ASSERT_EQ(o.opcode, 0x0E);
    const auto opcode = static_cast<uint8_t>(o.content[0]);
    const uint64_t start = Le(o.content, 1, 8), length = Le(o.content, 9, 8);
    for (const ParsedRecord& r : Records(bytes, start, start + length)) {
      EXPECT_EQ(r.opcode, opcode);
      ++group_records[opcode];
    }
  }
  EXPECT_EQ(group_records[0x03], 2);
  EXPECT_EQ(group_records[0x04], 3);
  EXPECT_EQ(group_records[0x0B], 1);
  EXPECT_EQ(group_records[0x0D], 1);
  int chunks = 0;
  std::map<uint16_t, uint64_t> counts;
  for (const Sent& s : sent) ++counts[s.channel];
  for (const ParsedRecord& r : summary) {
    if (r.opcode == 0x08) {
      ++chunks;
      const std::string& x = r.content;
      const uint64_t chunk_offset = Le(x, 16, 8);
      ASSERT_TRUE(by_offset.count(chunk_offset));
      EXPECT_EQ(by_offset[chunk_offset]->opcode, 0x06);
      EXPECT_EQ(Le(x, 24, 8), 9 + by_offset[chunk_offset]->content.size());
      const uint64_t map_length = Le(x, 32, 4);
      for (size_t e = 36; e < 36 + map_length; e += 10) {
        const uint64_t index_offset = Le(x, e + 2, 8);
        ASSERT_TRUE(by_offset.count(index_offset));
        EXPECT_EQ(by_offset[index_offset]->opcode, 0x07);
        EXPECT_EQ(Le(by_offset[index_offset]->content, 0, 2), Le(x, e, 2));
      }
    } else if (r.opcode == 0x0B) {
      EXPECT_EQ(Le(r.content, 0, 8), sent.size());
      EXPECT_EQ(Le(r.content, 8, 2), 2u);
      EXPECT_EQ(Le(r.content, 10, 4), 3u);
      EXPECT_EQ(Le(r.content, 18, 4), 1u);  // metadata
      EXPECT_EQ(Le(r.content, 26, 8), sent.front().log_time_ns);
      EXPECT_EQ(Le(r.content, 34, 8), sent.back().log_time_ns);
      const uint64_t map_length = Le(r.content, 42, 4);
      EXPECT_EQ(map_length, 3u * 10);
      for (size_t e = 46; e < 46 + map_length; e += 10) {
        EXPECT_EQ(Le(r.content, e + 2, 8), counts[static_cast<uint16_t>(Le(r.content, e, 2))]);
      }
    } else if (r.opcode == 0x0D) {
      const ParsedRecord* m = by_offset.at(Le(r.content, 0, 8));
      EXPECT_EQ(m->opcode, 0x0C);
      EXPECT_EQ(Le(r.content, 8, 8), 9 + m->content.size());
    }
  }
  for (const ParsedRecord& r : summary) {
    if (r.opcode == 0x0B) {
      EXPECT_EQ(Le(r.content, 22, 4), static_cast<uint64_t>(chunks));
    }
  }
  EXPECT_GT(chunks, 1);
}

TEST(Crc32, MatchesTheCheckValue) {
  // The CRC-32/ISO-HDLC check value of "123456789".
  EXPECT_EQ(Crc32("123456789", 9), 0xCBF43926u);
  // Continuing a CRC equals one pass over the whole.
  EXPECT_EQ(Crc32("6789", 4, Crc32("12345", 5)), 0xCBF43926u);
  EXPECT_EQ(Crc32("", 0), 0u);
}

TEST(McapWriter, UncompressedChunksReadBack) {
  McapWriterParams params;
  params.compression = "";
  params.chunk_size_bytes = 500;
  const std::vector<Sent> sent = SeededMessages(200);
  CheckFile(WriteFile(params, sent), sent, "");
}

TEST(McapWriter, ZstdChunksReadBack) {
  McapWriterParams params;
  params.chunk_size_bytes = 2000;
  const std::vector<Sent> sent = SeededMessages(500);
  const std::string bytes = WriteFile(params, sent);
  CheckFile(bytes, sent, "zstd");
  // The padding compresses: the file is smaller than the messages it holds.
  size_t payload = 0;
  for (const Sent& s : sent) payload += s.data.size();
  EXPECT_LT(bytes.size(), payload);
}

TEST(McapWriter, RejectsMisuse) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  McapWriterParams bad;
  bad.compression = "lz4";
  EXPECT_THROW(McapWriter(f, bad), std::invalid_argument);
  bad.compression = "zstd";
  bad.chunk_size_bytes = 0;
  EXPECT_THROW(McapWriter(f, bad), std::invalid_argument);
  std::rewind(f);
  McapWriter writer(f, McapWriterParams{});
  EXPECT_THROW(writer.AddChannel(1, "/x", "json"), std::invalid_argument);
  EXPECT_THROW(writer.WriteMessage(0, 0, 0, "{}"), std::invalid_argument);
  writer.AddChannel(0, "/x", "json");
  writer.WriteMessage(0, 5, 5, "{}");
  EXPECT_EQ(writer.Close().message_count, 1u);
  EXPECT_THROW(writer.Close(), std::logic_error);
  std::fclose(f);
}

TEST(McapWriter, WriteFailureGivesTheReason) {
  // GIVEN a stream on a full device (every write fails once the buffer is flushed)
  std::FILE* f = std::fopen("/dev/full", "wb");
  ASSERT_NE(f, nullptr);
  McapWriter writer(f, McapWriterParams{});
  writer.AddChannel(0, "/x", "json");
  writer.WriteMessage(0, 5, 5, "{}");
  // WHEN it is closed THEN the error says why the bytes did not get written
  try {
    writer.Close();
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
  std::fclose(f);
}

}  // namespace
}  // namespace hexsim::app
