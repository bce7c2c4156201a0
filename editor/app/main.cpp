// octaray-editor: live editing of procedural scenes and every render and
// camera setting. See editor_app.hpp for the scripted (--frames) mode.
#include <CLI/CLI.hpp>

#include "editor_app.hpp"

int main(int argc, char** argv) {
  octaray::editor::EditorOptions options;
  std::string scene, screenshot;
  CLI::App app{"octaray-editor: edit a scene, tune rendering and camera live, save the scene file"};
  app.set_version_flag("--version", std::string("octaray-editor ") + OCTARAY_VERSION);
  app.add_option("scene", scene, "Scene file (.json) to open; default: the default scene")->check(CLI::ExistingFile);
  app.add_option("--frames", options.frames,
                 "Scripted run: wait for the first build, draw N frames, write --screenshot, exit")
      ->check(CLI::Range(1, 1 << 30));
  app.add_option("--screenshot", screenshot, "Scripted run: PNG of the last frame as the window showed it (UI included)");
  app.add_option("--shader-dir", options.shader_dir, "Read shaders from DIR and reload them when they change")
      ->check(CLI::ExistingDirectory);
  app.add_option("--width", options.width, "Window width in pixels (default: the last size, else 1280; scripted runs: 1280)")
      ->check(CLI::Range(64, 16384));
  app.add_option("--height", options.height, "Window height in pixels (default: the last size, else 800; scripted runs: 800)")
      ->check(CLI::Range(64, 16384));
  app.add_option("--resolution-scale", options.resolution_scale, "Raycast size relative to the window (default 1)")
      ->check(CLI::Range(0.1f, 2.0f));
  CLI11_PARSE(app, argc, argv);
  if (!screenshot.empty() && options.frames == 0) {
    std::fprintf(stderr, "octaray-editor: --screenshot needs --frames N (the frame to capture)\n");
    return 2;
  }
  options.scene = scene;
  options.screenshot = screenshot;
  return octaray::editor::run_editor(options);
}
