#include "bridge/wire/gs_signing.h"

#include <fcntl.h>
#include <sodium.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "bridge/wire/check.h"

namespace hexsim::wire::gs {
namespace {

static_assert(crypto_auth_hmacsha256_KEYBYTES == kKeySize, "HMAC-SHA-256 takes a 32-byte key");
static_assert(kMacSize <= crypto_auth_hmacsha256_BYTES, "the MAC is a truncated HMAC-SHA-256");

// libsodium must be initialised once before use; sodium_init is idempotent and
// thread-safe, and fails only when the system has no random source.
void InitSodium() {
  HEXSIM_CHECK_MSG(sodium_init() >= 0, "libsodium cannot be initialised (no random source)");
}

std::string Octal(unsigned mode) {
  char text[8];
  std::snprintf(text, sizeof text, "%04o", mode & 07777U);
  return text;
}

std::string FileError(const std::string& path, const std::string& why) {
  return "key file '" + path + "': " + why;
}

// The bytes the MAC covers: the packet from its magic through the CRC, then link id
// and timestamp, which are contiguous in a signed packet.
void ComputeMac(const SigningKey& key, const uint8_t* packet, size_t mac_at,
                uint8_t mac[crypto_auth_hmacsha256_BYTES]) {
  crypto_auth_hmacsha256(mac, packet, mac_at, key.data());
}

// The signature block's offset in a signed packet of `size` bytes.
size_t BlockAt(size_t size) { return size - kSignatureSize; }

uint64_t GetU48(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 5; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

void PutU48(uint8_t* p, uint64_t v) {
  for (int i = 0; i < 6; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}

}  // namespace

// Key files: a regular file of exactly 32 bytes that only its owner may read.
SigningKey ReadKeyFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) throw InputError(FileError(path, std::string("cannot open: ") + std::strerror(errno)));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw InputError(FileError(path, "not a regular file"));
  }
  if ((st.st_mode & 077) != 0) {
    ::close(fd);
    throw InputError(FileError(path, "mode " + Octal(st.st_mode) +
                                         " lets group or others access the key; chmod 600 it"));
  }
  if (st.st_size != static_cast<off_t>(kKeySize)) {
    ::close(fd);
    throw InputError(FileError(path, "holds " + std::to_string(st.st_size) + " bytes, a key is " +
                                         std::to_string(kKeySize)));
  }
  SigningKey key{};
  size_t got = 0;
  while (got < key.size()) {
    const ssize_t n = ::read(fd, key.data() + got, key.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ::close(fd);
      throw InputError(FileError(path, "cannot read 32 bytes"));
    }
    got += static_cast<size_t>(n);
  }
  ::close(fd);
  return key;
}

SigningKey RandomKey() {
  InitSodium();
  SigningKey key{};
  randombytes_buf(key.data(), key.size());
  return key;
}

SigningKey DeriveSimulationKey(uint64_t seed) {
  InitSodium();
  static const char kLabel[] = "hexsim simulated Ground Station link key";
  uint8_t seed_bytes[8];
  for (int i = 0; i < 8; ++i) seed_bytes[i] = static_cast<uint8_t>(seed >> (8 * i));
  crypto_generichash_state state;
  crypto_generichash_init(&state, nullptr, 0, kKeySize);
  crypto_generichash_update(&state, reinterpret_cast<const uint8_t*>(kLabel), sizeof kLabel - 1);
  crypto_generichash_update(&state, seed_bytes, sizeof seed_bytes);
  SigningKey key{};
  crypto_generichash_final(&state, key.data(), key.size());
  return key;
}

// O_EXCL, or with `overwrite` a replace that still ends with mode 0600.
void WriteKeyFile(const std::string& path, const SigningKey& key, bool overwrite) {
  const int flags = O_WRONLY | O_CREAT | O_CLOEXEC | O_NOFOLLOW | (overwrite ? O_TRUNC : O_EXCL);
  const int fd = ::open(path.c_str(), flags, 0600);
  if (fd < 0) {
    if (errno == EEXIST) throw InputError(FileError(path, "exists; --force replaces it"));
    throw InputError(FileError(path, std::string("cannot create: ") + std::strerror(errno)));
  }
  bool ok = ::fchmod(fd, 0600) == 0;
  size_t put = 0;
  while (ok && put < key.size()) {
    const ssize_t n = ::write(fd, key.data() + put, key.size() - put);
    if (n < 0 && errno == EINTR) continue;
    ok = n > 0;
    if (ok) put += static_cast<size_t>(n);
  }
  ok = ok && ::fsync(fd) == 0;
  const std::string why = std::strerror(errno);
  ok = (::close(fd) == 0) && ok;
  if (!ok) throw InputError(FileError(path, "cannot write: " + why));
}

