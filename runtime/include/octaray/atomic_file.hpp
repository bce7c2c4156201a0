// octaray: files written whole or not at all, and read within stated bounds.
//
// The output policy every writer follows (trees, images, scene files, JSON):
// - a save writes a temporary file beside the target and renames it over the
//   target, so a crash or a full disk never leaves a user's file half-written;
// - it replaces only a regular file, never a device, pipe, socket or folder,
//   nor a read-only file (no write permission for its owner);
// - through a symlink it writes the file the link names (dangling or not):
//   the link stays a link;
// - a cancel (Ctrl-C) before the rename leaves nothing written;
// - temporaries that a killed process left beside the target are removed by
//   the next save to that name.
// Inputs are read only from regular files and up to a stated size.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "octaray/limits.hpp"
#include "octaray/result.hpp"

namespace octaray {

// Whether a save may write `path`: Error "PATH: is a directory", "is not a
// regular file (...)", "is read-only ...", "folder F does not exist", or a
// symlink chain that does not end. Writers check it before writing and again
// before the rename; call it up front to fail before long work.
Status check_output_path(const std::filesystem::path& path);

// The file a save to `path` replaces or creates: the end of a symlink chain
// (the link stays a link), else `path` itself.
std::filesystem::path save_target(const std::filesystem::path& path);

// A temporary name beside the save target that keeps `path`'s extension
// ("a/b.png" -> "a/b.tmp<pid>-<n>.png"), for writers that choose the format
// by extension. Removes such temporaries of processes that no longer run.
std::filesystem::path temporary_path_for(const std::filesystem::path& path);

// Renames `tmp` over the save target of `path` after flushing it to disk,
// with the replaced file's permissions. Refuses (and removes `tmp`) when
// check_output_path() fails now, or when `cancel` is set: Error
// "PATH: not saved: cancelled".
Status replace_with(const std::filesystem::path& tmp, const std::filesystem::path& path,
                    const std::atomic<bool>* cancel = nullptr);

// A file written in pieces to a temporary beside its target, then renamed
// over it by commit(); dropped (the temporary removed) by the destructor or
// by any failed step. `cancel` is checked between blocks and before the
// rename. Not copyable; one thread at a time.
class AtomicFileWriter {
 public:
  // Error: check_output_path() refuses `path`, or the temporary cannot be made.
  static Result<AtomicFileWriter> open(const std::filesystem::path& path, const std::atomic<bool>* cancel = nullptr);
  AtomicFileWriter(AtomicFileWriter&& other) noexcept;
  AtomicFileWriter& operator=(AtomicFileWriter&&) = delete;
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  ~AtomicFileWriter();

  // Appends `bytes` (written in blocks of at most 8 MiB).
  Status write(std::string_view bytes);
  // Closes the temporary and renames it over the target (replace_with()).
  Status commit();

 private:
  AtomicFileWriter(std::filesystem::path path, std::filesystem::path tmp, int fd, const std::atomic<bool>* cancel);
  Status fail(const std::string& why);

  std::filesystem::path path_, tmp_;
  int fd_ = -1;
  const std::atomic<bool>* cancel_ = nullptr;
};

// Writes `bytes` to `path` through an AtomicFileWriter.
Status write_file_atomic(const std::filesystem::path& path, std::string_view bytes,
                         const std::atomic<bool>* cancel = nullptr);

// Whether `path` names a regular file (after symlinks) that can be read
// whole: Error "PATH: cannot open (missing or unreadable)", or "PATH: is a
// directory" / "is not a regular file" (a device or pipe may never end).
Status check_regular_file(const std::filesystem::path& path);

// The whole of `path`, a regular file of at most `max_bytes` (opened without
// blocking, so a file swapped for a pipe after the check is refused too).
Result<std::string> read_file(const std::filesystem::path& path, std::uint64_t max_bytes = k_max_text_file_bytes);
// The same for binary files (meshes, their buffers and images).
Result<std::vector<std::uint8_t>> read_binary_file(const std::filesystem::path& path, std::uint64_t max_bytes);

}  // namespace octaray
