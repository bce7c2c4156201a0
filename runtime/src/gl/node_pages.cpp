#include "gl/node_pages.hpp"

#include <epoxy/gl.h>

#include <algorithm>
#include <bit>
#include <cassert>

#include "octaray/layout.h"

namespace octaray::gl {
namespace {

std::uint64_t storage_block_limit(const RendererDesc& d) {
  GLint64 max_block = 0;
  glGetInteger64v(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &max_block);
  std::uint64_t bytes = static_cast<std::uint64_t>(std::max<GLint64>(max_block, 4));
  if (d.max_storage_block_bytes > 0) bytes = std::min<std::uint64_t>(bytes, d.max_storage_block_bytes);
  return std::max<std::uint64_t>(bytes, 4);
}

// Pages of at most `bytes` (the storage block limit), and
// OCTARAY_MAX_NODE_PAGES of them where the compute shaders may have that
// many storage blocks beside the raycaster's others and the context has
// their binding points (else one page); the word count stays below 2^31.
NodePaging storage_paging(std::uint64_t bytes) {
  GLint blocks = 0, bindings = 0;
  glGetIntegerv(GL_MAX_COMPUTE_SHADER_STORAGE_BLOCKS, &blocks);
  glGetIntegerv(GL_MAX_SHADER_STORAGE_BUFFER_BINDINGS, &bindings);
  NodePaging paging;
  bool room = blocks - 8 >= OCTARAY_MAX_NODE_PAGES && bindings >= OCTARAY_BINDING_NODE_PAGES + OCTARAY_MAX_NODE_PAGES - 1;
  paging.pages = room ? OCTARAY_MAX_NODE_PAGES : 1;
  paging.page_log2 = std::min(static_cast<int>(std::bit_width(bytes / 4)) - 1, 28);
  return paging;
}

// The fallback for trees the storage pages cannot hold: OCTARAY_MAX_NODE_TEXTURES
// buffer textures of at most GL_MAX_TEXTURE_BUFFER_SIZE words (and of
// desc.max_storage_block_bytes where set), 2^31 words in all; none (0 pages)
// where the compute shaders may not sample that many textures.
NodePaging texture_paging(const RendererDesc& d) {
  GLint texels = 0, units = 0;
  glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &texels);
  glGetIntegerv(GL_MAX_COMPUTE_TEXTURE_IMAGE_UNITS, &units);
  NodePaging paging;
  paging.textures = true;
  std::uint64_t words = static_cast<std::uint64_t>(std::max(texels, 1));
  if (d.max_storage_block_bytes > 0) words = std::min<std::uint64_t>(words, std::max<std::uint64_t>(d.max_storage_block_bytes / 4, 1));
  paging.page_log2 = std::min(static_cast<int>(std::bit_width(words)) - 1, 27);
  paging.pages = units >= OCTARAY_MAX_NODE_TEXTURES ? OCTARAY_MAX_NODE_TEXTURES : 0;
  return paging;
}

GlObject buffer_texture(GLuint buffer, const char* name) {
  GlObject texture = make_texture(GL_TEXTURE_BUFFER);
  glTextureBuffer(texture.id(), GL_R32UI, buffer);
  label(GL_TEXTURE, texture.id(), name);
  return texture;
}

}  // namespace

std::string NodePaging::defines() const {
  return "#define OCTARAY_NODE_PAGES " + std::to_string(pages) + "\n#define OCTARAY_NODE_PAGE_LOG2 " +
         std::to_string(page_log2) + "u\n" + (textures ? "#define OCTARAY_NODE_TEXTURES 1\n" : "");
}

std::string NodePaging::describe() const {
  return std::to_string(pages) + (textures ? " buffer textures of " : " pages of ") + std::to_string(page_words() * 4) +
         " bytes";
}

