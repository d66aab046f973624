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
#include <utility>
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
    std::lock_guard<std::mutex> lock(mutex_);
    return NewLocked(prefix);
  }

  std::string Named(const std::string& prefix) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = named_.find(prefix);
    if (it != named_.end()) return it->second;
    return named_.emplace(prefix, NewLocked(prefix)).first->second;
  }

  ~Folders() {
    const char* keep = std::getenv("HEXSIM_KEEP_SCRATCH");
    const bool kept_by_request = keep != nullptr && keep[0] != '\0' && std::strcmp(keep, "0") != 0;
    const bool failed = ::testing::UnitTest::GetInstance()->Failed();
    for (const auto& [dir, maker_pid] : made_) {
      // A child forked by a test (and exiting without exec) leaves alone the folders
      // its parent made and is still using; it removes only its own.
      if (maker_pid != ::getpid()) continue;
      if (kept_by_request || failed) {
        std::fprintf(stderr, "scratch folder kept: %s\n", dir.c_str());
      } else {
        std::error_code ignored;
        std::filesystem::remove_all(dir, ignored);
      }
    }
  }

 private:
  Folders() = default;

  std::string NewLocked(const std::string& prefix) {
    std::string pattern = std::string(::testing::TempDir()) + prefix + "_XXXXXX";
    if (mkdtemp(pattern.data()) == nullptr) {
      ADD_FAILURE() << "cannot make a scratch folder " << pattern << ": " << std::strerror(errno);
      return pattern;
    }
    made_.emplace_back(pattern, ::getpid());
    return pattern;
  }

  std::mutex mutex_;
  std::vector<std::pair<std::string, pid_t>> made_;  // each folder and the process that made it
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
