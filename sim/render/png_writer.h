// A dependency-free PNG encoder for 8-bit RGB images (stored, uncompressed deflate).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hexsim::render {

/// CRC-32 (ISO 3309, as PNG chunks use it) of `size` bytes, continuing from `crc`
/// (pass 0 to start).
uint32_t Crc32(const uint8_t* data, size_t size, uint32_t crc = 0);

/// Adler-32 (RFC 1950, as zlib streams use it) of `size` bytes, continuing from
/// `adler` (pass 1 to start).
uint32_t Adler32(const uint8_t* data, size_t size, uint32_t adler = 1);

/// Encodes a top-row-first RGB image (`rgb.size() == 3 * width * height`, both
/// positive; checked, aborts) as a complete PNG file: IHDR (8-bit truecolour), one IDAT with
/// a zlib stream of stored deflate blocks (filter type 0 on every row) and IEND.
std::vector<uint8_t> EncodePng(const std::vector<uint8_t>& rgb, int width_px, int height_px);

/// Writes EncodePng's output to `path`; returns false (with `error` set to a message
/// naming the path and the system error) when the file cannot be written completely.
bool WritePngFile(const std::string& path, const std::vector<uint8_t>& rgb, int width_px,
                  int height_px, std::string* error);

}  // namespace hexsim::render