NodePages::NodePages(const RendererDesc& desc)
    : block_limit_(storage_block_limit(desc)),
      capped_(desc.max_storage_block_bytes > 0),
      storage_paging_(storage_paging(block_limit_)),
      texture_paging_(texture_paging(desc)),
      paging_(storage_paging_),
      zero_page_(make_buffer()) {
  static const std::uint32_t k_zero = 0;
  glNamedBufferStorage(zero_page_.id(), 4, &k_zero, 0);
  label(GL_BUFFER, zero_page_.id(), "octaray nodes (empty page)");
  zero_texture_ = buffer_texture(zero_page_.id(), "octaray nodes (empty page)");
}

std::string NodePages::over_block_limit(std::uint64_t bytes) const {
  return std::to_string(bytes) + " bytes, over the " + std::to_string(block_limit_) +
         "-byte storage block limit (GL_MAX_SHADER_STORAGE_BLOCK_SIZE or max_storage_block_bytes)";
}

Result<NodePaging> NodePages::paging_for(std::uint64_t words) const {
  if (storage_paging_.holds(words)) return storage_paging_;
  if (texture_paging_.holds(words)) return texture_paging_;
  const char* cap = capped_ ? " or max_storage_block_bytes" : "";
  std::string textures = texture_paging_.pages > 0
                             ? " and " + texture_paging_.describe() + " (GL_MAX_TEXTURE_BUFFER_SIZE" + cap + ")"
                             : "";
  return Error{"node buffer of " + std::to_string(words * 4) + " bytes exceeds " + storage_paging_.describe() +
               " (GL_MAX_SHADER_STORAGE_BLOCK_SIZE" + cap + ", GL_MAX_COMPUTE_SHADER_STORAGE_BLOCKS)" + textures};
}

void NodePages::store(const Svo& svo, const NodePaging& paging) {
  static const std::uint32_t k_zero = 0;  // an empty tree still binds a buffer
  textures_.clear();
  buffers_.clear();
  std::uint64_t words = std::max<std::uint64_t>(svo.words().size(), 1);
  for (std::uint64_t k = 0, pages = paging.pages_for(words); k < pages; ++k) {
    std::uint64_t first = k * paging.page_words();
    std::uint64_t count = std::min(paging.page_words(), words - first);
    GlObject buffer = make_buffer();
    glNamedBufferStorage(buffer.id(), static_cast<GLsizeiptr>(count * 4),
                         svo.words().empty() ? &k_zero : svo.words().data() + first, GL_DYNAMIC_STORAGE_BIT);
    label(GL_BUFFER, buffer.id(), "octaray nodes");
    if (paging.textures) textures_.push_back(buffer_texture(buffer.id(), "octaray nodes"));
    buffers_.push_back(std::move(buffer));
  }
  paging_ = paging;
  words_ = words;
}

void NodePages::update(const Svo& svo, std::uint64_t first, std::uint64_t count) {
  assert(first + count <= words_ && first + count <= svo.words().size());
  const std::uint64_t page_words = paging_.page_words();
  for (std::uint64_t at = first, end = first + count; at < end;) {
    std::uint64_t page = at / page_words, offset = at % page_words;
    std::uint64_t n = std::min(end - at, page_words - offset);
    glNamedBufferSubData(buffers_[page].id(), static_cast<GLintptr>(offset * 4), static_cast<GLsizeiptr>(n * 4),
                         svo.words().data() + at);
    at += n;
  }
}

void NodePages::bind() const {
  for (int k = 0; k < (paged() ? paging_.pages : 1); ++k) {
    auto at = static_cast<std::size_t>(k);
    if (paging_.textures) {
      glBindTextureUnit(OCTARAY_NODE_TEXTURE_UNIT + k, at < textures_.size() ? textures_[at].id() : zero_texture_.id());
    } else {
      GLuint page = at < buffers_.size() ? buffers_[at].id() : zero_page_.id();
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, k == 0 ? OCTARAY_BINDING_NODES : OCTARAY_BINDING_NODE_PAGES + k - 1, page);
    }
  }
}

}  // namespace octaray::gl
