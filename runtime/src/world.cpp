#include "octaray/world.hpp"

#include "octaray/svo_file.hpp"

#include <atomic>
#include <cmath>
#include <limits>
#include <string>

#include <glm/matrix.hpp>

namespace octaray {
namespace {

// Ids only tell worlds apart; they carry no state.
std::atomic<std::uint32_t> g_next_world_id{1};

std::string name(const char* kind, std::uint32_t index, std::uint32_t generation) {
  std::string s = kind;
  s += " handle (index ";
  s += std::to_string(index);
  s += ", generation ";
  s += std::to_string(generation);
  s += ")";
  return s;
}

// The handle's slot index; the message is only built for an error (a
// valid handle is checked on every ECS sync without allocating).
template <class Handle, class Slot>
Result<std::uint32_t> check_handle(const Handle& h, const std::vector<Slot>& slots, std::uint32_t world,
                                   const char* what, const char* kind) {
  const char* problem = nullptr;
  if (h.generation == 0) {
    problem = " is null";
  } else if (h.world != world) {
    problem = " belongs to another world";
  } else if (h.index >= slots.size()) {
    problem = " is out of range";
  } else if (!slots[h.index].alive || slots[h.index].generation != h.generation) {
    problem = " is stale: what it named was removed";
  } else {
    return h.index;
  }
  return Error{std::string(what) + ": " + name(kind, h.index, h.generation) + problem};
}

Status check_transform(const VolumeTransform& t, const char* what) {
  const glm::mat4& m = t.world_from_volume;
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      if (!std::isfinite(m[c][r])) return Error{std::string(what) + ": the transform is not finite"};
    }
  }
  // Within 1e12, as validate_svo bounds a tree: a volume 1e38 away passed
  // here and then failed every frame that drew the world.
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 3; ++r) {
      if (std::abs(m[c][r]) > 1e12f) return Error{std::string(what) + ": transform entries must be within 1e12"};
    }
  }
  if (std::abs(m[0][3]) > 1e-6f || std::abs(m[1][3]) > 1e-6f || std::abs(m[2][3]) > 1e-6f || std::abs(m[3][3] - 1.0f) > 1e-6f) {
    return Error{std::string(what) + ": the transform must be affine (last row 0 0 0 1)"};
  }
  double det = glm::determinant(glm::dmat3(glm::mat3(m)));
  if (!(std::abs(det) >= 1e-30)) return Error{std::string(what) + ": the transform is singular"};
  if (!(std::abs(det) <= 1e30)) return Error{std::string(what) + ": the transform's scale is too large"};
  return {};
}

// A slot for a new element: a free one (its generation bumped) or a new one.
template <class Slot>
std::uint32_t take_slot(std::vector<Slot>& slots, std::vector<std::uint32_t>& free) {
  if (!free.empty()) {
    std::uint32_t i = free.back();
    free.pop_back();
    return i;
  }
  slots.emplace_back();
  return static_cast<std::uint32_t>(slots.size() - 1);
}

// A removed element's slot back on the free list, unless its generation is
// spent: a slot taken 2^32 - 1 times is retired (never reused), so its
// generation never wraps around to a value an old handle holds.
void release_slot(std::vector<std::uint32_t>& free, std::uint32_t index, std::uint32_t generation) {
  if (generation != std::numeric_limits<std::uint32_t>::max()) free.push_back(index);
}

}  // namespace

World::World() : id_(g_next_world_id.fetch_add(1)) {}

World::World(World&& other) noexcept : World() { swap(other); }

World& World::operator=(World&& other) noexcept {
  if (this != &other) {
    World old(std::move(*this));  // this: empty, with a new id
    swap(other);                  // this: other's; other: empty, with that new id
  }
  return *this;
}

void World::swap(World& other) noexcept {
  std::swap(id_, other.id_);
  volumes_.swap(other.volumes_);
  instances_.swap(other.instances_);
  free_volumes_.swap(other.free_volumes_);
  free_instances_.swap(other.free_instances_);
  std::swap(volume_count_, other.volume_count_);
  std::swap(instance_count_, other.instance_count_);
  std::swap(next_revision_, other.next_revision_);
}

Result<std::uint32_t> World::check(VolumeHandle h, const char* what) const {
  return check_handle(h, volumes_, id_, what, "volume");
}

Result<std::uint32_t> World::check(InstanceHandle h, const char* what) const {
  return check_handle(h, instances_, id_, what, "instance");
}

Result<VolumeHandle> World::add_volume(Svo svo, VolumeSource source) {
  if (svo.depth() < 1) return Error{"add_volume: the tree is empty (depth 0); build() or load_svo() one"};
  if (Status v = validate_svo(svo.header(), svo.words()); !v) return Error{"add_volume: " + v.error().message};
  std::uint32_t i = take_slot(volumes_, free_volumes_);
  VolumeSlot& s = volumes_[i];
  s.svo = std::move(svo);
  s.occupied = occupied_cells(s.svo);
  s.source = std::move(source);
  s.generation += 1;
  s.revision = next_revision_++;
  s.instances = 0;
  s.alive = true;
  volume_count_ += 1;
  return VolumeHandle{i, s.generation, id_};
}

