#include "gltf_scene_reader.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <atomic>
#include <optional>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "accessor_view.hpp"
#include "gltf_material_reader.hpp"
#include "huge_pages.hpp"
#include "octaray/log.hpp"
#include "tinygltf_config.hpp"

namespace octaray::import {
namespace {

constexpr int k_byte = TINYGLTF_COMPONENT_TYPE_BYTE, k_ubyte = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
              k_short = TINYGLTF_COMPONENT_TYPE_SHORT, k_ushort = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
              k_uint = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, k_float = TINYGLTF_COMPONENT_TYPE_FLOAT;

// Required extensions whose absence of support cannot change what is solid or its base colour.
bool supported_required_extension(const std::string& name) {
  return name == "KHR_mesh_quantization" || name == "KHR_materials_unlit";
}

bool all_finite(const std::vector<double>& values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

bool all_finite(const glm::dmat4& m) {
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      if (!std::isfinite(m[c][r])) return false;
    }
  }
  return true;
}

bool all_finite(glm::dvec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// A node's local matrix: `matrix` (column-major) or translation * rotation * scale.
Result<glm::dmat4> local_matrix(const tinygltf::Node& node) {
  if (!node.matrix.empty()) {
    if (node.matrix.size() != 16 || !all_finite(node.matrix)) return Error{"matrix is not 16 finite numbers"};
    return glm::make_mat4(node.matrix.data());
  }
  const auto& t = node.translation;
  const auto& r = node.rotation;
  const auto& s = node.scale;
  if ((!t.empty() && t.size() != 3) || !all_finite(t)) return Error{"translation is not 3 finite numbers"};
  if ((!r.empty() && r.size() != 4) || !all_finite(r)) return Error{"rotation is not 4 finite numbers"};
  if ((!s.empty() && s.size() != 3) || !all_finite(s)) return Error{"scale is not 3 finite numbers"};
  glm::dmat4 m(1.0);
  if (!t.empty()) m = glm::translate(m, glm::dvec3(t[0], t[1], t[2]));
  if (!r.empty()) {
    glm::dquat q(r[3], r[0], r[1], r[2]);  // glTF stores x, y, z, w
    double length = glm::length(q);
    if (!(length > 0.0)) return Error{"rotation is the zero quaternion"};
    m *= glm::mat4_cast(q / length);
  }
  if (!s.empty()) m = glm::scale(m, glm::dvec3(s[0], s[1], s[2]));
  return m;
}

// A primitive instance, validated, waiting for the world -> volume transform.
struct PrimitiveSource {
  glm::dmat4 world{1.0};
  AccessorView positions;
  std::optional<AccessorView> indices, normals, uvs, colors;
  std::uint32_t material = 0;
  std::size_t triangles = 0;
};

class SceneReader {
 public:
  SceneReader(const tinygltf::Model& gltf, const MeshDesc& desc, const std::string& source)
      : gltf_(gltf), desc_(desc), source_(source), materials_(gltf, out_, source) {}

  Result<MeshModel> read();

 private:
  Status check_extensions();
  Result<int> pick_scene() const;
  Status walk_nodes(int scene);
  Status add_primitive(const glm::dmat4& world, int mesh, int index);
  Status open_attributes(PrimitiveSource& p, const tinygltf::Primitive& prim, const std::string& name);
  Status check_formats(const PrimitiveSource& p) const;
  Status count_triangles(PrimitiveSource& p, const std::string& name);
  Status extend_bounds(const PrimitiveSource& p, const std::string& name);
  Status place();
  Status emit(const PrimitiveSource& p);
  Error fail(const std::string& what) const { return Error{source_ + ": " + what}; }

  const tinygltf::Model& gltf_;
  const MeshDesc& desc_;
  const std::string& source_;
  MeshModel out_;
  MaterialReader materials_;
  bool quantized_ = false;  // KHR_mesh_quantization: integer attributes allowed
  std::vector<PrimitiveSource> primitives_;
  std::uint64_t triangles_ = 0, vertices_ = 0;
  glm::dvec3 lo_{HUGE_VAL}, hi_{-HUGE_VAL};
};

Result<MeshModel> SceneReader::read() {
  if (Status s = check_extensions(); !s) return s.error();
  auto scene = pick_scene();
  if (!scene) return scene.error();
  if (Status s = walk_nodes(*scene); !s) return s.error();
  if (out_.stats.skipped_primitives > 0) {
    log(LogLevel::warning, source_ + ": " + std::to_string(out_.stats.skipped_primitives) +
                               " primitives are points, lines or strips, not TRIANGLES; skipped");
  }
  if (triangles_ == 0) return fail("scene " + std::to_string(*scene) + " has no triangles");
  if (Status s = place(); !s) return s.error();
  out_.triangles.reserve(triangles_);
  out_.attributes.reserve(triangles_);
  advise_huge_pages(out_.triangles.data(), triangles_ * sizeof(MeshTriangle));
  advise_huge_pages(out_.attributes.data(), triangles_ * sizeof(TriangleAttributes));
  out_.vertices.reserve(vertices_);
  auto any = [&](auto member) {
    return std::any_of(primitives_.begin(), primitives_.end(), [&](const PrimitiveSource& p) { return bool(p.*member); });
  };
  if (any(&PrimitiveSource::normals)) out_.normals.resize(vertices_);
  if (any(&PrimitiveSource::uvs)) out_.uvs.resize(vertices_);
  if (any(&PrimitiveSource::colors)) out_.colors.resize(vertices_);
  for (const PrimitiveSource& p : primitives_) {
    if (Status s = emit(p); !s) return s.error();
  }
  out_.stats.triangles = out_.triangles.size();
  out_.stats.textures = static_cast<std::uint32_t>(out_.textures.size());
  return std::move(out_);
}

Status SceneReader::check_extensions() {
  for (const std::string& name : gltf_.extensionsRequired) {
    if (!supported_required_extension(name)) return fail("requires extension " + name + ", which is not supported");
  }
  auto uses = [&](const std::vector<std::string>& list) {
    return std::find(list.begin(), list.end(), "KHR_mesh_quantization") != list.end();
  };
  quantized_ = uses(gltf_.extensionsUsed) || uses(gltf_.extensionsRequired);
  return {};
}

Result<int> SceneReader::pick_scene() const {
  int count = static_cast<int>(gltf_.scenes.size());
  int scene = desc_.scene >= 0 ? desc_.scene : gltf_.defaultScene >= 0 ? gltf_.defaultScene : 0;
  if (count == 0) return fail("the file has no scenes");
  if (scene >= count) {
    return fail("scene " + std::to_string(scene) + " does not exist (the file has " + std::to_string(count) + ")");
  }
  return scene;
}

// Depth-first, children in order, with an explicit stack: a file may nest
// nodes deeper than the call stack would allow. A node met twice means the
// graph is not a tree (a cycle, or two parents): an Error, never a loop.
Status SceneReader::walk_nodes(int scene) {
  struct Pending {
    int node;
    glm::dmat4 parent;
  };
  std::vector<Pending> stack;
  const std::vector<int>& roots = gltf_.scenes[static_cast<std::size_t>(scene)].nodes;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({*it, glm::dmat4(1.0)});
  std::vector<bool> seen(gltf_.nodes.size(), false);
  while (!stack.empty()) {
    Pending at = stack.back();
    stack.pop_back();
    std::string name = "node " + std::to_string(at.node);
    if (at.node < 0 || static_cast<std::size_t>(at.node) >= gltf_.nodes.size()) return fail(name + " does not exist");
    if (seen[static_cast<std::size_t>(at.node)]) return fail(name + " is reached twice: the node graph is not a tree");
    seen[static_cast<std::size_t>(at.node)] = true;
    const tinygltf::Node& node = gltf_.nodes[static_cast<std::size_t>(at.node)];
    auto local = local_matrix(node);
    if (!local) return fail(name + ": " + local.error().message);
    glm::dmat4 world = at.parent * *local;
    if (node.mesh >= 0) {
      if (static_cast<std::size_t>(node.mesh) >= gltf_.meshes.size()) {
        return fail(name + ": mesh " + std::to_string(node.mesh) + " does not exist");
      }
      const auto& prims = gltf_.meshes[static_cast<std::size_t>(node.mesh)].primitives;
      for (std::size_t i = 0; i < prims.size(); ++i) {
        if (Status s = add_primitive(world, node.mesh, static_cast<int>(i)); !s) return s;
      }
    }
    for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) stack.push_back({*it, world});
  }
  return {};
}

Status SceneReader::add_primitive(const glm::dmat4& world, int mesh, int index) {
  const tinygltf::Primitive& prim =
      gltf_.meshes[static_cast<std::size_t>(mesh)].primitives[static_cast<std::size_t>(index)];
  std::string name = "mesh " + std::to_string(mesh) + " primitive " + std::to_string(index);
  if (prim.mode != TINYGLTF_MODE_TRIANGLES) {
    ++out_.stats.skipped_primitives;  // reported once, in read()
    return {};
  }
  PrimitiveSource p;
  p.world = world;
  if (Status s = open_attributes(p, prim, name); !s) return s;
  if (Status s = count_triangles(p, name); !s) return s;
  if (Status s = extend_bounds(p, name); !s) return s;
  ++out_.stats.primitives;
  primitives_.push_back(std::move(p));
  return {};
}

// Opens and format-checks every accessor the primitive needs; integer
// attribute formats are allowed with KHR_mesh_quantization only.
Status SceneReader::open_attributes(PrimitiveSource& p, const tinygltf::Primitive& prim, const std::string& name) {
  auto open = [&](int accessor, const std::string& what) -> Result<std::optional<AccessorView>> {
    if (accessor < 0) return std::optional<AccessorView>();
    auto view = AccessorView::open(gltf_, accessor, what + " of " + name);
    if (!view) return fail(view.error().message);
    return std::optional<AccessorView>(std::move(*view));
  };
  auto attribute = [&](const std::string& key) {
    auto found = prim.attributes.find(key);
    return open(found == prim.attributes.end() ? -1 : found->second, key);
  };
  auto material = materials_.material(prim.material);
  if (!material) return material.error();
  p.material = *material;
  const MeshMaterial& m = out_.materials[p.material];
  Result<std::optional<AccessorView>> views[] = {
      attribute("POSITION"), open(prim.indices, "indices"), attribute("NORMAL"),
      m.texture >= 0 ? attribute("TEXCOORD_" + std::to_string(m.texcoord)) : std::optional<AccessorView>(),
      attribute("COLOR_0")};
  for (const auto& v : views) {
    if (!v) return v.error();
  }
  if (!*views[0]) return fail(name + " has no POSITION attribute");
  p.positions = std::move(**views[0]);
  p.indices = std::move(*views[1]);
  p.normals = std::move(*views[2]);
  p.uvs = std::move(*views[3]);
  p.colors = std::move(*views[4]);
  if (Status s = check_formats(p); !s) return s;
  for (const auto* view : {&p.normals, &p.uvs, &p.colors}) {
    if (*view && (*view)->count() != p.positions.count()) {
      return fail(name + ": an attribute has " + std::to_string((*view)->count()) + " elements, POSITION has " +
                  std::to_string(p.positions.count()));
    }
  }
  return {};
}

// The component encodings the glTF spec allows for each attribute (core,
// and what KHR_mesh_quantization adds).
constexpr ComponentFormat k_float_only[] = {{k_float, false}};
constexpr ComponentFormat k_index_types[] = {{k_ubyte, false}, {k_ushort, false}, {k_uint, false}};
constexpr ComponentFormat k_float_or_unit_ints[] = {{k_float, false}, {k_ubyte, true}, {k_ushort, true}};
constexpr ComponentFormat k_signed_unit_ints[] = {{k_byte, true}, {k_short, true}};
constexpr ComponentFormat k_small_ints[] = {{k_byte, false},  {k_byte, true},  {k_ubyte, false},  {k_ubyte, true},
                                            {k_short, false}, {k_short, true}, {k_ushort, false}, {k_ushort, true}};

Status SceneReader::check_formats(const PrimitiveSource& p) const {
  using Formats = std::span<const ComponentFormat>;
  auto check = [&](const std::optional<AccessorView>& view, std::initializer_list<int> components, Formats core,
                   Formats quantized) -> Status {
    if (!view) return {};
    Status s = view->expect(components, core);
    if (s || (quantized_ && view->expect(components, quantized))) return {};
    return fail(s.error().message);
  };
  const Status results[] = {
      check(p.positions, {3}, k_float_only, k_small_ints),
      check(p.indices, {1}, k_index_types, {}),
      check(p.normals, {3}, k_float_only, k_signed_unit_ints),
      check(p.uvs, {2}, k_float_or_unit_ints, k_small_ints),  // quantized: any 8/16-bit integer
      check(p.colors, {3, 4}, k_float_or_unit_ints, {}),
  };
  for (const Status& s : results) {
    if (!s) return s;
  }
  return {};
}

// Triangles of the primitive, every index checked against the vertex count
// so that emit() can trust them.
Status SceneReader::count_triangles(PrimitiveSource& p, const std::string& name) {
  std::size_t corners = p.indices ? p.indices->count() : p.positions.count();
  if (corners % 3 != 0) {
    log(LogLevel::warning, source_ + ": " + name + ": " + std::to_string(corners) +
                               " corners is not a multiple of 3; the last " + std::to_string(corners % 3) +
                               " are ignored");
  }
  p.triangles = corners / 3;
  if (p.indices) {
    const std::size_t count = p.triangles * 3, vertices = p.positions.count();
    // The first index out of range, if any (on worker threads: the smallest found).
    std::size_t bad = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, count, 1 << 16), count,
        [&](const auto& range, std::size_t found) {
          for (std::size_t i = range.begin(); i < range.end() && i < found; ++i) {
            if (p.indices->index(i) >= vertices) return i;
          }
          return found;
        },
        [](std::size_t a, std::size_t b) { return std::min(a, b); });
    if (bad < count) {
      return fail(name + ": index " + std::to_string(bad) + " is " + std::to_string(p.indices->index(bad)) +
                  ", but POSITION has " + std::to_string(vertices) + " vertices");
    }
  }
  triangles_ += p.triangles;
  if (triangles_ > desc_.max_triangles) {
    return fail("the scene has more than " + std::to_string(desc_.max_triangles) +
                " triangles (MeshDesc::max_triangles)");
  }
  return {};
}

