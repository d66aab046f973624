// Scratch folders for the tests: every file a test writes goes into one of them, and
// they are removed with everything in them when the test program ends. CTest runs each
// test in a process of its own, so that is when the test ends. Kept instead when a test
// of the program failed (to look at; the path is printed on stderr) or when the
// environment sets HEXSIM_KEEP_SCRATCH to anything but "" or "0". A program killed by
// its timeout keeps its folders too: the kernel gives it no chance to remove them.
#pragma once

#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <system_error>
#include <vector>

namespace hexsim::scratch {

namespace internal {

/// Every scratch folder this program made; its destructor, run as the program exits,
/// removes them (or keeps them, as the file comment says).
class Folders {
 public:
  static Folders& Instance() {
    static Folders folders;
    return folders;
  }

  std::string New(const std::string& prefix) {
    std::string pattern = std::string(::testing::TempDir()) + prefix + "_XXXXXX";
    if (mkdtemp(pattern.data()) == nullptr) {
      ADD_FAILURE() << "cannot make a scratch folder " << pattern << ": " << std::strerror(errno);
      return pattern;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    made_.push_back(pattern);
    return pattern;
  }

  std::string Named(const std::string& prefix) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const auto it = named_.find(prefix);
      if (it != named_.end()) return it->second;
    }
    const std::string dir = New(prefix);
    std::lock_guard<std::mutex> lock(mutex_);
    return named_.emplace(prefix, dir).first->second;
  }

  ~Folders() {
    // A child forked by a test (and exiting without exec) must not remove the folders
    // its parent is still using.
    if (::getpid() != owner_pid_) return;
    const char* keep = std::getenv("HEXSIM_KEEP_SCRATCH");
    const bool kept_by_request = keep != nullptr && keep[0] != '\0' && std::strcmp(keep, "0") != 0;
    const bool failed = ::testing::UnitTest::GetInstance()->Failed();
    for (const std::string& dir : made_) {
      if (kept_by_request || failed) {
        std::fprintf(stderr, "scratch folder kept: %s\n", dir.c_str());
      } else {
        std::error_code ignored;
        std::filesystem::remove_all(dir, ignored);
      }
    }
  }

 private:
  Folders() : owner_pid_(::getpid()) {}

  const pid_t owner_pid_;
  std::mutex mutex_;
  std::vector<std::string> made_;
  std::map<std::string, std::string> named_;
};

}  // namespace internal

/// A new empty folder "TEMPDIR/PREFIX_XXXXXX" on every call (mkdtemp, mode 0700).
inline std::string NewDir(const std::string& prefix) {
  return internal::Folders::Instance().New(prefix);
}

/// This program's one folder for `prefix`: made by the first call, the same afterwards.
inline std::string Dir(const std::string& prefix) {
  return internal::Folders::Instance().Named(prefix);
}

/// The path of a file `name` in this program's folder for `prefix`.
inline std::string Path(const std::string& prefix, const std::string& name) {
  return Dir(prefix) + "/" + name;
}

}  // namespace hexsim::scratch
