// octaray-editor: everything the editor knows and does, without a window or
// ImGui. The panels are thin: each widget reads a value from EditorState and
// calls one of its setters on change, so a test that calls the same setter
// walks the same code path as a user moving the widget.
//
//   auto ctx = gl::HeadlessContext::create();          // or a window's context
//   auto state = EditorState::create({});              // compiles the shaders
//   (*state)->open_scene("scene.json");                // or new_scene(): starts the first build
//   each frame: state->poll(); state->update_camera(input, dt);
//               state->render_viewport(fb_w, fb_h); state->present(fb_w, fb_h);
//
// The document is a SceneFile (what Save writes and `octaray render` reads):
// generator and parameters, build settings, render settings, camera,
// bookmarks. Every scene change starts a rebuild on a worker thread; the
// previous tree stays on screen until the new one is uploaded by poll().
//
// Threading: one thread, the one whose GL context was current at create()
// (builds run on BackgroundBuild's worker). Not thread-safe.
#pragma once

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "background_build.hpp"
#include "octaray/fly_camera.hpp"
#include "octaray/gl/renderer.hpp"
#include "scene_file.hpp"
#include "shader_watch.hpp"

namespace octaray::editor {

struct EditorStateDesc {
  std::string shader_dir{};     // "" = embedded shaders; else read (and hot-reloaded) from here
  int build_threads = 0;        // builder threads; 0 = all cores
  bool renderer_debug = false;  // GL debug output to octaray::log
};

// Where the background build stands.
struct BuildInfo {
  bool running = false;         // a build runs or waits
  double progress = 0.0;        // 0..1 of the running build
  std::string label;            // of the tree on screen, e.g. "sphere 128^3 b8"
  std::string error;            // why the last build gave no tree ("" if it did)
  BuildStats stats;             // of the tree on screen
  bool rebranched = false;      // it is the previous tree at a new branching or DAG mode (no sampling)
  std::optional<MeshStats> mesh;  // of the tree on screen, when it came from a mesh
  int builds_done = 0;          // trees uploaded so far
};

// Figures the Stats panel shows, gathered by poll() and render_viewport().
struct EditorStats {
  std::vector<float> frame_ms;  // the latest frame times, oldest first (at most k_history)
  gl::RendererStats gpu;        // newest finished GPU frame
  int viewport_width = 0, viewport_height = 0;  // the raycast size (window x resolution scale)
  static constexpr std::size_t k_history = 240;
};

class EditorState {
 public:
  // Makes the Renderer in the current GL 4.5 context, with the default
  // document (SceneFile's defaults) but no tree: new_scene(), open_scene()
  // or rebuild() starts the first build.
  static Result<std::unique_ptr<EditorState>> create(const EditorStateDesc& desc = {});
  ~EditorState();

  // ---- Document -----------------------------------------------------------
  // The scene as edited; params hold every parameter (defaults filled in).
  const SceneFile& scene() const { return scene_; }
  // What Save writes: scene() with the live camera, its fov, and the size of
  // the latest viewport frame as render.width/height, so `octaray render`
  // of the file gives the picture on screen.
  SceneFile document() const;
  // Replaces the document (camera jumps to its pose; rebuild).
  Status set_document(SceneFile scene);
  Status new_scene();                                   // the defaults
  Status open_scene(const std::filesystem::path& path);  // load_scene_file + set_document
  Status save_scene(const std::filesystem::path& path);  // document() to JSON
  const std::filesystem::path& scene_path() const { return scene_path_; }  // of the last open/save
  // Whether the scene (generator, parameters, tree settings, render settings,
  // bookmarks) differs from what was last opened, saved or made new; the
  // camera's flight alone does not count.
  bool modified() const;

  // ---- Scene (each change starts a background rebuild) --------------------
  Status set_generator(std::string_view name);         // another built-in scene, with default params (the
                                                        // one shown keeps its params)
  void reset_params();                                  // the shown built-in's params to their defaults
  // A glTF mesh (.gltf/.glb) to voxelise; the camera frames the unit cube.
  // The file is read by the background build (its errors reach build_info()).
  Status set_mesh(const std::filesystem::path& path, bool solid_fill);
  Status set_param(std::string_view name, glm::vec3 value);  // checked against the scene's ParamDesc
  Status set_depth(int depth);                          // 1..OCTARAY_MAX_DEPTH
  Status set_branching(Branching branching);
  Status set_dag(bool dag);
  void rebuild();                                       // the current document again
  void cancel_build();                                  // the tree on screen stays
  BuildInfo build_info() const;
  bool has_volume() const { return svo_ != nullptr; }
  const Svo* volume() const { return svo_.get(); }
  // Blocks until no build runs, then poll()s it in. False on timeout or
  // when the build failed. For tests and scripted runs.
  bool wait_for_build(double timeout_s);

