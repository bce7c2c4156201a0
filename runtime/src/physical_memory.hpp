// octaray internal: the machine's physical memory, for the limits the
// builder and CPU frames check before they allocate.
#pragma once

#include <cstdint>
#include <unistd.h>

namespace octaray {

// Bytes of physical memory; 0 where the system does not say.
inline std::uint64_t physical_memory_bytes() {
  long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page) : 0;
}

}  // namespace octaray
