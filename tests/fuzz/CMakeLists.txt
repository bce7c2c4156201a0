# libFuzzer targets, built only with -DOCTARAY_FUZZ=ON (clang); never part of
# the default build or of ctest. Commands: see the top of gltf_fuzz.cpp.
add_executable(octaray_gltf_fuzz gltf_fuzz.cpp)
target_link_libraries(octaray_gltf_fuzz PRIVATE octaray::import octaray_options)
target_link_options(octaray_gltf_fuzz PRIVATE -fsanitize=fuzzer)

add_executable(octaray_svo_fuzz svo_fuzz.cpp)
target_link_libraries(octaray_svo_fuzz PRIVATE octaray::core octaray_options)
target_link_options(octaray_svo_fuzz PRIVATE -fsanitize=fuzzer)

# Scene files: the parser is in editor/common, so only with the apps.
if(TARGET octaray_editor_common)
  add_executable(octaray_scene_fuzz scene_fuzz.cpp)
  target_link_libraries(octaray_scene_fuzz PRIVATE octaray::editor_common octaray::procgen octaray_options)
  target_link_options(octaray_scene_fuzz PRIVATE -fsanitize=fuzzer)
endif()
