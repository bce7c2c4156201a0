// A single volume's node words on the GPU, split as nodes.glsl reads them:
// one storage buffer, up to OCTARAY_MAX_NODE_PAGES storage pages (a tree
// larger than one storage block), or up to OCTARAY_MAX_NODE_TEXTURES buffer
// textures (a tree those pages cannot hold). Pages past the tree's last are
// bound to one zero word, so every read past the tree gives 0.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gl/gl_object.hpp"
#include "octaray/gl/renderer.hpp"
#include "octaray/result.hpp"
#include "octaray/svo.hpp"

namespace octaray::gl {

// How a tree's words are split into pages.
struct NodePaging {
  int pages = 1;          // pages a tree may span: 1, OCTARAY_MAX_NODE_PAGES, or OCTARAY_MAX_NODE_TEXTURES
  int page_log2 = 0;      // words per page (but the last): 2^page_log2
  bool textures = false;  // the pages are read as buffer textures, not storage blocks

  std::uint64_t page_words() const { return std::uint64_t{1} << page_log2; }
  std::uint64_t pages_for(std::uint64_t words) const { return (words + page_words() - 1) / page_words(); }
  bool holds(std::uint64_t words) const { return pages > 0 && pages_for(words) <= static_cast<std::uint64_t>(pages); }
  // Do shaders reading a tree of `words` need the paged variant (several pages, or textures)?
  bool needs_paged_shaders(std::uint64_t words) const { return textures || pages_for(words) > 1; }
  // The shader defines of this split (nodes.glsl).
  std::string defines() const;
  std::string describe() const;
};

class NodePages {
 public:
  // Reads the context's limits; desc.max_storage_block_bytes caps every page.
  explicit NodePages(const RendererDesc& desc);

  // The largest storage buffer range a shader is given: the context's
  // limit, or desc.max_storage_block_bytes where smaller (at least one word).
  std::uint64_t block_limit() const { return block_limit_; }
  // "N bytes, over the L-byte storage block limit (...)": why a buffer of
  // `bytes` is refused.
  std::string over_block_limit(std::uint64_t bytes) const;
  // How a tree of `words` words is split: storage pages where they hold it,
  // else buffer textures. Error: neither holds it (the message names the
  // limits that bound them).
  Result<NodePaging> paging_for(std::uint64_t words) const;
  // Replaces the stored words by the tree's, split as `paging` (from
  // paging_for) says. The old buffers go first, so a replaced tree never
  // holds GPU memory beside the new one.
  void store(const Svo& svo, const NodePaging& paging);
  // Rewrites words [first, first + count) of the stored tree from `svo`;
  // they must lie inside it (the caller checks).
  void update(const Svo& svo, std::uint64_t first, std::uint64_t count);
  // Binds the pages where the shaders of paged() read them.
  void bind() const;

  const NodePaging& paging() const { return paging_; }
  std::uint64_t words() const { return words_; }
  std::size_t page_count() const { return buffers_.size(); }
  // Do the shaders need the paged variant (several pages, or textures)?
  bool paged() const { return paging_.needs_paged_shaders(words_); }

 private:
  std::uint64_t block_limit_ = 4;
  bool capped_ = false;                          // desc.max_storage_block_bytes set
  NodePaging storage_paging_, texture_paging_;  // the two ways a tree may be split
  NodePaging paging_;                           // the stored tree's: one of them
  std::vector<GlObject> buffers_;               // paging_.page_words() words each, but the last
  std::vector<GlObject> textures_;              // with paging_.textures: a buffer texture over each buffer
  GlObject zero_page_, zero_texture_;           // one zero word, bound in place of pages the tree does not fill
  std::uint64_t words_ = 0;                     // words in buffers_
};

}  // namespace octaray::gl
