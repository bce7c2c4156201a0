# The `octaray` command-line tool: build and inspect .svo files headless.
# Public headers only (through octaray_editor_common).
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

add_executable(octaray
  main.cpp
  cli_support.cpp
  build_command.cpp
  info_command.cpp
  render_command.cpp
  bench_command.cpp
  stream_bench.cpp
)
target_link_libraries(octaray PRIVATE octaray::editor_common octaray::gl CLI11::CLI11 nlohmann_json::nlohmann_json octaray_options)
target_compile_definitions(octaray PRIVATE OCTARAY_VERSION="${PROJECT_VERSION}")
