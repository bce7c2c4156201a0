// octaray-editor: the window as shown (viewport and UI) to an image file.
#pragma once

#include <filesystem>

#include "octaray/result.hpp"

namespace octaray::editor {

// Reads the bound default framebuffer's back buffer (width x height, after
// the UI was drawn and before the swap), flips it to row 0 at the top and
// writes it with save_image (PNG: 8-bit sRGB, the bytes as shown).
Status save_screenshot(const std::filesystem::path& path, int width, int height);

}  // namespace octaray::editor
