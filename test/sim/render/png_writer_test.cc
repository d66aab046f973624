#include "sim/render/png_writer.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace hexsim::render {
namespace {

uint32_t BigEndian(const std::vector<uint8_t>& b, size_t at) {
  return (uint32_t(b[at]) << 24) | (uint32_t(b[at + 1]) << 16) | (uint32_t(b[at + 2]) << 8) | b[at + 3];
}

// Decodes a PNG written by EncodePng: walks the chunks (checking every CRC), inflates
// the stored deflate blocks (checking LEN/NLEN and the Adler-32) and removes the
// filter bytes. Fails the test on any inconsistency.
std::vector<uint8_t> DecodeStoredPng(const std::vector<uint8_t>& png, int* width, int* height) {
  const uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  EXPECT_TRUE(std::equal(signature, signature + 8, png.begin()));
  std::vector<uint8_t> idat;
  size_t at = 8;
  bool saw_end = false;
  while (at + 12 <= png.size()) {
    const uint32_t len = BigEndian(png, at);
    const std::string type(png.begin() + long(at + 4), png.begin() + long(at + 8));
    EXPECT_EQ(Crc32(png.data() + at + 4, 4 + len), BigEndian(png, at + 8 + len)) << type;
    if (type == "IHDR") {
      *width = int(BigEndian(png, at + 8));
      *height = int(BigEndian(png, at + 12));
      EXPECT_EQ(png[at + 16], 8);  // bit depth
      EXPECT_EQ(png[at + 17], 2);  // RGB
    } else if (type == "IDAT") {
      idat.insert(idat.end(), png.begin() + long(at + 8), png.begin() + long(at + 8 + len));
    } else if (type == "IEND") {
      saw_end = true;
    }
    at += 12 + len;
  }
  EXPECT_TRUE(saw_end);
  EXPECT_EQ(at, png.size());
  // zlib header, stored blocks, Adler-32.
  EXPECT_EQ((idat[0] * 256 + idat[1]) % 31, 0);
  std::vector<uint8_t> raw;
  size_t p = 2;
  for (;;) {
    const uint8_t head = idat[p];
    EXPECT_EQ(head & 6, 0);  // BTYPE 00 = stored
    const uint16_t len = uint16_t(idat[p + 1] | (idat[p + 2] << 8));
    const uint16_t nlen = uint16_t(idat[p + 3] | (idat[p + 4] << 8));
    EXPECT_EQ(uint16_t(~len), nlen);
    raw.insert(raw.end(), idat.begin() + long(p + 5), idat.begin() + long(p + 5 + len));
    p += 5 + len;
    if (head & 1) break;
  }
  EXPECT_EQ(Adler32(raw.data(), raw.size()), BigEndian(idat, p));
  std::vector<uint8_t> rgb;
  const size_t row = size_t(*width) * 3;
  for (int y = 0; y < *height; ++y) {
    EXPECT_EQ(raw[size_t(y) * (row + 1)], 0);  // filter none
    rgb.insert(rgb.end(), raw.begin() + long(size_t(y) * (row + 1) + 1), raw.begin() + long(size_t(y + 1) * (row + 1)));
  }
  return rgb;
}

TEST(PngWriterTest, ChecksumsMatchKnownValues) {
  const std::string text = "123456789";
  const auto* data = reinterpret_cast<const uint8_t*>(text.data());
  EXPECT_EQ(Crc32(data, text.size()), 0xCBF43926u);   // the CRC-32 check value
  EXPECT_EQ(Adler32(data, text.size()), 0x091E01DEu); // Adler-32 of "123456789"
  EXPECT_EQ(Crc32(data + 4, 5, Crc32(data, 4)), 0xCBF43926u);  // continued
}

TEST(PngWriterTest, RoundTripsRandomImagesAcrossSeveralStoredBlocks) {
  std::mt19937_64 rng(7);
  for (const auto& [w, h] : {std::pair{1, 1}, std::pair{3, 2}, std::pair{200, 150}}) {
    std::vector<uint8_t> rgb(size_t(w) * size_t(h) * 3);
    for (auto& v : rgb) v = uint8_t(rng());
    int dw = 0, dh = 0;
    const std::vector<uint8_t> decoded = DecodeStoredPng(EncodePng(rgb, w, h), &dw, &dh);
    EXPECT_EQ(dw, w);
    EXPECT_EQ(dh, h);
    EXPECT_EQ(decoded, rgb);
  }
}

TEST(PngWriterTest, UnwritablePathIsAnErrorNamingThePath) {
  std::string error;
  EXPECT_FALSE(WritePngFile("/nonexistent-dir-for-png-test/x.png", std::vector<uint8_t>(3, 0), 1, 1, &error));
  EXPECT_NE(error.find("/nonexistent-dir-for-png-test/x.png"), std::string::npos) << error;
}

}  // namespace
}  // namespace hexsim::render
