// Generators for the CPU tests: random, independent of procgen, with exact
// (integer) classify() so region skipping is exercised and checkable.
#pragma once

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include <glm/common.hpp>
#include <glm/vector_relational.hpp>

#include "octaray/generator.hpp"

namespace octaray::test {

inline std::uint32_t hash3(glm::ivec3 v, std::uint32_t seed) {
  std::uint32_t h = seed * 0x9E3779B9u ^ static_cast<std::uint32_t>(v.x) * 0x85EBCA6Bu ^
                    static_cast<std::uint32_t>(v.y) * 0xC2B2AE35u ^ static_cast<std::uint32_t>(v.z) * 0x27D4EB2Fu;
  h ^= h >> 15, h *= 0x2C1B3C6Du, h ^= h >> 12, h *= 0x297A2D39u, h ^= h >> 15;
  return h;
}

// Axis-aligned boxes of the finest grid with one payload each; the last box
// containing a voxel wins. classify() is exact on box unions.
class BoxesGenerator : public Generator {
 public:
  struct Box {
    glm::ivec3 lo, hi;  // inclusive voxel range
    Payload payload;
  };

  BoxesGenerator(std::uint32_t seed, int depth, int count, int palette) {
    std::mt19937 rng(seed);
    int n = 1 << depth;
    std::uniform_int_distribution<int> coord(0, n - 1);
    for (int i = 0; i < count; ++i) {
      glm::ivec3 a(coord(rng), coord(rng), coord(rng)), b(coord(rng), coord(rng), coord(rng));
      boxes.push_back({glm::min(a, b), glm::max(a, b), 1u + static_cast<Payload>(rng() % palette)});
    }
  }

  Payload sample(glm::ivec3 v, int) const override {
    for (auto it = boxes.rbegin(); it != boxes.rend(); ++it) {
      if (glm::all(glm::greaterThanEqual(v, it->lo)) && glm::all(glm::lessThanEqual(v, it->hi))) return it->payload;
    }
    return k_empty;
  }

  Classification classify(VoxelBox box, int) const override {
    glm::ivec3 lo = box.origin, hi = box.origin + (1 << box.log2_size) - 1;
    // From the top box down: a box covering the cube decides it, unless a
    // later (higher) box partly overlaps it first.
    for (auto it = boxes.rbegin(); it != boxes.rend(); ++it) {
      bool overlaps = glm::all(glm::lessThanEqual(it->lo, hi)) && glm::all(glm::lessThanEqual(lo, it->hi));
      if (!overlaps) continue;
      bool covers = glm::all(glm::lessThanEqual(it->lo, lo)) && glm::all(glm::lessThanEqual(hi, it->hi));
      if (covers) return {Coverage::uniform, it->payload};
      return {};
    }
    return {Coverage::empty, k_empty};
  }

  std::vector<Box> boxes;
};

// Random solid voxels (density 0..1) with a few payloads, no classify():
// the builder must sample everything and merge runs itself.
class NoiseGenerator : public Generator {
 public:
  NoiseGenerator(std::uint32_t seed, float density, int palette) : seed_(seed), density_(density), palette_(palette) {}
  Payload sample(glm::ivec3 v, int) const override {
    std::uint32_t h = hash3(v, seed_);
    if (static_cast<float>(h & 0xFFFFu) / 65536.0f >= density_) return k_empty;
    return 1u + (h >> 16) % static_cast<std::uint32_t>(palette_);
  }

 private:
  std::uint32_t seed_;
  float density_;
  int palette_;
};

// Big smooth features (spheres of one payload) with voxel noise inside some
// of them: uniform regions at many levels, both merged and classified.
class BlobGenerator : public Generator {
 public:
  BlobGenerator(std::uint32_t seed, int depth) : seed_(seed) {
    std::mt19937 rng(seed);
    int n = 1 << depth;
    std::uniform_int_distribution<int> coord(0, n - 1), radius(1, std::max(1, n / 3));
    for (int i = 0; i < 4; ++i) blobs_.push_back({{coord(rng), coord(rng), coord(rng)}, radius(rng), 1u + i});
  }
  Payload sample(glm::ivec3 v, int) const override {
    for (const auto& b : blobs_) {
      glm::ivec3 d = v - b.c;
      if (d.x * d.x + d.y * d.y + d.z * d.z <= b.r * b.r) {
        return b.payload == 4 ? 4u + (hash3(v, seed_) & 1u) : b.payload;
      }
    }
    return k_empty;
  }

 private:
  struct Blob {
    glm::ivec3 c;
    int r;
    Payload payload;
  };
  std::uint32_t seed_;
  std::vector<Blob> blobs_;
};

}  // namespace octaray::test
