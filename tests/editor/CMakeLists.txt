# Editor tests (ctest label "editor"):
#   octaray_editor_tests  EditorState in a headless EGL context, through the
#                         setters the panels call; the saved scene file against
#                         the `octaray render` CLI
#   editor.screenshot     a scripted octaray-editor run in a real window under
#                         Xvfb (only where xvfb-run exists at configure time)
#   editor.no_display / editor.bad_scene_file  clear errors, no window needed
if(NOT TARGET octaray-editor OR NOT TARGET octaray)
  return()  # no GLFW/ImGui, or OCTARAY_BUILD_APPS=OFF
endif()

set(data ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${work})

add_executable(octaray_editor_tests editor_state_test.cpp)
target_link_libraries(octaray_editor_tests PRIVATE octaray_editor_state octaray::import octaray_options
                      GTest::gtest GTest::gtest_main)
target_compile_definitions(octaray_editor_tests PRIVATE OCTARAY_CLI="$<TARGET_FILE:octaray>" OCTARAY_TEST_DATA="${data}"
                           OCTARAY_TEST_WORK="${work}" OCTARAY_SHADER_DIR="${PROJECT_SOURCE_DIR}/shaders")
add_dependencies(octaray_editor_tests octaray)
gtest_discover_tests(octaray_editor_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS editor TIMEOUT 300)

# Errors that come before any window.
add_test(NAME editor.no_display COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY
                                        $<TARGET_FILE:octaray-editor> --frames 1)
set_tests_properties(editor.no_display PROPERTIES LABELS editor TIMEOUT 60 WILL_FAIL FALSE
                     PASS_REGULAR_EXPRESSION "cannot start GLFW.*xvfb-run")
add_test(NAME editor.bad_scene_file COMMAND $<TARGET_FILE:octaray-editor> ${data}/bad_bookmark.json --frames 1)
set_tests_properties(editor.bad_scene_file PROPERTIES LABELS editor TIMEOUT 60
                     PASS_REGULAR_EXPRESSION "bad_bookmark.json: camera.bookmarks\\[0\\].fov: unknown key")

find_program(OCTARAY_XVFB_RUN xvfb-run)
if(OCTARAY_XVFB_RUN)
  add_executable(editor_screenshot_check screenshot_check.cpp)
  target_link_libraries(editor_screenshot_check PRIVATE octaray::import octaray_options)
  add_test(NAME editor.screenshot
           COMMAND ${CMAKE_COMMAND} -DXVFB_RUN=${OCTARAY_XVFB_RUN} -DEDITOR=$<TARGET_FILE:octaray-editor>
                   -DCHECK=$<TARGET_FILE:editor_screenshot_check> -DSCENE=${data}/csg7.json -DOUT=${work}/shot.png
                   -DWIDTH=640 -DHEIGHT=400 -DFRAMES=30 -P ${CMAKE_CURRENT_SOURCE_DIR}/screenshot.cmake)
  # The GL driver that Xvfb's GLX loads is unloaded when the window closes, so
  # LeakSanitizer cannot read its last allocations (112 bytes in "<unknown
  # module>"); leak checking stays on for every test that keeps the driver.
  set_tests_properties(editor.screenshot PROPERTIES LABELS editor TIMEOUT 300
                       ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::detect_leaks=0")
else()
  message(STATUS "editor.screenshot: not registered (xvfb-run not found; apt install xvfb xauth)")
endif()
