// rebranch(): a tree at another branching, walked from the tree itself.
//
// The output is walked as build() walks the grid: each node's children in
// Morton order of their cubes, every child block written before its parent,
// and pack_children() merging and averaging as the builder's combine()
// does. What the builder asks the generator, the walk reads off the input:
// the deepest input node that holds the cube. So a tree comes out as the
// bytes build() writes at the new branching, since both hold the same
// voxels and the same merged leaves.
//
// A tree output is split as a parallel build is: the output nodes of one
// level are independent subtrees, converted by worker threads into their
// own buffers and spliced in walk order by replaying the levels above.
// A DAG output is one serial walk, hash-consed as it is written, and an
// output node whose cube is exactly an input node's of a DAG is converted
// once and reused (at 8 -> 64 and 8 -> 512 every output cube is an input
// cube), so a DAG input is never expanded.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <new>
#include <string>
#include <unordered_map>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "child_blocks.hpp"
#include "huge_pages.hpp"
#include "octaray/builder.hpp"
#include "octaray/limits.hpp"
#include "octaray/morton.hpp"

namespace octaray {
namespace {

// An input node and the log2 edge of its cube.
struct Ref {
  Node node;
  int log2 = 0;
};

// One walk over output cubes. As in the builder, three modes share the
// recursion: `full` converts everything below; `discover` stops at the
// split level and records the cubes there as tasks; `assemble` replays the
// walk and splices the finished tasks' buffers.
class Rebrancher {
 public:
  enum class Mode { full, discover, assemble };

  struct Task {
    Ref ref;
    glm::ivec3 origin{0};
    std::vector<std::uint32_t> words;
    PackedNode root;
    bool overflow = false;
  };

  Rebrancher(const Svo& in, const RebranchDesc& desc, MemoryGauge& gauge)
      : in_(in),
        in_bits_(in.bits()),
        bits_(bits_per_axis(desc.branching)),
        levels_(levels_for(in.depth(), desc.branching)),
        grid_(1 << in.depth()),
        dag_(desc.dag),
        format_{bits_, in.header().interior},
        cancel_(desc.cancel),
        gauge_(gauge),
        stacks_(static_cast<std::size_t>(levels_ + 1) << (3 * bits_)) {
    reuse_ = dag_ && in.shares_blocks();
  }
  // The word buffer outlives the walk (its share stays in the gauge until
  // the caller hands it on); the DAG table and memo do not.
  ~Rebrancher() { gauge_.update(share_, out_.capacity() * 4ull); }
  Rebrancher(const Rebrancher&) = delete;
  Rebrancher& operator=(const Rebrancher&) = delete;

  void set_split(Mode mode, int split_level, std::vector<Task>* tasks) {
    mode_ = mode, split_level_ = split_level, tasks_ = tasks, task_cursor_ = 0;
  }

  // The output root.
  PackedNode run() {
    Ref root = locate({in_.root(), in_.levels() * in_bits_}, glm::ivec3(0), levels_ * bits_);
    return convert(root, glm::ivec3(0), 0);
  }

  // The output node at `level` whose cube is at `origin`, from `r`, the
  // deepest input node holding that cube.
  PackedNode convert(Ref r, glm::ivec3 origin, int level) {
    const int log2 = (levels_ - level) * bits_;
    // A partial top level's root reaches past the grid, where it is empty
    // (as build() makes it): a leaf input root still gets children there.
    const bool past_grid = log2 > 0 && (1 << log2) > grid_;
    if ((r.node.is_leaf() && !past_grid) || overflow_) return {r.node.payload, OCTARAY_LEAF, 0};
    if (cancelled() || gauge_.over()) overflow_ = true;  // the walk stops as on an overflow
    if (mode_ != Mode::full && level == split_level_) return split_point(r, origin);
    const bool reuse = reuse_ && !r.node.is_leaf() && r.log2 == log2;
    // Shared input blocks are told by their offset (at branching 8 each
    // parent reaches one through its own child word).
    const std::uint32_t input_block = reuse ? child_block(in_.words(), r.node.child, in_bits_).offset : 0;
    if (reuse) {
      if (auto it = memo_.find(input_block); it != memo_.end()) {
        blocks_ += it->second.blocks;
        memo_shared_ += it->second.blocks;  // every block of the subtree, as a DAG build counts them
        return it->second.node;
      }
    }
    const std::uint64_t blocks_before = blocks_;
    PackedNode* kids = &stacks_[static_cast<std::size_t>(level) << (3 * bits_)];
    gather(r, origin, origin, log2, log2 - bits_, level, kids);
    if (mode_ == Mode::discover) return {};
    PackedNode node = pack_children(out_, kids, format_);
    if (!node.is_leaf()) ++blocks_;
    if (!node.is_leaf() && dag_) node.block = table_.share(out_, node, bits_);
    if (out_.size() > k_max_words) overflow_ = true;
    track();
    if (reuse) memo_.emplace(input_block, Converted{node, blocks_ - blocks_before});
    return node;
  }

