#include "octaray/payload.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "cpu_shader.hpp"

namespace octaray {
namespace {

std::uint32_t quantize(float v, std::uint32_t max) {
  float c = std::clamp(std::isfinite(v) ? v : 0.0f, 0.0f, 1.0f);
  return static_cast<std::uint32_t>(c * static_cast<float>(max) + 0.5f);
}

std::uint32_t pack_color(glm::vec3 c) {
  return quantize(c.x, 31) << 11 | quantize(c.y, 63) << 5 | quantize(c.z, 31);
}

// A solid payload must not be 0; the darkest blue step stands in for black
// with "no normal".
Payload ensure_solid(Payload p) { return p == k_empty ? (1u << OCTARAY_COLOR_SHIFT) : p; }

}  // namespace

std::uint32_t encode_normal(glm::vec3 n) {
  float len = std::abs(n.x) + std::abs(n.y) + std::abs(n.z);
  if (!(len > 0.0f) || !std::isfinite(len)) n = {0.0f, 0.0f, 1.0f}, len = 1.0f;
  float u = n.x / len, v = n.y / len;
  if (n.z < 0.0f) {  // fold the lower hemisphere over the diagonals
    float fu = (1.0f - std::abs(v)) * (u >= 0.0f ? 1.0f : -1.0f);
    float fv = (1.0f - std::abs(u)) * (v >= 0.0f ? 1.0f : -1.0f);
    u = fu, v = fv;
  }
  std::uint32_t code = quantize(u * 0.5f + 0.5f, 255) << 8 | quantize(v * 0.5f + 0.5f, 255);
  // Code 0 means "no normal"; (0,0) is a corner of the octahedron, which is
  // the same direction (0,0,-1) as the (255,255) corner.
  return code == 0 ? 0xFFFFu : code;
}

glm::vec3 decode_normal(std::uint32_t code) { return shader::octahedral_normal(code); }

Payload make_payload(glm::vec3 color, glm::vec3 normal, bool has_normal) {
  Payload p = pack_color(color) << OCTARAY_COLOR_SHIFT;
  if (has_normal) p |= encode_normal(normal);
  return ensure_solid(p);
}

Payload make_interior_payload(glm::vec3 color) { return make_payload(color, {}, false); }

glm::vec3 payload_color(Payload p) { return shader::payload_rgb(p); }

glm::vec3 payload_normal(Payload p) { return decode_normal(p & OCTARAY_NORMAL_MASK); }

Payload payload_without_normal(Payload p) { return ensure_solid(p & ~OCTARAY_NORMAL_MASK); }

Payload average_payloads(const Payload* payloads, int count) {
  if (count <= 0) return 0;  // nothing to average: empty space
  std::uint32_t r = 0, g = 0, b = 0;
  glm::vec3 normal_sum(0.0f);
  bool any_normal = false;
  for (int i = 0; i < count; ++i) {
    std::uint32_t c = payloads[i] >> OCTARAY_COLOR_SHIFT;
    r += c >> 11, g += (c >> 5) & 63u, b += c & 31u;
    if (payload_has_normal(payloads[i])) {
      normal_sum += payload_normal(payloads[i]);
      any_normal = true;
    }
  }
  auto n = static_cast<std::uint32_t>(count);
  std::uint32_t color = (r + n / 2) / n << 11 | (g + n / 2) / n << 5 | (b + n / 2) / n;
  Payload p = color << OCTARAY_COLOR_SHIFT;
  // Opposite normals can cancel; the averaged node then shades without one.
  if (any_normal && glm::dot(normal_sum, normal_sum) > 1e-12f) p |= encode_normal(normal_sum);
  return ensure_solid(p);
}

}  // namespace octaray
