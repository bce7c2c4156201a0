#include "octaray/generator.hpp"

#include <cmath>

namespace octaray {

float voxel_size(int depth) { return std::ldexp(1.0f, -depth); }

glm::vec3 voxel_center(glm::ivec3 v, int depth) {
  return (glm::vec3(v) + 0.5f) * voxel_size(depth);
}

}  // namespace octaray