// World bounds of the primitive's vertices (for the fit), and the check that
// every position is finite: after this nothing later can meet a NaN.
Status SceneReader::extend_bounds(const PrimitiveSource& p, const std::string& name) {
  // More vertices than triangle corners is waste; bounding it keeps a file
  // that instances a huge vertex array in many nodes from taking forever.
  vertices_ += p.positions.count();
  if (vertices_ > 3ull * desc_.max_triangles) {
    return fail("the scene has more than " + std::to_string(3ull * desc_.max_triangles) +
                " vertices (3 x MeshDesc::max_triangles)");
  }
  // Bounds and the first position that is not finite, on worker threads.
  struct Extent {
    glm::dvec3 lo{HUGE_VAL}, hi{-HUGE_VAL};
    std::size_t bad = SIZE_MAX;
  };
  Extent extent = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, p.positions.count(), 1 << 14), Extent{},
      [&](const auto& range, Extent e) {
        for (std::size_t i = range.begin(); i < range.end() && i < e.bad; ++i) {
          glm::dvec3 w(p.world * glm::dvec4(glm::dvec3(p.positions.element(i)), 1.0));
          if (!all_finite(w)) {
            e.bad = i;
            break;
          }
          e.lo = glm::min(e.lo, w);
          e.hi = glm::max(e.hi, w);
        }
        return e;
      },
      [](Extent a, const Extent& b) {
        return Extent{glm::min(a.lo, b.lo), glm::max(a.hi, b.hi), std::min(a.bad, b.bad)};
      });
  if (extent.bad != SIZE_MAX) {
    return fail(name + ": POSITION " + std::to_string(extent.bad) +
                " is not finite (in the file or after node transforms)");
  }
  lo_ = glm::min(lo_, extent.lo);
  hi_ = glm::max(hi_, extent.hi);
  return {};
}

