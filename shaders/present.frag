#version 450 core
// octaray present pass: the linear colour texture, sRGB-encoded here (the
// renderer turns GL_FRAMEBUFFER_SRGB off while it draws, so it is encoded once).
// OCTARAY_PRESENT_UNIT is inserted by the renderer after #version.
layout(binding = OCTARAY_PRESENT_UNIT) uniform sampler2D color_texture;
in vec2 v_uv;
layout(location = 0) out vec4 out_color;

vec3 srgb_encode(vec3 c) {
  c = clamp(c, vec3(0.0), vec3(1.0));
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, greaterThan(c, vec3(0.0031308)));
}

void main() { out_color = vec4(srgb_encode(texture(color_texture, v_uv).rgb), 1.0); }
