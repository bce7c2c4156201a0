// octaray::procgen (private): turns a scalar field into a Generator.
//
// Every procedural scene is a "field": a function of volume-space position
// whose value is <= 0 inside the solid (a signed distance, or any function
// with that sign convention), plus a conservative range of it over a box.
// FieldGenerator does the voxel-level work once for all of them: voxel
// centres, hidden-voxel detection, normals, payload packing and the
// conservative classify(). A field's functions are inlined into it (one
// template instance per field type), so sample() costs no virtual call beyond
// the Generator interface itself.
//
// The voxel rules, shared by sample() and classify():
//  - voxel v of a 2^D grid is solid iff eval(centre).value <= 0, with
//    centre = (v + 0.5) / 2^D computed in double (exact up to depth 52);
//  - a solid voxel is hidden (interior payload of its material, no normal)
//    iff all six face neighbours are solid. Neighbours outside the grid count
//    as empty: a solid cut by the volume border shows its cut face. A field
//    may declare a Lipschitz-style shortcut, hidden_below(h): a voxel off the
//    border whose value is below it has only solid neighbours, and is taken
//    as hidden without looking at them;
//  - a visible voxel's normal is the field's central-difference gradient over
//    the face neighbours, or, where only the grid border exposes it, the
//    outward border direction.
#pragma once

#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "interval.hpp"
#include "octaray/generator.hpp"
#include "octaray/payload.hpp"

namespace octaray::procgen {

// What a field says about one point.
struct FieldSample {
  double value = 1.0;  // <= 0: solid
  int material = 0;    // index below material_count()
  double extra = 0.0;  // a field's own colour input (orbit trap, height...)
};

// A conservative range of a field over every point of a box.
struct FieldBound {
  Interval value{-1.0, 1.0};
  int material = -1;  // the material of every solid point, or -1 if unknown
};

// A closed axis-aligned box in volume space.
struct Box3 {
  glm::dvec3 lo{0.0};
  glm::dvec3 hi{0.0};
  glm::dvec3 center() const { return 0.5 * (lo + hi); }
  glm::dvec3 half_size() const { return 0.5 * (hi - lo); }
  // Half of the diagonal: every point lies this close to center().
  double radius() const { return glm::length(half_size()); }
};

// What FieldGenerator needs of a field. All members are const and pure.
// Optional speed-ups a field may add: eval_neighbour(q, axis, centre) to
// reuse the centre sample's work for a face neighbour, a static
// k_bound_before_neighbours to try bound() over a voxel's neighbourhood
// before sampling its six neighbours (for costly fields), and a static
// k_cheap_eval to evaluate afresh instead of through SampleMemo.
template <class F>
concept VolumeField = requires(const F& f, glm::dvec3 p, const Box3& box, const FieldSample& s,
                               glm::vec3 normal, int material, double h) {
  { f.eval(p) } -> std::same_as<FieldSample>;
  // Covers eval() over every point of the box, rounding included.
  { f.bound(box) } -> std::same_as<FieldBound>;
  // value < hidden_below(h) implies every face neighbour (h away) is solid.
  // -infinity where the field knows no such bound.
  { f.hidden_below(h) } -> std::convertible_to<double>;
  { f.surface_color(p, s, normal) } -> std::convertible_to<glm::vec3>;
  // Constant per material, so interiors merge into large uniform nodes.
  { f.interior_color(material) } -> std::convertible_to<glm::vec3>;
  { f.material_count() } -> std::convertible_to<int>;
};

// 2^-depth exactly, without a libm call on the hot path.
inline double voxel_edge(int depth) {
  return std::bit_cast<double>(static_cast<std::uint64_t>(1023 - depth) << 52);
}

// A per-thread memo of field samples at voxel centres. sample() evaluates a
// voxel and its six face neighbours, and the builder samples neighbouring
// voxels one after another (Morton order), so without it most centres near
// a surface are evaluated several times. Direct-mapped and exact: an entry
// answers only for the same generator, depth and voxel, and eval() is pure,
// so a build gives the same bytes with or without it.
class SampleMemo {
 public:
  // The generator's tag (from next_tag) with the depth in its low byte.
  static std::uint64_t tag(std::uint64_t generator, int depth) {
    return generator << 8 | static_cast<std::uint64_t>(depth);
  }
  static std::uint64_t next_tag() {
    static std::atomic<std::uint64_t> counter{0};
    return counter.fetch_add(1, std::memory_order_relaxed) + 1;  // 0 marks a free entry
  }

