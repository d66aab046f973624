// truth.csv's writer (sim/app/truth_log.cc): rows formatted as printf would, in order,
// written by its thread after Flush() without a Close(), and all of them on Close().
#include "sim/app/truth_log.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <thread>
#include "test/scratch_dir.h"
#include "test/timeout_scale.h"

namespace hexsim::app {
namespace {

std::string TempPath(const std::string& name) {
  return scratch::Path("truth_log_test", name);
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

size_t Lines(const std::string& text) { return static_cast<size_t>(std::count(text.begin(), text.end(), '\n')); }

// A seeded truth row and the line printf gives for it.
struct Sample {
  sim::TruthState truth;
  groundstation::CortexSample ned;
};

Sample RandomSample(std::mt19937_64& rng, double t_s) {
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  Sample s;
  s.truth.t_s = t_s;
  for (double& w : s.truth.omega) w = u(rng) + 100.0;
  for (double& w : s.truth.omega_des) w = u(rng) + 100.0;
  s.truth.f_imu_flu_m_s2 = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 1e-3;
  s.ned.p_ned_m = Eigen::Vector3d(u(rng), u(rng), u(rng));
  s.ned.euler_rad = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 1e-2;
  s.ned.v_frd_m_s = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 1e-5;
  s.ned.w_frd_rad_s = Eigen::Vector3d(u(rng), u(rng), u(rng));
  s.truth.battery_V = 15.0 + u(rng) * 1e-2;
  s.truth.battery_current_A = 18.0 + u(rng) * 1e-1;
  s.truth.battery_soc = 0.5 + u(rng) * 1e-3;
  return s;
}

std::string PrintfLine(const Sample& s) {
  char text[1024];
  int n = std::snprintf(text, sizeof text, "%.6f", s.truth.t_s);
  for (const Eigen::Vector3d* v : {&s.ned.p_ned_m, &s.ned.euler_rad, &s.ned.v_frd_m_s, &s.ned.w_frd_rad_s}) {
    for (int i = 0; i < 3; ++i) n += std::snprintf(text + n, sizeof text - n, ",%.9g", (*v)[i]);
  }
  for (double w : s.truth.omega) n += std::snprintf(text + n, sizeof text - n, ",%.6g", w);
  for (double w : s.truth.omega_des) n += std::snprintf(text + n, sizeof text - n, ",%.6g", w);
  const Eigen::Vector3d& f = s.truth.f_imu_flu_m_s2;
  n += std::snprintf(text + n, sizeof text - n, ",%.9g,%.9g,%.9g", f.x(), -f.y(), -f.z());
  std::snprintf(text + n, sizeof text - n, ",%.9g,%.9g,%.9g\n", s.truth.battery_V, s.truth.battery_current_A,
                s.truth.battery_soc);
  return text;
}

TEST(TruthLogTest, RowsAreWrittenInOrderAsPrintfWouldFormatThem) {
  const std::string path = TempPath("order.csv");
  std::mt19937_64 rng(3);
  std::string expected;
  {
    TruthLog log(path);
    for (int k = 0; k < 5000; ++k) {
      const Sample s = RandomSample(rng, 0.005 * k);
      log.Write(s.truth, s.ned);
      expected += PrintfLine(s);
      if (k % 200 == 199) log.Flush();  // every simulated second, as the runner does
    }
    log.Close();
  }
  const std::string text = ReadAll(path);
  const size_t header_end = text.find('\n') + 1;
  EXPECT_EQ(text.substr(0, 4), "t_s,");
  EXPECT_EQ(std::count(text.begin(), text.begin() + header_end, ','), TruthLog::kColumns - 1);
  EXPECT_TRUE(text.substr(header_end) == expected) << "truth rows differ from printf's";
}

// Takes `rows` seeded rows 5 ms apart into `log`.
void TakeRows(TruthLog* log, std::mt19937_64* rng, int rows) {
  for (int k = 0; k < rows; ++k) {
    const Sample s = RandomSample(*rng, 0.005 * k);
    log->Write(s.truth, s.ned);
  }
}

TEST(TruthLogTest, FlushedRowsReachTheFileWithoutAClose) {
  const std::string path = TempPath("flush.csv");
  std::mt19937_64 rng(4);
  TruthLog log(path);
  TakeRows(&log, &rng, 300);
  EXPECT_EQ(Lines(ReadAll(path)), 0u) << "nothing handed over yet, nothing written";
  log.Flush();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5 * HEXSIM_TIMEOUT_SCALE);
  while (Lines(ReadAll(path)) < 301 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_EQ(Lines(ReadAll(path)), 301u);  // header and every row
}

TEST(TruthLogTest, TheDestructorWritesEveryRowAndCloseIsIdempotent) {
  const std::string path = TempPath("dtor.csv");
  std::mt19937_64 rng(5);
  {
    TruthLog log(path);
    TakeRows(&log, &rng, 123);
  }
  EXPECT_EQ(Lines(ReadAll(path)), 124u);
  const std::string path2 = TempPath("close.csv");
  TruthLog log(path2);
  const Sample s = RandomSample(rng, 0.0);
  log.Write(s.truth, s.ned);
  log.Close();
  log.Close();
  log.Write(s.truth, s.ned);  // ignored after Close
  log.Flush();
  EXPECT_EQ(Lines(ReadAll(path2)), 2u);
}

TEST(TruthLogTest, AFailedWriteIsReportedNamingTheFileAndTheSystemError) {
  // GIVEN a truth.csv that is a link to /dev/full (every write fails with ENOSPC)
  const std::string path = TempPath("full.csv");
  std::remove(path.c_str());
  ASSERT_EQ(::symlink("/dev/full", path.c_str()), 0);
  std::mt19937_64 rng(6);
  TruthLog log(path);
  EXPECT_EQ(log.Error(), "") << "nothing written yet";
  // WHEN rows are taken and the file closed
  TakeRows(&log, &rng, 50);
  log.Close();
  // THEN the failure names the file and the reason
  EXPECT_EQ(log.Error(), "cannot write " + path + ": " + std::strerror(ENOSPC));
  std::remove(path.c_str());
}

TEST(TruthLogTest, AWrittenFileHasNoError) {
  const std::string path = TempPath("fine.csv");
  std::mt19937_64 rng(7);
  TruthLog log(path);
  TakeRows(&log, &rng, 50);
  log.Close();
  EXPECT_EQ(log.Error(), "");
  EXPECT_EQ(Lines(ReadAll(path)), 51u);
}

TEST(TruthLogTest, AnUnwritablePathThrowsNamingIt) {
  try {
    TruthLog log("/nonexistent-dir/truth.csv");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/truth.csv"), std::string::npos);
  }
}

}  // namespace
}  // namespace hexsim::app
