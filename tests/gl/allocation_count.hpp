// Counts operator new calls on the calling thread while a scope is open: the
// GL tier's check that a frame of the renderer allocates nothing.
#pragma once

#include <cstdint>

namespace octaray::test {

// Allocations made by this thread since the process started.
std::uint64_t thread_allocations();

}  // namespace octaray::test
