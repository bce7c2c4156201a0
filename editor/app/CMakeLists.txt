# octaray-editor: the ImGui editor (GLFW + Dear ImGui 1.86 from libimgui-dev,
# whose libimgui.a holds the GLFW and OpenGL3 backends; GL through libepoxy).
# Public octaray headers and editor/common only.
#
#   octaray_editor_state  the editor without a window or ImGui (EditorState,
#                         background builds, shader watch), so that tests can
#                         drive it in a headless GL context
#   octaray-editor        the window, the panels and the frame loop
find_package(glfw3 3.3 QUIET)
find_package(PkgConfig REQUIRED)
pkg_check_modules(octaray_imgui QUIET IMPORTED_TARGET imgui)
pkg_check_modules(octaray_editor_epoxy QUIET IMPORTED_TARGET epoxy)
find_package(CLI11 QUIET)
if(NOT glfw3_FOUND OR NOT octaray_imgui_FOUND OR NOT octaray_editor_epoxy_FOUND OR NOT CLI11_FOUND)
  message(STATUS "octaray-editor: not built (needs libglfw3-dev, libimgui-dev, libepoxy-dev and libcli11-dev)")
  return()
endif()

add_library(octaray_editor_state STATIC
  editor_state.cpp
  background_build.cpp
  shader_watch.cpp
)
target_include_directories(octaray_editor_state PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(octaray_editor_state PUBLIC octaray::gl octaray::editor_common PRIVATE octaray_options)

add_executable(octaray-editor
  main.cpp
  editor_app.cpp
  file_menu.cpp
  scene_panel.cpp
  render_panel.cpp
  camera_panel.cpp
  stats_panel.cpp
  ui_support.cpp
  input_map.cpp
  screenshot.cpp
  user_config.cpp
)
# imgui before glfw: the static backends in libimgui.a call into GLFW.
target_link_libraries(octaray-editor PRIVATE octaray_editor_state PkgConfig::octaray_imgui glfw
                      PkgConfig::octaray_editor_epoxy CLI11::CLI11 ${CMAKE_DL_LIBS} octaray_options)
target_compile_definitions(octaray-editor PRIVATE GLFW_INCLUDE_NONE OCTARAY_VERSION="${PROJECT_VERSION}")
