// libFuzzer target for the .svo reader: any bytes must give a tree or an
// Error, never a crash, an out-of-bounds read, a hang or a leak. The input's
// last 8 bytes are replaced by the FNV-1a 64 checksum of the rest (the format
// of README "SVO format"), or hardly any input would get past the checksum to
// the structural checks. A tree that loads is rendered too (small CPU frames:
// shaded with shadows, beam on and off, LOD on and off), so the traversal and
// the beam pre-pass meet the fuzzed node words as well.
//
// Build as for gltf_fuzz.cpp (see its top), target octaray_svo_fuzz, and run
// for a minute, seeded with the small trees in tests/fuzz/corpus:
//   build-fuzz/tests/fuzz/octaray_svo_fuzz build-fuzz/corpus-svo tests/fuzz/corpus \
//     -max_total_time=60 -max_len=65536
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "octaray/camera.hpp"
#include "octaray/log.hpp"
#include "octaray/render.hpp"
#include "octaray/svo_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool quiet = [] {  // errors about bad files are expected by the thousand
    octaray::set_log_callback([](octaray::LogLevel, std::string_view) {});
    return true;
  }();
  (void)quiet;
  std::vector<std::uint8_t> bytes(data, data + size);
  if (bytes.size() >= 8) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (std::size_t i = 0; i + 8 < bytes.size(); ++i) h = (h ^ bytes[i]) * 0x100000001b3ull;
    std::memcpy(bytes.data() + bytes.size() - 8, &h, 8);
  }
  auto svo = octaray::deserialize_svo(bytes, "fuzz input");
  if (!svo) return 0;
  const octaray::Camera cameras[2] = {octaray::look_at({1.6f, 1.3f, 1.9f}, {0.5f, 0.5f, 0.5f}),
                                      octaray::look_at({0.5f, 0.55f, 0.45f}, {0.9f, 0.2f, 0.7f})};  // inside
  for (const octaray::Camera& camera : cameras) {
    for (int k = 0; k < 2; ++k) {
      octaray::RenderSettings s{.lod_bias = k == 0 ? 1.0f : 0.0f, .max_iterations = 512, .shadows = true, .beam = k == 0};
      auto frame = octaray::render_cpu(*svo, camera, s, {.width = 12, .height = 12, .threads = 1});
      (void)frame;
    }
  }
  return 0;
}
