// octaray: the limits every input and output is held to, stated in one
// place. Past any of them the work is refused up front with an Error that
// names the limit: never a hang, a crash or the out-of-memory killer.
//
// Also limits, where they are set: the grid (OCTARAY_MAX_DEPTH, layout.h),
// the builder's memory (BuildDesc::max_bytes, default 3/4 of physical
// memory), a mesh's triangles and texture pixels (MeshDesc), the GPU's
// storage blocks (RendererDesc::max_storage_block_bytes).
#pragma once

#include <cstdint>

namespace octaray {

// Scene files and camera paths (read_file()), refused by size before they
// are read: their JSON costs several times its bytes to parse.
inline constexpr std::uint64_t k_max_text_file_bytes = std::uint64_t{16} << 20;

// A glTF's JSON, data: URIs inside it (MeshDesc::max_json_bytes), and each
// file it reads: the model, an external buffer or image (max_file_bytes).
inline constexpr std::uint64_t k_max_gltf_json_bytes = std::uint64_t{256} << 20;
inline constexpr std::uint64_t k_max_mesh_file_bytes = std::uint64_t{2} << 30;

// A frame, for every renderer (check_frame_size()): each side at most
// k_max_frame_side pixels, at most k_max_frame_pixels in all (8192 x 8192;
// a CPU frame holds 56 bytes a pixel, 3.5 GiB there). A CPU frame's buffers
// must also fit in half of physical memory, a GPU frame in its textures
// (GL_MAX_TEXTURE_SIZE) and memory.
inline constexpr int k_max_frame_side = 16384;
inline constexpr std::uint64_t k_max_frame_pixels = std::uint64_t{1} << 26;

// A DAG expanded to a tree (rebranch() without dag): its tree form's nodes,
// counted before the walk (expanded_node_count()). A tree of more needs
// more than the 2^32 node words it can address, two a node.
inline constexpr std::uint64_t k_max_expanded_nodes = std::uint64_t{1} << 32;

}  // namespace octaray
