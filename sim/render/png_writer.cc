#include "sim/render/png_writer.h"

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "bridge/wire/check.h"

namespace hexsim::render {

namespace {

// Table for the reflected CRC-32 polynomial 0xEDB88320 (PNG specification, Annex D).
const std::array<uint32_t, 256>& CrcTable() {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t n = 0; n < 256; ++n) {
      uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  return table;
}

void PutU32BigEndian(std::vector<uint8_t>* out, uint32_t v) {
  out->push_back(static_cast<uint8_t>(v >> 24));
  out->push_back(static_cast<uint8_t>(v >> 16));
  out->push_back(static_cast<uint8_t>(v >> 8));
  out->push_back(static_cast<uint8_t>(v));
}

// One PNG chunk: length, type, data, CRC over type and data.
void PutChunk(std::vector<uint8_t>* out, const char type[4], const std::vector<uint8_t>& data) {
  PutU32BigEndian(out, static_cast<uint32_t>(data.size()));
  const size_t type_at = out->size();
  out->insert(out->end(), type, type + 4);
  out->insert(out->end(), data.begin(), data.end());
  PutU32BigEndian(out, Crc32(out->data() + type_at, 4 + data.size()));
}

}  // namespace

uint32_t Crc32(const uint8_t* data, size_t size, uint32_t crc) {
  const auto& table = CrcTable();
  uint32_t c = crc ^ 0xFFFFFFFFu;
  for (size_t i = 0; i < size; ++i) c = table[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

uint32_t Adler32(const uint8_t* data, size_t size, uint32_t adler) {
  constexpr uint32_t kMod = 65521;
  uint32_t a = adler & 0xFFFFu;
  uint32_t b = adler >> 16;
  // 5552 is the largest run for which the sums cannot overflow 32 bits (zlib's NMAX).
  while (size > 0) {
    size_t run = size < 5552 ? size : 5552;
    size -= run;
    while (run-- > 0) {
      a += *data++;
      b += a;
    }
    a %= kMod;
    b %= kMod;
  }
  return (b << 16) | a;
}

std::vector<uint8_t> EncodePng(const std::vector<uint8_t>& rgb, int width_px, int height_px) {
  HEXSIM_CHECK(width_px > 0 && height_px > 0);
  const size_t row_bytes = static_cast<size_t>(width_px) * 3;
  HEXSIM_CHECK(rgb.size() == row_bytes * static_cast<size_t>(height_px));

  // Raw scanlines: a filter-type byte (0, none) before each row.
  std::vector<uint8_t> raw;
  raw.reserve((row_bytes + 1) * static_cast<size_t>(height_px));
  for (int y = 0; y < height_px; ++y) {
    raw.push_back(0);
    const uint8_t* row = rgb.data() + row_bytes * static_cast<size_t>(y);
    raw.insert(raw.end(), row, row + row_bytes);
  }

  // zlib stream (RFC 1950): header 0x78 0x01, stored deflate blocks (RFC 1951 3.2.4)
  // of at most 65535 bytes, Adler-32 of the raw data.
  std::vector<uint8_t> zlib;
  zlib.reserve(raw.size() + raw.size() / 65535 * 5 + 16);
  zlib.push_back(0x78);
  zlib.push_back(0x01);
  size_t at = 0;
  do {
    const size_t len = raw.size() - at < 65535 ? raw.size() - at : 65535;
    const bool final_block = at + len == raw.size();
    zlib.push_back(final_block ? 1 : 0);
    zlib.push_back(static_cast<uint8_t>(len & 0xFF));
    zlib.push_back(static_cast<uint8_t>(len >> 8));
    zlib.push_back(static_cast<uint8_t>(~len & 0xFF));
    zlib.push_back(static_cast<uint8_t>((~len >> 8) & 0xFF));
    zlib.insert(zlib.end(), raw.begin() + static_cast<long>(at),
                raw.begin() + static_cast<long>(at + len));
    at += len;
  } while (at < raw.size());
  PutU32BigEndian(&zlib, Adler32(raw.data(), raw.size()));

  // Signature, IHDR (8-bit depth, colour type 2 = RGB, deflate, filter 0, no interlace),
  // IDAT, IEND.
  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<uint8_t> ihdr;
  PutU32BigEndian(&ihdr, static_cast<uint32_t>(width_px));
  PutU32BigEndian(&ihdr, static_cast<uint32_t>(height_px));
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});
  PutChunk(&png, "IHDR", ihdr);
  PutChunk(&png, "IDAT", zlib);
  PutChunk(&png, "IEND", {});
  return png;
}

bool WritePngFile(const std::string& path, const std::vector<uint8_t>& rgb, int width_px,
                  int height_px, std::string* error) {
  const std::vector<uint8_t> png = EncodePng(rgb, width_px, height_px);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    *error = "cannot open '" + path + "' for writing: " + std::strerror(errno);
    return false;
  }
  const size_t written = std::fwrite(png.data(), 1, png.size(), f);
  const int write_errno = errno;
  const bool closed = std::fclose(f) == 0;
  if (written != png.size() || !closed) {
    *error = "cannot write '" + path + "': " + std::strerror(written != png.size() ? write_errno : errno);
    std::remove(path.c_str());
    return false;
  }
  return true;
}

}  // namespace hexsim::render
