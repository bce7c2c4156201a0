# libFuzzer targets, built only with -DOCTARAY_FUZZ=ON (clang); never part of
# the default build or of ctest. Commands: see the top of each target's file.
function(octaray_fuzz_target name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN} octaray_options)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

octaray_fuzz_target(octaray_gltf_fuzz gltf_fuzz.cpp octaray::import)
octaray_fuzz_target(octaray_svo_fuzz svo_fuzz.cpp octaray::core)
octaray_fuzz_target(octaray_camera_path_fuzz camera_path_fuzz.cpp octaray::core)
# Scene files: the parser is in editor/common, so only with the apps.
if(TARGET octaray_editor_common)
  octaray_fuzz_target(octaray_scene_fuzz scene_fuzz.cpp octaray::editor_common octaray::procgen)
endif()
