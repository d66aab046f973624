// inputs.log's format: what is written reads back, a record cut short at the end is told
// apart from corruption, and every malformed piece is refused with its byte offset.
#include "bridge/wire/inputs_log.h"

#include <gtest/gtest.h>

#include <random>

namespace hexsim::wire {
namespace {

std::vector<uint8_t> SampleFile() {
  std::vector<uint8_t> file = EncodeInputsHeader({{"hexfsw_version", "0.1.0"}, {"config", "a: 1\nb: [2, 3]\n"}});
  const uint8_t serial[] = {'#', 'a', 'D', 0x0d};
  AppendInputRecord(InputRecordType::kClock, 1000, nullptr, 0, &file);
  AppendInputRecord(InputRecordType::kSerialRx, 1010, serial, sizeof(serial), &file);
  GsReceiveRecord receive;
  receive.connected = true;
  receive.has_verdicts = true;
  receive.verdicts.counts = {0, 1, 2};
  receive.packets = {{1, 2, 3}, {}};
  std::vector<uint8_t> payload;
  AppendGsReceivePayload(receive, &payload);
  AppendInputRecord(InputRecordType::kGsReceive, 1010, payload.data(), payload.size(), &file);
  const uint8_t stop[] = {15, 0, 0, 0};
  AppendInputRecord(InputRecordType::kStop, 1010, stop, sizeof(stop), &file);
  return file;
}

TEST(InputsLogTest, WhatIsWrittenReadsBack) {
  // GIVEN a header and four records WHEN read THEN each comes back with its offset
  const std::vector<uint8_t> file = SampleFile();
  InputLogReader reader(file);
  ASSERT_TRUE(reader.ok()) << reader.error();
  EXPECT_EQ(reader.HeaderValue("config"), "a: 1\nb: [2, 3]\n");
  EXPECT_EQ(reader.HeaderValue("missing"), "");
  std::vector<InputRecordType> types;
  InputRecord record;
  while (reader.Peek(&record)) {
    types.push_back(record.type);
    if (record.type == InputRecordType::kSerialRx) {
      EXPECT_EQ(record.t_us, 1010);
      EXPECT_EQ(std::string(record.payload, record.payload + record.size), "#aD\r");
    }
    if (record.type == InputRecordType::kGsReceive) {
      GsReceiveRecord receive;
      std::string why;
      ASSERT_TRUE(DecodeGsReceivePayload(record.payload, record.size, &receive, &why)) << why;
      EXPECT_TRUE(receive.connected);
      EXPECT_EQ(receive.verdicts.counts, (std::vector<uint64_t>{0, 1, 2}));
      EXPECT_EQ(receive.packets, (std::vector<std::vector<uint8_t>>{{1, 2, 3}, {}}));
    }
    reader.Consume();
  }
  EXPECT_EQ(types, (std::vector<InputRecordType>{InputRecordType::kClock, InputRecordType::kSerialRx,
                                                 InputRecordType::kGsReceive, InputRecordType::kStop}));
  EXPECT_TRUE(reader.ok());
  EXPECT_FALSE(reader.truncated());
  EXPECT_EQ(reader.offset(), file.size());
}

TEST(InputsLogTest, EveryCutShortEndIsTruncationNotCorruption) {
  // GIVEN the file cut at every length inside its records
  const std::vector<uint8_t> file = SampleFile();
  InputLogReader whole(file);
  const size_t records_start = whole.offset();
  for (size_t size = records_start; size < file.size(); ++size) {
    InputLogReader reader(std::vector<uint8_t>(file.begin(), file.begin() + size));
    ASSERT_TRUE(reader.ok()) << size;
    InputRecord record;
    size_t last_end = records_start;
    while (reader.Peek(&record)) {
      reader.Consume();
      last_end = reader.offset();
    }
    // THEN the reader stops after the last whole record and says where the rest starts
    EXPECT_TRUE(reader.ok()) << size << ": " << reader.error();
    EXPECT_EQ(reader.truncated(), size != last_end) << size;
    EXPECT_EQ(reader.truncated_offset(), last_end) << size;
  }
}

TEST(InputsLogTest, MalformedPiecesNameTheirOffset) {
  const std::vector<uint8_t> file = SampleFile();
  // A file too short, of another kind, or of another version.
  EXPECT_EQ(InputLogReader({1, 2, 3}).error().rfind("byte 0: the file is 3 bytes", 0), 0u);
  std::vector<uint8_t> other = file;
  other[0] = 'X';
  EXPECT_EQ(InputLogReader(other).error(), "byte 0: not an inputs.log (the magic \"HXINPUTS\" is missing)");
  other = file;
  other[8] = 9;
  EXPECT_EQ(InputLogReader(other).error(), "byte 8: format version 9, this hexfsw reads version 1");
  // A header cut inside an entry.
  EXPECT_NE(InputLogReader(std::vector<uint8_t>(file.begin(), file.begin() + 30)).error().find("the header ends inside"),
            std::string::npos);
  // An unknown record type and a payload length that does not fit its type.
  InputLogReader whole(file);
  const size_t first = whole.offset();
  other = file;
  other[first] = 0;
  InputLogReader bad_type(other);
  InputRecord record;
  EXPECT_FALSE(bad_type.Peek(&record));
  EXPECT_EQ(bad_type.error(), "byte " + std::to_string(first) + ": unknown record type 0");
  other = file;
  other[first + 9] = 4;  // a clock record with a 4-byte payload
  InputLogReader bad_size(other);
  EXPECT_FALSE(bad_size.Peek(&record));
  EXPECT_EQ(bad_size.error(), "byte " + std::to_string(first) + ": a clock record of 4 payload bytes");
}

TEST(InputsLogTest, GsReceivePayloadRefusesEveryCutAndTrailingBytes) {
  GsReceiveRecord receive;
  receive.has_verdicts = true;
  receive.verdicts.counts = {7};
  receive.packets = {{9, 9}};
  std::vector<uint8_t> payload;
  AppendGsReceivePayload(receive, &payload);
  GsReceiveRecord out;
  std::string why;
  ASSERT_TRUE(DecodeGsReceivePayload(payload.data(), payload.size(), &out, &why)) << why;
  for (size_t size = 0; size < payload.size(); ++size) {
    EXPECT_FALSE(DecodeGsReceivePayload(payload.data(), size, &out, &why)) << size;
    EXPECT_NE(why.find("ends inside"), std::string::npos) << why;
  }
  payload.push_back(0);
  EXPECT_FALSE(DecodeGsReceivePayload(payload.data(), payload.size(), &out, &why));
  EXPECT_EQ(why, "1 bytes after the last packet");
  payload.pop_back();
  payload[0] = 0x80;
  EXPECT_FALSE(DecodeGsReceivePayload(payload.data(), payload.size(), &out, &why));
  EXPECT_EQ(why, "flags 128 has unknown bits");
}

TEST(InputsLogTest, RandomBytesNeverReadOutOfBounds) {
  // GIVEN seeded random files behind a valid preamble WHEN read to their end THEN the
  // reader stops with ok, truncated or an error, never past the buffer (asan builds)
  std::mt19937 rng(7);
  const std::vector<uint8_t> header = EncodeInputsHeader({});
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<uint8_t> file = header;
    const size_t extra = rng() % 64;
    for (size_t i = 0; i < extra; ++i) file.push_back(static_cast<uint8_t>(rng() % 10));
    InputLogReader reader(file);
    InputRecord record;
    int records = 0;
    while (reader.Peek(&record) && records < 100) {
      EXPECT_LE(record.offset + kInputRecordHeaderBytes + record.size, file.size());
      reader.Consume();
      ++records;
    }
  }
}

}  // namespace
}  // namespace hexsim::wire
