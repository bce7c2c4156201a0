// The boundary between octaray::import and its OpenImageIO codec, a module
// (liboctaray_oiio.so) loaded on the first image read or write. OpenImageIO
// pulls in some 260 shared libraries (GDAL, OpenCV, FFmpeg, ...): linked
// directly, every process paid ~0.3 s and ~120 MB of RSS at start, images
// or not. Both sides are built from this tree by one compiler, so the table
// passes C++ types; `abi` catches a module left over from another build.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace octaray::import {

inline constexpr std::uint32_t k_image_codec_abi = 1;

// Pixels, interleaved, row 0 at the top.
struct CodecImage {
  int width = 0, height = 0, channels = 0;
  std::vector<float> pixels;  // width x height x channels
  bool encoded = false;       // read from 8/16-bit integers (sRGB by convention)
};

struct ImageCodec {
  std::uint32_t abi = k_image_codec_abi;
  // Writes `pixels` (uint8 or float, `channels` per pixel) to `path`, whose
  // extension picks the writer; `names` names the channels (may be empty),
  // `srgb` marks 8-bit data as sRGB. False with `error` set on failure.
  bool (*write)(const std::string& path, int width, int height, int channels, bool is_float, const void* pixels,
                const std::vector<std::string>& names, bool srgb, std::string& error);
  // Reads `path` as float. A header over `max_pixels` or over 64 channels is
  // refused before pixel memory is taken; `error` then says so.
  bool (*read)(const std::string& path, std::uint64_t max_pixels, CodecImage& out, std::string& error);
};

// The module's one export.
extern "C" using ImageCodecEntry = const ImageCodec* ();
#if OCTARAY_CODEC_LINKED
}  // namespace octaray::import
extern "C" const octaray::import::ImageCodec* octaray_image_codec();  // linked in (sanitizer builds)
namespace octaray::import {
#endif
inline constexpr const char* k_image_codec_entry = "octaray_image_codec";
inline constexpr const char* k_image_codec_file = "liboctaray_oiio.so";

}  // namespace octaray::import
