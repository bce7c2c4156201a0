# libFuzzer targets, built only with -DOCTARAY_FUZZ=ON (clang); never part of
# the default build or of ctest. Commands: see the top of gltf_fuzz.cpp.
add_executable(octaray_gltf_fuzz gltf_fuzz.cpp)
target_link_libraries(octaray_gltf_fuzz PRIVATE octaray::import octaray_options)
target_link_options(octaray_gltf_fuzz PRIVATE -fsanitize=fuzzer)

add_executable(octaray_svo_fuzz svo_fuzz.cpp)
target_link_libraries(octaray_svo_fuzz PRIVATE octaray::core octaray_options)
target_link_options(octaray_svo_fuzz PRIVATE -fsanitize=fuzzer)
