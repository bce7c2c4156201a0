#include "editor_state.hpp"

#include <algorithm>
#include <cmath>

#include "octaray/log.hpp"
#include "scene_source.hpp"

namespace octaray::editor {
namespace {

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

procgen::Params filled_params(const procgen::SceneDesc& scene, const procgen::Params& params) {
  procgen::Params out = procgen::default_params(scene);
  for (const auto& [name, value] : params) out[name] = value;
  return out;
}

Result<std::unique_ptr<EditorState>> EditorState::create(const EditorStateDesc& desc) {
  gl::RendererDesc rd{.shader_dir = desc.shader_dir, .debug_output = desc.renderer_debug};
  auto renderer = gl::Renderer::create(rd);
  if (!renderer) return renderer.error();
  std::unique_ptr<EditorState> state(new EditorState(desc, std::move(*renderer)));
  SceneFile fresh;
  fresh.generator = std::string(procgen::default_scene());
  if (Status s = state->adopt(std::move(fresh)); !s) return s.error();
  return state;
}

EditorState::EditorState(const EditorStateDesc& desc, std::unique_ptr<gl::Renderer> renderer)
    : desc_(desc), renderer_(std::move(renderer)), shader_watch_(desc.shader_dir) {}

EditorState::~EditorState() = default;

gl::RendererDesc EditorState::renderer_desc() const { return renderer_->desc(); }

// ---- Document ---------------------------------------------------------------

SceneFile EditorState::document() const {
  SceneFile out = scene_;
  Camera c = camera();
  out.camera_position = c.position;
  // A look-at target in front of the camera, as far as the orbit pivot.
  out.camera_target = c.position + camera_forward(c) * orbit_.distance;
  if (stats_.viewport_width > 0) {
    out.width = stats_.viewport_width;
    out.height = stats_.viewport_height;
  }
  return out;
}

Status EditorState::adopt(SceneFile scene) {
  if (!scene.mesh.empty()) {
    if (!is_mesh_path(scene.mesh.string())) return Error{scene.mesh.string() + ": a mesh must be a .gltf or .glb file"};
  } else if (scene.svo.empty()) {
    const procgen::SceneDesc* desc = procgen::find_scene(scene.generator);
    if (!desc) return Error{"unknown scene '" + printable(scene.generator) + "'"};
    scene.params = filled_params(*desc, scene.params);
    if (Status s = procgen::check_params(*desc, scene.params); !s) return s;
  }
  if (Status s = check_settings(scene.render); !s) return s;
  scene_ = std::move(scene);
  orbit_.distance = std::max(glm::distance(scene_.camera_position, scene_.camera_target), 1e-3f);
  orbit_.target = scene_.camera_target;
  fly_.set_pose(scene_camera(scene_));
  return {};
}

Status EditorState::set_document(SceneFile scene) {
  if (Status s = adopt(std::move(scene)); !s) return s;
  rebuild();
  return {};
}

namespace {

// What modified() compares: the scene's text without the camera pose.
std::string content_of(SceneFile scene) {
  scene.camera_position = {0.0f, 0.0f, 0.0f};
  scene.camera_target = {0.0f, 0.0f, 1.0f};
  try {
    return scene_to_json(scene);
  } catch (const std::exception&) {  // a path JSON cannot hold: never equal to a saved state
    return {};
  }
}

}  // namespace

bool EditorState::modified() const {
  std::string now = content_of(scene_);
  return now.empty() || now != saved_content_;
}

Status EditorState::new_scene() {
  SceneFile fresh;
  fresh.generator = std::string(procgen::default_scene());
  if (Status s = set_document(std::move(fresh)); !s) return s;
  scene_path_.clear();
  saved_content_ = content_of(scene_);
  return {};
}

Status EditorState::open_scene(const std::filesystem::path& path) {
  auto loaded = load_scene_file(path);
  if (!loaded) return loaded.error();
  if (Status s = set_document(std::move(*loaded)); !s) return Error{path.string() + ": " + s.error().message};
  scene_path_ = path;
  saved_content_ = content_of(scene_);
  return {};
}

Status EditorState::save_scene(const std::filesystem::path& path) {
  if (Status s = save_scene_file(document(), path); !s) return s;
  scene_path_ = path;
  saved_content_ = content_of(scene_);
  return {};
}

// ---- Scene ------------------------------------------------------------------

Status EditorState::set_generator(std::string_view name) {
  const procgen::SceneDesc* desc = procgen::find_scene(name);
  if (!desc) return Error{"unknown scene '" + printable(name) + "' (known: " + builtin_scene_names() + ")"};
  // Picking the generator already shown keeps its parameters.
  if (scene_.generator == desc->name && scene_.svo.empty() && scene_.mesh.empty()) return {};
  scene_.generator = desc->name;
  scene_.svo.clear();
  scene_.mesh.clear();
  scene_.params = procgen::default_params(*desc);
  rebuild();
  return {};
}

void EditorState::reset_params() {
  const procgen::SceneDesc* desc = procgen::find_scene(scene_.generator);
  if (!desc || !scene_.svo.empty() || !scene_.mesh.empty()) return;
  scene_.params = procgen::default_params(*desc);
  rebuild();
}

Status EditorState::set_mesh(const std::filesystem::path& path, bool solid_fill) {
  if (!is_mesh_path(path.string())) return Error{path.string() + ": not a .gltf or .glb file"};
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return Error{path.string() + ": no such file"};
  bool same = scene_.mesh == path && scene_.solid_fill == solid_fill;
  scene_.mesh = path;
  scene_.solid_fill = solid_fill;
  scene_.generator.clear();
  scene_.svo.clear();
  scene_.params.clear();
  if (!same) {
    // The fit puts the mesh in the middle of the unit cube: look at it whole.
    Camera view = look_at({1.55f, 1.15f, 1.85f}, glm::vec3(0.5f), scene_.fov_y_degrees);
    view.near_plane = scene_.near_plane;
    view.far_plane = scene_.far_plane;
    set_camera(view);
    orbit_.target = glm::vec3(0.5f);
    orbit_.distance = glm::distance(view.position, orbit_.target);
  }
  rebuild();
  return {};
}

Status EditorState::set_param(std::string_view name, glm::vec3 value) {
  const procgen::SceneDesc* desc = procgen::find_scene(scene_.generator);
  if (!desc || !scene_.svo.empty() || !scene_.mesh.empty()) return Error{"set_param: the scene is not a built-in generator"};
  procgen::Params params = scene_.params;
  params[std::string(name)] = value;
  if (Status s = procgen::check_params(*desc, params); !s) return s;
  if (params == scene_.params) return {};
  scene_.params = std::move(params);
  rebuild();
  return {};
}

Status EditorState::set_depth(int depth) {
  if (depth < 1 || depth > OCTARAY_MAX_DEPTH) {
    return Error{"depth must be in 1.." + std::to_string(OCTARAY_MAX_DEPTH) + ", got " + std::to_string(depth)};
  }
  if (depth == scene_.depth) return {};
  scene_.depth = depth;
  rebuild();
  return {};
}

Status EditorState::set_branching(Branching branching) {
  if (branching == scene_.branching) return {};
  scene_.branching = branching;
  rebuild();
  return {};
}

Status EditorState::set_dag(bool dag) {
  if (dag == scene_.dag) return {};
  scene_.dag = dag;
  rebuild();
  return {};
}

void EditorState::rebuild() {
  builder_.start({.generator = scene_.generator, .params = scene_.params, .svo_file = scene_.svo,
                  .mesh_file = scene_.mesh, .solid_fill = scene_.solid_fill, .depth = scene_.depth, .branching = scene_.branching, .dag = scene_.dag,
                  .threads = desc_.build_threads});
}

void EditorState::cancel_build() { builder_.cancel(); }

BuildInfo EditorState::build_info() const {
  BuildInfo info = built_;
  info.running = builder_.busy();
  info.progress = builder_.progress();
  return info;
}

bool EditorState::wait_for_build(double timeout_s) {
  if (!builder_.wait_idle(timeout_s)) return false;
  take_build();
  return built_.error.empty() && svo_ != nullptr;
}

void EditorState::take_build() {
  auto outcome = builder_.take();
  if (!outcome) return;
  if (!outcome->svo) {
    built_.error = outcome->error;
    if (!outcome->cancelled) log(LogLevel::error, "build " + outcome->label + ": " + outcome->error);
    return;
  }
  std::shared_ptr<const Svo> svo = std::move(outcome->svo);
  if (Status s = renderer_->upload(*svo); !s) {
    built_.error = s.error().message;
    return;
  }
  svo_ = std::move(svo);
  built_.error.clear();
  built_.label = outcome->label;
  built_.stats = outcome->stats;
  built_.rebranched = outcome->rebranched;
  built_.mesh = outcome->mesh;
  ++built_.builds_done;
}

// ---- Render settings ----------------------------------------------------------

Status EditorState::set_render_settings(const RenderSettings& settings) {
  if (Status s = check_settings(settings); !s) return s;
  scene_.render = settings;
  return {};
}

Status EditorState::set_resolution_scale(float scale) {
  if (!(scale >= 0.1f && scale <= 2.0f)) return Error{"resolution scale must be in 0.1..2"};
  resolution_scale_ = scale;
  return {};
}

// ---- Camera -------------------------------------------------------------------

Status EditorState::set_fly_desc(const FlyCameraDesc& desc) {
  if (Status s = check_fly_camera_desc(desc); !s) return s;
  fly_.set_desc(desc);
  return {};
}

Status EditorState::set_fov(float degrees) {
  if (!(degrees >= 1.0f && degrees <= 170.0f)) return Error{"fov must be in 1..170 degrees"};
  scene_.fov_y_degrees = degrees;
  return {};
}

void EditorState::update_camera(const CameraInput& input, double dt) {
  if (!keep_level_) {
    fly_.update(input, dt, svo_.get());
    return;
  }
  // FlyCamera takes torques in camera axes; express "pitch about the camera's
  // right, yaw about world up" in them, plus a roll torque against tilt.
  Camera c = fly_.camera();
  glm::vec3 right = camera_right(c);
  glm::vec3 world = right * std::clamp(input.torque.x, -1.0f, 1.0f) +
                    glm::vec3(0.0f, 1.0f, 0.0f) * std::clamp(input.torque.y, -1.0f, 1.0f);
  glm::vec3 local = glm::inverse(c.orientation) * world;
  // right.y > 0: the right side is up; a torque about camera +Z (input -z) rolls it down.
  constexpr float k_righting_gain = 4.0f;
  CameraInput levelled = input;
  levelled.torque = {local.x, local.y, -local.z + k_righting_gain * right.y};
  fly_.update(levelled, dt, svo_.get());
}

void EditorState::begin_orbit() {
  Camera c = camera();
  glm::vec3 back = -camera_forward(c);
  orbit_.target = c.position - back * orbit_.distance;
  orbit_.pitch_degrees = glm::degrees(std::asin(std::clamp(back.y, -1.0f, 1.0f)));
  orbit_.yaw_degrees = glm::degrees(std::atan2(back.x, back.z));
  orbit_.fov_y_degrees = scene_.fov_y_degrees;
}

void EditorState::orbit_drag(float dx_pixels, float dy_pixels) {
  orbit_.drag(dx_pixels, dy_pixels);
  orbit_.fov_y_degrees = scene_.fov_y_degrees;
  set_camera(orbit_.camera());
}

void EditorState::scale_thrust(float steps) {
  FlyCameraDesc d = fly_.desc();
  d.thrust = std::clamp(d.thrust * std::pow(1.15f, steps), 1e-3f, 1e4f);
  fly_.set_desc(d);
}

Camera EditorState::camera() const {
  Camera c = fly_.camera();
  // Level: show the look-at pose of the camera's view direction, exactly what
  // a scene file stores, not the last trace of roll the righting torque is taking out.
  if (keep_level_) c.orientation = look_at(c.position, c.position + camera_forward(c)).orientation;
  c.fov_y_degrees = scene_.fov_y_degrees;
  c.near_plane = scene_.near_plane;
  c.far_plane = scene_.far_plane;
  return c;
}

void EditorState::set_camera(const Camera& camera) { fly_.set_pose(camera); }

Camera EditorState::pose_of(glm::vec3 position, glm::vec3 target) const {
  Camera c = look_at(position, target, scene_.fov_y_degrees);
  c.near_plane = scene_.near_plane;
  c.far_plane = scene_.far_plane;
  return c;
}

void EditorState::add_bookmark(std::string name) {
  Camera c = camera();
  if (name.empty()) name = "view " + std::to_string(scene_.bookmarks.size() + 1);
  scene_.bookmarks.push_back({std::move(name), c.position, c.position + camera_forward(c) * orbit_.distance});
}

Status EditorState::jump_to_bookmark(std::size_t index) {
  if (index >= scene_.bookmarks.size()) return Error{"no bookmark " + std::to_string(index)};
  const Bookmark& b = scene_.bookmarks[index];
  if (!finite(b.position) || !finite(b.target) || b.position == b.target) return Error{"bookmark '" + b.name + "' is degenerate"};
  orbit_.distance = glm::distance(b.position, b.target);
  set_camera(pose_of(b.position, b.target));
  return {};
}

void EditorState::remove_bookmark(std::size_t index) {
  if (index < scene_.bookmarks.size()) scene_.bookmarks.erase(scene_.bookmarks.begin() + static_cast<long>(index));
}

// ---- Frame --------------------------------------------------------------------

void EditorState::poll(double frame_ms) {
  take_build();
  if (!desc_.shader_dir.empty()) {
    auto now = std::chrono::steady_clock::now();
    if (now >= next_shader_check_) {
      next_shader_check_ = now + std::chrono::seconds(1);
      if (shader_watch_.changed()) (void)reload_shaders();
    }
  }
  stats_.gpu = renderer_->stats();
  if (frame_ms > 0.0) {
    if (stats_.frame_ms.size() >= EditorStats::k_history) stats_.frame_ms.erase(stats_.frame_ms.begin());
    stats_.frame_ms.push_back(static_cast<float>(frame_ms));
  }
}

Status EditorState::render_viewport(int framebuffer_width, int framebuffer_height) {
  if (!svo_) return {};
  // The renderer's largest image (16384): a wide window at resolution 2 stays within it.
  int w = std::clamp(static_cast<int>(std::lround(framebuffer_width * resolution_scale_)), 1, 16384);
  int h = std::clamp(static_cast<int>(std::lround(framebuffer_height * resolution_scale_)), 1, 16384);
  if (Status s = renderer_->render(camera(), scene_.render, w, h); !s) return s;
  stats_.viewport_width = w;
  stats_.viewport_height = h;
  return {};
}

Status EditorState::present(int width, int height) {
  if (!svo_ || renderer_->color_texture() == 0) return {};
  return renderer_->present(0, 0, width, height);
}

Status EditorState::reload_shaders() {
  auto fresh = gl::Renderer::create(renderer_desc());
  if (!fresh) {
    shader_error_ = fresh.error().message;
    log(LogLevel::error, "shader reload: " + shader_error_);
    return fresh.error();
  }
  if (svo_) {
    if (Status s = (*fresh)->upload(*svo_); !s) {
      shader_error_ = s.error().message;
      return s;
    }
  }
  renderer_ = std::move(*fresh);
  shader_error_.clear();
  ++shader_reloads_;
  log(LogLevel::info, "shaders reloaded from " + desc_.shader_dir);
  return {};
}

}  // namespace octaray::editor
