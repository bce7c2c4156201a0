// octaray GPU node buffer as the shared sources read it (GLSL only):
// out-of-range reads give 0, as on the CPU, so a corrupt buffer can only end
// rays early.
#ifndef OCTARAY_NODES_GLSL
#define OCTARAY_NODES_GLSL

layout(std430, binding = OCTARAY_BINDING_NODES) readonly buffer Nodes { uint nodes[]; };
#define NodeBuf int
uint svo_word(NodeBuf buf, uint i) { return i < uint(nodes.length()) ? nodes[i] : 0u; }
// No multiply-add fusion where rounding decides which cell a ray is in.
#define OCTARAY_PRECISE precise
// Function prefix of the shared sources (C++: inline).
#define OCTARAY_FN

#endif  // OCTARAY_NODES_GLSL