Signer::Signer(const SigningKey& key, uint8_t link_id) : key_(key), link_id_(link_id) {
  InitSodium();
}

Signer::~Signer() { sodium_memzero(key_.data(), key_.size()); }

// Flag, CRC again (it covers the flags byte), then link id, timestamp and MAC.
size_t Signer::Sign(uint8_t* packet, size_t size, size_t capacity, int64_t clock_us) {
  HEXSIM_CHECK(size >= kHeaderSize + kCrcSize && !IsSigned(packet));
  HEXSIM_CHECK(capacity >= size + kSignatureSize);
  packet[10] |= kFlagSigned;
  const size_t crc_at = size - kCrcSize;
  const uint32_t crc = Crc32(packet, crc_at);
  for (int i = 0; i < 4; ++i) packet[crc_at + i] = static_cast<uint8_t>(crc >> (8 * i));
  const uint64_t from_clock = clock_us > 0 ? static_cast<uint64_t>(clock_us / kTimestampUnitUs) : 0;
  uint64_t stamp = std::max(from_clock, last_timestamp_ + 1);
  HEXSIM_CHECK_MSG(stamp <= kMaxTimestamp, "signing timestamp beyond 48 bits");
  last_timestamp_ = stamp;
  uint8_t* block = packet + size;
  block[0] = link_id_;
  PutU48(block + 1, stamp);
  uint8_t mac[crypto_auth_hmacsha256_BYTES];
  ComputeMac(key_, packet, size + 1 + kTimestampSize, mac);
  std::memcpy(block + 1 + kTimestampSize, mac, kMacSize);
  return size + kSignatureSize;
}

void Signer::Sign(std::vector<uint8_t>* packet, int64_t clock_us) {
  const size_t size = packet->size();
  packet->resize(size + kSignatureSize);
  Sign(packet->data(), size, packet->size(), clock_us);
}

Verifier::Verifier(const SigningKey& key, const VerifierParams& params)
    : key_(key), params_(params) {
  RequireFinitePositive(params.stale_window_s, "VerifierParams.stale_window_s");
  InitSodium();
}

Verifier::~Verifier() { sodium_memzero(key_.data(), key_.size()); }

// Unsigned, then the MAC in constant time, then the timestamp rules; the receiver's
// state changes only for a packet that passes them all.
DecodeStatus Verifier::Check(const uint8_t* packet, size_t size, double now_s) {
  if (size < kHeaderSize + kCrcSize + kSignatureSize || !IsSigned(packet)) {
    return DecodeStatus::kUnsigned;
  }
  const uint8_t* block = packet + BlockAt(size);
  uint8_t mac[crypto_auth_hmacsha256_BYTES];
  ComputeMac(key_, packet, BlockAt(size) + 1 + kTimestampSize, mac);
  if (sodium_memcmp(mac, block + 1 + kTimestampSize, kMacSize) != 0) return DecodeStatus::kBadMac;
  const uint8_t link_id = block[0];
  const uint64_t stamp = GetU48(block + 1);
  if (stamp <= last_[link_id]) return DecodeStatus::kReplayed;
  if (have_newest_) {
    // The sender clock now, as far as the receiver can tell: the newest stamp advanced by
    // the receiver's elapsed time (never backwards).
    const double elapsed_units = std::max(0.0, (now_s - newest_at_s_) * 1e6 / kTimestampUnitUs);
    const double notion = static_cast<double>(newest_) + elapsed_units;
    const double window_units = params_.stale_window_s * 1e6 / kTimestampUnitUs;
    if (static_cast<double>(stamp) < notion - window_units) return DecodeStatus::kStale;
  }
  last_[link_id] = stamp;
  if (!have_newest_ || stamp >= newest_) {
    newest_ = stamp;
    newest_at_s_ = now_s;
    have_newest_ = true;
  }
  return DecodeStatus::kOk;
}

uint64_t SignatureTimestamp(const uint8_t* packet, size_t size) {
  HEXSIM_CHECK(size >= kHeaderSize + kCrcSize + kSignatureSize && IsSigned(packet));
  return GetU48(packet + BlockAt(size) + 1);
}

}  // namespace hexsim::wire::gs
