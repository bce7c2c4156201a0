// octaray GPU node buffer as the shared sources read it (GLSL only):
// out-of-range reads give 0, as on the CPU, so a corrupt buffer can only end
// rays early.
//
// A single volume's words may span OCTARAY_NODE_PAGES buffers (the renderer
// defines it, with OCTARAY_NODE_PAGE_LOG2, the words per page but the last):
// word i lies in page i >> OCTARAY_NODE_PAGE_LOG2. Each page is bounds-checked
// on its own; pages past the tree's last are bound to one zero word.
#ifndef OCTARAY_NODES_GLSL
#define OCTARAY_NODES_GLSL

#ifndef OCTARAY_NODE_PAGES
#define OCTARAY_NODE_PAGES 1
#endif

layout(std430, binding = OCTARAY_BINDING_NODES) readonly buffer Nodes { uint nodes[]; };
#if OCTARAY_NODE_PAGES > 1
layout(std430, binding = OCTARAY_BINDING_NODE_PAGES + 0) readonly buffer NodePage1 { uint node_page1[]; };
#endif
#if OCTARAY_NODE_PAGES > 2
layout(std430, binding = OCTARAY_BINDING_NODE_PAGES + 1) readonly buffer NodePage2 { uint node_page2[]; };
#endif
#if OCTARAY_NODE_PAGES > 3
layout(std430, binding = OCTARAY_BINDING_NODE_PAGES + 2) readonly buffer NodePage3 { uint node_page3[]; };
#endif
#if OCTARAY_NODE_PAGES > 4
layout(std430, binding = OCTARAY_BINDING_NODE_PAGES + 3) readonly buffer NodePage4 { uint node_page4[]; };
#endif
#if OCTARAY_NODE_PAGES > 5
layout(std430, binding = OCTARAY_BINDING_NODE_PAGES + 4) readonly buffer NodePage5 { uint node_page5[]; };
#endif
#if OCTARAY_NODE_PAGES > 6
layout(std430, binding = OCTARAY_BINDING_NODE_PAGES + 5) readonly buffer NodePage6 { uint node_page6[]; };
#endif
#if OCTARAY_NODE_PAGES > 7
layout(std430, binding = OCTARAY_BINDING_NODE_PAGES + 6) readonly buffer NodePage7 { uint node_page7[]; };
#endif

uint svo_stored_word(uint at) {
#if OCTARAY_NODE_PAGES == 1
  return at < uint(nodes.length()) ? nodes[at] : 0u;
#else
  uint page = at >> OCTARAY_NODE_PAGE_LOG2;
  uint k = at & ((1u << OCTARAY_NODE_PAGE_LOG2) - 1u);
  if (page == 0u) return k < uint(nodes.length()) ? nodes[k] : 0u;
#if OCTARAY_NODE_PAGES > 1
  if (page == 1u) return k < uint(node_page1.length()) ? node_page1[k] : 0u;
#endif
#if OCTARAY_NODE_PAGES > 2
  if (page == 2u) return k < uint(node_page2.length()) ? node_page2[k] : 0u;
#endif
#if OCTARAY_NODE_PAGES > 3
  if (page == 3u) return k < uint(node_page3.length()) ? node_page3[k] : 0u;
#endif
#if OCTARAY_NODE_PAGES > 4
  if (page == 4u) return k < uint(node_page4.length()) ? node_page4[k] : 0u;
#endif
#if OCTARAY_NODE_PAGES > 5
  if (page == 5u) return k < uint(node_page5.length()) ? node_page5[k] : 0u;
#endif
#if OCTARAY_NODE_PAGES > 6
  if (page == 6u) return k < uint(node_page6.length()) ? node_page6[k] : 0u;
#endif
#if OCTARAY_NODE_PAGES > 7
  if (page == 7u) return k < uint(node_page7.length()) ? node_page7[k] : 0u;
#endif
  return 0u;
#endif
}

uint svo_stored_words() {
  uint words = uint(nodes.length());
#if OCTARAY_NODE_PAGES > 1
  words += uint(node_page1.length());
#endif
#if OCTARAY_NODE_PAGES > 2
  words += uint(node_page2.length());
#endif
#if OCTARAY_NODE_PAGES > 3
  words += uint(node_page3.length());
#endif
#if OCTARAY_NODE_PAGES > 4
  words += uint(node_page4.length());
#endif
#if OCTARAY_NODE_PAGES > 5
  words += uint(node_page5.length());
#endif
#if OCTARAY_NODE_PAGES > 6
  words += uint(node_page6.length());
#endif
#if OCTARAY_NODE_PAGES > 7
  words += uint(node_page7.length());
#endif
  return words;
}

// One tree's words in the buffer: x: first word, y: word count (a world
// pool holds many trees; a single volume is all the pages).
#define NodeBuf uvec2
uint svo_word(NodeBuf buf, uint i) { return i < buf.y ? svo_stored_word(buf.x + i) : 0u; }
NodeBuf all_nodes() { return uvec2(0u, svo_stored_words()); }
// No multiply-add fusion where rounding decides which cell a ray is in.
#define OCTARAY_PRECISE precise
// Function prefix of the shared sources (C++: inline).
#define OCTARAY_FN

#endif  // OCTARAY_NODES_GLSL
