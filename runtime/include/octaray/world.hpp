// octaray: a world of volumes and their instances, shaped for a host ECS.
//
//   octaray::World world;
//   auto rock = world.add_volume(std::move(svo), {.description = "rock"});
//   auto a = world.add_instance(*rock, {glm::translate(glm::mat4(1), {4, 0, 0})});
//   world.set_transform(*a, next_pose);             // or set_transforms() for a whole array
//   auto frame = octaray::render_cpu(world, camera, settings, {});   // gl::Renderer draws it too
//
// A volume is an SVO plus what it was built from; an instance is a volume
// placed by a transform, and many instances may share one volume. Handles
// are slot index + generation + the world's id: a handle of a removed thing
// (stale), removed twice, or of another World is an Error, never undefined
// behaviour. Instance and VolumeTransform are plain data a host ECS stores
// as components; systems are free functions. Nothing is global: worlds and
// renderers are independent of each other.
//
// Threading: const methods are safe from many threads; a mutation needs
// exclusive access (as for a std::vector).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "octaray/generator.hpp"
#include "octaray/render.hpp"
#include "octaray/result.hpp"
#include "octaray/svo.hpp"

namespace octaray {

// A volume of one World. Default-constructed: names nothing (always an Error).
struct VolumeHandle {
  std::uint32_t index = 0;
  std::uint32_t generation = 0;  // 0: null; grows each time its slot is reused (a slot is retired before it wraps)
  std::uint32_t world = 0;       // World::id() of the owner
  friend bool operator==(const VolumeHandle&, const VolumeHandle&) = default;
};

// An instance of one World.
struct InstanceHandle {
  std::uint32_t index = 0;
  std::uint32_t generation = 0;
  std::uint32_t world = 0;
  friend bool operator==(const InstanceHandle&, const InstanceHandle&) = default;
};

// What a volume was built from, so it can be rebuilt (edits, other depths).
struct VolumeSource {
  std::string description{};                     // for tools: a scene name, a file, a chunk key
  std::shared_ptr<const Generator> generator{};  // null for a tree loaded from a file
  int depth = 0;                               // the build's depth and branching
  Branching branching = Branching::b8;
};

// An instance component: which volume, where, and whether it is drawn.
struct Instance {
  VolumeHandle volume{};
  VolumeTransform transform{};
  bool visible = true;
};

// A world-space axis-aligned box.
struct Box {
  glm::vec3 min{0.0f}, max{0.0f};
};

class World {
 public:
  // One volume slot; `alive` false for a free slot.
  struct VolumeSlot {
    Svo svo;
    VolumeSource source;
    std::uint32_t generation = 0;
    std::uint64_t revision = 0;  // unique in this world per tree stored (add or replace)
    std::uint32_t instances = 0;  // live instances using it
    CellBox occupied;             // occupied_cells(svo): renderers cull with it
    bool alive = false;
  };
  struct InstanceSlot {
    Instance instance;
    std::uint32_t generation = 0;
    bool alive = false;
  };

  World();
  // A moved-from World is empty and takes a new id, so the handles it gave
  // out before are another world's (the moved-to one's) and fail its checks.
  World(World&& other) noexcept;
  World& operator=(World&& other) noexcept;
  World(const World&) = delete;  // a copy would accept the original's handles
  World& operator=(const World&) = delete;

  // This world's id (unique in the process), carried by its handles.
  std::uint32_t id() const { return id_; }

  // Adds a volume. Errors: the tree has no depth (a default Svo).
  Result<VolumeHandle> add_volume(Svo svo, VolumeSource source = {});
  // Replaces a volume's tree (an edit or a rebuild); its instances draw the
  // new one, and renderers re-upload it (a new revision). Keeps the source
  // unless one is given.
  Status replace_volume(VolumeHandle volume, Svo svo);
  Status replace_volume(VolumeHandle volume, Svo svo, VolumeSource source);
  // Removes a volume. Errors: bad handle; instances still use it.
  Status remove_volume(VolumeHandle volume);
  // Pointers into the world's slots: valid until the next add_volume,
  // replace_volume or remove_volume (as a std::vector element's address).
  Result<const Svo*> svo(VolumeHandle volume) const;
  Result<const VolumeSource*> source(VolumeHandle volume) const;
  Result<std::uint64_t> revision(VolumeHandle volume) const;

  // Adds an instance of `volume`. Errors: bad handle, a transform that is not
  // finite, not affine, singular, or has entries beyond 1e12.
  Result<InstanceHandle> add_instance(VolumeHandle volume, const VolumeTransform& transform = {});
  Status remove_instance(InstanceHandle instance);
  // Errors: bad handle, a transform add_instance() refuses.
  Status set_transform(InstanceHandle instance, const VolumeTransform& transform);
  Status set_visible(InstanceHandle instance, bool visible);
  Result<Instance> instance(InstanceHandle instance) const;
  // The world box of an instance's volume bounds, transformed.
  Result<Box> bounds(InstanceHandle instance) const;

  std::size_t volume_count() const { return volume_count_; }
  std::size_t instance_count() const { return instance_count_; }
  // Every slot, live or free, for renderers and tools (index = handle index).
  std::span<const VolumeSlot> volume_slots() const { return volumes_; }
  std::span<const InstanceSlot> instance_slots() const { return instances_; }

 private:
  Result<std::uint32_t> check(VolumeHandle h, const char* what) const;
  Result<std::uint32_t> check(InstanceHandle h, const char* what) const;
  void swap(World& other) noexcept;

  std::uint32_t id_;
  std::vector<VolumeSlot> volumes_;
  std::vector<InstanceSlot> instances_;
  std::vector<std::uint32_t> free_volumes_, free_instances_;
  std::size_t volume_count_ = 0, instance_count_ = 0;
  std::uint64_t next_revision_ = 1;
};

// ---- systems ----------------------------------------------------------------

// Copies a host's transform column into the world: handles[i] gets
// transforms[i]. Errors: different lengths, the first bad handle or transform
// (the ones before it are applied).
Status set_transforms(World& world, std::span<const InstanceHandle> handles,
                      std::span<const VolumeTransform> transforms);

// The world box of a volume's bounds under a transform.
Box transformed_bounds(const SvoHeader& svo, const VolumeTransform& transform);

// Renders every visible instance of `world` (nearest hit over instances;
// PixelHit::instance is the hit instance's handle index, node_origin is in
// its volume's grid). Shadow rays test every instance. Errors: bad size,
// settings or camera. The beam pre-pass is per volume and not used here.
Result<CpuFrame> render_cpu(const World& world, const Camera& camera, const RenderSettings& settings,
                            const CpuRenderDesc& desc);

}  // namespace octaray
