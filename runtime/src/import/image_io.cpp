#include "octaray/image_io.hpp"

#include "octaray/atomic_file.hpp"

#include <cmath>
#include <limits>

#include <OpenImageIO/imageio.h>

namespace octaray {
namespace {

Status write_then_rename(const std::filesystem::path& path, const OIIO::ImageSpec& spec, OIIO::TypeDesc type,
                         const void* pixels) {
  if (Status s = check_output_path(path); !s) return s;
  std::filesystem::path tmp = temporary_path_for(path);
  auto out = OIIO::ImageOutput::create(tmp.string());
  if (!out) return Error{path.string() + ": no image writer for this extension (" + OIIO::geterror() + ")"};
  if (!out->open(tmp.string(), spec) || !out->write_image(type, pixels) || !out->close()) {
    std::string why = out->geterror();
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    return Error{path.string() + ": cannot write image (" + why + ")"};
  }
  return replace_with(tmp, path);
}

bool is_float_format(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".exr" || ext == ".hdr";
}

}  // namespace

float linear_to_srgb(float x) {
  x = std::isfinite(x) ? std::clamp(x, 0.0f, 1.0f) : 0.0f;
  return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

float srgb_to_linear(float x) { return x <= 0.04045f ? x / 12.92f : std::pow((x + 0.055f) / 1.055f, 2.4f); }

Status save_image(const std::filesystem::path& path, int width, int height, std::span<const glm::vec3> rgb) {
  if (width < 1 || height < 1 || rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    return Error{path.string() + ": image size does not match its pixels"};
  }
  if (is_float_format(path)) {
    OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::FLOAT);
    return write_then_rename(path, spec, OIIO::TypeDesc::FLOAT, rgb.data());
  }
  std::vector<std::uint8_t> bytes(rgb.size() * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      bytes[i * 3 + c] = static_cast<std::uint8_t>(std::lround(linear_to_srgb(rgb[i][c]) * 255.0f));
    }
  }
  OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", "sRGB");
  return write_then_rename(path, spec, OIIO::TypeDesc::UINT8, bytes.data());
}

Status save_aov_exr(const std::filesystem::path& path, int width, int height, std::span<const PixelHit> hits) {
  if (width < 1 || height < 1 || hits.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    return Error{path.string() + ": AOV size does not match its pixels"};
  }
  constexpr int k_channels = 6;
  std::vector<float> data(hits.size() * k_channels);
  for (std::size_t i = 0; i < hits.size(); ++i) {
    const PixelHit& h = hits[i];
    float* p = &data[i * k_channels];
    p[0] = h.hit ? h.t : std::numeric_limits<float>::infinity();
    p[1] = h.hit ? static_cast<float>(h.node_origin.x) : -1.0f;
    p[2] = h.hit ? static_cast<float>(h.node_origin.y) : -1.0f;
    p[3] = h.hit ? static_cast<float>(h.node_origin.z) : -1.0f;
    p[4] = h.hit ? static_cast<float>(h.level) : -1.0f;
    p[5] = static_cast<float>(h.iterations);
  }
  OIIO::ImageSpec spec(width, height, k_channels, OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"t", "x", "y", "z", "level", "iterations"};
  return write_then_rename(path, spec, OIIO::TypeDesc::FLOAT, data.data());
}

Result<Image> load_image(const std::filesystem::path& path) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) return Error{path.string() + ": cannot open image (" + OIIO::geterror() + ")"};
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width < 1 || spec.height < 1 || spec.nchannels < 1) return Error{path.string() + ": empty image"};
  if (spec.nchannels > 64) return Error{path.string() + ": " + std::to_string(spec.nchannels) + " channels (at most 64)"};
  if (static_cast<std::uint64_t>(spec.width) * static_cast<std::uint64_t>(spec.height) > k_max_image_pixels) {
    return Error{path.string() + ": " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                 " pixels is more than load_image reads (" + std::to_string(k_max_image_pixels) + ")"};
  }
  bool encoded = spec.format == OIIO::TypeDesc::UINT8 || spec.format == OIIO::TypeDesc::UINT16;
  std::vector<float> data(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, data.data())) {
    return Error{path.string() + ": cannot read image (" + in->geterror() + ")"};
  }
  Image img{spec.width, spec.height, std::vector<glm::vec3>(static_cast<std::size_t>(spec.width) * spec.height)};
  for (std::size_t i = 0; i < img.rgb.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      float v = data[i * spec.nchannels + std::min(c, spec.nchannels - 1)];
      img.rgb[i][c] = encoded ? srgb_to_linear(v) : v;
    }
  }
  return img;
}

}  // namespace octaray