  // This thread's memo, made on its first sample.
  static SampleMemo& local() {
    thread_local std::unique_ptr<SampleMemo> memo = std::make_unique<SampleMemo>();
    return *memo;
  }

  // The sample of voxel v (any integers: a border voxel's neighbour lies
  // outside the grid), computed by eval() when this thread has not kept it.
  template <class Eval>
  FieldSample get(std::uint64_t tag, glm::ivec3 v, Eval&& eval) {
    // The low coordinate bits: voxels of one 32x16x16 block never collide.
    const auto slot = static_cast<std::uint32_t>(v.x & 31) | static_cast<std::uint32_t>(v.y & 15) << 5 |
                      static_cast<std::uint32_t>(v.z & 15) << 9;
    Entry& e = entries_[slot];
    if (e.tag != tag || e.voxel != v) e = {tag, v, eval()};
    return e.sample;
  }

 private:
  struct Entry {
    std::uint64_t tag = 0;
    glm::ivec3 voxel{0};
    FieldSample sample;
  };
  std::array<Entry, 32 * 16 * 16> entries_{};  // one per voxel of a block, below
};

template <VolumeField F>
class FieldGenerator final : public Generator {
 public:
  explicit FieldGenerator(F field) : field_(std::move(field)), tag_(SampleMemo::next_tag()) {
    for (int m = 0; m < field_.material_count(); ++m) {
      interior_.push_back(make_interior_payload(field_.interior_color(m)));
    }
  }

  const F& field() const { return field_; }
  Payload interior_payload() const override { return interior_.empty() ? k_empty : interior_[0]; }

  Payload sample(glm::ivec3 v, int depth) const override {
    const double h = voxel_edge(depth);
    const glm::dvec3 p = (glm::dvec3(v) + 0.5) * h;
    SampleMemo* memo = k_cheap ? nullptr : &SampleMemo::local();  // one thread-local lookup per sample
    const std::uint64_t tag = SampleMemo::tag(tag_, depth);
    const FieldSample s = eval_at(memo, tag, v, [&] { return field_.eval(p); });
    if (!(s.value <= 0.0)) return k_empty;  // NaN reads as empty
    const int last = (1 << depth) - 1;
    const bool on_border =
        v.x == 0 || v.y == 0 || v.z == 0 || v.x == last || v.y == last || v.z == last;
    if (!on_border && (s.value < field_.hidden_below(h) || proves_hidden(p, h))) {
      return interior_[s.material];
    }
    return sample_surface(memo, tag, v, last, p, h, s);
  }

  Classification classify(VoxelBox box, int depth) const override {
    const std::int64_t n = std::int64_t{1} << depth;
    const std::int64_t size = std::int64_t{1} << box.log2_size;
    const double h = voxel_edge(depth);
    Box3 centres;       // the centres of the box's voxels inside the grid
    bool inner = true;  // the box keeps off the grid's outermost voxel layer
    for (int a = 0; a < 3; ++a) {
      const std::int64_t first = std::max<std::int64_t>(box.origin[a], 0);
      const std::int64_t end = std::min<std::int64_t>(box.origin[a] + size, n);
      if (first >= end) return {Coverage::empty, k_empty};  // wholly outside
      inner = inner && box.origin[a] >= 1 && box.origin[a] + size <= n - 1;
      centres.lo[a] = (static_cast<double>(first) + 0.5) * h;
      centres.hi[a] = (static_cast<double>(end) - 0.5) * h;
    }
    const FieldBound b = field_.bound(centres);
    if (b.value.lo > 0.0) return {Coverage::empty, k_empty};
    // Uniform needs every voxel hidden: none on the border (those show their
    // cut face), one material, and either the shortcut for every voxel or
    // every face neighbour solid (the box grown by one voxel is all solid).
    if (!inner || b.material < 0 || !(b.value.hi <= 0.0)) return {};
    const bool hidden = b.value.hi < field_.hidden_below(h) ||
                        field_.bound({centres.lo - h, centres.hi + h}).value.hi <= 0.0;
    if (hidden) return {Coverage::uniform, interior_[b.material]};
    return {};
  }

