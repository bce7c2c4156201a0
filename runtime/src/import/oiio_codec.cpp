// liboctaray_oiio.so: octaray's image codec over OpenImageIO (image_codec.hpp).
#include <OpenImageIO/imageio.h>

#include "image_codec.hpp"

namespace octaray::import {
namespace {

bool write(const std::string& path, int width, int height, int channels, bool is_float, const void* pixels,
           const std::vector<std::string>& names, bool srgb, std::string& error) {
  OIIO::TypeDesc type = is_float ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8;
  OIIO::ImageSpec spec(width, height, channels, type);
  if (!names.empty()) spec.channelnames = names;
  if (srgb) spec.attribute("oiio:ColorSpace", "sRGB");
  auto out = OIIO::ImageOutput::create(path);
  if (!out) {
    error = "no image writer for this extension (" + OIIO::geterror() + ")";
    return false;
  }
  if (!out->open(path, spec) || !out->write_image(type, pixels) || !out->close()) {
    error = "cannot write image (" + out->geterror() + ")";
    return false;
  }
  return true;
}

bool read(const std::string& path, std::uint64_t max_pixels, CodecImage& image, std::string& error) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    error = "cannot open image (" + OIIO::geterror() + ")";
    return false;
  }
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width < 1 || spec.height < 1 || spec.nchannels < 1) {
    error = "empty image";
    return false;
  }
  if (spec.nchannels > 64) {
    error = std::to_string(spec.nchannels) + " channels (at most 64)";
    return false;
  }
  if (static_cast<std::uint64_t>(spec.width) * static_cast<std::uint64_t>(spec.height) > max_pixels) {
    error = std::to_string(spec.width) + "x" + std::to_string(spec.height) + " pixels is more than load_image reads (" +
            std::to_string(max_pixels) + ")";
    return false;
  }
  image.width = spec.width;
  image.height = spec.height;
  image.channels = spec.nchannels;
  image.encoded = spec.format == OIIO::TypeDesc::UINT8 || spec.format == OIIO::TypeDesc::UINT16;
  image.pixels.resize(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data())) {
    error = "cannot read image (" + in->geterror() + ")";
    return false;
  }
  return true;
}

constexpr ImageCodec k_codec{k_image_codec_abi, write, read};

}  // namespace
}  // namespace octaray::import

extern "C" __attribute__((visibility("default"))) const octaray::import::ImageCodec* octaray_image_codec() {
  return &octaray::import::k_codec;
}
