// The Morton streaming builder (DESIGN section 3).
//
// The grid is walked depth-first in Morton order. Each tree level owns one
// stack of W entries (the children of the node being built at that level):
// memory is O(levels x W) beside the output. When a level's W entries are
// complete they either merge into one leaf one level up (all childless and
// equal) or are written out as a packed child block, so blocks are always
// written before their parents. classify() lets a uniform cube become one
// entry at its own level without sampling a voxel of it; inside a 64- or
// 512-wide node it is asked about every octree cube between the node and
// its children, so wide trees sample exactly the voxels an octree samples.
//
// Parallel tree builds split the walk at a level k: the cubes of level k are
// independent subtrees, built by worker threads into their own buffers, then
// stitched by replaying the walk above level k in the same order as the
// serial build, so the output is the same bytes.
//
// DAG mode hash-conses while building: a block equal to one already in its
// buffer is dropped again at once and its parent points at the first copy.
// A DAG build always splits, whatever the thread count: its tasks run in
// batches, and after each batch their blocks are absorbed into the output
// in task order, each shared with an equal block there. So the build holds
// the distinct blocks and one batch of task buffers, and its layout (the
// tasks' blocks in Morton order, then the blocks above the split) is the
// same for every thread count.
#include "octaray/builder.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cassert>
#include <chrono>
#include <cstdio>
#include <exception>
#include <mutex>
#include <new>
#include <optional>
#include <string>
#include <unordered_map>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "child_blocks.hpp"
#include "huge_pages.hpp"
#include "octaray/morton.hpp"

namespace octaray {
namespace {

// Shared progress in fixed point: the unit is a cube of the unit level (a
// few levels below the root) inside the grid; a settled cube counts the
// unit cubes it holds inside the grid, so a partial top level still ends
// at exactly 1.
class Progress {
 public:
  Progress(const BuildDesc& desc, int levels, int unit_level, int bits)
      : callback_(desc.on_progress), unit_log2_(bits * (levels - unit_level)), grid_(std::int64_t{1} << desc.depth) {
    std::uint64_t per_axis = units_along(0, bits * levels);
    total_ = per_axis * per_axis * per_axis;
  }

  // Edge (log2 voxels) of the unit cube.
  int unit_log2() const { return unit_log2_; }

  // Counts the cube at `origin` of edge 2^log2 as done; cubes smaller than
  // a unit are counted by the unit cube holding them.
  void add_cube(glm::ivec3 origin, int log2) {
    if (log2 < unit_log2_) return;
    std::uint64_t units = units_along(origin.x, log2) * units_along(origin.y, log2) * units_along(origin.z, log2);
    if (units == 0) return;
    std::uint64_t done = done_.fetch_add(units) + units;
    if (!callback_) return;
    double fraction = static_cast<double>(done) / static_cast<double>(total_);
    std::lock_guard lock(mutex_);
    if (fraction >= reported_ + 0.005 || done == total_) {
      reported_ = fraction;
      callback_(fraction);
    }
  }

 private:
  // Unit cubes along one axis of [origin, origin + 2^log2) inside the grid.
  std::uint64_t units_along(std::int64_t origin, int log2) const {
    std::int64_t inside = std::min(std::int64_t{1} << log2, grid_ - origin);
    if (inside <= 0) return 0;
    std::int64_t unit = std::int64_t{1} << unit_log2_;
    return static_cast<std::uint64_t>((inside + unit - 1) / unit);
  }

  const std::function<void(double)>& callback_;
  int unit_log2_;
  std::int64_t grid_;
  std::uint64_t total_ = 1;
  std::atomic<std::uint64_t> done_{0};
  std::mutex mutex_;
  double reported_ = -1.0;
};

// One walk over a cube of the grid. Three modes share the same recursion:
// `full` builds everything below; `discover` stops at the split level and
// records the cubes there as tasks (and every classify() answer above it);
// `assemble` replays those answers and splices the finished task buffers
// (DAG mode: takes the roots of the tasks absorbed already).
class Walker {
 public:
  enum class Mode { full, discover, assemble };

  struct Task {
    glm::ivec3 origin{0};
    std::vector<std::uint32_t> words;
    PackedNode root;
    std::uint64_t samples = 0, classifies = 0, shared = 0, table_bytes = 0;
  };

