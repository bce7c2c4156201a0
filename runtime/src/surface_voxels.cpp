// surface_voxels(): solid voxels with an empty (or outside) face neighbour,
// counted in tiles of 32^3 voxels. A tile's voxels and a one-voxel border
// around it are filled into a bitmap (a 64-bit row per (y, z), bit x + 1 for
// x in -1..32) from the tree, and a solid voxel is on the surface unless its
// six neighbours' bits are all set. The walk gives tiles only where the
// tree is neither empty nor one solid leaf that holds the tile's border too.
#include <algorithm>
#include <functional>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <glm/common.hpp>
#include <glm/vector_relational.hpp>

#include "bit_count.hpp"
#include "octaray/svo.hpp"

namespace octaray {
namespace {

constexpr int k_tile_log2 = 5;

class SurfaceCounter {
 public:
  SurfaceCounter(const Svo& svo, std::uint64_t max_tiles)
      : svo_(svo), bits_(svo.bits()), grid_(1 << svo.depth()), tile_log2_(std::min(k_tile_log2, svo.depth())),
        tile_(1 << tile_log2_), max_tiles_(max_tiles) {}

  // The tiles first (one walk), then each counted on its own, in parallel.
  std::optional<std::uint64_t> count() {
    walk(svo_.root(), glm::ivec3(0), svo_.levels() * bits_);
    if (over_) return std::nullopt;
    return tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, tiles_.size(), 16), std::uint64_t{0},
        [&](const tbb::blocked_range<std::size_t>& range, std::uint64_t sum) {
          Bitmap map(tile_);
          for (std::size_t i = range.begin(); i < range.end(); ++i) sum += count_tile(map, tiles_[i]);
          return sum;
        },
        std::plus<>());
  }

 private:
  // The node at `origin` of edge 2^log2: tiles where its voxels may be on
  // the surface.
  void walk(const Node& node, glm::ivec3 origin, int log2) {
    if (node.payload == k_empty || over_) return;
    // Past the budget (of tiles, and of nodes walked to find them) the walk stops.
    if (tiles_.size() > max_tiles_ || ++walked_ > 64 * max_tiles_) {
      over_ = true;
      return;
    }
    if (origin.x >= grid_ || origin.y >= grid_ || origin.z >= grid_) return;
    if (log2 <= tile_log2_) return tiles_.push_back(origin & ~(tile_ - 1));
    if (node.is_leaf()) {  // only tiles along its faces with something not solid beyond
      const glm::ivec3 hi = glm::min(origin + (1 << log2), glm::ivec3(grid_));
      const glm::ivec3 n = (hi - origin) >> tile_log2_;
      bool open[3][2];  // [axis][high side]: the layer beyond that face is not all solid
      for (int a = 0; a < 3; ++a) {
        glm::ivec3 lo = origin, up = hi;
        lo[a] = origin[a] - 1, up[a] = origin[a];
        open[a][0] = !solid_box(lo, up);
        lo[a] = hi[a], up[a] = hi[a] + 1;
        open[a][1] = !solid_box(lo, up);
      }
      // The tiles of each open face, each tile once: not again where it lies
      // on an open face met before (a lower axis, or the same layer).
      auto on_open = [&](glm::ivec3 t, int axis) {
        return (t[axis] == 0 && open[axis][0]) || (t[axis] == n[axis] - 1 && open[axis][1]);
      };
      for (int a = 0; a < 3; ++a) {
        for (int side = 0; side < 2; ++side) {
          if (!open[a][side] || (side == 1 && n[a] == 1 && open[a][0])) continue;
          const int u = (a + 1) % 3, v = (a + 2) % 3;
          glm::ivec3 t(0);
          t[a] = side == 0 ? 0 : n[a] - 1;
          for (t[v] = 0; t[v] < n[v]; ++t[v]) {
            for (t[u] = 0; t[u] < n[u]; ++t[u]) {
              if ((u < a && on_open(t, u)) || (v < a && on_open(t, v))) continue;
              if (tiles_.size() > max_tiles_) {
                over_ = true;
                return;
              }
              tiles_.push_back(origin + t * tile_);
            }
          }
        }
      }
      return;
    }
    const ChildBlock block = child_block(svo_.words(), node.child, bits_);
    const int side = 1 << bits_, child_log2 = log2 - bits_;
    if (child_log2 < tile_log2_) {  // children smaller than a tile (a wide node): its tiles whole
      const int n = 1 << (log2 - tile_log2_);
      for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
          for (int x = 0; x < n; ++x) {
            const glm::ivec3 at = origin + glm::ivec3(x, y, z) * tile_;
            if (at.x < grid_ && at.y < grid_ && at.z < grid_) tiles_.push_back(at);
          }
      return;
    }
    for (int s = 0; s < side * side * side; ++s) {
      if (!block.solid(static_cast<std::uint32_t>(s))) continue;
      const glm::ivec3 sub{s & (side - 1), (s >> bits_) & (side - 1), s >> (2 * bits_)};
      walk(block_child(svo_.words(), block, static_cast<std::uint32_t>(s), svo_.header().interior), origin + (sub << child_log2),
           child_log2);
    }
  }

