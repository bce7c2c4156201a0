// What the glTF reader hands the voxeliser: volume-space triangles with the
// attributes that colour and shade them.
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "octaray/gltf.hpp"

namespace octaray::import {

// A base colour texture: decoded pixels and how coordinates wrap.
struct MeshTexture {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;      // 8-bit sRGB RGBA, row 0 at v = 0 (the top, as glTF says)
  int wrap_s = 10497, wrap_t = 10497;  // glTF wrap modes (REPEAT, CLAMP_TO_EDGE, MIRRORED_REPEAT)

  // The texel nearest to `uv`, linear RGB.
  glm::vec3 texel(glm::vec2 uv) const;
  // The mean of all texels, linear RGB.
  glm::vec3 mean() const;
};

struct MeshMaterial {
  glm::vec3 base_color{1.0f};  // baseColorFactor, linear RGB
  int texture = -1;            // index into MeshModel::textures, -1: none
  int texcoord = 0;            // the TEXCOORD_n set the texture reads
};

// Per-triangle shading data: the corners' vertices (in the order of
// MeshTriangle) index MeshModel's per-vertex arrays, which a flag says hold
// data for this triangle.
struct TriangleAttributes {
  enum Flags : std::uint8_t { has_normals = 1, has_uv = 2, mirrored = 4, has_colors = 8 };
  std::uint32_t vertex[3]{};
  std::uint32_t material = 0;  // index into MeshModel::materials
  std::uint8_t flags = 0;      // mirrored: the front face is clockwise in volume space
};

struct MeshModel {
  std::vector<MeshTriangle> triangles;         // volume space
  std::vector<TriangleAttributes> attributes;  // one per triangle
  // Per vertex (TriangleAttributes::vertex), each empty unless some
  // primitive has it: unit normals in volume space, the material's TEXCOORD
  // set, COLOR_0 as linear RGB clamped to 0..1.
  std::vector<glm::vec3> normals;
  std::vector<glm::vec2> uvs;
  std::vector<glm::vec3> colors;
  std::vector<MeshMaterial> materials;         // those in use, plus glTF's default material
  std::vector<MeshTexture> textures;
  // Every primitive instance's vertex positions in volume space: what
  // is_closed() welds (the triangles hold their own copies).
  std::vector<glm::dvec3> vertices;
  MeshStats stats;  // filled as far as the reader knows
};

}  // namespace octaray::import
