#include "world_draw.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <glm/geometric.hpp>

namespace octaray {
namespace {

// Nothing of the instance is on screen: traced by shadow rays only.
constexpr float k_off_screen = 3.0e38f;


// The screen rectangle and view-depth bound of the occupied cells of `p`'s
// volume, from the box's eight corners: conservative by two pixels and a
// relative 1e-5 in depth; and, from the same corners, the cull record: the
// world box of the cells, grown by a relative 1e-5 (rounding of the
// transform) so that no ray that meets the cells misses it.
shader::InstanceCull bound_instance(shader::InstanceParams& p, const CellBox& cells, const Camera& camera,
                                    const FrameSetup& world, int width, int height) {
  glm::vec3 forward = camera_forward(camera), right = camera_right(camera), up = camera_up(camera);
  float near = camera.near_plane, far = camera.far_plane;
  float z_min = 3.0e38f, z_max = -3.0e38f;
  glm::vec2 lo(3.0e38f), hi(-3.0e38f);
  glm::vec3 world_lo(3.0e38f), world_hi(-3.0e38f);
  bool straddles = false;
  for (int c = 0; c < 8; ++c) {
    glm::vec4 g(static_cast<float>((c & 1) ? cells.hi.x : cells.lo.x), static_cast<float>((c & 2) ? cells.hi.y : cells.lo.y),
                static_cast<float>((c & 4) ? cells.hi.z : cells.lo.z), 1.0f);
    glm::vec3 corner(p.world_from_grid * g);
    world_lo = glm::min(world_lo, corner), world_hi = glm::max(world_hi, corner);
    glm::vec3 d = corner - camera.position;
    float z = glm::dot(d, forward);
    z_min = std::min(z_min, z), z_max = std::max(z_max, z);
    if (!(z > near * 0.5f)) {
      straddles = true;
      continue;
    }
    glm::vec2 ndc(glm::dot(d, right) / (z * world.tan_half_x), glm::dot(d, up) / (z * world.tan_half_y));
    glm::vec2 px((ndc.x + 1.0f) * 0.5f * static_cast<float>(width), (1.0f - ndc.y) * 0.5f * static_cast<float>(height));
    lo = glm::min(lo, px), hi = glm::max(hi, px);
  }
  p.bound = {z_min - std::abs(z_min) * 1.0e-5f - 1.0e-6f, 0.0f, 0.0f, 0.0f};
  auto cull = [&] {
    glm::vec3 pad = (glm::abs(world_lo) + glm::abs(world_hi) + (world_hi - world_lo)) * 1.0e-5f + 1.0e-6f;
    return shader::InstanceCull{p.rect, glm::vec4(world_lo - pad, p.bound.x), glm::vec4(world_hi + pad, 0.0f)};
  };
  if (!(z_max >= near) || !(z_min <= far)) {
    p.rect = {0, 0, 0, 0};
    p.bound.x = k_off_screen;
    return cull();
  }
  if (straddles) {
    p.rect = {0, 0, width, height};
    return cull();
  }
  auto clamp_x = [&](float v) { return static_cast<int>(std::clamp(v, -1.0f, static_cast<float>(width) + 1.0f)); };
  auto clamp_y = [&](float v) { return static_cast<int>(std::clamp(v, -1.0f, static_cast<float>(height) + 1.0f)); };
  p.rect = {std::max(clamp_x(std::floor(lo.x)) - 2, 0), std::max(clamp_y(std::floor(lo.y)) - 2, 0),
            std::min(clamp_x(std::ceil(hi.x)) + 2, width), std::min(clamp_y(std::ceil(hi.y)) + 2, height)};
  if (p.rect.x >= p.rect.z || p.rect.y >= p.rect.w) {
    p.rect = {0, 0, 0, 0};
    p.bound.x = k_off_screen;
  }
  return cull();
}

// The occupied cells grown to whole nodes of the coarsest size the LOD
// cutoff may stop at in this frame (nodes smaller than lod_cone * t, t at
// most the view depth of the grid's far corner): a cut node contains solid
// voxels, so it lies inside, and narrowing rays to the box (world.glsl)
// changes no hit.
CellBox lod_box(const CellBox& occupied, const SvoHeader& svo, const shader::InstanceParams& p, const Camera& camera) {
  float cone = p.f.cam_right.w;
  if (!(cone > 0.0f)) return occupied;
  float cells = std::ldexp(1.0f, static_cast<int>(svo.depth));
  float z_max = 0.0f;
  for (int c = 0; c < 8; ++c) {
    glm::vec4 g((c & 1) ? cells : 0.0f, (c & 2) ? cells : 0.0f, (c & 4) ? cells : 0.0f, 1.0f);
    z_max = std::max(z_max, glm::dot(glm::vec3(p.world_from_grid * g) - camera.position, camera_forward(camera)));
  }
  float reach = cone * std::min(z_max, camera.far_plane) * 1.001f;
  int bits = bits_per_axis(svo.branching), edge_log2 = -1;
  for (int l = static_cast<int>(svo.levels); l >= 0; --l) {
    int log2 = (static_cast<int>(svo.levels) - l) * bits;
    if (log2 > 30 || !(std::ldexp(1.0f, log2) < reach)) break;
    edge_log2 = log2;
  }
  if (edge_log2 <= 0) return occupied;
  int grid = 1 << svo.depth, mask = ~((1 << std::min(edge_log2, 30)) - 1);
  CellBox b;
  b.lo = occupied.lo & glm::ivec3(mask);
  b.hi = glm::min((occupied.hi + ((1 << std::min(edge_log2, 30)) - 1)) & glm::ivec3(mask), glm::ivec3(grid));
  return b;
}

}  // namespace

Status make_world_draw(const World& world, const Camera& camera, const RenderSettings& settings, int width,
                       int height, WorldDraw& out) {
  SvoHeader unit;  // grid = world space
  auto ws = make_frame_setup(unit, camera, settings, width, height, {});
  if (!ws) return ws.error();
  out.world = *ws;
  out.params.clear();
  out.entries.clear();
  out.culls.clear();
  out.unsorted_params.clear();
  out.unsorted_entries.clear();
  out.unsorted_culls.clear();
  std::span<const World::VolumeSlot> volumes = world.volume_slots();
  std::span<const World::InstanceSlot> instances = world.instance_slots();
  for (std::uint32_t i = 0; i < instances.size(); ++i) {
    const World::InstanceSlot& slot = instances[i];
    if (!slot.alive || !slot.instance.visible) continue;
    const World::VolumeSlot& v = volumes[slot.instance.volume.index];
    if (v.occupied.empty()) continue;  // nothing to hit or to shadow
    auto setup = make_frame_setup(v.svo.header(), camera, settings, width, height, slot.instance.transform);
    if (!setup) return Error{"instance " + std::to_string(i) + ": " + setup.error().message};
    shader::InstanceParams p{};
    p.f = setup->params;
    p.grid_from_world = setup->grid_from_world;
    p.world_from_grid = world_from_grid(v.svo.header(), slot.instance.transform);
    p.nodes = {0u, static_cast<std::uint32_t>(v.svo.words().size()), i, 0u};
    CellBox box = lod_box(v.occupied, v.svo.header(), p, camera);
    out.unsorted_culls.push_back(bound_instance(p, box, camera, out.world, width, height));
    p.box_lo = glm::vec4(glm::vec3(box.lo), 0.0f);
    p.box_hi = glm::vec4(glm::vec3(box.hi), 0.0f);
    out.unsorted_params.push_back(p);
    out.unsorted_entries.push_back({*setup, &v, slot.instance.volume.index});
  }
  // Front to back by bound, ties by instance index: the same order on every
  // renderer, so equal-depth ties resolve alike.
  const std::vector<shader::InstanceParams>& u = out.unsorted_params;
  out.order.resize(u.size());
  std::iota(out.order.begin(), out.order.end(), 0u);
  std::sort(out.order.begin(), out.order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return u[a].bound.x < u[b].bound.x || (u[a].bound.x == u[b].bound.x && u[a].nodes.z < u[b].nodes.z);
  });
  for (std::uint32_t k : out.order) {
    out.params.push_back(u[k]);
    out.entries.push_back(out.unsorted_entries[k]);
    out.culls.push_back(out.unsorted_culls[k]);
  }
  return bin_world_draw(out, width, height);
}

