// octaray: the Morton streaming builder: a Generator in, an Svo out.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

#include "octaray/generator.hpp"
#include "octaray/result.hpp"
#include "octaray/svo.hpp"

namespace octaray {

// The most worker threads a build takes.
inline constexpr int k_max_build_threads = 1024;

// How to build. Defaults: 256^3 voxels, branching 8, all cores.
struct BuildDesc {
  int depth = 8;                         // 2^depth voxels per axis, 1..OCTARAY_MAX_DEPTH
  Branching branching = Branching::b8;   // children per node
  bool dag = false;                      // share identical child blocks
  int threads = 0;                       // worker threads, 0..k_max_build_threads; 0 = all cores, 1 = serial
  // Called with the fraction (0..1) of the Morton range done; from any
  // worker thread, never two at once. May be empty.
  std::function<void(double fraction)> on_progress{};
  // When set and it becomes true, build() stops soon and returns an Error.
  const std::atomic<bool>* cancel = nullptr;
  // The builder's own memory (output, DAG table, worker buffers; what
  // BuildStats::peak_builder_bytes counts): build() stops soon after it
  // passes this and returns an Error naming the limit, rather than running
  // the machine out of memory (a depth-20 surface). 0 = three quarters of
  // physical memory; UINT64_MAX = no limit.
  std::uint64_t max_bytes = 0;
};

// What a build did and made.
struct BuildStats {
  std::uint64_t nodes = 0;                  // nodes in the tree, root included
  std::uint64_t bytes = 0;                  // node buffer bytes
  std::vector<std::uint64_t> leaves_per_level{};  // solid leaves, level 0 = root
  std::vector<std::uint64_t> nodes_per_level{};
  std::uint64_t sample_calls = 0;           // Generator::sample() calls
  std::uint64_t classify_calls = 0;         // Generator::classify() calls
  std::uint64_t shared_blocks = 0;          // child blocks removed by DAG sharing
  double wall_ms = 0.0;                     // build wall time
  std::uint64_t peak_builder_bytes = 0;     // the builder's own peak heap (output included)
  std::uint64_t peak_rss_bytes = 0;         // the process's peak resident set after the build
};

// Builds a tree of `generator` as `desc` says. The generator must outlive
// the call. The output is the same byte for byte for every thread count.
// Errors: bad depth, threads or branching, cancellation, the memory limit
// (max_bytes), a tree too large for 32-bit offsets, and an exception thrown
// by the generator or on_progress (the build stops; nothing escapes).
Result<Svo> build(const Generator& generator, const BuildDesc& desc, BuildStats* stats = nullptr);

// How rebranch() reshapes a tree.
struct RebranchDesc {
  Branching branching = Branching::b64;  // children per node of the new tree
  bool dag = false;                      // share identical child blocks
  int threads = 0;                       // 0..k_max_build_threads; 0 = all cores (a DAG output is serial)
  // When set and it becomes true, rebranch() stops soon and returns an Error.
  const std::atomic<bool>* cancel = nullptr;
  // Its own memory (output, worker buffers, DAG table): rebranch() stops
  // soon after it passes this and returns an Error naming the limit. 0 =
  // three quarters of physical memory; UINT64_MAX = no limit.
  std::uint64_t max_bytes = 0;
};

// The same voxels at another branching, as a DAG, or a DAG expanded back
// into a tree, without the generator: cheaper than a build wherever
// sampling is costly (a fractal, noise, a mesh). A tree output is byte for
// byte what build() writes at that branching from the generator that made
// `tree` (tested), so it renders the same images with the same counts; a
// DAG output holds the same distinct blocks as a DAG build, in walk order,
// and a DAG input's shared blocks are converted once for it.
// Errors: a bad branching or thread count, cancellation, the memory limit
// (max_bytes), a tree too large for 32-bit offsets (a DAG expanded, say),
// out of memory.
Result<Svo> rebranch(const Svo& tree, const RebranchDesc& desc, BuildStats* stats = nullptr);

}  // namespace octaray
