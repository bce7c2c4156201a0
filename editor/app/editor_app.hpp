// octaray-editor: the window (GLFW, OpenGL 4.5 core), Dear ImGui and the
// frame loop around an EditorState. Interactive by default; with `frames`
// it is a scripted run: it waits for the first build, draws that many
// frames, optionally writes a screenshot of the last one (UI included) and
// exits. A scripted run neither reads nor writes the per-user layout, so its
// pictures are the same on every machine.
#pragma once

#include <filesystem>
#include <string>

namespace octaray::editor {

struct EditorOptions {
  std::filesystem::path scene;       // scene file to open; empty = the default scene
  int frames = 0;                    // > 0: scripted run of this many frames after the first build
  std::filesystem::path screenshot;  // scripted run: write the last frame here (PNG)
  std::string shader_dir;            // hot-reload shaders from this folder
  int width = 0, height = 0;         // window size; 0 = the saved size (interactive) or 1280 x 800
  float resolution_scale = 1.0f;     // initial Render > resolution
  double build_timeout_s = 600.0;    // scripted run: give up waiting for the first build
};

// Runs the editor; returns the process exit code (0 ok, 1 error). Errors
// (no display, no GL 4.5, a bad scene file) are printed to stderr.
int run_editor(const EditorOptions& options);

}  // namespace octaray::editor
