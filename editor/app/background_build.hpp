// octaray-editor: builds trees on a worker thread while the UI keeps
// drawing the previous one. The newest request wins: start() cancels the
// build in progress (through BuildDesc::cancel) and queues itself, so
// dragging a slider never piles up builds. A new branching or DAG mode for
// the same scene rebranches the last tree instead of sampling it again.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "octaray/builder.hpp"
#include "octaray/gltf.hpp"
#include "octaray/procgen/scenes.hpp"
#include "octaray/svo.hpp"

namespace octaray::editor {

// What to build: a built-in scene with parameters, a glTF mesh, or a
// prebuilt .svo file.
struct BuildJob {
  std::string generator;           // built-in scene name (ignored when svo_file or mesh_file is set)
  procgen::Params params;          // missing names take their defaults
  std::filesystem::path svo_file;  // load this tree instead of building
  std::filesystem::path mesh_file; // voxelise this .gltf/.glb instead of a built-in scene
  bool solid_fill = false;         // mesh: fill it if closed
  int depth = 8;
  Branching branching = Branching::b8;
  bool dag = false;
  int threads = 0;                 // builder threads; 0 = all cores
};

// The end of one job.
struct BuildOutcome {
  std::uint64_t id = 0;       // what start() returned
  std::shared_ptr<const Svo> svo;  // the tree, or null with `error` set
  std::string error;          // why there is no tree ("cancelled" after cancel())
  bool cancelled = false;     // stopped by cancel()
  BuildStats stats;           // of a built tree (zero for a loaded .svo but wall_ms)
  bool rebranched = false;    // the last tree of the same voxels, rebranched (no sampling)
  std::string label;          // "sphere 128^3 b8", or the .svo path
  std::optional<MeshStats> mesh;  // what the mesh loader found (mesh jobs)
};

// One worker thread. Every method is thread-safe; the destructor cancels
// and joins.
class BackgroundBuild {
 public:
  BackgroundBuild();
  ~BackgroundBuild();
  BackgroundBuild(const BackgroundBuild&) = delete;
  BackgroundBuild& operator=(const BackgroundBuild&) = delete;

  // Queues `job`, replacing a queued one and cancelling the running one
  // (whose outcome is then dropped). Returns the job's id (1, 2, ...).
  std::uint64_t start(BuildJob job);
  // Cancels the running job (its outcome reports cancelled) and drops a queued one.
  void cancel();
  // True while a job runs or waits.
  bool busy() const;
  // Fraction (0..1) of the running job.
  double progress() const;
  // The outcome of the newest finished job that was not superseded, once.
  std::optional<BuildOutcome> take();
  // Waits until no job runs or waits; false on timeout.
  bool wait_idle(double timeout_s);

 private:
  void run(std::stop_token stop);
  BuildOutcome execute(const BuildJob& job, std::uint64_t id);

  mutable std::mutex mutex_;
  std::condition_variable_any wake_;   // a job was queued, or stop
  std::condition_variable idle_;       // the worker went idle
  std::optional<BuildJob> queued_;
  std::uint64_t queued_id_ = 0;
  std::uint64_t next_id_ = 0;
  std::uint64_t running_id_ = 0;       // 0 when idle
  bool user_cancelled_ = false;
  std::optional<BuildOutcome> finished_;
  // The last mesh loaded (worker thread only): a rebuild at another depth or
  // branching reuses it instead of parsing and binning the file again.
  struct LoadedMesh {
    std::filesystem::path path;
    bool solid_fill = false;
    std::filesystem::file_time_type written{};
    std::shared_ptr<const MeshGenerator> generator;
  };
  LoadedMesh mesh_cache_;
  // The last tree built or rebranched (worker thread only), and its job: a
  // job that differs from it only in branching or DAG mode rebranches it.
  struct LastTree {
    BuildJob job;
    std::filesystem::file_time_type mesh_written{};
    std::shared_ptr<const Svo> svo;
    std::optional<MeshStats> mesh;
  };
  LastTree last_;
  std::atomic<bool> cancel_{false};
  std::atomic<double> progress_{0.0};
  std::jthread worker_;                // last: starts after the members above exist
};

// "sphere 128^3 b8" (plus " dag").
std::string build_label(const BuildJob& job);

}  // namespace octaray::editor
