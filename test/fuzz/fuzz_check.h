// What the fuzz targets of this folder share: the check that turns a violated
// invariant into an abort (a crash for libFuzzer, a failed test for the replay
// driver), and a scratch file for the readers that take a path.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bridge/wire/gs_packet.h"

namespace hexsim::fuzz {

/// Aborts with "TARGET: invariant violated: WHAT" on stderr when `ok` is false.
inline void Check(bool ok, const char* target, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "%s: invariant violated: %s\n", target, what);
    std::abort();
  }
}

/// Writes the right CRC-32 into every Ground Station packet found in `bytes`, in
/// order: at each magic whose header and claimed length fit, the CRC after the
/// payload is recomputed and the scan goes on after it (gs_packet.h layout).
inline void FixCrcs(std::vector<uint8_t>* bytes) {
  namespace gs = hexsim::wire::gs;
  std::vector<uint8_t>& b = *bytes;
  size_t i = 0;
  while (i + gs::kHeaderSize <= b.size()) {
    if (b[i] != gs::kMagic0 || b[i + 1] != gs::kMagic1) {
      ++i;
      continue;
    }
    const size_t payload = b[i + 8] | static_cast<size_t>(b[i + 9]) << 8;
    const size_t crc_at = i + gs::kHeaderSize + payload;
    if (crc_at + gs::kCrcSize > b.size()) {
      ++i;
      continue;
    }
    const uint32_t crc = gs::Crc32(b.data() + i, crc_at - i);
    for (size_t k = 0; k < gs::kCrcSize; ++k) b[crc_at + k] = static_cast<uint8_t>(crc >> (8 * k));
    i = crc_at + gs::kCrcSize;
  }
}

/// A file of this process in the temporary folder, rewritten for each input and
/// removed at exit.
class ScratchFile {
 public:
  /// Creates the file (aborts when it cannot: the machine, not the input, is at fault).
  explicit ScratchFile(const char* stem) {
    std::string pattern = std::string("/tmp/") + stem + "_XXXXXX";
    const int fd = mkstemp(pattern.data());
    Check(fd >= 0, stem, "scratch file can be created");
    close(fd);
    path_ = pattern;
  }
  ~ScratchFile() { unlink(path_.c_str()); }
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;

  /// Replaces the file's contents with `size` bytes at `data`.
  void Write(const uint8_t* data, size_t size) {
    std::FILE* out = std::fopen(path_.c_str(), "wb");
    Check(out != nullptr, path_.c_str(), "scratch file can be opened");
    Check(size == 0 || std::fwrite(data, 1, size, out) == size, path_.c_str(), "scratch file written");
    std::fclose(out);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace hexsim::fuzz
