// Whether a triangle mesh bounds a volume.
#pragma once

#include "mesh_model.hpp"

namespace octaray::import {

// True when every edge is shared by an even number of triangles, corners
// matched by exact position (split vertices, e.g. at UV seams, still join).
// Then the surface has no boundary and the even-odd inside label of a point
// does not depend on the path used to find it. Zero-length edges are ignored.
// Reads the model's vertices and its triangles' vertex indices.
bool is_closed(const MeshModel& model);

}  // namespace octaray::import
