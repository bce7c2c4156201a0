#version 450 core
// octaray present pass: one triangle covering the viewport, no vertex
// buffers (drawn with an empty vertex array, vertices 0..2).
out vec2 v_uv;

void main() {
  vec2 p = vec2(float((gl_VertexID & 1) << 2), float((gl_VertexID & 2) << 1)) - 1.0;
  v_uv = p * 0.5 + 0.5;
  gl_Position = vec4(p, 0.0, 1.0);
}
