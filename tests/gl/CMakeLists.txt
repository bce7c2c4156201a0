# GL tier: tests/gl/*.cpp on a headless EGL context (Mesa llvmpipe in CI, the
# EGL device platform on NVIDIA). No context is a failure, never a skip.
file(GLOB OCTARAY_GL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(octaray_gl_tests ${OCTARAY_GL_TESTS})
target_link_libraries(octaray_gl_tests PRIVATE octaray::gl octaray::core octaray::procgen octaray_options
                      octaray_shaders PkgConfig::octaray_epoxy GTest::gtest GTest::gtest_main)
# The gl layer's private headers (shader programs, hit records, frame setup)
# and the CPU tier's generators.
target_include_directories(octaray_gl_tests PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src ${PROJECT_SOURCE_DIR}/tests/cpu)
gtest_discover_tests(octaray_gl_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gl TIMEOUT 300)