  // True when every voxel of [lo, hi) is solid (outside the grid is not).
  bool solid_box(glm::ivec3 lo, glm::ivec3 hi) const {
    if (glm::any(glm::lessThan(lo, glm::ivec3(0))) || glm::any(glm::greaterThan(hi, glm::ivec3(grid_)))) return false;
    return solid_in(svo_.root(), glm::ivec3(0), svo_.levels() * bits_, lo, hi);
  }
  bool solid_in(const Node& node, glm::ivec3 origin, int log2, glm::ivec3 lo, glm::ivec3 hi) const {
    const glm::ivec3 a = glm::max(origin, lo), b = glm::min(origin + (1 << log2), hi);
    if (a.x >= b.x || a.y >= b.y || a.z >= b.z) return true;  // nothing of the box here
    if (node.payload == k_empty) return false;
    if (node.is_leaf()) return true;
    const ChildBlock block = child_block(svo_.words(), node.child, bits_);
    const int child_log2 = log2 - bits_, side = 1 << bits_;
    const glm::ivec3 first = (a - origin) >> child_log2, last = glm::min((b - 1 - origin) >> child_log2, glm::ivec3(side - 1));
    for (int z = first.z; z <= last.z; ++z)
      for (int y = first.y; y <= last.y; ++y)
        for (int x = first.x; x <= last.x; ++x) {
          const auto s = static_cast<std::uint32_t>(x | y << bits_ | z << (2 * bits_));
          if (!block.solid(s)) return false;
          if (!solid_in(block_child(svo_.words(), block, s, svo_.header().interior), origin + (glm::ivec3(x, y, z) << child_log2),
                        child_log2, a, b)) {
            return false;
          }
        }
    return true;
  }

  // A tile and its border: a 64-bit row per (y, z), bit x + 1 for x in -1..tile.
  struct Bitmap {
    explicit Bitmap(int tile) : rows(static_cast<std::size_t>(tile + 2) * static_cast<std::size_t>(tile + 2)) {}
    std::vector<std::uint64_t> rows;
    glm::ivec3 lo{0}, hi{0};  // the box the rows hold
  };

  // The surface voxels of the tile at `lo`.
  std::uint64_t count_tile(Bitmap& map, glm::ivec3 lo) const {
    std::vector<std::uint64_t>& rows_ = map.rows;
    std::fill(rows_.begin(), rows_.end(), 0ull);
    map.lo = lo - 1;
    map.hi = lo + tile_ + 1;
    fill(map, svo_.root(), glm::ivec3(0), svo_.levels() * bits_);
    std::uint64_t total = 0;
    const int w = tile_ + 2;
    const std::uint64_t inside = ((std::uint64_t{1} << tile_) - 1) << 1;
    for (int z = 1; z <= tile_; ++z) {
      for (int y = 1; y <= tile_; ++y) {
        const std::uint64_t r = rows_[static_cast<std::size_t>(z * w + y)];
        if (r == 0) continue;
        const std::uint64_t covered = (r << 1) & (r >> 1) & rows_[static_cast<std::size_t>(z * w + y - 1)] &
                                      rows_[static_cast<std::size_t>(z * w + y + 1)] & rows_[static_cast<std::size_t>((z - 1) * w + y)] &
                                      rows_[static_cast<std::size_t>((z + 1) * w + y)];
        const std::uint64_t open = r & ~covered & inside;
        total += static_cast<std::uint64_t>(bit_count(static_cast<std::uint32_t>(open)) + bit_count(static_cast<std::uint32_t>(open >> 32)));
      }
    }
    return total;
  }

  // Sets the bits of the node's solid voxels inside the tile's box.
  void fill(Bitmap& map, const Node& node, glm::ivec3 origin, int log2) const {
    if (node.payload == k_empty) return;
    const glm::ivec3 hi = origin + (1 << log2), box_lo_ = map.lo;
    std::vector<std::uint64_t>& rows_ = map.rows;
    const glm::ivec3 a = glm::max(origin, map.lo), b = glm::min(glm::min(hi, map.hi), glm::ivec3(grid_));
    if (a.x >= b.x || a.y >= b.y || a.z >= b.z) return;
    if (node.is_leaf()) {
      const int w = tile_ + 2;
      const std::uint64_t bits = ((b.x - a.x) >= 64 ? ~0ull : ((std::uint64_t{1} << (b.x - a.x)) - 1)) << (a.x - box_lo_.x);
      for (int z = a.z; z < b.z; ++z)
        for (int y = a.y; y < b.y; ++y) rows_[static_cast<std::size_t>((z - box_lo_.z) * w + (y - box_lo_.y))] |= bits;
      return;
    }
    const ChildBlock block = child_block(svo_.words(), node.child, bits_);
    const int side = 1 << bits_, child_log2 = log2 - bits_;
    // Only the children whose cubes meet the box.
    const glm::ivec3 first = glm::max((a - origin) >> child_log2, glm::ivec3(0));
    const glm::ivec3 last = glm::min((b - 1 - origin) >> child_log2, glm::ivec3(side - 1));
    const int w = tile_ + 2;
    for (int z = first.z; z <= last.z; ++z)
      for (int y = first.y; y <= last.y; ++y)
        for (int x = first.x; x <= last.x; ++x) {
          const auto s = static_cast<std::uint32_t>(x | y << bits_ | z << (2 * bits_));
          if (!block.solid(s)) continue;
          if (child_log2 == 0) {  // the children are voxels: their bits straight from the masks
            const glm::ivec3 v = origin + glm::ivec3(x, y, z) - box_lo_;
            rows_[static_cast<std::size_t>(v.z * w + v.y)] |= std::uint64_t{1} << v.x;
            continue;
          }
          fill(map, block_child(svo_.words(), block, s, svo_.header().interior), origin + (glm::ivec3(x, y, z) << child_log2), child_log2);
        }
  }

  const Svo& svo_;
  int bits_, grid_, tile_log2_, tile_;
  std::uint64_t max_tiles_, walked_ = 0;
  bool over_ = false;
  std::vector<glm::ivec3> tiles_;
};

}  // namespace

std::optional<std::uint64_t> surface_voxels(const Svo& svo, std::uint64_t max_tiles) {
  if (svo.depth() < 1) return 0;
  return SurfaceCounter(svo, max_tiles).count();
}

}  // namespace octaray
