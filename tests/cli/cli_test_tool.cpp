// Helper for the CLI smoke tests; uses no octaray code so that it checks the
// CLI independently.
//
//   cli_test_tool sphere-count D        solid voxels of the default sphere scene
//   cli_test_tool corrupt IN.svo DIR    writes damaged copies of IN.svo into DIR
//   cli_test_tool fractal-dag OUT.svo   a valid 1 KB depth-20 DAG of 2^60 solid voxels
//   cli_test_tool external-gltf DIR URI DIR/model.gltf: one triangle in an external
//                                       buffer named URI; its bytes in DIR/inside.bin
//                                       and DIR/../outside.bin
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#define XXH_INLINE_ALL
#include <xxhash.h>

namespace {

// Voxel (i,j,k) of a 2^D grid is solid iff its centre c = ((i,j,k)+0.5)/2^D
// satisfies |c - 0.5| <= 0.375. In integers, with d = 2i+1-2^D per axis:
// |c - 0.5| = |d| / 2^(D+1), so the test is 64 * sum(d^2) <= 9 * 4^(D+1). Exact.
std::uint64_t sphere_count(int depth) {
  const std::int64_t n = std::int64_t{1} << depth;
  const std::int64_t limit = 9 * (std::int64_t{1} << (2 * depth + 2));
  std::uint64_t count = 0;
  for (std::int64_t i = 0; i < n; ++i) {
    std::int64_t di = 2 * i + 1 - n;
    for (std::int64_t j = 0; j < n; ++j) {
      std::int64_t dj = 2 * j + 1 - n;
      for (std::int64_t k = 0; k < n; ++k) {
        std::int64_t dk = 2 * k + 1 - n;
        if (64 * (di * di + dj * dj + dk * dk) <= limit) ++count;
      }
    }
  }
  return count;
}

bool write(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return static_cast<bool>(f);
}

int corrupt(const std::string& in, const std::string& dir) {
  std::ifstream f(in, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (bytes.size() < 80) {
    std::fprintf(stderr, "%s: too small to corrupt (%zu bytes)\n", in.c_str(), bytes.size());
    return 1;
  }
  std::vector<char> truncated(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(bytes.size() / 2));
  std::vector<char> flipped = bytes;
  flipped[64 + (bytes.size() - 72) / 2] ^= 0x10;  // inside the node words: only the checksum notices
  std::vector<char> bad_magic = bytes;
  bad_magic[0] = 'X';
  std::vector<char> bad_version = bytes;
  bad_version[8] = 99;  // little-endian u32 version at offset 8
  bool ok = write(dir + "/truncated.svo", truncated) && write(dir + "/flipped.svo", flipped) &&
            write(dir + "/bad_magic.svo", bad_magic) && write(dir + "/bad_version.svo", bad_version) &&
            write(dir + "/empty.svo", {});
  return ok ? 0 : 1;
}

// The .svo format written by hand (header, words, FNV-1a checksum; see
// docs and layout.h): a depth-20 branching-8 DAG whose 20 full blocks each
// point all 8 children at the block below, so it stands for a solid
// 2^20-voxel cube whose tree form has sum(8^k, k = 0..20) nodes.
int fractal_dag(const std::string& out) {
  const std::uint32_t solid = 0x12340101u, leaf = 0xFFFFFFFFu;
  // Format version 2 (layout.h): a block is 8 payload words, then (above
  // the finest level) 8 child words, each the masks of the block below and
  // a link back to it; the root's child word ends the buffer.
  std::vector<std::uint32_t> words;
  std::uint32_t below = leaf, masks = 0;
  for (int level = 0; level < 20; ++level) {
    auto at = static_cast<std::uint32_t>(words.size());
    for (int c = 0; c < 8; ++c) words.push_back(solid);
    for (int c = 0; c < 8 && below != leaf; ++c) words.push_back(masks | static_cast<std::uint32_t>(words.size() - below) << 16);
    masks = below == leaf ? 0xFF00u : 0xFFFFu;
    below = at;
  }
  const auto root_word = static_cast<std::uint32_t>(words.size());
  words.push_back(masks | (root_word - below) << 16);
  std::vector<char> bytes(72 + words.size() * 4 + 8, 0);
  auto put32 = [&](std::size_t at, std::uint32_t v) { std::memcpy(bytes.data() + at, &v, 4); };
  std::memcpy(bytes.data(), "OCTASVO", 8);
  const std::uint32_t one = 0x3F800000u;  // 1.0f
  std::uint32_t fields[] = {2, 8, 20, 20, solid, root_word, 20 * 8 + 1, static_cast<std::uint32_t>(words.size()), 0, 0, 0, one, one, one};
  for (std::size_t i = 0; i < std::size(fields); ++i) put32(8 + 4 * i, fields[i]);
  std::memcpy(bytes.data() + 72, words.data(), words.size() * 4);
  const std::uint64_t h = XXH3_64bits(bytes.data(), bytes.size() - 8);  // the checksum of format 2
  std::memcpy(bytes.data() + bytes.size() - 8, &h, 8);
  return write(out, bytes) ? 0 : 1;
}

int external_gltf(const std::string& dir, const std::string& uri) {
  const float corners[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::vector<char> bin(sizeof corners);
  std::memcpy(bin.data(), corners, sizeof corners);
  std::string json = R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
                     R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],)"
                     R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3",)"
                     R"("min":[0,0,0],"max":[1,1,0]}],"bufferViews":[{"buffer":0,"byteLength":36}],)"
                     R"("buffers":[{"byteLength":36,"uri":")" + uri + R"("}]})";
  bool ok = write(dir + "/model.gltf", std::vector<char>(json.begin(), json.end())) && write(dir + "/inside.bin", bin) &&
            write(dir + "/../outside.bin", bin);
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "sphere-count") == 0) {
    int depth = std::atoi(argv[2]);
    if (depth < 1 || depth > 10) return 2;
    std::printf("%llu\n", static_cast<unsigned long long>(sphere_count(depth)));
    return 0;
  }
  if (argc == 4 && std::strcmp(argv[1], "corrupt") == 0) return corrupt(argv[2], argv[3]);
  if (argc == 3 && std::strcmp(argv[1], "fractal-dag") == 0) return fractal_dag(argv[2]);
  if (argc == 4 && std::strcmp(argv[1], "external-gltf") == 0) return external_gltf(argv[2], argv[3]);
  std::fprintf(stderr, "usage: cli_test_tool sphere-count D | corrupt IN.svo DIR | fractal-dag OUT.svo | external-gltf DIR URI\n");
  return 2;
}
