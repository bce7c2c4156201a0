// 03_custom_generator: your own voxel source. A Generator answers sample()
// for one voxel and, optionally, classify() for a whole cube: "all empty" or
// "all the same payload" lets the builder skip the cube instead of sampling
// it voxel by voxel. The same generator is built with and without classify()
// to show that the trees are identical and what classify() saves. CPU only.
//   build/release/samples/03_custom_generator [out.png]
#include <algorithm>
#include <cstdio>
#include <utility>
#include <vector>
#include <glm/glm.hpp>

#include <octaray/builder.hpp>
#include <octaray/generator.hpp>
#include <octaray/image_io.hpp>
#include <octaray/payload.hpp>
#include <octaray/render.hpp>

namespace {

using octaray::Classification;
using octaray::Coverage;
using octaray::Payload;

// One solid box of the design, in cells of a 64^3 design grid: [lo, hi).
struct Block {
  glm::ivec3 lo, hi;
  glm::vec3 color;  // linear RGB
};

// A stepped pyramid on a ground slab between two colonnades with lintels.
// Every block is at least 3 cells thick, so no voxel has open opposite faces.
std::vector<Block> temple() {
  std::vector<Block> blocks{{{0, 0, 0}, {64, 3, 64}, {0.30f, 0.36f, 0.26f}}};  // ground
  for (int tier = 0; tier < 5; ++tier) {
    int r = 18 - 3 * tier;
    blocks.push_back({{32 - r, 3 + 5 * tier, 32 - r}, {32 + r, 8 + 5 * tier, 32 + r},
                      glm::vec3(0.78f, 0.62f, 0.40f) * (1.0f - 0.06f * tier)});
  }
  for (int x : {3, 57}) {
    for (int z = 6; z < 58; z += 12) blocks.push_back({{x, 3, z}, {x + 4, 24, z + 4}, {0.7f, 0.7f, 0.68f}});
    blocks.push_back({{x - 1, 24, 4}, {x + 5, 27, 60}, {0.55f, 0.52f, 0.5f}});  // lintel over the row
  }
  return blocks;
}

// Voxelises the blocks at any depth >= 6: a design cell is 2^(depth-6) voxels.
// A voxel takes the colour of the first block holding it. Pure and immutable,
// so it is thread-safe as the builder requires.
class TempleGenerator final : public octaray::Generator {
 public:
  explicit TempleGenerator(std::vector<Block> blocks) : blocks_(std::move(blocks)) {}

  Payload sample(glm::ivec3 v, int depth) const override {
    int b = block_at(v, depth);
    if (b < 0) return octaray::k_empty;
    // The normal points to the open faces. A voxel with none is hidden and
    // carries the interior payload, so solid insides merge into big nodes.
    glm::vec3 normal(0.0f);
    for (int axis = 0; axis < 3; ++axis) {
      for (int sign : {-1, 1}) {
        glm::ivec3 n = v;
        n[axis] += sign;
        if (block_at(n, depth) < 0) normal[axis] += static_cast<float>(sign);
      }
    }
    glm::vec3 color = blocks_[b].color;
    if (normal == glm::vec3(0.0f)) return octaray::make_interior_payload(color);
    // Only surface voxels vary (darker every other course of cells): a
    // classify() answer covers hidden voxels only, so this costs it nothing.
    if ((v.y >> (depth - 6)) % 2 == 1) color *= 0.88f;
    return octaray::make_payload(color, glm::normalize(normal));
  }

  // Conservative, never a guess: empty only when no block touches the cube;
  // uniform only when the cube grown by one voxel lies inside the first block
  // that touches it, so every voxel is that block's and hidden (its six
  // neighbours are solid), hence exactly what sample() would return.
  // Anything else is "mixed" and the builder looks at the cube's children.
  Classification classify(octaray::VoxelBox box, int depth) const override {
    glm::ivec3 lo = box.origin, hi = box.origin + (1 << box.log2_size);
    for (const Block& block : blocks_) {
      glm::ivec3 b_lo = block.lo << (depth - 6), b_hi = block.hi << (depth - 6);
      bool touches = glm::all(glm::lessThan(lo, b_hi)) && glm::all(glm::lessThan(b_lo, hi));
      if (!touches) continue;
      bool encloses = glm::all(glm::lessThanEqual(b_lo, lo - 1)) && glm::all(glm::lessThanEqual(hi + 1, b_hi));
      if (encloses) return {Coverage::uniform, octaray::make_interior_payload(block.color)};
      return {};  // mixed
    }
    return {Coverage::empty};
  }

