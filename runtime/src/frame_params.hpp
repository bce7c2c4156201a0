// Turns a camera, settings and a volume placement into the FrameParams the
// shared traversal reads (grid space), for the CPU and GPU renderers alike.
#pragma once

#include "cpu_shader.hpp"
#include "octaray/render.hpp"

namespace octaray {

struct FrameSetup {
  shader::FrameParams params;
  glm::mat4 grid_from_world{1.0f};
  float tan_half_y = 0.0f, tan_half_x = 0.0f;
};

// Errors name the bad camera field or setting.
Result<FrameSetup> make_frame_setup(const SvoHeader& svo, const Camera& camera, const RenderSettings& settings,
                                    int width, int height, const VolumeTransform& transform);

// The public per-pixel record of a traversal result.
PixelHit make_pixel_hit(const FrameSetup& setup, const shader::TraceHit& hit, const shader::TraceRay& ray,
                        int x, int y);

}  // namespace octaray
