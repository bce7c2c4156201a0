/* octaray SVO layout constants: the one source of truth for C++ and GLSL.
 *
 * This file is valid C, C++ and GLSL (preprocessor only, no types). The node
 * buffer is an array of 32-bit words, uploaded to the GPU unchanged:
 *
 *   words = child block, child block, ...   (every block before its parents)
 *   child block = mask words | prefix words (512-wide only) | packed nodes
 *   node = payload word | child word (OCTARAY_LEAF or word offset of a block)
 *
 * A node has W = 2^(3b) children (b = 1, 2, 3 bits per axis: 8, 64, 512).
 * Child slot s = x | y << b | z << 2b for the child's b-bit sub-coordinates.
 * Only non-empty children are stored; child s sits at rank(s) = number of
 * mask bits set below s. Payload 0 means empty; leaves may be at any level.
 */
#ifndef OCTARAY_LAYOUT_H
#define OCTARAY_LAYOUT_H

#define OCTARAY_FORMAT_VERSION 1u

/* Child word of a node that has no children (a uniform leaf). */
#define OCTARAY_LEAF 0xFFFFFFFFu
/* Words per node: payload, child block offset. */
#define OCTARAY_NODE_WORDS 2u
/* Payload of empty space. */
#define OCTARAY_EMPTY 0u

/* Finest grid: at most 2^OCTARAY_MAX_DEPTH voxels per axis. */
#define OCTARAY_MAX_DEPTH 20
/* Tree levels below the root are at most OCTARAY_MAX_DEPTH (branching 8). */
#define OCTARAY_MAX_LEVELS 20

/* Child-block header size in words for b bits per axis:
 * b=1: 1 mask word (8 bits used); b=2: 2 mask words;
 * b=3: 16 mask words + 8 prefix words (16 x 16-bit counts of set bits in
 * the mask words before each word). */
#define OCTARAY_MASK_WORDS(b) ((b) == 3 ? 16u : (b) == 2 ? 2u : 1u)
#define OCTARAY_PREFIX_WORDS(b) ((b) == 3 ? 8u : 0u)
#define OCTARAY_BLOCK_HEADER_WORDS(b) (OCTARAY_MASK_WORDS(b) + OCTARAY_PREFIX_WORDS(b))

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
