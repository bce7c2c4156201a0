// libFuzzer target for the glTF importer: any bytes must give a generator or
// an Error, never a crash, an out-of-bounds read, a hang or a leak. A file
// that loads is voxelised too (a small build with solid fill), so the octree,
// the inside labels and the attribute lookups meet the fuzzed data as well.
//
// Build (clang 14 with libclang-rt-14-dev; ASan + UBSan + libFuzzer, every
// finding fatal: -DOCTARAY_FUZZ=ON adds -fno-sanitize-recover=all) and run
// for a minute, seeded with the small files in tests/fuzz/corpus:
//   cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
//     -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DOCTARAY_FUZZ=ON \
//     -DOCTARAY_BUILD_TESTS=OFF -DOCTARAY_BUILD_APPS=OFF -DOCTARAY_BUILD_SAMPLES=OFF
//   cmake --build build-fuzz --target octaray_gltf_fuzz
//   mkdir -p build-fuzz/corpus
//   build-fuzz/tests/fuzz/octaray_gltf_fuzz build-fuzz/corpus tests/fuzz/corpus \
//     -max_total_time=60 -max_len=65536 -dict=tests/fuzz/gltf.dict
// New inputs go to build-fuzz/corpus; a crash is written as crash-<hash>.
#include <cstddef>
#include <cstdint>
#include <span>

#include "octaray/builder.hpp"
#include "octaray/gltf.hpp"
#include "octaray/log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool quiet = [] {  // warnings about bad files are expected by the thousand
    octaray::set_log_callback([](octaray::LogLevel, std::string_view) {});
    return true;
  }();
  (void)quiet;
  // Limits small enough that one input cannot take seconds or gigabytes.
  octaray::MeshDesc desc{.solid_fill = true, .max_triangles = 1u << 14, .max_texture_pixels = 1u << 18};
  auto mesh = octaray::load_gltf_generator_from_memory(std::span(data, size), desc);
  if (!mesh) return 0;
  auto svo = octaray::build(**mesh, {.depth = 5, .threads = 1});
  (void)svo;
  return 0;
}
