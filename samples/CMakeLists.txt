# Embedding samples: one file each, public headers only.
add_executable(00_headless_png 00_headless_png/main.cpp)
target_link_libraries(00_headless_png PRIVATE octaray::gl octaray::procgen octaray::import octaray_options)
add_executable(02_ecs_world 02_ecs_world/main.cpp)
target_link_libraries(02_ecs_world PRIVATE octaray::gl octaray::procgen octaray::import octaray_options)
add_executable(03_custom_generator 03_custom_generator/main.cpp)
target_link_libraries(03_custom_generator PRIVATE octaray::core octaray::import octaray_options)

find_package(glfw3 QUIET)
find_package(PkgConfig QUIET)
if(glfw3_FOUND AND PkgConfig_FOUND)
  pkg_check_modules(OCTARAY_SAMPLE_EPOXY QUIET IMPORTED_TARGET epoxy)
  if(OCTARAY_SAMPLE_EPOXY_FOUND)
    add_executable(01_embed_glfw 01_embed_glfw/main.cpp)
    target_link_libraries(01_embed_glfw PRIVATE octaray::gl octaray::procgen glfw PkgConfig::OCTARAY_SAMPLE_EPOXY octaray_options)
  endif()
endif()

# Smoke tests: the samples run as a user would run them.
if(OCTARAY_BUILD_TESTS)
  add_test(NAME sample.00_headless_png COMMAND 00_headless_png ${CMAKE_CURRENT_BINARY_DIR}/headless.png)
  set_tests_properties(sample.00_headless_png PROPERTIES LABELS gl TIMEOUT 300)
  # GL when a context can be made, else its CPU fallback: it passes either way.
  add_test(NAME sample.02_ecs_world COMMAND 02_ecs_world ${CMAKE_CURRENT_BINARY_DIR}/ecs_world.png --frames 4)
  set_tests_properties(sample.02_ecs_world PROPERTIES LABELS gl TIMEOUT 300)
  add_test(NAME sample.03_custom_generator COMMAND 03_custom_generator ${CMAKE_CURRENT_BINARY_DIR}/custom_generator.png)
  set_tests_properties(sample.03_custom_generator PROPERTIES LABELS cpu TIMEOUT 300)
  find_program(OCTARAY_XVFB_RUN xvfb-run)
  if(TARGET 01_embed_glfw AND OCTARAY_XVFB_RUN)
    add_test(NAME sample.01_embed_glfw COMMAND ${OCTARAY_XVFB_RUN} -a -s "-screen 0 1280x800x24" $<TARGET_FILE:01_embed_glfw> --frames 5)
    # GLFW unloads the GL driver at exit; LeakSanitizer then reports its last
    # allocations in "<unknown module>", so leak checking is off for this one.
    set_tests_properties(sample.01_embed_glfw PROPERTIES LABELS gl TIMEOUT 300
                         ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::detect_leaks=0")
  endif()
endif()
