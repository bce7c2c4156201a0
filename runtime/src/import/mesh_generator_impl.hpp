// What a MeshGenerator holds; made by gltf_loader.cpp.
#pragma once

#include "mesh_model.hpp"
#include "octaray/gltf.hpp"
#include "triangle_octree.hpp"

namespace octaray {

struct MeshGenerator::Impl {
  import::MeshModel model;
  import::TriangleOctree octree;  // over model.triangles: build it once the model is in place
  bool fill = false;              // solid fill (asked for, and the mesh is closed)
  Payload interior = k_empty;     // payload of hidden voxels
};

}  // namespace octaray
