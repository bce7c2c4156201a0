// octaray internal: whether every component of a vector is finite.
#pragma once

#include <cmath>

#include <glm/vec3.hpp>

namespace octaray {

inline bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace octaray