  Walker(const Generator& gen, const BuildDesc& desc, Progress& progress, MemoryGauge& gauge,
         std::vector<std::uint32_t>& out)
      : gen_(gen), depth_(desc.depth), bits_(bits_per_axis(desc.branching)),
        levels_(levels_for(desc.depth, desc.branching)), dag_(desc.dag),
        format_{bits_, gen.interior_payload()}, cancel_(desc.cancel), progress_(progress),
        gauge_(gauge), out_(out), stacks_(static_cast<std::size_t>(levels_ + 1) << (3 * bits_)) {}
  // The word buffer outlives the walk (its share stays in the gauge until
  // absorb() or the splice frees it); the DAG table does not.
  ~Walker() { gauge_.update(share_, out_.capacity() * 4ull); }
  Walker(const Walker&) = delete;
  Walker& operator=(const Walker&) = delete;

  void set_split(Mode mode, int split_level, std::vector<Task>* tasks,
                 std::vector<Classification>* decisions) {
    mode_ = mode, split_level_ = split_level, tasks_ = tasks, decisions_ = decisions;
  }

  PackedNode build(int level, glm::ivec3 origin) {
    int log2_size = (levels_ - level) * bits_;
    int grid = 1 << depth_;
    if (origin.x >= grid || origin.y >= grid || origin.z >= grid) return {};  // partial top level
    if (mode_ != Mode::full && level == split_level_) return split_point(origin);
    if (level == levels_) {
      ++samples_;
      if (progress_.unit_log2() == 0) progress_.add_cube(origin, 0);  // a tree of few levels
      return {gen_.sample(origin, depth_), OCTARAY_LEAF, 0};
    }
    // Relaxed loads: cheap enough for every inner node, so a walk stops
    // within one node's children (at most 512 samples) of a cancel. After an
    // overflow or past the memory limit the build fails anyway, so the walk
    // stops as for a cancel.
    if (cancelled() || overflow_ || gauge_.over()) return {};
    Classification c = classify(VoxelBox{origin, log2_size});
    if (c.coverage != Coverage::mixed) {
      if (mode_ != Mode::assemble) progress_.add_cube(origin, log2_size);  // the replay was counted when discovered
      return {c.coverage == Coverage::uniform ? c.payload : k_empty, OCTARAY_LEAF, 0};
    }
    // The children of this node, in Morton order of their sub-cubes; the
    // slot of a child is its linear index x | y<<b | z<<2b.
    PackedNode* kids = &stacks_[static_cast<std::size_t>(level) << (3 * bits_)];
    build_children(level, origin, origin, log2_size, kids);
    if (log2_size == progress_.unit_log2()) progress_.add_cube(origin, log2_size);
    return mode_ == Mode::discover ? PackedNode{} : combine(kids);
  }

  bool cancelled() const {
    return cancel_ != nullptr && cancel_->load(std::memory_order_relaxed);
  }
  bool overflowed() const { return overflow_; }
  std::uint64_t samples() const { return samples_; }
  std::uint64_t classifies() const { return classifies_; }
  std::uint64_t shared() const { return blocks_.shared(); }
  std::uint64_t table_bytes() const { return blocks_.bytes(); }

  // DAG mode: appends a finished task's blocks to the output, children
  // before parents, each written again there (its links are relative to
  // where it lies) and shared with an equal block there when there is one;
  // frees the task's buffer and gives its root in the output.
  PackedNode absorb(Task& task) {
    std::unordered_map<std::uint32_t, PackedNode> moved;  // task block -> the node in the output
    const std::size_t width = std::size_t{1} << (3 * bits_);
    auto move = [&](auto&& self, const PackedNode& node) -> PackedNode {
      if (auto it = moved.find(node.block); it != moved.end()) return it->second;
      std::vector<PackedNode> children(width);
      unpack_children(task.words, node, format_, children.data());
      for (PackedNode& child : children) {
        if (!child.is_leaf() && !overflow_) child = self(self, child);
      }
      PackedNode out = node;
      if (overflow_) return out;
      out.block = static_cast<std::uint32_t>(out_.size());
      pack_children(out_, children.data(), format_);
      out.block = blocks_.share(out_, out, bits_);
      if (out_.size() > k_max_words) overflow_ = true;
      moved.emplace(node.block, out);
      return out;
    };
    PackedNode root = task.root;
    if (!root.is_leaf()) root = move(move, root);
    track();
    gauge_.release(task.words.capacity() * 4ull);
    std::vector<std::uint32_t>().swap(task.words);
    return root;
  }