 private:
  // The field at voxel w's centre: through this thread's memo, or afresh
  // for a field that is cheaper to evaluate than to look up (memo null).
  template <class Eval>
  static FieldSample eval_at(SampleMemo* memo, std::uint64_t tag, glm::ivec3 w, Eval&& eval) {
    if constexpr (k_cheap) {
      return eval();
    } else {
      return memo->get(tag, w, eval);
    }
  }

  // A solid voxel near the surface: hidden unless a face neighbour is open.
  Payload sample_surface(SampleMemo* memo, std::uint64_t tag, glm::ivec3 v, int last,
                         glm::dvec3 p, double h, const FieldSample& s) const {
    glm::dvec3 gradient(0.0);    // central differences of the field
    glm::dvec3 open_dir(0.0);    // sum of directions towards open neighbours
    glm::dvec3 border_dir(0.0);  // the same, for neighbours outside the grid
    bool any_open = false;       // some neighbour is empty or outside
    bool field_open = false;     // some neighbour inside the grid is empty
    for (int a = 0; a < 3; ++a) {
      std::array<double, 2> side{};
      for (int k = 0; k < 2; ++k) {
        const int sign = 2 * k - 1;
        glm::dvec3 q = p;
        q[a] += sign * h;  // exact: the centre of voxel v +- 1 along a
        glm::ivec3 w = v;
        w[a] += sign;
        side[k] = eval_at(memo, tag, w, [&] { return neighbour(q, a, s); }).value;
        const bool outside = v[a] + sign < 0 || v[a] + sign > last;
        const bool open = outside || !(side[k] <= 0.0);
        if (outside) border_dir[a] += sign;
        if (open) open_dir[a] += sign;
        any_open = any_open || open;
        field_open = field_open || (open && !outside);
      }
      gradient[a] = side[1] - side[0];
    }
    if (!any_open) return interior_[s.material];
    const glm::vec3 normal = pick_normal(field_open ? gradient : border_dir, open_dir);
    return make_payload(field_.surface_color(p, s, normal), normal);
  }

  // Fields whose eval() is costly (fractals) may ask for their bound over
  // the voxel and its face neighbours before the six neighbour samples.
  bool proves_hidden(glm::dvec3 p, double h) const {
    if constexpr (requires { F::k_bound_before_neighbours; }) {
      return field_.bound({p - h, p + h}).value.hi <= 0.0;
    } else {
      return false;
    }
  }

  // A face neighbour's sample; a field may reuse the centre's work for it
  // (terrain: a vertical neighbour has the same ground height).
  FieldSample neighbour(glm::dvec3 q, int axis, const FieldSample& centre) const {
    if constexpr (requires { field_.eval_neighbour(q, axis, centre); }) {
      return field_.eval_neighbour(q, axis, centre);
    } else {
      return field_.eval(q);
    }
  }

  // The first usable direction of: the preferred one, the open faces, up.
  static glm::vec3 pick_normal(glm::dvec3 preferred, glm::dvec3 open_dir) {
    for (const glm::dvec3& d : {preferred, open_dir}) {
      const double len = glm::length(d);
      if (len > 0.0 && std::isfinite(len)) return glm::vec3(d / len);
    }
    return {0.0f, 1.0f, 0.0f};
  }

  static constexpr bool k_cheap = requires { F::k_cheap_eval; };

  F field_;
  std::uint64_t tag_;              // this generator's entries in SampleMemo
  std::vector<Payload> interior_;  // per material
};

}  // namespace octaray::procgen
