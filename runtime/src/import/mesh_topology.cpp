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
  // Each edge (a, b), a < b, filed under a by a counting sort; then every
  // vertex's few edges are sorted and their runs counted.
  std::vector<std::uint32_t> first(model.vertices.size() + 1, 0);
  auto for_each_edge = [&](auto&& visit) {
    for (const TriangleAttributes& t : model.attributes) {
      for (int e = 0; e < 3; ++e) {
        std::uint32_t a = id[t.vertex[e]], b = id[t.vertex[(e + 1) % 3]];
        if (a != b) visit(std::min(a, b), std::max(a, b));
      }
    }
  };
  for_each_edge([&](std::uint32_t a, std::uint32_t) { ++first[a + 1]; });
  for (std::size_t v = 1; v < first.size(); ++v) first[v] += first[v - 1];
  std::vector<std::uint32_t> other(first.back());
  std::vector<std::uint32_t> cursor(first.begin(), first.end() - 1);
  for_each_edge([&](std::uint32_t a, std::uint32_t b) { other[cursor[a]++] = b; });
  for (std::size_t v = 0; v + 1 < first.size(); ++v) {
    auto begin = other.begin() + first[v], end = other.begin() + first[v + 1];
    std::sort(begin, end);
    for (auto i = begin; i != end;) {
      auto j = std::find_if(i, end, [&](std::uint32_t b) { return b != *i; });
      if ((j - i) % 2 != 0) return false;
      i = j;
    }
  }
  return true;
}

}  // namespace octaray::import