Status bin_world_draw(WorldDraw& draw, int width, int height) {
  constexpr int t = OCTARAY_WORLD_TILE;
  int tiles_x = (width + t - 1) / t, tiles_y = (height + t - 1) / t;
  std::size_t n_tiles = static_cast<std::size_t>(tiles_x) * static_cast<std::size_t>(tiles_y);
  auto for_tiles = [&](const glm::ivec4& r, auto&& fn) {
    if (r.x >= r.z || r.y >= r.w) return;
    for (int ty = r.y / t; ty <= (r.w - 1) / t; ++ty) {
      for (int tx = r.x / t; tx <= (r.z - 1) / t; ++tx) fn(static_cast<std::size_t>(ty) * static_cast<std::size_t>(tiles_x) + static_cast<std::size_t>(tx));
    }
  };
  // Counts, then absolute offsets (the lists follow the n_tiles + 1 offsets).
  draw.cursor.assign(n_tiles, 0u);
  std::uint64_t total = n_tiles + 1;
  for (const shader::InstanceParams& p : draw.params) for_tiles(p.rect, [&](std::size_t k) { draw.cursor[k] += 1, ++total; });
  // 32-bit offsets, and a buffer the shader can index with int.
  if (total > 0x7FFFFFFFull) {
    draw.tiles.clear();
    return Error{"the instances cover " + std::to_string(total) + " screen-tile entries (at most 2^31): draw fewer or smaller instances"};
  }
  draw.tiles.resize(n_tiles + 1);
  std::uint32_t at = static_cast<std::uint32_t>(n_tiles + 1);
  for (std::size_t k = 0; k < n_tiles; ++k) {
    draw.tiles[k] = at;
    at += draw.cursor[k];
    draw.cursor[k] = draw.tiles[k];
  }
  draw.tiles[n_tiles] = at;
  draw.tiles.resize(at);
  for (std::uint32_t i = 0; i < draw.params.size(); ++i) {
    for_tiles(draw.params[i].rect, [&](std::size_t k) { draw.tiles[draw.cursor[k]++] = i; });
  }
  return {};
}

}  // namespace octaray
