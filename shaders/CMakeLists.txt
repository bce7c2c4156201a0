# GLSL sources shared with the CPU reference. The traversal (traverse.glsl)
# is written in the common subset of GLSL and C++/GLM so one function serves
# both raycasters; the gl layer embeds these files at build time.
add_library(octaray_shaders INTERFACE)
target_include_directories(octaray_shaders INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
