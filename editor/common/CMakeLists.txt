# octaray_editor_common: what the CLI and the editor share (scene sources and
# parameter syntax). Public octaray headers only.
find_package(nlohmann_json REQUIRED)
add_library(octaray_editor_common STATIC scene_source.cpp scene_file.cpp)
add_library(octaray::editor_common ALIAS octaray_editor_common)
target_include_directories(octaray_editor_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(octaray_editor_common PUBLIC octaray::core octaray::procgen octaray::import PRIVATE nlohmann_json::nlohmann_json octaray_options)
