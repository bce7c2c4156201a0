#include "mesh_topology.hpp"

#include <algorithm>
#include <cstdint>
#include <tuple>
#include <vector>

namespace octaray::import {
namespace {

// One id per distinct corner position: sort the corners by position and
// number the runs of equal ones.
std::vector<std::uint32_t> weld(std::span<const MeshTriangle> triangles) {
  struct Corner {
    glm::dvec3 p;
    std::uint32_t index;
    bool operator<(const Corner& o) const { return std::tie(p.x, p.y, p.z) < std::tie(o.p.x, o.p.y, o.p.z); }
  };
  std::vector<Corner> corners;
  corners.reserve(triangles.size() * 3);
  for (std::uint32_t i = 0; i < triangles.size() * 3; ++i) corners.push_back({triangles[i / 3].corner[i % 3], i});
  std::sort(corners.begin(), corners.end());
  std::vector<std::uint32_t> id(corners.size());
  std::uint32_t next = 0;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    if (i > 0 && corners[i - 1] < corners[i]) ++next;
    id[corners[i].index] = next;
  }
  return id;
}

}  // namespace

bool is_closed(std::span<const MeshTriangle> triangles) {
  std::vector<std::uint32_t> id = weld(triangles);
  std::vector<std::uint64_t> edges;
  edges.reserve(id.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (int e = 0; e < 3; ++e) {
      std::uint64_t a = id[t * 3 + e], b = id[t * 3 + (e + 1) % 3];
      if (a != b) edges.push_back(std::min(a, b) << 32 | std::max(a, b));
    }
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if ((j - i) % 2 != 0) return false;
    i = j;
  }
  return true;
}

}  // namespace octaray::import
