// octaray internal: large buffers (a tree's node words) backed by huge pages.
#pragma once

#include <cstddef>
#include <cstdint>
#include <sys/mman.h>

namespace octaray {

// Asks the kernel to back the untouched memory of a large buffer with huge
// pages where it can (transparent huge pages in madvise mode): a 578 MB tree
// otherwise takes 141k page faults of 4 KiB as it is filled. Best effort;
// call it right after reserving, before the buffer is written.
inline void advise_huge_pages(void* data, std::size_t bytes) {
  constexpr std::uintptr_t k_page = 4096;
  auto lo = (reinterpret_cast<std::uintptr_t>(data) + k_page - 1) & ~(k_page - 1);
  auto hi = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(k_page - 1);
  if (hi > lo + (std::uintptr_t{2} << 20)) (void)::madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
}

}  // namespace octaray
