#include "octaray/streaming.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <stop_token>
#include <string>
#include <thread>
#include <unordered_map>
#include <unordered_set>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/vector_relational.hpp>

#include "finite.hpp"
#include "octaray/builder.hpp"
#include "octaray/log.hpp"

namespace octaray {
namespace {

struct KeyHash {
  std::size_t operator()(glm::ivec3 k) const {
    std::uint64_t h = static_cast<std::uint32_t>(k.x) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint32_t>(k.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint32_t>(k.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};
template <class T>
using KeyMap = std::unordered_map<glm::ivec3, T, KeyHash>;

enum class EditOp { carve, fill, paint };

struct Edit {
  EditOp op;
  Brush brush;
  glm::vec3 color{0.0f};
  glm::vec3 lo{0.0f}, hi{0.0f};  // world bounds
};

bool inside(const Brush& b, glm::vec3 p) {
  glm::vec3 d = p - b.center;
  if (b.shape == Brush::Shape::sphere) return glm::dot(d, d) <= b.half_extent.x * b.half_extent.x;
  return std::abs(d.x) <= b.half_extent.x && std::abs(d.y) <= b.half_extent.y && std::abs(d.z) <= b.half_extent.z;
}

// The outward normal of the brush's surface nearest to p.
glm::vec3 brush_normal(const Brush& b, glm::vec3 p) {
  glm::vec3 d = p - b.center;
  if (b.shape == Brush::Shape::sphere) return glm::dot(d, d) > 0.0f ? glm::normalize(d) : glm::vec3(0, 1, 0);
  glm::vec3 r = glm::abs(d) / b.half_extent;
  int axis = r.x >= r.y && r.x >= r.z ? 0 : (r.y >= r.z ? 1 : 2);
  glm::vec3 n(0.0f);
  n[axis] = d[axis] >= 0.0f ? 1.0f : -1.0f;
  return n;
}

using Edits = std::vector<Edit>;

// What one chunk build samples: the field through the chunk's window at its
// coarsening (a coarse voxel takes the finest voxel at its centre), with
// the edits on top, in order. Only the edits whose box meets the chunk's
// are kept: a long session's thousands of edits cost a chunk nothing
// unless they touch it.
class ChunkGenerator : public Generator {
 public:
  ChunkGenerator(const WorldField& field, const Edits& edits, glm::ivec3 origin, int edge_log2, int coarsening,
                 float voxel_size)
      : field_(field), origin_(origin), c_(coarsening), voxel_size_(voxel_size) {
    // A margin of a voxel, and of float rounding far from the origin (a
    // sample's position there rounds by up to 2^-23 of its coordinates):
    // an edit a sample meets is never dropped.
    glm::vec3 far_corner = glm::max(glm::abs(glm::vec3(origin)), glm::abs(glm::vec3(origin + (1 << edge_log2))));
    float margin = 1.0f + std::max({far_corner.x, far_corner.y, far_corner.z}) * 0x1p-20f;
    glm::vec3 lo = (glm::vec3(origin) - margin) * voxel_size, hi = (glm::vec3(origin + (1 << edge_log2)) + margin) * voxel_size;
    for (const Edit& e : edits) {
      if (glm::all(glm::lessThanEqual(e.lo, hi)) && glm::all(glm::lessThanEqual(lo, e.hi))) edits_.push_back(e);
    }
  }

  Payload sample(glm::ivec3 v, int) const override {
    glm::ivec3 fine = origin_ + (v << c_) + (c_ > 0 ? 1 << (c_ - 1) : 0);
    Payload p = field_.sample(fine);
    if (edits_.empty()) return p;
    glm::vec3 w = (glm::vec3(fine) + 0.5f) * voxel_size_;
    for (const Edit& e : edits_) {
      if (!inside(e.brush, w)) continue;
      switch (e.op) {
        case EditOp::carve: p = k_empty; break;
        case EditOp::fill: p = make_payload(e.color, brush_normal(e.brush, w)); break;
        case EditOp::paint:
          if (p != k_empty) p = make_payload(e.color, payload_normal(p), payload_has_normal(p));
          break;
      }
    }
    return p;
  }

  Classification classify(VoxelBox box, int) const override {
    glm::ivec3 fine = origin_ + (box.origin << c_);
    int log2 = box.log2_size + c_;
    glm::vec3 lo = glm::vec3(fine) * voxel_size_, hi = glm::vec3(fine + (1 << log2)) * voxel_size_;
    for (const Edit& e : edits_) {
      if (glm::all(glm::lessThanEqual(e.lo, hi)) && glm::all(glm::lessThanEqual(lo, e.hi))) return {};
    }
    return field_.classify(fine, log2);
  }

 private:
  const WorldField& field_;
  Edits edits_;
  glm::ivec3 origin_;
  int c_;
  float voxel_size_;
};

struct Job {
  glm::ivec3 key{0};
  int depth = 0;
  std::uint64_t edit_version = 0;  // of the edits the build saw (set when a worker takes it)
  float distance = 0.0f;
  bool for_edit = false;
};

struct Done {
  Job job;
  Svo svo;
  bool ok = false;
  std::string error;  // when not ok
  double ms = 0.0;
};

struct ChunkState {
  int depth = 0;
  std::uint64_t edit_version = 0;
  std::uint64_t bytes = 0;
  float distance = 0.0f;  // at the latest update
  VolumeHandle volume;
  InstanceHandle instance;
};

// Chunk edges of slack before a chunk that moved out of its ring (or out of
// the far radius) is rebuilt coarser (or evicted): a camera weaving across
// a boundary does not rebuild the chunks along it each time.
constexpr float k_hysteresis = 0.5f;

// LOD rings: one level fewer per ring_width beyond near_radius.
int depth_for(const StreamingDesc& d, float distance) {
  int c = distance <= d.near_radius ? 0
                                    : std::min(d.max_coarsening, 1 + static_cast<int>((distance - d.near_radius) / d.ring_width));
  return std::max(1, d.chunk_log2 - c);
}

}  // namespace

struct ChunkStreamer::Impl {
  Impl(World& w, StreamingDesc d) : world(w), desc(std::move(d)) {}

  float distance(glm::ivec3 key) const;
  bool wanted(glm::ivec3 key, int& depth) const;
  bool in_world(glm::ivec3 key) const;
  // A resident tree still good for a chunk that wants `depth`: that depth,
  // or a finer one within k_hysteresis of its ring.
  bool current(const ChunkState& c, int depth, float distance) const {
    return c.depth == depth || (c.depth > depth && depth_for(desc, std::max(0.0f, distance - k_hysteresis)) >= c.depth);
  }
  std::uint64_t required_version(glm::ivec3 key) const {
    auto it = touched.find(key);
    return it == touched.end() ? 0 : it->second;
  }
  void work(std::stop_token stop);
  void take(Done& d);
  void evict(glm::ivec3 key);
  void requeue();
  Status edit(EditOp op, const Brush& brush, glm::vec3 color);

  World& world;
  StreamingDesc desc;
  glm::vec3 camera_chunk{0.0f};  // camera position in chunk edges
  glm::ivec3 camera_key{0};
  KeyMap<ChunkState> resident;
  KeyMap<std::uint64_t> touched;  // latest edit version that touched a chunk
  std::unordered_set<glm::ivec3, KeyHash> refused;  // over budget since the camera entered its chunk
  // Chunks at this distance or farther are not queued: one there did not
  // fit the budget. It grows by a chunk each time the camera enters another
  // chunk, so a budget that binds does not keep the workers building trees
  // only to refuse them.
  float budget_radius = 3.0e38f;
  // What requeue() reads changed since it last ran (the camera, resident,
  // refused or budget_radius); otherwise the queue already holds its result
  // less the jobs workers took, and update() does not walk the keys again.
  bool queue_stale = true;
  StreamingStats st;
  // Scratch kept between updates (update() allocates only for new chunks).
  std::vector<Job> jobs;
  std::vector<Done> finished;
  std::vector<glm::ivec3> gone;

  // Shared with the workers, under `m`.
  std::mutex m;
  std::condition_variable_any cv;
  std::vector<Job> queue;
  std::vector<Job> in_flight;  // one per busy worker (a key may be in it twice)
  std::vector<Done> done;
  std::shared_ptr<const Edits> edits = std::make_shared<Edits>();
  std::uint64_t edit_version = 0;
  std::atomic<bool> cancel{false};
  std::vector<std::jthread> workers;  // last: joined first
};

float ChunkStreamer::Impl::distance(glm::ivec3 key) const {
  glm::vec3 d = glm::max(glm::abs(camera_chunk - (glm::vec3(key) + 0.5f)) - 0.5f, glm::vec3(0.0f));
  return glm::length(d);
}

bool ChunkStreamer::Impl::in_world(glm::ivec3 key) const {
  int half = 1 << (desc.world_log2 - 1 - desc.chunk_log2);
  if (key.y < desc.chunk_y_min || key.y >= desc.chunk_y_max) return false;
  return key.x >= -half && key.x < half && key.z >= -half && key.z < half;
}

bool ChunkStreamer::Impl::wanted(glm::ivec3 key, int& depth) const {
  if (!in_world(key)) return false;
  float d = distance(key);
  if (d > desc.far_radius) return false;
  depth = depth_for(desc, d);
  return true;
}

void ChunkStreamer::Impl::work(std::stop_token stop) {
  while (true) {
    Job job;
    std::shared_ptr<const Edits> snapshot;
    {
      std::unique_lock lock(m);
      if (!cv.wait(lock, stop, [&] { return !queue.empty(); })) return;
      auto nearest = std::min_element(queue.begin(), queue.end(), [](const Job& a, const Job& b) {
        return a.distance < b.distance || (a.distance == b.distance && std::tie(a.key.x, a.key.y, a.key.z) <
                                                                             std::tie(b.key.x, b.key.y, b.key.z));
      });
      job = *nearest;
      queue.erase(nearest);
      job.edit_version = edit_version;
      snapshot = edits;
      in_flight.push_back(job);
    }
    auto start = std::chrono::steady_clock::now();
    int c = desc.chunk_log2 - job.depth;
    ChunkGenerator gen(*desc.field, *snapshot, job.key << desc.chunk_log2, desc.chunk_log2, c, desc.voxel_size);
    BuildDesc b;
    b.depth = job.depth;
    b.branching = desc.branching;
    b.threads = 1;
    b.cancel = &cancel;
    // A chunk over the whole budget is refused anyway: its build may stop
    // early (twice the budget, for the output's growth, and the stacks).
    b.max_bytes = 2 * desc.memory_budget_bytes + (16ull << 20);
    Result<Svo> svo = build(gen, b);
    Done d;
    d.job = job;
    d.ok = svo.ok();
    if (d.ok) {
      d.svo = std::move(*svo);
    } else {
      d.error = svo.error().message;
    }
    d.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    std::lock_guard lock(m);
    auto mine = std::find_if(in_flight.begin(), in_flight.end(), [&](const Job& j) {
      return j.key == job.key && j.depth == job.depth && j.edit_version == job.edit_version;
    });
    in_flight.erase(mine);
    done.push_back(std::move(d));
  }
}

void ChunkStreamer::Impl::evict(glm::ivec3 key) {
  auto it = resident.find(key);
  if (it == resident.end()) return;
  if (it->second.instance.generation) (void)world.remove_instance(it->second.instance);
  if (it->second.volume.generation) (void)world.remove_volume(it->second.volume);
  st.resident_bytes -= it->second.bytes;
  resident.erase(it);
  st.evicted += 1;
}

// A finished build into the World: dropped if no longer wanted as built,
// made to fit the budget by evicting farther chunks, or refused.
void ChunkStreamer::Impl::take(Done& d) {
  st.build_ms += d.ms;
  const Job& job = d.job;
  if (!d.ok) {
    // Not retried until the camera enters another chunk (a failing build
    // must not spin the workers).
    if (!cancel) {
      log(LogLevel::error, "streaming: chunk " + std::to_string(job.key.x) + "," + std::to_string(job.key.y) + "," +
                               std::to_string(job.key.z) + ": " + d.error);
      refused.insert(job.key);
      st.refused += 1;
    }
    return;
  }
  int depth = 0;
  if (!wanted(job.key, depth) || depth != job.depth || job.edit_version < required_version(job.key)) return;
  float dist = distance(job.key);
  std::uint64_t bytes = d.svo.byte_size();
  bool empty = d.svo.words().empty() && d.svo.root().payload == k_empty;
  auto existing = resident.find(job.key);
  const std::uint64_t old_bytes = existing == resident.end() ? 0 : existing->second.bytes;
  while (st.resident_bytes - old_bytes + bytes > desc.memory_budget_bytes) {
    auto farthest = resident.end();
    for (auto it = resident.begin(); it != resident.end(); ++it) {
      if (it->first == job.key || it->second.bytes == 0 || !(it->second.distance > dist)) continue;
      if (farthest == resident.end() || it->second.distance > farthest->second.distance) farthest = it;
    }
    if (farthest == resident.end()) {
      st.refused += 1;
      refused.insert(job.key);
      budget_radius = std::min(budget_radius, dist);
      return;
    }
    evict(farthest->first);
  }
  ChunkState& s = resident[job.key];
  glm::vec3 origin = glm::vec3(job.key << desc.chunk_log2) * desc.voxel_size;
  float edge = std::ldexp(desc.voxel_size, desc.chunk_log2);
  VolumeTransform t{glm::scale(glm::translate(glm::mat4(1.0f), origin), glm::vec3(edge))};
  if (empty) {
    if (s.instance.generation) (void)world.remove_instance(s.instance);
    if (s.volume.generation) (void)world.remove_volume(s.volume);
    s.instance = {}, s.volume = {};
  } else if (s.volume.generation) {
    if (Status r = world.replace_volume(s.volume, std::move(d.svo)); !r) log(LogLevel::error, "streaming: " + r.error().message);
  } else {
    VolumeSource src;
    src.description = "chunk " + std::to_string(job.key.x) + "," + std::to_string(job.key.y) + "," + std::to_string(job.key.z);
    src.depth = job.depth;
    src.branching = desc.branching;
    auto v = world.add_volume(std::move(d.svo), std::move(src));
    auto i = v ? world.add_instance(*v, t) : Result<InstanceHandle>(v.error());
    if (!v || !i) {
      log(LogLevel::error, "streaming: " + (v ? i.error().message : v.error().message));
      if (v) (void)world.remove_volume(*v);
      resident.erase(job.key);
      st.resident_bytes -= old_bytes;
      // Not built again until the camera enters another chunk, as for a failed build.
      refused.insert(job.key);
      st.refused += 1;
      return;
    }
    s.volume = *v, s.instance = *i;
  }
  st.resident_bytes = st.resident_bytes - old_bytes + bytes;
  st.peak_resident_bytes = std::max(st.peak_resident_bytes, st.resident_bytes);
  s.depth = job.depth;
  s.edit_version = job.edit_version;
  s.bytes = bytes;
  s.distance = dist;
  st.built += 1;
  st.rebuilt_for_edits += job.for_edit ? 1 : 0;
}

// The queue becomes the wanted chunks that lack a current build, nearest
// first (workers take the nearest).
void ChunkStreamer::Impl::requeue() {
  jobs.clear();
  queue_stale = false;
  // Only keys nearer than both far_radius and budget_radius are queued: the
  // walk covers the disc of that radius in each row, not the cube around it
  // (a tall world, chunk_y_min..max wide, costs no more than a cube either).
  float radius = std::min(desc.far_radius, budget_radius);
  int r = static_cast<int>(std::ceil(radius)) + 1;
  int y_lo = std::max(desc.chunk_y_min, camera_key.y - r), y_hi = std::min(desc.chunk_y_max, camera_key.y + r + 1);
  auto axis_gap = [](float camera, int key) { return std::max(std::abs(camera - (static_cast<float>(key) + 0.5f)) - 0.5f, 0.0f); };
  for (int y = y_lo; y < y_hi; ++y) {
    for (int z = camera_key.z - r; z <= camera_key.z + r; ++z) {
      float gy = axis_gap(camera_chunk.y, y), gz = axis_gap(camera_chunk.z, z);
      // The row's nearest key as distance() rounds it (every key of the row
      // is at least that far): the row test is exact, whereas radius^2 -
      // gy^2 - gz^2 may round below 0 for a key at exactly far_radius.
      float row = glm::length(glm::vec3(0.0f, gy, gz));
      if (!(row <= desc.far_radius) || !(row < budget_radius)) continue;
      // Keys of this row within `radius` on x, two keys of slack each side
      // (distance() below decides).
      float reach = std::sqrt(std::max(radius * radius - gy * gy - gz * gz, 0.0f));
      int x_lo = std::max(camera_key.x - r, static_cast<int>(std::floor(camera_chunk.x - reach)) - 2);
      int x_hi = std::min(camera_key.x + r, static_cast<int>(std::floor(camera_chunk.x + reach)) + 2);
      for (int x = x_lo; x <= x_hi; ++x) {
        glm::ivec3 key{x, y, z};
        int depth = 0;
        if (!wanted(key, depth)) continue;
        float d = distance(key);
        if (!(d < budget_radius) || (!refused.empty() && refused.count(key))) continue;
        std::uint64_t need = touched.empty() ? 0 : required_version(key);
        auto it = resident.find(key);
        bool current_tree = it != resident.end() && current(it->second, depth, d);
        if (current_tree && it->second.edit_version >= need) continue;
        Job j;
        j.key = key, j.depth = depth, j.distance = d;
        j.for_edit = current_tree;
        jobs.push_back(j);
      }
    }
  }
  std::lock_guard lock(m);
  queue.clear();
  // A build in flight, or finished since update() took the finished ones,
  // is not queued again (a worker would build the same tree twice).
  auto same = [&](const Job& j, const Job& f) {
    return f.key == j.key && f.depth == j.depth && f.edit_version >= required_version(j.key);
  };
  for (const Job& j : jobs) {
    bool building = std::any_of(in_flight.begin(), in_flight.end(), [&](const Job& f) { return same(j, f); }) ||
                    std::any_of(done.begin(), done.end(), [&](const Done& f) { return same(j, f.job); });
    if (building) continue;
    queue.push_back(j);
  }
  cv.notify_all();
}

Status ChunkStreamer::Impl::edit(EditOp op, const Brush& brush, glm::vec3 color) {
  if (!finite(brush.center) || !finite(brush.half_extent) || !finite(color)) return Error{"edit: the brush is not finite"};
  glm::vec3 h = brush.shape == Brush::Shape::sphere ? glm::vec3(brush.half_extent.x) : brush.half_extent;
  if (!(h.x > 0.0f && h.y > 0.0f && h.z > 0.0f)) return Error{"edit: the brush size must be positive"};
  Edit e{op, brush, color, brush.center - h, brush.center + h};
  // Chunks whose box meets the brush's box (a voxel of margin).
  // Counted in doubles first: chunk coordinates of a huge brush would
  // overflow an int.
  double edge = std::ldexp(static_cast<double>(desc.voxel_size), desc.chunk_log2);
  glm::dvec3 lo_d = glm::floor((glm::dvec3(e.lo) - static_cast<double>(desc.voxel_size)) / edge);
  glm::dvec3 hi_d = glm::floor((glm::dvec3(e.hi) + static_cast<double>(desc.voxel_size)) / edge);
  double chunks = (hi_d.x - lo_d.x + 1.0) * (hi_d.y - lo_d.y + 1.0) * (hi_d.z - lo_d.z + 1.0);
  constexpr double k_max_chunks = 100000.0;
  if (!(chunks <= k_max_chunks)) return Error{"edit: the brush covers more than 100000 chunks"};
  if (glm::any(glm::greaterThan(glm::abs(lo_d), glm::dvec3(1e9))) || glm::any(glm::greaterThan(glm::abs(hi_d), glm::dvec3(1e9)))) {
    return Error{"edit: the brush lies beyond a billion chunks from the origin"};
  }
  glm::ivec3 lo(lo_d), hi(hi_d);
  std::uint64_t version = 0;
  {
    std::lock_guard lock(m);
    auto next = std::make_shared<Edits>(*edits);
    next->push_back(e);
    edits = std::move(next);
    version = ++edit_version;
  }
  for (int z = lo.z; z <= hi.z; ++z)
    for (int y = lo.y; y <= hi.y; ++y)
      for (int x = lo.x; x <= hi.x; ++x) touched[{x, y, z}] = version;
  requeue();
  return {};
}

ChunkStreamer::ChunkStreamer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

ChunkStreamer::~ChunkStreamer() {
  impl_->cancel = true;
  for (std::jthread& w : impl_->workers) w.request_stop();
  impl_->workers.clear();  // joins
}

Result<std::unique_ptr<ChunkStreamer>> ChunkStreamer::create(World& world, StreamingDesc desc) {
  if (!desc.field) return Error{"streaming: no field"};
  if (desc.chunk_log2 < 3 || desc.chunk_log2 > 10) return Error{"streaming: chunk_log2 must be in 3..10"};
  if (desc.world_log2 <= desc.chunk_log2 || desc.world_log2 > 30) {
    return Error{"streaming: world_log2 must be in chunk_log2+1..30"};
  }
  // Chunk transforms the World accepts: voxels of at least 1e-9, chunks at
  // most 1e9 wide (a scale whose determinant stays below 1e30) and a world
  // within 1e12 units (as validate_svo bounds a tree).
  if (!(desc.voxel_size >= 1e-9f && std::ldexp(static_cast<double>(desc.voxel_size), desc.chunk_log2) <= 1e9 &&
        std::ldexp(static_cast<double>(desc.voxel_size), desc.world_log2) <= 1e12)) {
    return Error{"streaming: voxel_size must be at least 1e-9, a chunk (voxel_size * 2^chunk_log2) at most 1e9 and "
                 "the world (voxel_size * 2^world_log2) at most 1e12"};
  }
  if (auto b = branching_from_int(static_cast<long>(desc.branching)); !b) return Error{"streaming: " + b.error().message};
  if (desc.chunk_y_max <= desc.chunk_y_min) return Error{"streaming: chunk_y_max must exceed chunk_y_min"};
  if (!(desc.near_radius >= 0.0f && desc.ring_width > 0.0f && desc.far_radius >= desc.near_radius &&
        desc.far_radius <= 256.0f)) {
    return Error{"streaming: radii must satisfy 0 <= near <= far <= 256 and ring_width > 0"};
  }
  if (desc.max_coarsening < 0 || desc.max_coarsening >= desc.chunk_log2) {
    return Error{"streaming: max_coarsening must be in 0..chunk_log2-1"};
  }
  if (desc.threads < 1 || desc.threads > 64) return Error{"streaming: threads must be in 1..64"};
  auto impl = std::make_unique<Impl>(world, std::move(desc));
  Impl* p = impl.get();
  for (int i = 0; i < p->desc.threads; ++i) p->workers.emplace_back([p](std::stop_token s) { p->work(s); });
  return std::unique_ptr<ChunkStreamer>(new ChunkStreamer(std::move(impl)));
}

void ChunkStreamer::update(glm::vec3 camera_position) {
  Impl& s = *impl_;
  if (!finite(camera_position)) return;
  const glm::vec3 previous = s.camera_chunk;
  s.camera_chunk = camera_position / std::ldexp(s.desc.voxel_size, s.desc.chunk_log2);
  // A camera far outside the world streams what it would from just beyond
  // its edge (nothing): chunk keys stay far from integer overflow. Rows are
  // bounded by chunk_y_min..max, columns by world_log2.
  float margin = s.desc.far_radius + 2.0f, edge = std::ldexp(1.0f, s.desc.world_log2 - 1 - s.desc.chunk_log2) + margin;
  s.camera_chunk.x = std::clamp(s.camera_chunk.x, -edge, edge);
  s.camera_chunk.z = std::clamp(s.camera_chunk.z, -edge, edge);
  s.camera_chunk.y = std::clamp(s.camera_chunk.y, static_cast<float>(s.desc.chunk_y_min) - margin,
                                static_cast<float>(s.desc.chunk_y_max) + margin);
  glm::ivec3 key = glm::ivec3(glm::floor(s.camera_chunk));
  if (key != s.camera_key) {
    s.refused.clear();
    if (s.budget_radius < 1.0e30f) s.budget_radius += 1.0f;
  }
  const bool moved = key != s.camera_key || s.camera_chunk != previous;
  s.queue_stale = s.queue_stale || moved;
  s.camera_key = key;
  if (moved) {
    for (auto& [k, c] : s.resident) c.distance = s.distance(k);
  }
  s.finished.clear();
  {
    std::lock_guard lock(s.m);
    s.finished.swap(s.done);
  }
  std::sort(s.finished.begin(), s.finished.end(), [](const Done& a, const Done& b) { return a.job.distance < b.job.distance; });
  for (Done& d : s.finished) s.take(d);
  s.queue_stale = s.queue_stale || !s.finished.empty();
  s.finished.clear();
  s.gone.clear();
  // take() keeps only chunks within far_radius: a still camera evicts nothing.
  if (moved) {
    for (const auto& [k, c] : s.resident) {
      if (!s.in_world(k) || c.distance > s.desc.far_radius + k_hysteresis) s.gone.push_back(k);
    }
  }
  for (glm::ivec3 k : s.gone) s.evict(k);
  s.queue_stale = s.queue_stale || !s.gone.empty();
  if (s.queue_stale) s.requeue();
}

void ChunkStreamer::drain(glm::vec3 camera_position) {
  while (true) {
    update(camera_position);
    {
      std::lock_guard lock(impl_->m);
      if (impl_->queue.empty() && impl_->in_flight.empty() && impl_->done.empty()) return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

Status ChunkStreamer::carve(const Brush& brush) { return impl_->edit(EditOp::carve, brush, {}); }
Status ChunkStreamer::fill(const Brush& brush, glm::vec3 color) { return impl_->edit(EditOp::fill, brush, color); }
Status ChunkStreamer::paint(const Brush& brush, glm::vec3 color) { return impl_->edit(EditOp::paint, brush, color); }

Payload ChunkStreamer::lookup(glm::vec3 p) const {
  const Impl& s = *impl_;
  if (!finite(p)) return k_empty;
  // Clamped before the conversion (undefined past the int range); the world
  // is at most 2^world_log2 voxels wide, so a clamped point is outside it.
  glm::vec3 v = glm::clamp(glm::floor(p / s.desc.voxel_size), glm::vec3(-1.0e9f), glm::vec3(1.0e9f));
  glm::ivec3 fine = glm::ivec3(v);
  glm::ivec3 key = fine >> s.desc.chunk_log2;
  auto it = s.resident.find(key);
  if (it == s.resident.end() || !it->second.volume.generation) return k_empty;
  auto svo = s.world.svo(it->second.volume);
  if (!svo) return k_empty;
  int c = s.desc.chunk_log2 - it->second.depth;
  return (*svo)->payload_at((fine - (key << s.desc.chunk_log2)) >> c);
}

std::vector<ChunkStreamer::Chunk> ChunkStreamer::resident_chunks() const {
  std::vector<Chunk> out;
  for (const auto& [k, c] : impl_->resident) out.push_back({k, c.depth, c.bytes, c.volume, c.instance});
  std::sort(out.begin(), out.end(), [](const Chunk& a, const Chunk& b) {
    return std::tie(a.key.x, a.key.y, a.key.z) < std::tie(b.key.x, b.key.y, b.key.z);
  });
  return out;
}

StreamingStats ChunkStreamer::stats() const {
  StreamingStats st = impl_->st;
  st.resident = static_cast<std::uint32_t>(impl_->resident.size());
  st.drawn = 0;
  for (const auto& [k, c] : impl_->resident) st.drawn += c.volume.generation ? 1 : 0;
  std::lock_guard lock(impl_->m);
  st.building = static_cast<std::uint32_t>(impl_->in_flight.size());
  st.queued = static_cast<std::uint32_t>(impl_->queue.size());
  return st;
}

const StreamingDesc& ChunkStreamer::desc() const { return impl_->desc; }

int ChunkStreamer::depth_at(float distance) const { return depth_for(impl_->desc, distance); }

}  // namespace octaray
