// The per-pixel record raycast.comp writes (struct HitRecord, std430), as C++.
// The GL test compares these offsets with the driver's.
#pragma once

#include <cstdint>

namespace octaray::gl {

struct HitRecord {
  std::int32_t cell[3];     // finest voxel where the ray entered the hit node
  std::int32_t level;       // the hit node's tree level, -1 on a miss
  float t;                  // TraceHit.t (view depth)
  std::uint32_t payload;
  std::int32_t iterations;  // loop steps of the primary ray
  std::int32_t face;        // entry face axis + 1 (0: the ray started inside) + 4 x instance handle index (worlds)
};
static_assert(sizeof(HitRecord) == 32, "std430 array stride of HitRecord is 32 bytes");

}  // namespace octaray::gl