 private:
  Classification classify(VoxelBox box) {
    if (mode_ == Mode::assemble) return (*decisions_)[decision_cursor_++];
    ++classifies_;
    Classification c = gen_.classify(box, depth_);
    if (c.coverage == Coverage::uniform && c.payload == k_empty) c.coverage = Coverage::empty;
    if (mode_ == Mode::discover) decisions_->push_back(c);
    return c;
  }

  // The children of a node (cube `node` at `level`) inside its sub-cube at
  // `origin` of edge 2^log2, in Morton order. A 64- or 512-wide node's cube
  // is split as an octree first: a sub-cube that classify() settles gives
  // all its children that answer without a look at each (they would all
  // come out as the same leaf), so an empty or solid part of a wide node is
  // not sampled child by child. The output is the same either way.
  void build_children(int level, glm::ivec3 node, glm::ivec3 origin, int log2, PackedNode* kids) {
    int child_log2 = (levels_ - level - 1) * bits_;
    int grid = 1 << depth_;
    if (log2 == child_log2) {
      glm::ivec3 sub = (origin - node) >> child_log2;
      kids[sub.x | sub.y << bits_ | sub.z << 2 * bits_] = build(level + 1, origin);
      return;
    }
    if (origin.x >= grid || origin.y >= grid || origin.z >= grid) {  // wholly outside a partial top level
      fill_children(kids, bits_, 1 << depth_, node, origin, log2, child_log2, PackedNode{});
      return;
    }
    if (log2 < (levels_ - level) * bits_) {  // the node's own cube was classified by build()
      Classification c = classify(VoxelBox{origin, log2});
      if (c.coverage != Coverage::mixed) {
        PackedNode leaf{c.coverage == Coverage::uniform ? c.payload : k_empty, OCTARAY_LEAF, 0};
        fill_children(kids, bits_, 1 << depth_, node, origin, log2, child_log2, leaf);
        if (mode_ != Mode::assemble) progress_.add_cube(origin, log2);
        return;
      }
    }
    if (level + 1 == levels_ && log2 == 1) return sample_octet(node, origin, kids);
    for (std::uint32_t octant = 0; octant < 8; ++octant) {
      glm::ivec3 step(morton_decode(octant));
      build_children(level, node, origin + (step << (log2 - 1)), log2 - 1, kids);
    }
  }

  // The eight finest voxels of the 2x2x2 cube at `origin`, leaves of `node`,
  // in one call (Generator::sample_octet).
  void sample_octet(glm::ivec3 node, glm::ivec3 origin, PackedNode* kids) {
    Payload payloads[8];
    gen_.sample_octet(origin, depth_, payloads);
    samples_ += 8;
    if (progress_.unit_log2() == 0) progress_.add_cube(origin, 1);  // a tree of few levels
    for (int i = 0; i < 8; ++i) {
      glm::ivec3 sub = origin - node + octet_offset(i);
      kids[sub.x | sub.y << bits_ | sub.z << 2 * bits_] = {payloads[i], OCTARAY_LEAF, 0};
    }
  }

  PackedNode split_point(glm::ivec3 origin) {
    if (mode_ == Mode::discover) {
      tasks_->push_back(Task{origin});
      return {};
    }
    Task& task = (*tasks_)[task_cursor_++];
    if (dag_) return task.root;  // absorbed into the output already
    auto base = static_cast<std::uint32_t>(out_.size());
    if (out_.size() + task.words.size() > k_max_words) {
      overflow_ = true;
      return {};
    }
    relocate(task.words, task.root, base, bits_);
    out_.insert(out_.end(), task.words.begin(), task.words.end());
    track();
    gauge_.release(task.words.capacity() * 4ull);
    std::vector<std::uint32_t>().swap(task.words);  // keep peak memory near the output size
    PackedNode root = task.root;
    if (!root.is_leaf()) root.block += base;
    return root;
  }

