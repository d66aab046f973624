#include "bridge/wire/check.h"

#include <cstdio>
#include <cstdlib>

namespace hexsim::internal {

void CheckFailed(const char* file, int line, const char* condition, const char* detail) noexcept {
  if (detail != nullptr) {
    std::fprintf(stderr, "%s:%d: check failed: %s: %s\n", file, line, condition, detail);
  } else {
    std::fprintf(stderr, "%s:%d: check failed: %s\n", file, line, condition);
  }
  std::fflush(stderr);
  std::abort();
}

}  // namespace hexsim::internal
