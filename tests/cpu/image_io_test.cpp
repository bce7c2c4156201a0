// Image files: a PNG round trip through OpenImageIO, and a header that
// claims a huge image is refused before any pixel memory is taken.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "octaray/image_io.hpp"

namespace octaray {
namespace {

std::filesystem::path scratch(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / "octaray_image_io_test";
  std::filesystem::create_directories(dir);
  return dir / name;
}

std::uint32_t crc32(const std::uint8_t* p, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}

void put32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<std::uint8_t>(v >> s));
}

// A PNG signature, an IHDR chunk (8-bit RGB of the given size), an empty
// IDAT and an IEND: a header any reader accepts, with no pixels behind it.
std::vector<std::uint8_t> png_header_only(std::uint32_t width, std::uint32_t height) {
  std::vector<std::uint8_t> out{0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<std::uint8_t> ihdr{'I', 'H', 'D', 'R'};
  put32(ihdr, width);
  put32(ihdr, height);
  for (std::uint8_t b : {8, 2, 0, 0, 0}) ihdr.push_back(b);  // depth 8, RGB, deflate, filter 0, no interlace
  put32(out, 13);
  out.insert(out.end(), ihdr.begin(), ihdr.end());
  put32(out, crc32(ihdr.data(), ihdr.size()));
  // An IDAT of an empty zlib stream (readers look for one before they report the size).
  const std::uint8_t idat[15] = {'I', 'D', 'A', 'T', 0x78, 0x01, 0x01, 0x00, 0x00, 0xFF, 0xFF, 0x00, 0x00, 0x00, 0x01};
  put32(out, 11);
  out.insert(out.end(), idat, idat + 15);
  put32(out, crc32(idat, 15));
  const std::uint8_t iend[4] = {'I', 'E', 'N', 'D'};
  put32(out, 0);
  out.insert(out.end(), iend, iend + 4);
  put32(out, crc32(iend, 4));
  return out;
}

TEST(ImageIo, PngRoundTripIsSrgbEncoded) {
  std::vector<glm::vec3> rgb{{0.0f, 0.5f, 1.0f}, {0.25f, 0.75f, 0.1f}};
  auto path = scratch("two.png");
  ASSERT_TRUE(save_image(path, 2, 1, rgb).ok());
  auto back = load_image(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->width, 2);
  ASSERT_EQ(back->height, 1);
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(back->rgb[i][c], rgb[i][c], 0.01f) << i << " " << c;
  }
}

TEST(ImageIo, HugeHeaderIsAnErrorNotAnAllocation) {
  auto path = scratch("huge.png");
  std::vector<std::uint8_t> bytes = png_header_only(60000, 60000);
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  auto r = load_image(path);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("60000x60000"), std::string::npos) << r.error().message;
  // The same header at a small size passes the check and fails on the missing pixels.
  bytes = png_header_only(4, 4);
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  auto small = load_image(path);
  ASSERT_FALSE(small.ok());
  EXPECT_EQ(small.error().message.find("more than"), std::string::npos) << small.error().message;
}

}  // namespace
}  // namespace octaray
