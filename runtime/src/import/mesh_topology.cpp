#include "mesh_topology.hpp"

#include <algorithm>
#include <numeric>
#include <tbb/parallel_sort.h>
#include <tuple>
#include <vector>

namespace octaray::import {
namespace {

// One id per distinct position: sort the vertices by position and number
// the runs of equal ones. A glTF's index buffer already joins the corners
// of one vertex, so this sorts vertices, not corners (a sixth of them).
std::vector<std::uint32_t> weld(std::span<const glm::dvec3> vertices) {
  auto less = [&](std::uint32_t a, std::uint32_t b) {
    const glm::dvec3 &p = vertices[a], &q = vertices[b];
    return std::tie(p.x, p.y, p.z) < std::tie(q.x, q.y, q.z);
  };
  std::vector<std::uint32_t> order(vertices.size());
  std::iota(order.begin(), order.end(), 0u);
  tbb::parallel_sort(order.begin(), order.end(), less);
  std::vector<std::uint32_t> id(vertices.size());
  std::uint32_t next = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (i > 0 && less(order[i - 1], order[i])) ++next;
    id[order[i]] = next;
  }
  return id;
}

}  // namespace

bool is_closed(const MeshModel& model) {
  std::vector<std::uint32_t> id = weld(model.vertices);
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * model.attributes.size());
  for (const TriangleAttributes& t : model.attributes) {
    for (int e = 0; e < 3; ++e) {
      std::uint64_t a = id[t.vertex[e]], b = id[t.vertex[(e + 1) % 3]];
      if (a != b) edges.push_back(std::min(a, b) << 32 | std::max(a, b));
    }
  }
  tbb::parallel_sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if ((j - i) % 2 != 0) return false;
    i = j;
  }
  return true;
}

}  // namespace octaray::import
