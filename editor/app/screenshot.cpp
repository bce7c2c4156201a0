#include "screenshot.hpp"

#include <cstdint>
#include <vector>
#include <epoxy/gl.h>

#include "octaray/image_io.hpp"

namespace octaray::editor {

Status save_screenshot(const std::filesystem::path& path, int width, int height) {
  if (width <= 0 || height <= 0) return Error{path.string() + ": the window has no pixels"};
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(width) * height * 4);
  GLint pack_alignment = 4, pack_buffer = 0, read_framebuffer = 0;
  glGetIntegerv(GL_PACK_ALIGNMENT, &pack_alignment);
  glGetIntegerv(GL_PIXEL_PACK_BUFFER_BINDING, &pack_buffer);
  glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read_framebuffer);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  glPixelStorei(GL_PACK_ALIGNMENT, pack_alignment);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, static_cast<GLuint>(pack_buffer));
  glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(read_framebuffer));
  if (GLenum e = glGetError(); e != GL_NO_ERROR) return Error{path.string() + ": glReadPixels failed (GL error " + std::to_string(e) + ")"};

  // The framebuffer holds sRGB-encoded bytes (present() encodes; ImGui's
  // colours are sRGB); save_image takes linear values and encodes again.
  float to_linear[256];
  for (int i = 0; i < 256; ++i) to_linear[i] = srgb_to_linear(static_cast<float>(i) / 255.0f);
  std::vector<glm::vec3> rgb(static_cast<std::size_t>(width) * height);
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* row = rgba.data() + static_cast<std::size_t>(height - 1 - y) * width * 4;  // GL row 0 is the bottom
    for (int x = 0; x < width; ++x) {
      rgb[static_cast<std::size_t>(y) * width + x] = {to_linear[row[4 * x]], to_linear[row[4 * x + 1]], to_linear[row[4 * x + 2]]};
    }
  }
  return save_image(path, width, height, rgb);
}

}  // namespace octaray::editor
