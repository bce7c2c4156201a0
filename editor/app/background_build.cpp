#include "background_build.hpp"

#include <chrono>
#include <exception>

#include "octaray/builder.hpp"
#include "octaray/svo_file.hpp"

namespace octaray::editor {

std::string build_label(const BuildJob& job) {
  if (!job.svo_file.empty()) return job.svo_file.filename().string();
  std::string name = job.mesh_file.empty() ? job.generator : job.mesh_file.filename().string();
  std::string label = name + " " + std::to_string(1 << job.depth) + "^3 b" +
                      std::to_string(static_cast<int>(job.branching));
  return job.dag ? label + " dag" : label;
}

namespace {

// A job that makes the voxels of `last` (the same scene or mesh and depth)
// at another branching or DAG mode. The same job again is a rebuild.
bool rebranches(const BuildJob& last, const BuildJob& job) {
  return last.svo_file.empty() && job.svo_file.empty() && last.generator == job.generator && last.params == job.params &&
         last.mesh_file == job.mesh_file && last.solid_fill == job.solid_fill && last.depth == job.depth &&
         (last.branching != job.branching || last.dag != job.dag);
}

}  // namespace

BackgroundBuild::BackgroundBuild() : worker_([this](std::stop_token stop) { run(stop); }) {}

BackgroundBuild::~BackgroundBuild() {
  {
    std::lock_guard lock(mutex_);
    queued_.reset();
  }
  cancel_ = true;
  worker_.request_stop();
  worker_.join();
}

std::uint64_t BackgroundBuild::start(BuildJob job) {
  std::lock_guard lock(mutex_);
  queued_ = std::move(job);
  queued_id_ = ++next_id_;
  // Superseded: the running job stops soon and its outcome is dropped.
  if (running_id_ != 0) cancel_ = true;
  wake_.notify_one();
  return queued_id_;
}

void BackgroundBuild::cancel() {
  std::lock_guard lock(mutex_);
  queued_.reset();
  if (running_id_ != 0) {
    user_cancelled_ = true;
    cancel_ = true;
  }
}

bool BackgroundBuild::busy() const {
  std::lock_guard lock(mutex_);
  return running_id_ != 0 || queued_.has_value();
}

double BackgroundBuild::progress() const { return progress_.load(); }

std::optional<BuildOutcome> BackgroundBuild::take() {
  std::lock_guard lock(mutex_);
  std::optional<BuildOutcome> out = std::move(finished_);
  finished_.reset();
  return out;
}

bool BackgroundBuild::wait_idle(double timeout_s) {
  std::unique_lock lock(mutex_);
  return idle_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                        [&] { return running_id_ == 0 && !queued_.has_value(); });
}

void BackgroundBuild::run(std::stop_token stop) {
  std::unique_lock lock(mutex_);
  while (true) {
    if (!wake_.wait(lock, stop, [&] { return queued_.has_value(); })) return;
    BuildJob job = std::move(*queued_);
    queued_.reset();
    std::uint64_t id = queued_id_;
    running_id_ = id;
    user_cancelled_ = false;
    cancel_ = false;
    progress_ = 0.0;
    lock.unlock();
    BuildOutcome outcome;
    try {
      outcome = execute(job, id);
    } catch (const std::exception& e) {  // out of memory loading a file: an error, not the editor's end
      outcome.id = id;
      outcome.label = build_label(job);
      outcome.error = e.what();
    }
    lock.lock();
    bool superseded = queued_.has_value() || (cancel_ && !user_cancelled_);
    if (!superseded) {
      // Cancel wins even over a load that finished (an .svo or mesh load cannot stop midway).
      outcome.cancelled = user_cancelled_;
      if (outcome.cancelled) outcome.svo.reset(), outcome.error = "cancelled";
      finished_ = std::move(outcome);
    }
    running_id_ = 0;
    if (!queued_) idle_.notify_all();
  }
}

BuildOutcome BackgroundBuild::execute(const BuildJob& job, std::uint64_t id) {
  BuildOutcome out;
  out.id = id;
  out.label = build_label(job);
  auto t0 = std::chrono::steady_clock::now();
  if (!job.svo_file.empty()) {
    last_ = {};  // not kept alive beside the loaded tree
    auto svo = load_svo(job.svo_file);
    if (svo) out.svo = std::make_shared<const Svo>(std::move(*svo));
    else out.error = svo.error().message;
    out.stats.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (out.svo) out.stats.nodes = out.svo->node_count(), out.stats.bytes = out.svo->byte_size();
    progress_ = 1.0;
    return out;
  }
  std::error_code ec;
  auto written = job.mesh_file.empty() ? std::filesystem::file_time_type{}
                                       : std::filesystem::last_write_time(job.mesh_file, ec);
  if (last_.svo && rebranches(last_.job, job) && !ec && last_.mesh_written == written) {
    BuildStats stats;
    auto svo = rebranch(*last_.svo, {.branching = job.branching, .dag = job.dag, .threads = job.threads, .cancel = &cancel_}, &stats);
    if (!svo) {
      out.error = svo.error().message;
      return out;
    }
    out.svo = std::make_shared<const Svo>(std::move(*svo));
    out.stats = stats;
    out.rebranched = true;
    out.mesh = last_.mesh;
    last_ = {job, written, out.svo, out.mesh};
    progress_ = 1.0;
    return out;
  }
  last_ = {};  // not kept alive beside the tree being built
  std::shared_ptr<const Generator> generator;
  if (!job.mesh_file.empty()) {
    if (!mesh_cache_.generator || mesh_cache_.path != job.mesh_file || mesh_cache_.solid_fill != job.solid_fill ||
        ec || mesh_cache_.written != written) {
      mesh_cache_ = {};
      auto mesh = load_gltf_generator({.path = job.mesh_file, .solid_fill = job.solid_fill});
      if (!mesh) {
        out.error = mesh.error().message;
        return out;
      }
      mesh_cache_ = {job.mesh_file, job.solid_fill, written, std::move(*mesh)};
    }
    out.mesh = mesh_cache_.generator->stats();
    generator = mesh_cache_.generator;
  } else {
    auto made = procgen::make_scene(job.generator, job.params);
    if (!made) {
      out.error = made.error().message;
      return out;
    }
    generator = std::move(*made);
  }
  BuildDesc desc{.depth = job.depth, .branching = job.branching, .dag = job.dag, .threads = job.threads,
                 .on_progress = [this](double f) { progress_ = f; }, .cancel = &cancel_};
  auto svo = build(*generator, desc, &out.stats);
  if (!svo) {
    out.error = svo.error().message;
    return out;
  }
  out.svo = std::make_shared<const Svo>(std::move(*svo));
  last_ = {job, written, out.svo, out.mesh};
  return out;
}

}  // namespace octaray::editor