  std::vector<std::uint32_t>& words() { return out_; }
  bool overflowed() const { return overflow_; }
  bool cancelled() const { return cancel_ != nullptr && cancel_->load(std::memory_order_relaxed); }
  // Reports the buffer, table and memo capacity to the gauge when it changed.
  void track() { gauge_.update(share_, out_.capacity() * 4ull + table_bytes()); }
  // Blocks a DAG output does not store again: those dropped as equal to a
  // stored one, and those of the reused subtrees.
  std::uint64_t shared() const { return table_.shared() + memo_shared_; }
  std::uint64_t table_bytes() const { return table_.bytes() + memo_.size() * 32ull; }

 private:
  // The deepest node below `r` (which holds the cube) whose cube holds the
  // cube at `origin` of edge 2^log2.
  Ref locate(Ref r, glm::ivec3 origin, int log2) const {
    const std::uint32_t sub_mask = (1u << in_bits_) - 1u;
    while (!r.node.is_leaf() && r.log2 - in_bits_ >= log2) {
      r.log2 -= in_bits_;
      glm::uvec3 sub = (glm::uvec3(origin) >> static_cast<unsigned>(r.log2)) & sub_mask;
      r.node = in_.child(r.node, sub.x | sub.y << in_bits_ | sub.z << 2 * in_bits_);
    }
    return r;
  }

  // The children of the output node at `node` (at `level`, children of
  // edge 2^child_log2) inside its sub-cube at `origin` of edge 2^log2, from
  // `r`, the deepest input node holding the sub-cube (inside the grid): the
  // sub-cube is split as an octree, in Morton order, as build() splits a
  // wide node, and an input leaf fills all of its part at once.
  void gather(Ref r, glm::ivec3 node, glm::ivec3 origin, int log2, int child_log2, int level, PackedNode* kids) {
    if (log2 == child_log2) {
      glm::ivec3 sub = (origin - node) >> child_log2;
      kids[sub.x | sub.y << bits_ | sub.z << 2 * bits_] = convert(r, origin, level + 1);
      return;
    }
    if (r.node.is_leaf()) {
      fill_children(kids, bits_, grid_, node, origin, log2, child_log2, {r.node.payload, OCTARAY_LEAF, 0});
      return;
    }
    for (std::uint32_t octant = 0; octant < 8; ++octant) {
      glm::ivec3 at = origin + (glm::ivec3(morton_decode(octant)) << (log2 - 1));
      if (at.x >= grid_ || at.y >= grid_ || at.z >= grid_) {
        fill_children(kids, bits_, grid_, node, at, log2 - 1, child_log2, PackedNode{});
        continue;
      }
      gather(locate(r, at, log2 - 1), node, at, log2 - 1, child_log2, level, kids);
    }
  }

  PackedNode split_point(Ref r, glm::ivec3 origin) {
    if (mode_ == Mode::discover) {
      tasks_->push_back({r, origin});
      return {};
    }
    Task& task = (*tasks_)[task_cursor_++];
    auto base = static_cast<std::uint32_t>(out_.size());
    if (task.overflow || out_.size() + task.words.size() > k_max_words) {
      overflow_ = true;
      return {};
    }
    relocate(task.words, task.root, base, bits_);
    out_.insert(out_.end(), task.words.begin(), task.words.end());
    gauge_.release(task.words.capacity() * 4ull);
    std::vector<std::uint32_t>().swap(task.words);  // keep the peak near twice the output
    PackedNode root = task.root;
    if (!root.is_leaf()) root.block += base;
    return root;
  }

