// A World as one frame draws it: per visible instance the frame set up in
// its volume's grid (InstanceParams), sorted front to back by a lower bound
// of its view depth, with the screen rectangle its box may cover. Shared by
// the CPU reference and the GPU renderer; the vectors keep their capacity,
// so a warm WorldDraw rebuilds without allocating.
#pragma once

#include <vector>

#include "frame_params.hpp"
#include "octaray/world.hpp"

namespace octaray {

struct WorldDraw {
  struct Entry {
    FrameSetup setup;                        // the frame in the volume's grid (for PixelHit)
    const World::VolumeSlot* volume = nullptr;
    std::uint32_t volume_index = 0;          // its VolumeHandle index
  };
  FrameSetup world;                            // the frame in world space (sky, misses)
  std::vector<shader::InstanceParams> params;  // the draw list, front to back
  std::vector<Entry> entries;                  // params[i]'s frame and volume
  std::vector<std::uint32_t> tiles;            // the tile lists world.glsl reads (offsets, then entries)
  std::vector<shader::InstanceCull> culls;     // params[i]'s screen and world bounds
  // Scratch for the sort.
  std::vector<shader::InstanceParams> unsorted_params;
  std::vector<Entry> unsorted_entries;
  std::vector<shader::InstanceCull> unsorted_culls;
  std::vector<std::uint32_t> order, cursor;
};

// Bins the draw list into the tile lists (again after a NodePool dropped
// entries, and with them their cull records). Errors: more than 2^31
// entries (the lists are then empty).
Status bin_world_draw(WorldDraw& draw, int width, int height);

// Errors name the bad size, camera field or setting.
Status make_world_draw(const World& world, const Camera& camera, const RenderSettings& settings, int width,
                       int height, WorldDraw& out);

}  // namespace octaray
