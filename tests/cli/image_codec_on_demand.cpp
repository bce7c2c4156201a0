// The image codec (liboctaray_oiio.so, OpenImageIO) is not in a process
// until the first image is read or written, and then images work: a PNG
// written through it reads back as written. Run as its own process by ctest
// (the check needs a process that has not touched an image yet).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "octaray/image_io.hpp"

namespace {

bool mapped(const std::string& library) {
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);) {
    if (line.find(library) != std::string::npos) return true;
  }
  return false;
}

int fail(const std::string& why) {
  std::fprintf(stderr, "FAIL: %s\n", why.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return fail("usage: image_codec_on_demand OUTPUT.png");
  if (mapped("libOpenImageIO")) return fail("OpenImageIO is loaded before any image is touched");
  if (mapped("liboctaray_oiio")) return fail("the codec module is loaded before any image is touched");
  const std::vector<glm::vec3> rgb{{1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}, {0.5f, 0.5f, 0.5f}};
  if (auto s = octaray::save_image(argv[1], 2, 2, rgb); !s) return fail(s.error().message);
  if (!mapped("liboctaray_oiio") || !mapped("libOpenImageIO")) return fail("an image was written without the codec");
  auto back = octaray::load_image(argv[1]);
  if (!back) return fail(back.error().message);
  if (back->width != 2 || back->height != 2) return fail("the image read back has another size");
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      // 8-bit sRGB: within one step of the encoding.
      if (std::abs(back->rgb[i][c] - rgb[i][c]) > 0.01f) return fail("pixel " + std::to_string(i) + " differs");
    }
  }
  std::puts("image codec loaded on first use; PNG round trip exact to 8 bits");
  return 0;
}
