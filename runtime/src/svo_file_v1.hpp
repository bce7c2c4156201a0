// octaray (private): reading .svo files of format version 1, converted to
// the current format on load (svo_file.cpp hands them here).
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "octaray/result.hpp"
#include "octaray/svo.hpp"

namespace octaray {

// FNV-1a 64 of `n` bytes; `h` carries the sum of the bytes before `data`
// (a file read in pieces). The checksum of version 1 files.
inline std::uint64_t fnv1a(const std::uint8_t* data, std::size_t n, std::uint64_t h = 0xcbf29ce484222325ull) {
  for (std::size_t i = 0; i < n; ++i) h = (h ^ data[i]) * 0x100000001b3ull;
  return h;
}

// The tree of a version 1 file (`bytes` whole, magic and version read
// already): checked as version 1 was (sizes, checksum, every block, mask and
// child offset), then written in the current format, the same voxels and
// payloads; its interior payload the most common payload of its hidden
// leaves. The caller validates the result. `what` names the file in errors.
Result<Svo> read_version1(std::span<const std::uint8_t> bytes, const std::string& what);

}  // namespace octaray
