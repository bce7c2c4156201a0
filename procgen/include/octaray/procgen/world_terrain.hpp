// octaray::procgen: an unbounded terrain for chunk streaming
// (octaray/streaming.hpp): an fBm heightfield of value noise over finest
// voxel coordinates, with exact classify() bounds, so empty air and buried
// rock are skipped a whole region at a time.
#pragma once

#include <cstdint>
#include <memory>

#include "octaray/result.hpp"
#include "octaray/streaming.hpp"

namespace octaray::procgen {

struct WorldTerrainDesc {
  std::uint32_t seed = 1;
  int octaves = 6;            // 1..12
  double feature = 512.0;     // voxels across the first octave's features
  double height = 96.0;       // relief in voxels: the ground spans base +- height
  double base = 0.0;          // mean ground height in voxels
};

// Errors: a parameter out of range.
Result<std::unique_ptr<WorldField>> make_world_terrain(const WorldTerrainDesc& desc = {});

}  // namespace octaray::procgen