  // ---- Render settings (apply at the next render_viewport) ---------------
  const RenderSettings& render_settings() const { return scene_.render; }
  Status set_render_settings(const RenderSettings& settings);  // check_settings()
  float resolution_scale() const { return resolution_scale_; }
  Status set_resolution_scale(float scale);             // 0.1..2, of the window's framebuffer

  // ---- Camera -------------------------------------------------------------
  const FlyCameraDesc& fly_desc() const { return fly_.desc(); }
  Status set_fly_desc(const FlyCameraDesc& desc);      // check_fly_camera_desc(); momentum kept
  float fov() const { return scene_.fov_y_degrees; }
  Status set_fov(float degrees);                        // 1..170
  // Fixed-step physics (FlyCamera::update) with collision against the tree
  // on screen. With keep_level() (the default) input.torque.y turns about
  // world up rather than the camera's up, and a righting torque takes out
  // roll, so the horizon stays level; camera() is then the look-at pose of
  // the view direction, which a scene file (position, target, world up)
  // stores exactly.
  void update_camera(const CameraInput& input, double dt);
  bool keep_level() const { return keep_level_; }
  void set_keep_level(bool on) { keep_level_ = on; }
  // Right-drag orbit: begin_orbit() picks the point `orbit distance` ahead
  // as the pivot; orbit_drag() turns around it by pixels.
  void begin_orbit();
  void orbit_drag(float dx_pixels, float dy_pixels);
  // Scroll: thrust (and so top speed) times 1.15 per step.
  void scale_thrust(float steps);
  Camera camera() const;                                // the pose rendered now
  void set_camera(const Camera& camera);                // jumps there, stops
  glm::vec3 camera_velocity() const { return fly_.velocity(); }

  // Bookmarks live in the document (camera.bookmarks of the scene file).
  void add_bookmark(std::string name);                  // the current pose
  Status jump_to_bookmark(std::size_t index);
  void remove_bookmark(std::size_t index);

  // ---- Frame --------------------------------------------------------------
  // Once a frame: uploads a finished build, reloads changed shaders (checked
  // once a second), reads the GPU figures, records `frame_ms` (<= 0: none).
  void poll(double frame_ms = 0.0);
  // Raycasts at framebuffer size x resolution scale. Does nothing (ok)
  // before the first tree arrives.
  Status render_viewport(int framebuffer_width, int framebuffer_height);
  // Draws the latest frame over (0, 0, width, height) of the bound framebuffer.
  Status present(int width, int height);
  gl::Renderer& renderer() { return *renderer_; }
  const EditorStats& stats() const { return stats_; }

  // ---- Shader hot reload (EditorStateDesc::shader_dir) --------------------
  const std::string& shader_dir() const { return desc_.shader_dir; }
  // The compile error of the newest failed reload ("" after a good one).
  const std::string& shader_error() const { return shader_error_; }
  int shader_reloads() const { return shader_reloads_; }
  // Recreates the Renderer from the shader folder now; on failure the old
  // one keeps running and shader_error() says why.
  Status reload_shaders();

 private:
  EditorState(const EditorStateDesc& desc, std::unique_ptr<gl::Renderer> renderer);
  gl::RendererDesc renderer_desc() const;
  Status adopt(SceneFile scene);  // checks and takes a document; camera jumps; no rebuild
  void take_build();
  Camera pose_of(glm::vec3 position, glm::vec3 target) const;

  EditorStateDesc desc_;
  std::unique_ptr<gl::Renderer> renderer_;
  SceneFile scene_;
  std::filesystem::path scene_path_;
  std::string saved_content_;  // content_of(scene_) at the last open, save or new
  std::shared_ptr<const Svo> svo_;
  BackgroundBuild builder_;
  BuildInfo built_;                // of the tree on screen and the last outcome
  FlyCamera fly_;
  OrbitCamera orbit_;
  bool keep_level_ = true;
  float resolution_scale_ = 1.0f;
  ShaderWatch shader_watch_;
  std::chrono::steady_clock::time_point next_shader_check_{};
  std::string shader_error_;
  int shader_reloads_ = 0;
  EditorStats stats_;
};

// Every parameter of `scene` at its default, overridden by `params`.
procgen::Params filled_params(const procgen::SceneDesc& scene, const procgen::Params& params);

}  // namespace octaray::editor
