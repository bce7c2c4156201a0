// glTF materials and their base colour textures, converted on first use.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "mesh_model.hpp"
#include "octaray/result.hpp"

namespace tinygltf {
class Model;
}

namespace octaray::import {

class MaterialReader {
 public:
  // Fills out.materials and out.textures; `source` prefixes error messages.
  MaterialReader(const tinygltf::Model& gltf, MeshModel& out, std::string source);

  // Index into out.materials of glTF material `index` (-1: glTF's default
  // material), checked and converted the first time it is asked for.
  Result<std::uint32_t> material(int index);

 private:
  Result<int> texture(int index, const std::string& user);
  Error fail(const std::string& what) const { return Error{source_ + ": " + what}; }

  const tinygltf::Model& gltf_;
  MeshModel& out_;
  std::string source_;
  std::map<int, std::uint32_t> materials_;  // glTF material -> out.materials
  std::map<int, int> textures_;             // glTF texture -> out.textures
};

}  // namespace octaray::import