// World -> volume: the caller's transform, or the uniform fit.
Status SceneReader::place() {
  out_.stats.world_min = lo_;
  out_.stats.world_max = hi_;
  if (desc_.transform) {
    glm::dmat4 m(*desc_.transform);
    if (!all_finite(m)) return fail("MeshDesc::transform is not finite");
    out_.stats.world_to_volume = m;
    return {};
  }
  if (!(desc_.margin >= 0.0f && desc_.margin < 0.5f)) return fail("MeshDesc::margin must be in [0, 0.5)");
  glm::dvec3 extent = hi_ - lo_;
  double longest = std::max({extent.x, extent.y, extent.z});
  if (!(longest > 0.0)) return fail("every vertex of the scene is at one point; there is nothing to fit");
  double scale = (1.0 - 2.0 * static_cast<double>(desc_.margin)) / longest;
  glm::dvec3 offset = glm::dvec3(0.5) - scale * 0.5 * (lo_ + hi_);
  out_.stats.world_to_volume = glm::scale(glm::translate(glm::dmat4(1.0), offset), glm::dvec3(scale));
  return {};
}

// Each vertex is transformed once (its normal too), then the triangles
// gather their corners; both loops run on worker threads, writing disjoint
// slots, so the result does not depend on the thread count.
Status SceneReader::emit(const PrimitiveSource& p) {
  glm::dmat4 to_volume = out_.stats.world_to_volume * p.world;
  glm::dmat3 linear(to_volume);
  double det = glm::determinant(linear);
  // Normals go through the inverse transpose; a singular transform flattens
  // the mesh, and its normals are then meaningless: geometric ones are used.
  bool normals = p.normals && det != 0.0 && std::isfinite(det);
  glm::dmat3 normal_matrix = normals ? glm::transpose(glm::inverse(linear)) : glm::dmat3(1.0);
  std::uint8_t flags = (normals ? TriangleAttributes::has_normals : 0) | (p.uvs ? TriangleAttributes::has_uv : 0) |
                       (p.colors ? TriangleAttributes::has_colors : 0) | (det < 0.0 ? TriangleAttributes::mirrored : 0);
  const std::size_t vertex_count = p.positions.count();
  const std::size_t base = out_.vertices.size();
  out_.vertices.resize(base + vertex_count);
  std::atomic<bool> finite{true};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, vertex_count, 4096), [&](const auto& range) {
    for (std::size_t v = range.begin(); v < range.end(); ++v) {
      glm::dvec3 at(to_volume * glm::dvec4(glm::dvec3(p.positions.element(v)), 1.0));
      if (!all_finite(at)) finite = false;
      out_.vertices[base + v] = at;
      if (normals) {
        glm::dvec3 n = normal_matrix * glm::dvec3(p.normals->element(v));
        double length = glm::length(n);
        out_.normals[base + v] = length > 0.0 && std::isfinite(length) ? glm::vec3(n / length) : glm::vec3(0.0f);
      }
      if (p.uvs) out_.uvs[base + v] = glm::vec2(p.uvs->element(v));
      if (p.colors) out_.colors[base + v] = glm::clamp(glm::vec3(p.colors->element(v)), 0.0f, 1.0f);
    }
  });
  const std::size_t first = out_.triangles.size();
  auto corner_vertex = [&](std::size_t t, int c) { return p.indices ? p.indices->index(t * 3 + c) : t * 3 + c; };
  if (!finite) {
    for (std::size_t t = 0; t < p.triangles; ++t) {
      for (int c = 0; c < 3; ++c) {
        if (!all_finite(out_.vertices[base + corner_vertex(t, c)])) {
          return fail("triangle " + std::to_string(first + t) +
                      " is not finite in volume space (the world -> volume transform overflows)");
        }
      }
    }
  }
  out_.triangles.resize(first + p.triangles);
  out_.attributes.resize(first + p.triangles);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, p.triangles, 4096), [&](const auto& range) {
    for (std::size_t t = range.begin(); t < range.end(); ++t) {
      MeshTriangle& tri = out_.triangles[first + t];
      TriangleAttributes& attr = out_.attributes[first + t];
      attr.material = p.material;
      attr.flags = flags;
      for (int c = 0; c < 3; ++c) {
        auto v = static_cast<std::uint32_t>(base + corner_vertex(t, c));
        attr.vertex[c] = v;
        tri.corner[c] = out_.vertices[v];
      }
    }
  });
  return {};
}

}  // namespace

Result<MeshModel> read_gltf_scene(const tinygltf::Model& gltf, const MeshDesc& desc, const std::string& source) {
  return SceneReader(gltf, desc, source).read();
}

}  // namespace octaray::import
