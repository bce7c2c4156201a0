#include "editor_app.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <epoxy/gl.h>
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include "editor_state.hpp"
#include "input_map.hpp"
#include "panels.hpp"
#include "screenshot.hpp"
#include "user_config.hpp"

namespace octaray::editor {
namespace {

std::string glfw_error() {
  const char* description = nullptr;
  glfwGetError(&description);
  return description ? description : "no reason given";
}

int fail(const std::string& message) {
  std::fprintf(stderr, "octaray-editor: %s\n", message.c_str());
  return 1;
}

// Owns the window and the ImGui context; tears them down in order.
class EditorApp {
 public:
  explicit EditorApp(const EditorOptions& options) : options_(options), scripted_(options.frames > 0) {}
  ~EditorApp();
  // Window, GL context, EditorState, ImGui. "" on success, else the error.
  std::string init();
  int run();

 private:
  WindowSize initial_size() const;
  // One frame; false once the loop should end (exit_code_ says how).
  bool frame(double dt);
  bool scripted_step();
  void take_requested_screenshot(int fb_width, int fb_height);

  EditorOptions options_;
  bool scripted_;
  std::filesystem::path config_dir_;
  std::string ini_path_;  // ImGui keeps the pointer: must outlive the context
  GLFWwindow* window_ = nullptr;
  bool glfw_ready_ = false, imgui_ready_ = false;
  std::unique_ptr<EditorState> state_;
  UiState ui_;
  InputMap input_;
  long long frame_index_ = 0;
  long long shot_frame_ = -1;       // frame at whose end ui_.screenshot_path is written
  int counted_frames_ = 0;          // scripted: frames drawn since the first tree arrived
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  int exit_code_ = 0;
};

EditorApp::~EditorApp() {
  if (imgui_ready_) {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();  // writes imgui.ini (interactive runs)
  }
  state_.reset();  // GL objects go while the context is current
  if (window_ && !scripted_) {
    WindowSize size;
    glfwGetWindowSize(window_, &size.width, &size.height);
    save_window_size(config_dir_, size);
  }
  if (window_) glfwDestroyWindow(window_);
  if (glfw_ready_) glfwTerminate();
}

WindowSize EditorApp::initial_size() const {
  WindowSize size;
  if (!scripted_) size = load_window_size(config_dir_).value_or(size);
  if (options_.width > 0) size.width = options_.width;
  if (options_.height > 0) size.height = options_.height;
  return size;
}

std::string EditorApp::init() {
  if (!scripted_) config_dir_ = config_dir();
  // A bad scene file is reported before any window flashes up.
  if (!options_.scene.empty()) {
    if (auto scene = load_scene_file(options_.scene); !scene) return scene.error().message;
  }
  if (!glfwInit()) {
    return "cannot start GLFW: " + glfw_error() +
           " (no display? set DISPLAY, or run headless under xvfb-run -a -s \"-screen 0 1280x800x24\")";
  }
  glfw_ready_ = true;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  WindowSize size = initial_size();
  window_ = glfwCreateWindow(size.width, size.height, "octaray editor", nullptr, nullptr);
  if (!window_) return "cannot open a window with an OpenGL 4.5 core context: " + glfw_error();
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(scripted_ ? 0 : 1);

  auto state = EditorState::create({.shader_dir = options_.shader_dir});
  if (!state) return state.error().message;
  state_ = std::move(*state);
  if (Status s = state_->set_resolution_scale(options_.resolution_scale); !s) return s.error().message;
  Status opened = options_.scene.empty() ? state_->new_scene() : state_->open_scene(options_.scene);
  if (!opened) return opened.error().message;

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  if (!config_dir_.empty()) ini_path_ = (config_dir_ / "imgui.ini").string();
  io.IniFilename = ini_path_.empty() ? nullptr : ini_path_.c_str();
  ImGui::StyleColorsDark();
  ImGui::GetStyle().Colors[ImGuiCol_WindowBg].w = 0.88f;  // a hint of the scene behind the panels
  imgui_ready_ = ImGui_ImplGlfw_InitForOpenGL(window_, true) && ImGui_ImplOpenGL3_Init("#version 450");
  if (!imgui_ready_) return "cannot initialise Dear ImGui's GLFW/OpenGL3 backends";
  return {};
}

int EditorApp::run() {
  double last = glfwGetTime();
  while (!ui_.quit) {
    glfwPollEvents();
    if (glfwWindowShouldClose(window_)) {  // the window's close button: asks first when unsaved
      glfwSetWindowShouldClose(window_, GLFW_FALSE);
      if (scripted_) break;
      request(*state_, ui_, UiState::Action::quit);
      if (ui_.quit) break;
    }
    double now = glfwGetTime();
    double dt = now - last;
    last = now;
    if (!frame(dt)) break;
  }
  return exit_code_;
}

bool EditorApp::frame(double dt) {
  state_->poll(frame_index_ > 0 ? dt * 1000.0 : 0.0);
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  input_.apply(window_, *state_, ui_, dt);
  draw_main_menu(*state_, ui_);
  draw_scene_panel(*state_, ui_);
  draw_render_panel(*state_, ui_);
  draw_camera_panel(*state_, ui_);
  draw_stats_panel(*state_, ui_);
  ImGui::Render();

  int fb_width = 0, fb_height = 0;
  glfwGetFramebufferSize(window_, &fb_width, &fb_height);
  glViewport(0, 0, fb_width, fb_height);
  glClearColor(0.09f, 0.1f, 0.12f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  if (fb_width > 0 && fb_height > 0) {
    Status s = state_->render_viewport(fb_width, fb_height);
    if (s) s = state_->present(fb_width, fb_height);
    if (!s && scripted_) {
      exit_code_ = fail(s.error().message);
      return false;
    }
    ui_.report(s);
  }
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

  bool go_on = scripted_ ? scripted_step() : true;
  if (!ui_.screenshot_path.empty() && shot_frame_ < 0) shot_frame_ = frame_index_ + 1;  // after the dialog is gone
  if (shot_frame_ == frame_index_) take_requested_screenshot(fb_width, fb_height);
  glfwSwapBuffers(window_);
  ++frame_index_;
  return go_on;
}

// Counts frames once the first tree is on screen; at the last one asks for
// the screenshot (taken before this frame's swap).
bool EditorApp::scripted_step() {
  BuildInfo info = state_->build_info();
  if (!state_->has_volume()) {
    double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (!info.running && !info.error.empty()) {
      exit_code_ = fail("build failed: " + info.error);
      return false;
    }
    if (waited > options_.build_timeout_s) {
      exit_code_ = fail("the first build took longer than " + std::to_string(options_.build_timeout_s) + " s");
      return false;
    }
    return true;
  }
  if (++counted_frames_ < options_.frames) return true;
  if (!options_.screenshot.empty()) {
    ui_.screenshot_path = options_.screenshot.string();
    shot_frame_ = frame_index_;
  }
  return false;
}

void EditorApp::take_requested_screenshot(int fb_width, int fb_height) {
  std::string path = std::move(ui_.screenshot_path);
  ui_.screenshot_path.clear();
  shot_frame_ = -1;
  Status s = save_screenshot(path, fb_width, fb_height);
  if (scripted_) {
    if (!s) exit_code_ = fail(s.error().message);
    else std::printf("%s: %dx%d screenshot after %d frames\n", path.c_str(), fb_width, fb_height, counted_frames_);
  } else if (ui_.report(s)) {
    ui_.inform("screenshot " + path);
  }
}

}  // namespace

int run_editor(const EditorOptions& options) {
  EditorApp app(options);
  if (std::string error = app.init(); !error.empty()) return fail(error);
  return app.run();
}

}  // namespace octaray::editor
