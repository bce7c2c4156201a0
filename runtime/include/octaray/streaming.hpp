// octaray: chunk streaming of an unbounded procedural world into a World.
//
//   auto field = octaray::procgen::make_world_terrain({});   // Result<>: check it
//   octaray::StreamingDesc desc;
//   desc.field = std::move(*field);
//   auto streamer = octaray::ChunkStreamer::create(world, desc);
//   each frame:  (*streamer)->update(camera.position);     // never waits for a build
//                renderer->render(world, camera, settings, w, h);
//
// The world is cut into cubic chunks of 2^chunk_log2 finest voxels, each its
// own SVO, volume and instance in the World. Worker threads build the
// wanted chunks nearest first; chunks farther than near_radius are built
// with fewer levels (one per ring_width, LOD rings); a memory budget on the
// resident trees evicts the farthest chunks (the GPU node pool holds the
// same trees, so it is bounded by the same budget). Edits (carve, fill,
// paint with a sphere or box brush) rebuild only the chunks they touch, in
// the background; the old tree is drawn until the new one lands.
//
// Threading: call every method from one thread (the one that owns the World).
// Lifetime: the streamer holds a reference to its World, which must outlive
// it and must not be moved from while it runs; destroying the streamer
// leaves the chunks it added in the World.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <glm/vec3.hpp>

#include "octaray/generator.hpp"
#include "octaray/world.hpp"

namespace octaray {

// A generator over an unbounded grid of finest voxels (any int32 coordinate).
// Pure and thread-safe, like Generator.
class WorldField {
 public:
  virtual ~WorldField() = default;
  virtual Payload sample(glm::ivec3 voxel) const = 0;
  // A conservative answer for the cube [origin, origin + 2^log2_size) of
  // finest voxels (only empty/uniform when it holds for every voxel).
  virtual Classification classify(glm::ivec3 origin, int log2_size) const {
    (void)origin;
    (void)log2_size;
    return {};
  }
};

// A brush for edits, in world units.
struct Brush {
  enum class Shape { sphere, box };
  Shape shape = Shape::sphere;
  glm::vec3 center{0.0f};
  glm::vec3 half_extent{1.0f};  // sphere: x is the radius
};

struct StreamingDesc {
  std::shared_ptr<const WorldField> field{};
  int chunk_log2 = 6;               // finest voxels per chunk edge: 2^chunk_log2 (3..10)
  float voxel_size = 1.0f / 64.0f;  // world units per finest voxel
  int world_log2 = 20;              // the world spans [-2^(w-1), 2^(w-1)) finest voxels per axis
  int chunk_y_min = -1, chunk_y_max = 2;  // chunk rows [min, max) streamed vertically
  float near_radius = 3.0f;         // in chunk edges: chunks within are built at full depth
  float ring_width = 3.0f;          // each ring beyond: one level fewer
  int max_coarsening = 3;           // at most this many levels fewer
  float far_radius = 12.0f;         // in chunk edges: nothing farther is streamed
  std::uint64_t memory_budget_bytes = 256ull << 20;  // resident chunk trees
  int threads = 2;                  // worker threads, 1..64
  Branching branching = Branching::b8;
};

struct StreamingStats {
  std::uint32_t resident = 0;       // chunks built and kept (empty ones included)
  std::uint32_t drawn = 0;          // of them, non-empty (a volume and an instance in the World)
  std::uint32_t building = 0;       // on a worker now
  std::uint32_t queued = 0;         // wanted, waiting for a worker
  std::uint64_t resident_bytes = 0;  // node bytes of the resident trees
  std::uint64_t peak_resident_bytes = 0;
  std::uint64_t built = 0;          // builds taken into the World, ever
  std::uint64_t rebuilt_for_edits = 0;  // of them, rebuilds an edit asked for
  std::uint64_t evicted = 0;        // chunks dropped (out of range or over budget)
  std::uint64_t refused = 0;        // builds dropped: over the budget, or the build failed (logged)
  double build_ms = 0.0;            // worker time spent building, total
};

class ChunkStreamer {
 public:
  // Starts the workers. Errors: no field, bad sizes or radii, voxel_size
  // below 1e-9 or a world wider than 1e12 units, a branching not 8/64/512.
  static Result<std::unique_ptr<ChunkStreamer>> create(World& world, StreamingDesc desc);
  ~ChunkStreamer();  // stops and joins the workers (builds in flight are cancelled)
  ChunkStreamer(const ChunkStreamer&) = delete;
  ChunkStreamer& operator=(const ChunkStreamer&) = delete;

  // Wants the chunks around the camera: queues the missing ones nearest
  // first, takes finished builds into the World, evicts what is out of
  // range or over budget. Never waits for a build.
  void update(glm::vec3 camera_position);
  // update() until nothing is queued or building (for tools and tests).
  void drain(glm::vec3 camera_position);

  // Edits, applied to every later build; the touched chunks are rebuilt.
  // Errors: a non-finite or non-positive brush.
  Status carve(const Brush& brush);
  Status fill(const Brush& brush, glm::vec3 color);
  Status paint(const Brush& brush, glm::vec3 color);

  // The payload at a world point from the resident trees (k_empty where no
  // chunk is resident), at the resolution its chunk was built with.
  Payload lookup(glm::vec3 world_point) const;

  struct Chunk {
    glm::ivec3 key{0};     // chunk coordinates
    int depth = 0;         // levels it was built with (chunk_log2 - coarsening)
    std::uint64_t bytes = 0;
    VolumeHandle volume{};   // null for an empty chunk
    InstanceHandle instance{};
  };
  std::vector<Chunk> resident_chunks() const;
  StreamingStats stats() const;
  const StreamingDesc& desc() const;
  // The depth a chunk at `distance` chunk edges from the camera is built with.
  int depth_at(float distance) const;

 private:
  struct Impl;
  explicit ChunkStreamer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace octaray
