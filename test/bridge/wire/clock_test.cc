#include "bridge/wire/clock.h"
#include "test/scratch_dir.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

namespace hexsim::wire {
namespace {

std::string TempPath(const char* name) {
  return scratch::Path("clock_test", name);
}

TEST(SimClockTest, ReaderSeesWhatWriterPublishes) {
  const std::string path = TempPath("clock_rw");
  SimClockWriter writer(path);
  SimClockReader reader(path);
  EXPECT_EQ(reader.NowUs(), 0);
  writer.Publish(1234567);
  EXPECT_EQ(reader.NowUs(), 1234567);
  writer.Publish(1234568);
  EXPECT_EQ(reader.NowUs(), 1234568);
  std::remove(path.c_str());
}

TEST(SimClockTest, TheGroundStationByteCountIsAbsentUntilTheWriterKeepsIt) {
  const std::string path = TempPath("clock_gs");
  SimClockWriter writer(path);
  SimClockReader reader(path);
  EXPECT_FALSE(reader.gs_bytes_sent().has_value());  // a writer that only publishes time
  writer.Publish(10);
  EXPECT_FALSE(reader.gs_bytes_sent().has_value());
  writer.PublishGsBytesSent(0);
  EXPECT_EQ(reader.gs_bytes_sent(), std::optional<uint64_t>(0));
  writer.PublishGsBytesSent(1234);
  EXPECT_EQ(reader.gs_bytes_sent(), std::optional<uint64_t>(1234));
  EXPECT_EQ(reader.NowUs(), 10);
  std::remove(path.c_str());
}

TEST(SimClockTest, AVersion1PageIsRejectedNamingTheVersion) {
  // A version 1 file: 24 bytes, magic, version 1, reserved, time.
  const std::string path = TempPath("clock_v1");
  {
    const uint64_t magic = SimClockPage::kMagic, time_us = 5;
    const uint32_t version = 1, reserved = 0;
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(&magic), sizeof magic);
    out.write(reinterpret_cast<const char*>(&version), sizeof version);
    out.write(reinterpret_cast<const char*>(&reserved), sizeof reserved);
    out.write(reinterpret_cast<const char*>(&time_us), sizeof time_us);
  }
  try {
    SimClockReader reader(path);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("version 1, this build reads version 2"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

TEST(SimClockTest, MissingFileNamesThePath) {
  try {
    SimClockReader reader("/nonexistent/clock");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/clock"), std::string::npos) << e.what();
  }
}

TEST(SimClockTest, FileWithoutMagicIsRejected) {
  const std::string path = TempPath("clock_bad");
  {
    std::ofstream out(path);
    out << std::string(64, 'x');
  }
  EXPECT_THROW(SimClockReader reader(path), std::runtime_error);
  std::remove(path.c_str());
}

TEST(MakeClockTest, ParsesSpecs) {
  EXPECT_NE(MakeClock("monotonic"), nullptr);
  EXPECT_THROW(MakeClock("wall"), std::invalid_argument);
  EXPECT_THROW(MakeClock("sim:"), std::invalid_argument);
}

TEST(MonotonicClockTest, NeverDecreases) {
  MonotonicClock clock;
  int64_t last = clock.NowUs();
  for (int i = 0; i < 1000; ++i) {
    const int64_t now = clock.NowUs();
    EXPECT_GE(now, last);
    last = now;
  }
}

}  // namespace
}  // namespace hexsim::wire
