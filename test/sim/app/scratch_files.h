// Scratch files for the tests that run the hexsim executable: a private folder per test
// program, and writing and reading whole files.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace hexsim::app::testing {

/// A folder of this test program's own, "TEMPDIR/PREFIX_PID", created on the first call.
inline std::string ScratchDir(const std::string& prefix) {
  const std::string dir = std::string(::testing::TempDir()) + prefix + "_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  return dir;
}

/// Writes `text` to `path`, creating its folder; returns `path`.
inline std::string WriteFile(const std::string& path, const std::string& text) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path) << text;
  return path;
}

/// The bytes of the file at `path` ("" when it cannot be read).
inline std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace hexsim::app::testing
