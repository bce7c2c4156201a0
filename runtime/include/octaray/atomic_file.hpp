// octaray: files written whole or not at all. Everything octaray saves goes
// to a temporary name beside the target and is renamed over it, so a crash
// or a full disk never leaves a user's file half-written. Small files are
// read whole, with one error wording for a missing or unreadable file.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "octaray/result.hpp"

namespace octaray {

// A temporary name beside `path` (beside its target, for a symlink) that
// keeps its extension ("a/b.png" -> "a/b.tmp<pid>.png"), for writers that
// choose the format by extension.
std::filesystem::path temporary_path_for(const std::filesystem::path& path);
// Renames `tmp` over `path` (over the file a symlink names: the link stays)
// after flushing it to disk, with the replaced file's permissions; on
// failure removes `tmp` and names `path`.
Status replace_with(const std::filesystem::path& tmp, const std::filesystem::path& path);
// Writes `bytes` to `path` through a temporary file and a rename.
Status write_file_atomic(const std::filesystem::path& path, std::string_view bytes);
// Whether `path` names a regular file (after symlinks) that can be read
// whole: Error "PATH: cannot open (missing or unreadable)", or "PATH: is a
// directory" / "is not a regular file" (a device or pipe may never end).
Status check_regular_file(const std::filesystem::path& path);
// The whole of `path` (scene files, camera paths), with the errors of
// check_regular_file.
Result<std::string> read_file(const std::filesystem::path& path);

}  // namespace octaray
