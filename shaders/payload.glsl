// octaray payload decoding (layout.h), shared by C++ and GLSL like traverse.glsl.
#ifndef OCTARAY_PAYLOAD_GLSL
#define OCTARAY_PAYLOAD_GLSL

// RGB565 colour of a payload, 0..1 per channel (linear).
OCTARAY_FN vec3 payload_rgb(uint p) {
  uint c = p >> OCTARAY_COLOR_SHIFT;
  return vec3(float(c >> 11u) / 31.0f, float((c >> 5u) & 63u) / 63.0f, float(c & 31u) / 31.0f);
}

// The direction of an octahedral code, not yet of unit length; (0,0,0) for
// code 0 (no normal). Correctly rounded multiplies and adds only, unfused,
// so the CPU and the GPU get the same bits (shade_faces_sun decides on them).
OCTARAY_FN vec3 octahedral_direction(uint code) {
  if ((code & OCTARAY_NORMAL_MASK) == 0u) return vec3(0.0f);
  OCTARAY_PRECISE float u = float((code >> 8u) & 255u) * (2.0f / 255.0f) - 1.0f;
  OCTARAY_PRECISE float v = float(code & 255u) * (2.0f / 255.0f) - 1.0f;
  OCTARAY_PRECISE float z = 1.0f - abs(u) - abs(v);
  vec3 n = vec3(u, v, z);
  if (z < 0.0f) {
    n.x = (1.0f - abs(v)) * (u >= 0.0f ? 1.0f : -1.0f);
    n.y = (1.0f - abs(u)) * (v >= 0.0f ? 1.0f : -1.0f);
  }
  return n;
}

// Unit normal of an octahedral code; (0,0,0) for code 0 (no normal).
OCTARAY_FN vec3 octahedral_normal(uint code) {
  vec3 n = octahedral_direction(code);
  return n.x != 0.0f || n.y != 0.0f || n.z != 0.0f ? normalize(n) : n;
}

#endif  // OCTARAY_PAYLOAD_GLSL
