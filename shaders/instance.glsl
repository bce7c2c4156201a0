// octaray: one entry of a world's draw list (shaders/world.glsl), shared
// by C++ and GLSL; the renderers fill it from a World each frame.
#ifndef OCTARAY_INSTANCE_GLSL
#define OCTARAY_INSTANCE_GLSL

// std430 on the GPU; vec4-sized members only, so C++ has the same offsets.
struct InstanceParams {
  FrameParams f;          // camera and sun in this instance's grid space
  mat4 world_from_grid;
  mat4 grid_from_world;
  ivec4 rect;             // pixels [x, z) x [y, w) its box may cover (y = 0 the top row)
  vec4 bound;             // x: a lower bound of the view depth over its box
  uvec4 nodes;            // x: first word in the node buffer, y: words, z: instance handle index
  vec4 box_lo;            // xyz: the volume's occupied cells [box_lo, box_hi), grid space
  vec4 box_hi;
};

// What a pixel tests before it touches an instance's frame and tree: the
// screen rectangle, and the world-space box of the occupied cells (a
// little larger) with the view-depth bound in lo.w.
struct InstanceCull {
  ivec4 rect;
  vec4 lo;
  vec4 hi;
};

#endif  // OCTARAY_INSTANCE_GLSL
