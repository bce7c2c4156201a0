// The reprojection uniform block and history record (shaders/reproject.glsl),
// as C++. The GL test compares these offsets with the driver's.
#pragma once

#include <cstdint>
#include <glm/vec4.hpp>

namespace octaray::gl {

struct ReprojectParams {
  glm::vec4 view_t;       // rows of the inverse of [forward right up] (grid space)
  glm::vec4 view_a;
  glm::vec4 view_b;
  glm::vec4 origin;       // xyz: camera, grid space; w: previous / current pixel angle
  glm::vec4 prev_origin;  // xyz: previous camera; w: depth tolerance
  glm::vec4 prev_depth;   // xyz: previous depth axis; w: 1 = confirm reused surfaces by a short ray
  glm::ivec4 image;       // xy: this frame's size; zw: the previous frame's
  glm::ivec4 flags;       // x: history valid; y: the view changed; z: write history; w: refresh period
  glm::ivec4 refresh;     // x: the phase whose tiles are cast again this frame; y: 1 = the previous frame's
                          // camera origin, near and far planes; zw: unused
};
static_assert(sizeof(ReprojectParams) == 144, "std140 size of ReprojectParams");

struct HistoryRecord {
  std::uint32_t position[4];
  std::uint32_t color[4];
  std::int32_t cell[4];
};
static_assert(sizeof(HistoryRecord) == 48, "std430 array stride of HistoryRecord is 48 bytes");

}  // namespace octaray::gl
