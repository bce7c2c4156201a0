#include "octaray/image_io.hpp"

#include "octaray/atomic_file.hpp"

#include <dlfcn.h>
#include <link.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>
#include <limits>

#include "image_codec.hpp"

namespace octaray {
namespace {

#if OCTARAY_CODEC_LINKED
// Sanitizer builds link the codec in (runtime/CMakeLists.txt says why).
Result<const import::ImageCodec*> load_codec() { return octaray_image_codec(); }
#else
// The folders the loader searches for what `handle`'s object needs
// (LD_LIBRARY_PATH, its RUNPATH, the system's), as glibc reports them.
std::vector<std::string> search_path(void* handle) {
  std::vector<std::string> dirs;
  Dl_serinfo size{};
  if (handle == nullptr || dlinfo(handle, RTLD_DI_SERINFOSIZE, &size) != 0) return dirs;
  std::unique_ptr<Dl_serinfo, decltype(&std::free)> info(static_cast<Dl_serinfo*>(std::malloc(size.dls_size)), &std::free);
  if (!info || dlinfo(handle, RTLD_DI_SERINFOSIZE, info.get()) != 0 || dlinfo(handle, RTLD_DI_SERINFO, info.get()) != 0) {
    return dirs;
  }
  for (unsigned i = 0; i < info->dls_cnt; ++i) dirs.emplace_back(info->dls_serpath[i].dls_name);
  return dirs;
}

// The codec module, loaded once on first use (image_codec.hpp says why):
// $OCTARAY_IMAGE_CODEC if set, else liboctaray_oiio.so by the loader's
// search (the RUNPATH octaray::import adds to what links it, then
// LD_LIBRARY_PATH and the system's folders). The loader picks the RUNPATH
// of the object that calls dlopen(), which under a sanitizer runtime (it
// intercepts dlopen) is not ours: then the folders of the program's and
// this object's search paths are tried in turn.
void* open_codec(const std::string& file, std::string& why) {
  if (void* module = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL)) return module;
  const char* error = dlerror();
  why = error ? error : file + ": not found";
  if (file.find('/') != std::string::npos) return nullptr;  // a path: nothing to search
  std::vector<std::string> dirs = search_path(dlopen(nullptr, RTLD_NOW));
  Dl_info self{};
  if (dladdr(reinterpret_cast<void*>(&search_path), &self) != 0 && self.dli_fname != nullptr) {
    for (std::string& dir : search_path(dlopen(self.dli_fname, RTLD_NOW | RTLD_NOLOAD))) dirs.push_back(std::move(dir));
  }
  for (const std::string& dir : dirs) {
    if (void* module = dlopen((dir + "/" + file).c_str(), RTLD_NOW | RTLD_LOCAL)) return module;
  }
  return nullptr;
}

Result<const import::ImageCodec*> load_codec() {
  const char* override_path = std::getenv("OCTARAY_IMAGE_CODEC");
  std::string file = override_path && *override_path ? override_path : import::k_image_codec_file;
  std::string why;
  void* module = open_codec(file, why);
  auto* entry = module ? reinterpret_cast<import::ImageCodecEntry*>(dlsym(module, import::k_image_codec_entry)) : nullptr;
  if (!module || !entry) {
    return Error{"image files need octaray's OpenImageIO codec " + file + ", which could not be loaded (" +
                 (module ? "no entry point " + std::string(import::k_image_codec_entry) : why) +
                 "); set OCTARAY_IMAGE_CODEC to its path"};
  }
  const import::ImageCodec* codec = entry();
  if (!codec || codec->abi != import::k_image_codec_abi) {
    return Error{file + " is an image codec of another octaray build (ABI " +
                 std::to_string(codec ? codec->abi : 0) + ", this build needs " +
                 std::to_string(import::k_image_codec_abi) + ")"};
  }
  return codec;
}

#endif

const Result<const import::ImageCodec*>& codec() {
  static const Result<const import::ImageCodec*> loaded = load_codec();
  return loaded;
}

Status write_then_rename(const std::filesystem::path& path, int width, int height, int channels, bool is_float,
                         const void* pixels, const std::vector<std::string>& names = {}) {
  if (Status s = check_output_path(path); !s) return s;
  const auto& c = codec();
  if (!c) return Error{path.string() + ": " + c.error().message};
  std::filesystem::path tmp = temporary_path_for(path);
  std::string why;
  if (!(*c)->write(tmp.string(), width, height, channels, is_float, pixels, names, !is_float, why)) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    return Error{path.string() + ": " + why};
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
    return write_then_rename(path, width, height, 3, true, rgb.data());
  }
  std::vector<std::uint8_t> bytes(rgb.size() * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      bytes[i * 3 + c] = static_cast<std::uint8_t>(std::lround(linear_to_srgb(rgb[i][c]) * 255.0f));
    }
  }
  return write_then_rename(path, width, height, 3, false, bytes.data());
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
  return write_then_rename(path, width, height, k_channels, true, data.data(), {"t", "x", "y", "z", "level", "iterations"});
}

Result<Image> load_image(const std::filesystem::path& path) {
  const auto& c = codec();
  if (!c) return Error{path.string() + ": " + c.error().message};
  import::CodecImage in;
  std::string why;
  if (!(*c)->read(path.string(), k_max_image_pixels, in, why)) return Error{path.string() + ": " + why};
  Image img{in.width, in.height, std::vector<glm::vec3>(static_cast<std::size_t>(in.width) * in.height)};
  for (std::size_t i = 0; i < img.rgb.size(); ++i) {
    for (int ch = 0; ch < 3; ++ch) {
      float v = in.pixels[i * in.channels + std::min(ch, in.channels - 1)];
      img.rgb[i][ch] = in.encoded ? srgb_to_linear(v) : v;
    }
  }
  return img;
}

}  // namespace octaray
