# CPU tier: tests/cpu/*.cpp, one GoogleTest binary, never a GL context.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB OCTARAY_CPU_TESTS CONFIGURE_DEPENDS cpu/*.cpp)
add_executable(octaray_cpu_tests ${OCTARAY_CPU_TESTS})
target_link_libraries(octaray_cpu_tests PRIVATE octaray::core octaray::procgen octaray::import octaray_options GTest::gtest GTest::gtest_main)
target_include_directories(octaray_cpu_tests PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src ${PROJECT_SOURCE_DIR}/shaders)
target_compile_definitions(octaray_cpu_tests PRIVATE OCTARAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(octaray_cpu_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cpu)
add_subdirectory(cli)
add_subdirectory(gl)
add_subdirectory(bench)
add_subdirectory(editor)
