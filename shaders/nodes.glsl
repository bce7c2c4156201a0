// octaray GPU node buffer as the shared sources read it (GLSL only):
// out-of-range reads give 0, as on the CPU, so a corrupt buffer can only end
// rays early.
#ifndef OCTARAY_NODES_GLSL
#define OCTARAY_NODES_GLSL

layout(std430, binding = OCTARAY_BINDING_NODES) readonly buffer Nodes { uint nodes[]; };
// One tree's words in the buffer: x: first word, y: word count (a world
// pool holds many trees; a single volume is the whole buffer).
#define NodeBuf uvec2
uint svo_word(NodeBuf buf, uint i) {
  uint at = buf.x + i;
  return i < buf.y && at < uint(nodes.length()) ? nodes[at] : 0u;
}
NodeBuf all_nodes() { return uvec2(0u, uint(nodes.length())); }
// No multiply-add fusion where rounding decides which cell a ray is in.
#define OCTARAY_PRECISE precise
// Function prefix of the shared sources (C++: inline).
#define OCTARAY_FN

#endif  // OCTARAY_NODES_GLSL
