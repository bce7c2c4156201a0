// octaray::import: glTF 2.0 meshes (.gltf, .glb) as voxel generators.
//
// Voxelise a mesh in three steps:
//   1. auto mesh = octaray::load_gltf_generator({.path = "dragon.glb"});
//      if (!mesh) report(mesh.error().message);  // names the file and the fault
//   2. auto svo = octaray::build(**mesh, {.depth = 10});
//   3. draw, save or query the tree.
//
// What is solid: a voxel is solid iff some triangle of the scene overlaps its
// closed cube (an exact triangle/box test, so touching counts). With
// `solid_fill`, voxels inside a closed mesh are solid too (even-odd rule).
// Surface voxels take the nearest overlapping triangle (to the voxel centre;
// ties go to the lower triangle index): its normal (interpolated NORMAL, else
// the geometric normal of its front face) and its base colour (material
// baseColorFactor x COLOR_0 x baseColorTexture at the point's TEXCOORD,
// nearest texel, sRGB decoded to linear). With solid_fill, voxels that cannot
// be seen (inside, or on the surface with six solid face neighbours) get the
// mesh's interior payload, so the inside of the solid merges into few nodes.
//
// What is read: the chosen scene's node tree (matrix or TRS), every mesh
// primitive of mode TRIANGLES (others are skipped with a warning), indexed
// (u8/u16/u32) or not, float attributes and, with KHR_mesh_quantization,
// integer ones. Every accessor, index and image is checked against its
// buffer before it is read. Unsupported required extensions, sparse
// accessors, non-finite numbers, node cycles, JSON nested over 128 levels
// and scenes without triangles are Errors. Cost: loading bins the triangles
// into an octree (about 0.15 s and 60 MB for 200k triangles, 0.5 s and
// 200 MB for 800k, on 2 cores); sample() then tests a handful of triangles.
#pragma once

#include <cstdint>
#include <filesystem>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <memory>
#include <optional>
#include <span>

#include "octaray/generator.hpp"
#include "octaray/limits.hpp"
#include "octaray/result.hpp"

namespace octaray {

// How to read a glTF file and place it in the volume (the unit cube).
struct MeshDesc {
  std::filesystem::path path{};                   // .gltf or .glb; external buffers and images are found next to it
  int scene = -1;                               // scene index; -1 = the file's default scene (else scene 0)
  bool solid_fill = false;                      // fill closed meshes; a mesh with holes stays a surface (warning)
  std::optional<glm::mat4> transform{};           // world -> volume space; empty = fit the scene (below)
  float margin = 0.02f;                         // fit: free space on each side, in unit-cube units, 0 <= margin < 0.5
  std::uint32_t max_triangles = 1u << 24;       // a scene with more triangles is an Error (memory guard)
  std::uint32_t max_texture_pixels = 1u << 26;  // a larger image is an Error (memory guard)
  // External buffers and images are read from the model's folder (or below
  // it, after symlinks) only; true lets URIs name any file (trusted models).
  bool allow_outside_folder = false;
  std::uint64_t max_json_bytes = k_max_gltf_json_bytes;  // the JSON (data: URIs inside it), else an Error
  std::uint64_t max_file_bytes = k_max_mesh_file_bytes;  // the file itself, an external buffer or image
};
// The fit: the scene's world bounding box is scaled uniformly (aspect kept) so
// its longest side spans 1 - 2 x margin, and centred in the unit cube.

// What the loader found and decided. A plain value.
struct MeshStats {
  std::uint64_t triangles = 0;           // triangles voxelised, degenerate ones included
  std::uint32_t primitives = 0;          // TRIANGLES primitive instances in the scene
  std::uint32_t skipped_primitives = 0;  // primitive instances of other modes (points, lines, strips), ignored
  std::uint32_t textures = 0;            // base colour textures in use
  glm::dvec3 world_min{0.0};             // scene bounding box, glTF world units
  glm::dvec3 world_max{0.0};
  glm::dmat4 world_to_volume{1.0};      // the transform in use (given or fitted)
  bool closed = false;                  // every edge is shared by an even number of triangles
  bool solid_filled = false;            // solid_fill was asked for and the mesh is closed
  std::uint32_t octree_nodes = 0;       // nodes of the triangle binning octree
  int octree_levels = 0;                // its deepest level (0 = the unit cube)
  std::uint64_t octree_references = 0;  // triangle references held by its leaves
  double load_ms = 0.0;                 // wall time: read, parse, decode, transform, bin
  double read_ms = 0.0;                 // of which: the file read, parsed, decoded and transformed
  double bin_ms = 0.0;                  // of which: the triangles binned (and welded: is it closed?)
};

// One triangle in volume space, corners in file order (front face
// counter-clockwise unless its node mirrors).
struct MeshTriangle {
  glm::dvec3 corner[3];
};

// A glTF scene as a Generator. Immutable after loading: sample() and
// classify() are exact (see the top of this file), pure and safe from any
// number of threads. Made by load_gltf_generator*().
class MeshGenerator final : public Generator {
 public:
  struct Impl;  // private to the library
  explicit MeshGenerator(std::unique_ptr<const Impl> impl);
  ~MeshGenerator() override;

  // Payload of voxel `v` of a 2^depth grid; k_empty outside the grid or for depth outside 0..OCTARAY_MAX_DEPTH.
  Payload sample(glm::ivec3 v, int depth) const override;
  // The same for a 2x2x2 cube: one octree lookup, and the candidates that
  // may touch the cube tested against each voxel.
  void sample_octet(glm::ivec3 origin, int depth, Payload out[8]) const override;
  // Empty where no triangle reaches the box (and, filled, outside the mesh),
  // uniform interior where a filled box is wholly inside, otherwise mixed.
  Classification classify(VoxelBox box, int depth) const override;

  // What was loaded; see MeshStats.
  const MeshStats& stats() const;
  // Every triangle of the scene in volume space, in scene order: nodes
  // depth-first from the scene's roots, children in order; primitives and
  // their triangles in file order. Triangles outside the unit cube included.
  std::span<const MeshTriangle> triangles() const;
  // The payload of hidden voxels: interior (no normal), the area-weighted
  // mean surface colour of the scene.
  Payload interior_payload() const override;

 private:
  std::unique_ptr<const Impl> impl_;
};

// Reads `desc.path` and bins its triangles. Errors name the file and the
// fault (missing file, broken JSON, an accessor past its buffer, an index out
// of range, ...). Warnings (skipped primitives, an open mesh with solid_fill)
// go to octaray::log. Thread-safe (no shared state).
Result<std::unique_ptr<MeshGenerator>> load_gltf_generator(const MeshDesc& desc);

// The same from bytes in memory (.glb if they start with "glTF", else .gltf
// JSON). `desc.path` is ignored; external files are refused, data: URIs and
// the GLB binary chunk work. For tests and fuzzing. Thread-safe.
Result<std::unique_ptr<MeshGenerator>> load_gltf_generator_from_memory(std::span<const std::uint8_t> bytes,
                                                                       const MeshDesc& desc);

}  // namespace octaray
