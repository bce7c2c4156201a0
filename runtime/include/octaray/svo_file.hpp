// octaray: .svo files: header, node words, checksum (little-endian).
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "octaray/result.hpp"
#include "octaray/svo.hpp"

namespace octaray {

// The file bytes of a tree.
std::vector<std::uint8_t> serialize_svo(const Svo& svo);
// Parses and validates file bytes: magic, version, sizes, checksum, every
// block and child offset (in range, before its parent), masks, depth, payloads.
// `what` names the source in error messages.
Result<Svo> deserialize_svo(std::span<const std::uint8_t> bytes, const std::string& what = "buffer");

// Writes a tree to `path` through a temporary file and a rename, so an
// existing file is never left half-written, and only as atomic_file.hpp's
// output policy allows. Errors: a tree validate_svo() refuses (load_svo
// would), a path the policy refuses or cannot write, `cancel` set before the
// rename (nothing is written).
Status save_svo(const Svo& svo, const std::filesystem::path& path, const std::atomic<bool>* cancel = nullptr);
// Reads and validates a tree; the Error names the file and the fault. A
// file of format version 1 is converted on load (the same voxels and
// payloads; saving it writes the current version).
Result<Svo> load_svo(const std::filesystem::path& path);
// The format version an .svo file's header names (its magic checked only).
Result<std::uint32_t> svo_file_version(const std::filesystem::path& path);

// Checks a header and node words as the loader does (for buffers from
// anywhere: a network, an edit). Success means any traversal stays in range.
Status validate_svo(const SvoHeader& header, std::span<const std::uint32_t> words);

}  // namespace octaray