 private:
  int block_at(glm::ivec3 v, int depth) const {
    glm::ivec3 cell = v >> (depth - 6);  // v < 0 stays < 0: outside every block
    for (std::size_t i = 0; i < blocks_.size(); ++i) {
      if (glm::all(glm::greaterThanEqual(cell, blocks_[i].lo)) && glm::all(glm::lessThan(cell, blocks_[i].hi))) {
        return static_cast<int>(i);
      }
    }
    return -1;
  }

  std::vector<Block> blocks_;
};

// The same voxels with classify() hidden (the default says "mixed"), so the
// builder has to sample every voxel: the baseline classify() is measured against.
// The builder still asks, so its classify() calls are the default's "mixed" answers.
class SampleOnly final : public octaray::Generator {
 public:
  explicit SampleOnly(const octaray::Generator& inner) : inner_(inner) {}
  Payload sample(glm::ivec3 v, int depth) const override { return inner_.sample(v, depth); }

 private:
  const octaray::Generator& inner_;
};

bool same_tree(const octaray::Svo& a, const octaray::Svo& b) {
  return a.depth() == b.depth() && a.levels() == b.levels() && a.node_count() == b.node_count() &&
         a.root().payload == b.root().payload && a.root().child == b.root().child &&
         std::ranges::equal(a.words(), b.words());
}

void print_stats(const char* name, const octaray::BuildStats& s) {
  std::printf("%-14s %10llu %10llu %8llu %9llu %8.1f\n", name, static_cast<unsigned long long>(s.sample_calls),
              static_cast<unsigned long long>(s.classify_calls), static_cast<unsigned long long>(s.nodes),
              static_cast<unsigned long long>(s.bytes), s.wall_ms);
}

int fail(const char* message) {
  std::fprintf(stderr, "03_custom_generator: %s\n", message);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  const char* output = argc > 1 ? argv[1] : "03_custom_generator.png";
  constexpr int k_depth = 8;  // 256^3 voxels; the design needs depth >= 6
  constexpr int k_width = 640, k_height = 360;

  // 1. Build twice: once as written, once with classify() hidden.
  TempleGenerator temple_gen(temple());
  SampleOnly sample_only(temple_gen);
  octaray::BuildStats with, without;
  auto svo = octaray::build(temple_gen, {.depth = k_depth}, &with);
  if (!svo) return fail(svo.error().message.c_str());
  auto baseline = octaray::build(sample_only, {.depth = k_depth}, &without);
  if (!baseline) return fail(baseline.error().message.c_str());

  // 2. classify() may only skip work, never change the result: word for word.
  std::printf("%-14s %10s %10s %8s %9s %8s\n", "build", "sample()", "classify()", "nodes", "bytes", "wall ms");
  print_stats("with classify", with);
  print_stats("sample only", without);
  if (!same_tree(*svo, *baseline)) return fail("the trees differ: classify() disagrees with sample()");
  std::printf("trees identical (%zu words); classify() saved %.1f%% of sample() calls\n", svo->words().size(),
              100.0 * (1.0 - static_cast<double>(with.sample_calls) / static_cast<double>(without.sample_calls)));

  // 3. Render it with the CPU reference raycaster (all cores) and save a PNG.
  octaray::Camera camera = octaray::look_at({1.45f, 0.85f, 1.65f}, {0.5f, 0.18f, 0.5f}, 45.0f);
  octaray::RenderSettings settings{.shadows = true};
  auto frame = octaray::render_cpu(*svo, camera, settings, {.width = k_width, .height = k_height});
  if (!frame) return fail(frame.error().message.c_str());
  if (auto s = octaray::save_image(output, k_width, k_height, frame->color); !s) return fail(s.error().message.c_str());
  std::printf("wrote %s (%dx%d): %llu rays, %.1f iterations per ray, %.1f ms\n", output, k_width, k_height,
              static_cast<unsigned long long>(frame->stats.rays_cast), frame->stats.mean_iterations,
              frame->stats.wall_ms);
  return 0;
}
