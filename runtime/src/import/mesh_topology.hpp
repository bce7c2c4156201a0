// Whether a triangle soup bounds a volume.
#pragma once

#include <span>

#include "octaray/gltf.hpp"

namespace octaray::import {

// True when every edge is shared by an even number of triangles, corners
// matched by exact position (split vertices, e.g. at UV seams, still join).
// Then the surface has no boundary and the even-odd inside label of a point
// does not depend on the path used to find it. Zero-length edges are ignored.
bool is_closed(std::span<const MeshTriangle> triangles);

}  // namespace octaray::import
