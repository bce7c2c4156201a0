// octaray GPU node buffer as the shared sources read it (GLSL only):
// out-of-range reads give 0, as on the CPU, so a corrupt buffer can only end
// rays early.
//
// A single volume's words are one buffer, or with OCTARAY_NODE_PAGES 8 (the
// renderer's paged shaders, for trees larger than one storage block) up to 8
// buffers of 2^OCTARAY_NODE_PAGE_LOG2 words but the last: word i lies in page
// i >> OCTARAY_NODE_PAGE_LOG2. With OCTARAY_NODE_TEXTURES defined (trees
// those 8 cannot hold) the pages are 16 buffer textures instead. Each page is
// bounds-checked on its own; pages past the tree's last are bound to one zero
// word.
#ifndef OCTARAY_NODES_GLSL
#define OCTARAY_NODES_GLSL

#ifndef OCTARAY_NODE_PAGES
#define OCTARAY_NODE_PAGES 1
#endif

#ifndef OCTARAY_NODE_TEXTURES
layout(std430, binding = OCTARAY_BINDING_NODES) readonly buffer Nodes { uint nodes[]; };
#endif

#if defined(OCTARAY_NODE_TEXTURES)
// Textures 0..15 (written out: GLSL has no token pasting).
#define OCTARAY_NODE_TEXTURE(k, name) layout(binding = OCTARAY_NODE_TEXTURE_UNIT + k) uniform usamplerBuffer name;
OCTARAY_NODE_TEXTURE(0, node_texture0) OCTARAY_NODE_TEXTURE(1, node_texture1) OCTARAY_NODE_TEXTURE(2, node_texture2)
OCTARAY_NODE_TEXTURE(3, node_texture3) OCTARAY_NODE_TEXTURE(4, node_texture4) OCTARAY_NODE_TEXTURE(5, node_texture5)
OCTARAY_NODE_TEXTURE(6, node_texture6) OCTARAY_NODE_TEXTURE(7, node_texture7) OCTARAY_NODE_TEXTURE(8, node_texture8)
OCTARAY_NODE_TEXTURE(9, node_texture9) OCTARAY_NODE_TEXTURE(10, node_texture10) OCTARAY_NODE_TEXTURE(11, node_texture11)
OCTARAY_NODE_TEXTURE(12, node_texture12) OCTARAY_NODE_TEXTURE(13, node_texture13) OCTARAY_NODE_TEXTURE(14, node_texture14)
OCTARAY_NODE_TEXTURE(15, node_texture15)
#define OCTARAY_TEXTURE_WORD(t) return k < uint(textureSize(t)) ? texelFetch(t, int(k)).x : 0u

uint svo_stored_word(uint at) {
  uint k = at & ((1u << OCTARAY_NODE_PAGE_LOG2) - 1u);
  switch (at >> OCTARAY_NODE_PAGE_LOG2) {
    case 0u: OCTARAY_TEXTURE_WORD(node_texture0);
    case 1u: OCTARAY_TEXTURE_WORD(node_texture1);
    case 2u: OCTARAY_TEXTURE_WORD(node_texture2);
    case 3u: OCTARAY_TEXTURE_WORD(node_texture3);
    case 4u: OCTARAY_TEXTURE_WORD(node_texture4);
    case 5u: OCTARAY_TEXTURE_WORD(node_texture5);
    case 6u: OCTARAY_TEXTURE_WORD(node_texture6);
    case 7u: OCTARAY_TEXTURE_WORD(node_texture7);
    case 8u: OCTARAY_TEXTURE_WORD(node_texture8);
    case 9u: OCTARAY_TEXTURE_WORD(node_texture9);
    case 10u: OCTARAY_TEXTURE_WORD(node_texture10);
    case 11u: OCTARAY_TEXTURE_WORD(node_texture11);
    case 12u: OCTARAY_TEXTURE_WORD(node_texture12);
    case 13u: OCTARAY_TEXTURE_WORD(node_texture13);
    case 14u: OCTARAY_TEXTURE_WORD(node_texture14);
    case 15u: OCTARAY_TEXTURE_WORD(node_texture15);
  }
  return 0u;
}
uint svo_stored_words() {
  return uint(textureSize(node_texture0)) + uint(textureSize(node_texture1)) + uint(textureSize(node_texture2)) +
         uint(textureSize(node_texture3)) + uint(textureSize(node_texture4)) + uint(textureSize(node_texture5)) +
         uint(textureSize(node_texture6)) + uint(textureSize(node_texture7)) + uint(textureSize(node_texture8)) +
         uint(textureSize(node_texture9)) + uint(textureSize(node_texture10)) + uint(textureSize(node_texture11)) +
         uint(textureSize(node_texture12)) + uint(textureSize(node_texture13)) + uint(textureSize(node_texture14)) +
         uint(textureSize(node_texture15));
}
#elif OCTARAY_NODE_PAGES == 1
uint svo_stored_word(uint at) { return at < uint(nodes.length()) ? nodes[at] : 0u; }
uint svo_stored_words() { return uint(nodes.length()); }
#else
// Pages 1..7 (GLSL has no token pasting: each names its block and array).
#define OCTARAY_NODE_PAGE(k, Block, words) \
  layout(std430, binding = OCTARAY_BINDING_NODE_PAGES + k - 1) readonly buffer Block { uint words[]; };
OCTARAY_NODE_PAGE(1, NodePage1, page1) OCTARAY_NODE_PAGE(2, NodePage2, page2) OCTARAY_NODE_PAGE(3, NodePage3, page3)
OCTARAY_NODE_PAGE(4, NodePage4, page4) OCTARAY_NODE_PAGE(5, NodePage5, page5) OCTARAY_NODE_PAGE(6, NodePage6, page6)
OCTARAY_NODE_PAGE(7, NodePage7, page7)
#define OCTARAY_PAGE_WORD(words) return k < uint(words.length()) ? words[k] : 0u

uint svo_stored_word(uint at) {
  uint k = at & ((1u << OCTARAY_NODE_PAGE_LOG2) - 1u);
  switch (at >> OCTARAY_NODE_PAGE_LOG2) {
    case 0u: OCTARAY_PAGE_WORD(nodes);
    case 1u: OCTARAY_PAGE_WORD(page1);
    case 2u: OCTARAY_PAGE_WORD(page2);
    case 3u: OCTARAY_PAGE_WORD(page3);
    case 4u: OCTARAY_PAGE_WORD(page4);
    case 5u: OCTARAY_PAGE_WORD(page5);
    case 6u: OCTARAY_PAGE_WORD(page6);
    case 7u: OCTARAY_PAGE_WORD(page7);
  }
  return 0u;
}
uint svo_stored_words() {
  return uint(nodes.length()) + uint(page1.length()) + uint(page2.length()) + uint(page3.length()) +
         uint(page4.length()) + uint(page5.length()) + uint(page6.length()) + uint(page7.length());
}
#endif

// One tree's words in the buffer: x: first word, y: word count (a world
// pool holds many trees; a single volume is all its pages).
#define NodeBuf uvec2
uint svo_word(NodeBuf buf, uint i) { return i < buf.y ? svo_stored_word(buf.x + i) : 0u; }
NodeBuf all_nodes() { return uvec2(0u, svo_stored_words()); }
// No multiply-add fusion where rounding decides which cell a ray is in.
#define OCTARAY_PRECISE precise
// Function prefix of the shared sources (C++: inline).
#define OCTARAY_FN
// Value-initialises a local in C++, where copying one left uninitialised is
// undefined; in GLSL its unset members are only never read.
#define OCTARAY_ZERO_INIT

#endif  // OCTARAY_NODES_GLSL