  const Svo& in_;
  int in_bits_, bits_, levels_, grid_;
  bool dag_;
  BlockFormat format_;
  const std::atomic<bool>* cancel_;
  MemoryGauge& gauge_;
  std::uint64_t share_ = 0;  // bytes reported to gauge_
  std::vector<PackedNode> stacks_;  // (levels + 1) x W: one per output level
  std::vector<std::uint32_t> out_;
  Mode mode_ = Mode::full;
  int split_level_ = -1;
  std::vector<Task>* tasks_ = nullptr;
  std::size_t task_cursor_ = 0;
  BlockTable table_;                              // DAG output: the blocks written so far
  bool reuse_ = false;  // a DAG output of a DAG input: input blocks are converted once
  struct Converted {
    PackedNode node;
    std::uint64_t blocks = 0;  // blocks of its subtree, counted as a tree
  };
  std::unordered_map<std::uint32_t, Converted> memo_;  // input block -> its output node
  std::uint64_t blocks_ = 0;       // blocks walked (written or reused), counted as a tree
  std::uint64_t memo_shared_ = 0;  // blocks of reused subtrees
  bool overflow_ = false;
};

Result<Svo> rebranch_tree(const Svo& tree, const RebranchDesc& desc, BuildStats* stats) {
  if (auto b = branching_from_int(static_cast<long>(desc.branching)); !b) return b.error();
  if (desc.threads < 0 || desc.threads > k_max_build_threads) {
    return Error{"rebranch: threads must be 0.." + std::to_string(k_max_build_threads) + " (got " +
                 std::to_string(desc.threads) + ")"};
  }
  if (tree.depth() < 1) return Error{"rebranch: the tree has no grid (depth 0)"};
  // A tree from a DAG: the walk visits every node of the DAG's tree form,
  // so one too large for any tree is refused before the walk (a 1 KB DAG
  // can stand for 2^60 voxels, whose nodes may even merge again as written).
  if (!desc.dag && tree.shares_blocks()) {
    if (std::uint64_t nodes = expanded_node_count(tree); nodes > k_max_expanded_nodes) {
      return Error{"rebranch: expanding this DAG gives a tree of " + std::to_string(nodes) + " nodes, more than a tree holds (" +
                   std::to_string(k_max_expanded_nodes) + "); keep it a DAG (--dag)"};
    }
  }
  auto start = std::chrono::steady_clock::now();
  const int bits = bits_per_axis(desc.branching);
  const int levels = levels_for(tree.depth(), desc.branching);
  const int threads = desc.threads > 0 ? desc.threads : tbb::this_task_arena::max_concurrency();
  const int split = threads > 1 && !desc.dag ? split_level_for(bits, levels) : -1;

  MemoryGauge gauge(memory_limit(desc.max_bytes));
  Rebrancher top(tree, desc, gauge);
  PackedNode root;
  bool overflow = false;
  std::uint64_t peak_bytes = 0;
  if (split < 0) {
    root = top.run();
  } else {
    std::vector<Rebrancher::Task> tasks;
    top.set_split(Rebrancher::Mode::discover, split, &tasks);
    top.run();
    tbb::task_arena arena(threads);
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, tasks.size(), [&](std::size_t i) {
        Rebrancher::Task& task = tasks[i];
        {
          Rebrancher walker(tree, desc, gauge);
          task.root = walker.convert(task.ref, task.origin, split);
          task.overflow = walker.overflowed();
          task.words.swap(walker.words());  // the walker's share leaves with it; the buffer's comes back below
        }
        std::uint64_t share = 0;
        gauge.update(share, task.words.capacity() * 4ull);
      });
    });
    std::size_t total = 0;
    for (const auto& task : tasks) total += task.words.size(), peak_bytes += task.words.capacity() * 4ull;
    const std::size_t above = words_above_split(bits, split);  // room for the blocks above the split level
    overflow = total >= k_max_words;
    if (!overflow && !top.cancelled() && !gauge.over() && gauge.admits((total + above) * 4ull)) {
      top.words().reserve(total + above);
      advise_huge_pages(top.words().data(), top.words().capacity() * 4);
      peak_bytes += top.words().capacity() * 4ull;
      top.set_split(Rebrancher::Mode::assemble, split, &tasks);
      root = top.run();
    }
  }
  if (top.cancelled()) return Error{"rebranch cancelled"};
  if (gauge.over()) {
    return Error{"rebranch stopped: its memory passed its limit of " + mebibytes(gauge.limit()) +
                 (desc.max_bytes > 0 ? "" : " (three quarters of physical memory)") + (desc.dag ? "" : "; use DAG mode")};
  }
  std::vector<std::uint32_t>& words = top.words();
  if (overflow || top.overflowed() || words.size() >= k_max_words) {
    return Error{std::string("rebranch: tree too large: more than 2^32 node words") + (desc.dag ? "" : "; use DAG mode")};
  }
  peak_bytes = std::max<std::uint64_t>({peak_bytes, words.capacity() * 4ull + top.table_bytes(), gauge.peak()});
  if (words.capacity() > words.size() + words.size() / 8) {  // a serial walk's buffer grew by doubling
    peak_bytes = std::max<std::uint64_t>(peak_bytes, (words.capacity() + words.size()) * 4ull);
    words.shrink_to_fit();
  }

  SvoHeader header = tree.header();
  header.branching = desc.branching;
  header.levels = static_cast<std::uint32_t>(levels);
  finish_root(header, words, root);
  if (stats) *stats = {};
  Svo svo = make_tree(header, std::move(words), stats);
  if (stats) {
    stats->shared_blocks = top.shared();
    stats->wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    stats->peak_builder_bytes = peak_bytes;
  }
  return svo;
}

}  // namespace

Result<Svo> rebranch(const Svo& tree, const RebranchDesc& desc, BuildStats* stats) {
  try {
    return rebranch_tree(tree, desc, stats);
  } catch (const std::bad_alloc&) {
    return Error{desc.dag ? "rebranch: out of memory" : "rebranch: out of memory (use DAG mode)"};
  }
}

}  // namespace octaray
