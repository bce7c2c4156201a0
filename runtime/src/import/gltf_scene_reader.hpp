// A parsed glTF model's scene as volume-space triangles (MeshModel).
#pragma once

#include <string>

#include "mesh_model.hpp"
#include "octaray/result.hpp"

namespace tinygltf {
class Model;
}

namespace octaray::import {

// Reads scene `desc.scene` of `gltf`: node transforms, TRIANGLES primitives,
// their attributes and materials, all validated, placed by desc.transform or
// the fit. Fills MeshModel::stats except the octree and timing fields.
// `source` (the file name) prefixes every error and warning.
Result<MeshModel> read_gltf_scene(const tinygltf::Model& gltf, const MeshDesc& desc, const std::string& source);

}  // namespace octaray::import