Status World::replace_volume(VolumeHandle volume, Svo svo) {
  auto i = check(volume, "replace_volume");
  if (!i) return i.error();
  return replace_volume(volume, std::move(svo), volumes_[*i].source);
}

Status World::replace_volume(VolumeHandle volume, Svo svo, VolumeSource source) {
  auto i = check(volume, "replace_volume");
  if (!i) return i.error();
  if (svo.depth() < 1) return Error{"replace_volume: the tree is empty (depth 0)"};
  if (Status v = validate_svo(svo.header(), svo.words()); !v) return Error{"replace_volume: " + v.error().message};
  VolumeSlot& s = volumes_[*i];
  s.svo = std::move(svo);
  s.occupied = occupied_cells(s.svo);
  s.source = std::move(source);
  s.revision = next_revision_++;
  return {};
}

Status World::remove_volume(VolumeHandle volume) {
  auto i = check(volume, "remove_volume");
  if (!i) return i.error();
  VolumeSlot& s = volumes_[*i];
  if (s.instances > 0) {
    return Error{"remove_volume: " + std::to_string(s.instances) + " instance(s) still use the volume; remove them first"};
  }
  s.alive = false;
  s.svo = Svo{};
  s.source = VolumeSource{};
  release_slot(free_volumes_, *i, s.generation);
  volume_count_ -= 1;
  return {};
}

Result<const Svo*> World::svo(VolumeHandle volume) const {
  auto i = check(volume, "svo");
  if (!i) return i.error();
  return &volumes_[*i].svo;
}

Result<const VolumeSource*> World::source(VolumeHandle volume) const {
  auto i = check(volume, "source");
  if (!i) return i.error();
  return &volumes_[*i].source;
}

Result<std::uint64_t> World::revision(VolumeHandle volume) const {
  auto i = check(volume, "revision");
  if (!i) return i.error();
  return volumes_[*i].revision;
}

Result<InstanceHandle> World::add_instance(VolumeHandle volume, const VolumeTransform& transform) {
  auto v = check(volume, "add_instance");
  if (!v) return v.error();
  if (Status s = check_transform(transform, "add_instance"); !s) return s.error();
  std::uint32_t i = take_slot(instances_, free_instances_);
  InstanceSlot& s = instances_[i];
  s.instance = Instance{volume, transform, true};
  s.generation += 1;
  s.alive = true;
  volumes_[*v].instances += 1;
  instance_count_ += 1;
  return InstanceHandle{i, s.generation, id_};
}

Status World::remove_instance(InstanceHandle instance) {
  auto i = check(instance, "remove_instance");
  if (!i) return i.error();
  InstanceSlot& s = instances_[*i];
  volumes_[s.instance.volume.index].instances -= 1;
  s.alive = false;
  release_slot(free_instances_, *i, s.generation);
  instance_count_ -= 1;
  return {};
}

Status World::set_transform(InstanceHandle instance, const VolumeTransform& transform) {
  auto i = check(instance, "set_transform");
  if (!i) return i.error();
  if (Status s = check_transform(transform, "set_transform"); !s) return s;
  instances_[*i].instance.transform = transform;
  return {};
}

Status World::set_visible(InstanceHandle instance, bool visible) {
  auto i = check(instance, "set_visible");
  if (!i) return i.error();
  instances_[*i].instance.visible = visible;
  return {};
}

Result<Instance> World::instance(InstanceHandle instance) const {
  auto i = check(instance, "instance");
  if (!i) return i.error();
  return instances_[*i].instance;
}

Result<Box> World::bounds(InstanceHandle instance) const {
  auto i = check(instance, "bounds");
  if (!i) return i.error();
  const Instance& in = instances_[*i].instance;
  return transformed_bounds(volumes_[in.volume.index].svo.header(), in.transform);
}

Status set_transforms(World& world, std::span<const InstanceHandle> handles, std::span<const VolumeTransform> transforms) {
  if (handles.size() != transforms.size()) {
    return Error{"set_transforms: " + std::to_string(handles.size()) + " handles but " +
                 std::to_string(transforms.size()) + " transforms"};
  }
  for (std::size_t k = 0; k < handles.size(); ++k) {
    if (Status s = world.set_transform(handles[k], transforms[k]); !s) return s;
  }
  return {};
}

Box transformed_bounds(const SvoHeader& svo, const VolumeTransform& transform) {
  Box b{glm::vec3(3.0e38f), glm::vec3(-3.0e38f)};
  for (int c = 0; c < 8; ++c) {
    glm::vec3 corner((c & 1) ? svo.bounds_max.x : svo.bounds_min.x, (c & 2) ? svo.bounds_max.y : svo.bounds_min.y,
                     (c & 4) ? svo.bounds_max.z : svo.bounds_min.z);
    glm::vec3 w = glm::vec3(transform.world_from_volume * glm::vec4(corner, 1.0f));
    b.min = glm::min(b.min, w);
    b.max = glm::max(b.max, w);
  }
  return b;
}

}  // namespace octaray