  // Merges W finished children into a leaf, or writes them as a block.
  PackedNode combine(const PackedNode* kids) {
    PackedNode node = pack_children(out_, kids, format_);
    if (node.is_leaf()) return node;
    if (dag_) node.block = blocks_.share(out_, node, bits_);
    if (out_.size() > k_max_words) overflow_ = true;
    track();
    return node;
  }

  // Reports the buffer and table capacity to the gauge when it changed.
  void track() {
    std::uint64_t now = out_.capacity() * 4ull + blocks_.bytes();
    if (now != share_) gauge_.update(share_, now);
  }

  const Generator& gen_;
  int depth_, bits_, levels_;
  bool dag_;
  BlockFormat format_;
  const std::atomic<bool>* cancel_;
  Progress& progress_;
  MemoryGauge& gauge_;
  std::uint64_t share_ = 0;  // bytes reported to gauge_
  std::vector<std::uint32_t>& out_;
  std::vector<PackedNode> stacks_;  // (levels + 1) x W: one stack per level
  Mode mode_ = Mode::full;
  int split_level_ = -1;
  std::vector<Task>* tasks_ = nullptr;
  std::vector<Classification>* decisions_ = nullptr;
  std::size_t task_cursor_ = 0, decision_cursor_ = 0;
  std::uint64_t samples_ = 0, classifies_ = 0;
  BlockTable blocks_;  // DAG mode: the blocks written so far
  bool overflow_ = false;
};

Result<Svo> build_tree(const Generator& generator, const BuildDesc& desc, BuildStats* stats);

}  // namespace

// A generator (or progress callback) that throws ends the build with an
// Error naming what it threw; nothing escapes to the caller or a worker.
Result<Svo> build(const Generator& generator, const BuildDesc& desc, BuildStats* stats) {
  try {
    return build_tree(generator, desc, stats);
  } catch (const std::bad_alloc&) {
    return Error{"build: out of memory (use a smaller depth, DAG mode or a lower BuildDesc::max_bytes)"};
  } catch (const std::exception& e) {
    return Error{std::string("build: the generator or progress callback threw: ") + e.what()};
  } catch (...) {
    return Error{"build: the generator or progress callback threw a non-standard exception"};
  }
}

namespace {

Result<Svo> build_tree(const Generator& generator, const BuildDesc& desc, BuildStats* stats) {
  if (desc.depth < 1 || desc.depth > OCTARAY_MAX_DEPTH) {
    return Error{"depth must be 1.." + std::to_string(OCTARAY_MAX_DEPTH) + " (got " +
                 std::to_string(desc.depth) + ")"};
  }
  if (desc.threads < 0 || desc.threads > k_max_build_threads) {
    return Error{"threads must be 0.." + std::to_string(k_max_build_threads) + " (got " + std::to_string(desc.threads) + ")"};
  }
  if (auto b = branching_from_int(static_cast<long>(desc.branching)); !b) return b.error();
  auto start = std::chrono::steady_clock::now();
  int bits = bits_per_axis(desc.branching);
  int levels = levels_for(desc.depth, desc.branching);
  Progress progress(desc, levels, std::min(levels, bits == 1 ? 4 : 2), bits);
  int threads = desc.threads > 0 ? desc.threads : tbb::this_task_arena::max_concurrency();
  int split = threads > 1 || desc.dag ? split_level_for(bits, levels) : -1;

  MemoryGauge gauge(memory_limit(desc.max_bytes));
  std::vector<std::uint32_t> words;
  Walker top(generator, desc, progress, gauge, words);
  std::uint64_t samples = 0, classifies = 0, shared = 0, peak_bytes = 0;
  std::atomic<bool> overflow = false;
  PackedNode root;
  if (split < 0) {
    root = top.build(0, glm::ivec3(0));
    overflow = top.overflowed();
    peak_bytes = words.capacity() * 4ull + top.table_bytes();
  } else {
    std::vector<Walker::Task> tasks;
    std::vector<Classification> decisions;
    top.set_split(Walker::Mode::discover, split, &tasks, &decisions);
    top.build(0, glm::ivec3(0));
    // A DAG build absorbs its tasks batch by batch (at least one task per
    // thread, at most an eighth of them); a tree keeps them all for the
    // splice.
    std::size_t batch = desc.dag ? std::clamp<std::size_t>(tasks.size() / 8, static_cast<std::size_t>(threads),
                                                           std::size_t{16} * static_cast<std::size_t>(threads))
                                 : tasks.size();
    tbb::task_arena arena(threads);
    for (std::size_t first = 0; first < tasks.size() && !top.cancelled() && !overflow && !gauge.over(); first += batch) {
      std::size_t last = std::min(tasks.size(), first + batch);
      arena.execute([&] {
        tbb::parallel_for(first, last, [&](std::size_t i) {
          Walker::Task& task = tasks[i];
          Walker walker(generator, desc, progress, gauge, task.words);
          task.root = walker.build(split, task.origin);
          task.samples = walker.samples(), task.classifies = walker.classifies();
          task.shared = walker.shared(), task.table_bytes = walker.table_bytes();
          if (walker.overflowed()) overflow = true;
        });
      });
      // Capacities at the batch's end: the output, its table, the batch's
      // buffers, and the tables of as many tasks as ran at once.
      std::uint64_t batch_bytes = words.capacity() * 4ull + top.table_bytes(), largest_table = 0;
      for (std::size_t i = first; i < last; ++i) {
        Walker::Task& task = tasks[i];
        batch_bytes += task.words.capacity() * 4ull;
        largest_table = std::max(largest_table, task.table_bytes);
        samples += task.samples, classifies += task.classifies, shared += task.shared;
        if (desc.dag && !overflow) task.root = top.absorb(task);
      }
      batch_bytes += largest_table * std::min<std::uint64_t>(static_cast<std::uint64_t>(threads), last - first);
      peak_bytes = std::max(peak_bytes, batch_bytes);
      if (top.overflowed()) overflow = true;
    }
    std::size_t total = 0;
    for (const auto& task : tasks) total += task.words.size();
    // Room for the blocks above the split level too.
    std::size_t wanted = words.size() + total + words_above_split(bits, split);  // reserve() allocates only past the capacity
    if (words.size() + total >= k_max_words) overflow = true;  // the tasks fit 32-bit offsets, but not all together
    if (!top.cancelled() && !overflow &&
        gauge.admits(wanted > words.capacity() ? wanted * 4ull : 0)) {
      words.reserve(wanted);
      advise_huge_pages(words.data() + words.size(), (words.capacity() - words.size()) * 4);
      top.set_split(Walker::Mode::assemble, split, &tasks, &decisions);
      root = top.build(0, glm::ivec3(0));
      if (top.overflowed()) overflow = true;
    }
    peak_bytes = std::max<std::uint64_t>(peak_bytes, words.capacity() * 4ull + top.table_bytes());
  }
  samples += top.samples(), classifies += top.classifies(), shared += top.shared();
  if (top.cancelled()) return Error{"build cancelled"};
  if (gauge.over()) {
    return Error{"build stopped: the builder's memory passed its limit of " + mebibytes(gauge.limit()) +
                 (desc.max_bytes > 0 ? "" : " (three quarters of physical memory)") +
                 "; use a smaller depth" + (desc.dag ? "" : " or DAG mode")};
  }
  if (overflow || words.size() >= k_max_words) {
    return Error{std::string("tree too large: more than 2^32 node words; use a smaller depth") +
                 (desc.dag ? "" : " or DAG mode")};
  }

  if (desc.dag) {  // the buffer grew by doubling: hand on only the DAG (the copy counts)
    peak_bytes = std::max<std::uint64_t>(peak_bytes, (words.capacity() + words.size()) * 4ull);
    words.shrink_to_fit();
  }

  SvoHeader header;
  header.branching = desc.branching;
  header.depth = static_cast<std::uint32_t>(desc.depth);
  header.levels = static_cast<std::uint32_t>(levels);
  header.interior = generator.interior_payload();
  finish_root(header, words, root);
  Svo svo = make_tree(header, std::move(words), stats);
  if (stats) {
    stats->sample_calls = samples;
    stats->classify_calls = classifies;
    stats->shared_blocks = shared;
    stats->wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    stats->peak_builder_bytes = std::max(peak_bytes, gauge.peak());
  }
  return svo;
}

}  // namespace
}  // namespace octaray
