/* octaray SVO layout constants: the one source of truth for C++ and GLSL.
 *
 * This file is valid C, C++ and GLSL (preprocessor only, no types). The node
 * buffer is an array of 32-bit words, uploaded to the GPU unchanged.
 * Format version 2:
 *
 * A node has W = 2^(3b) children (b = 1, 2, 3 bits per axis: 8, 64, 512).
 * Child slot s = x | y << b | z << 2b for the child's b-bit sub-coordinates.
 * Each child of an inner node is in one of four states, told by two mask
 * bits (a, b) for its slot:
 *   (0, 0) empty;
 *   (1, 0) hidden: solid, its payload is the tree's interior payload (a
 *          header field), no word stored;
 *   (0, 1) leaf: one payload word;
 *   (1, 1) inner: one payload word (its children's average) and one child word.
 * So a child is solid when a | b, has a payload word when b, has children
 * when a & b. The children of one node are a child block:
 *
 *   b = 1: payload words | child words | far words
 *   b = 2: a mask (2 words) | b mask (2 words) | payload words | child words
 *   b = 3: a mask (16) | b mask (16) | 16 x 16-bit counts of b bits before
 *          each b-mask word (8 words) | 16 x 16-bit (b bits in all + a & b
 *          bits before each word) (8 words) | payload words | child words
 *
 * payload words for the slots with b set, child words for those with a & b
 * set, each in slot order: a child's payload sits at rank(b, s), its child
 * word after all payloads at rank(a & b, s). Every block is written before
 * its parent, so every link points back (no cycles possible).
 *
 * A node's child value (the second word of a traversal stack entry) is
 * OCTARAY_LEAF for a node without children; else at b = 2, 3 the word
 * offset of its child block, and the child word of an inner child is that
 * value. At b = 1 the masks live with the link instead of in the block:
 * a node's child value is the offset of its child word, which holds
 *   bits 0..7: a mask, bits 8..15: b mask, bits 16..31: link,
 * the block at (offset of the child word) - link for a link up to
 * OCTARAY_FAR_LINK, else the word offset stored in the far word at (offset
 * of the child word) + (link - OCTARAY_FAR_LINK). A b = 1 buffer ends with
 * the root's child word (and its far word), the root's child value its
 * offset. Payload 0 means empty; leaves may be at any level.
 */
#ifndef OCTARAY_LAYOUT_H
#define OCTARAY_LAYOUT_H

#define OCTARAY_FORMAT_VERSION 2u

/* Child value of a node that has no children (a uniform leaf). */
#define OCTARAY_LEAF 0xFFFFFFFFu
/* Payload of empty space. */
#define OCTARAY_EMPTY 0u
/* b = 1 links above this name a far word 1..15 words after the child word. */
#define OCTARAY_FAR_LINK 0xFFF0u

/* Finest grid: at most 2^OCTARAY_MAX_DEPTH voxels per axis. */
#define OCTARAY_MAX_DEPTH 20
/* Tree levels below the root are at most OCTARAY_MAX_DEPTH (branching 8). */
#define OCTARAY_MAX_LEVELS 20

/* Child-block header size in words for b bits per axis (see above). */
#define OCTARAY_MASK_WORDS(b) ((b) == 3 ? 16u : (b) == 2 ? 2u : 0u)
#define OCTARAY_BLOCK_HEADER_WORDS(b) ((b) == 3 ? 48u : (b) == 2 ? 4u : 0u)

/* Payload bits: colour RGB565 in bits 16..31 (r in 27..31), octahedral
 * normal 8+8 in bits 0..15 (u in 8..15). Normal code 0 = no normal (a
 * hidden interior voxel); a solid payload is never 0. */
#define OCTARAY_COLOR_SHIFT 16u
#define OCTARAY_NORMAL_MASK 0xFFFFu

/* GPU bindings and workgroup shape (used from gl on). */
#define OCTARAY_BINDING_NODES 0
#define OCTARAY_BINDING_FRAME 1
#define OCTARAY_BINDING_HITS 2
#define OCTARAY_BINDING_STATS 3
#define OCTARAY_BINDING_BEAM 4
#define OCTARAY_BINDING_HISTORY_IN 5
#define OCTARAY_BINDING_HISTORY_OUT 6
#define OCTARAY_BINDING_REPROJECT 7
#define OCTARAY_BINDING_REPROJECT_PARAMS 8
#define OCTARAY_BINDING_INSTANCES 9
#define OCTARAY_BINDING_TILES 10
#define OCTARAY_BINDING_CHANGED 11
#define OCTARAY_BINDING_CULL 12
/* A single volume's node words may span up to OCTARAY_MAX_NODE_PAGES
 * buffers ("pages"), each at most GL_MAX_SHADER_STORAGE_BLOCK_SIZE: page 0
 * binds at OCTARAY_BINDING_NODES, page k >= 1 at OCTARAY_BINDING_NODE_PAGES
 * + k - 1. */
#define OCTARAY_MAX_NODE_PAGES 8
#define OCTARAY_BINDING_NODE_PAGES 13
/* Where those pages cannot hold a tree (a context whose storage blocks are
 * small, as llvmpipe's 128 MiB), its words are read through up to
 * OCTARAY_MAX_NODE_TEXTURES buffer textures (GL_R32UI) instead, bound at
 * texture units OCTARAY_NODE_TEXTURE_UNIT + k. */
#define OCTARAY_MAX_NODE_TEXTURES 16
#define OCTARAY_NODE_TEXTURE_UNIT 1
/* Bytes of one beam tile record (BeamTile in shaders/beam.glsl, std430:
 * 32 + 21 x 8, rounded to 16). */
#define OCTARAY_BEAM_TILE_BYTES 208
/* Edge in pixels of the screen tiles a world render bins its instances into. */
#define OCTARAY_WORLD_TILE 16
/* Counter words of the Stats buffer: 64-bit sums as (low, high) pairs. */
#define OCTARAY_STAT_RAYS 0u
#define OCTARAY_STAT_ITERATIONS 2u
#define OCTARAY_STAT_PRIMARY 4u
#define OCTARAY_STAT_BEAM_STEPS 6u
#define OCTARAY_STAT_VERIFIED 8u
#define OCTARAY_STAT_WORDS 10
#define OCTARAY_IMAGE_COLOR 0
#define OCTARAY_WORKGROUP_X 8
#define OCTARAY_WORKGROUP_Y 8

/* Render modes. */
#define OCTARAY_MODE_SHADED 0
#define OCTARAY_MODE_NORMALS 1
#define OCTARAY_MODE_ITERATIONS 2
#define OCTARAY_MODE_DEPTH 3
#define OCTARAY_MODE_LOD 4

#endif /* OCTARAY_LAYOUT_H */
