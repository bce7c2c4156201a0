# GLSL sources shared with the CPU reference. The traversal (traverse.glsl)
# is written in the common subset of GLSL and C++/GLM so one function serves
# both raycasters; the gl layer embeds these files at build time.
add_library(octaray_shaders INTERFACE)
target_include_directories(octaray_shaders INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

# ---- Embedded shaders for octaray::gl --------------------------------------
# Every shader source (and layout.h, which they include as "octaray/layout.h")
# becomes a string in a generated header; octaray_shaders_embedded carries its
# include directory and the build-order dependency.
file(GLOB OCTARAY_SHADER_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*.glsl ${CMAKE_CURRENT_SOURCE_DIR}/*.comp
     ${CMAKE_CURRENT_SOURCE_DIR}/*.vert ${CMAKE_CURRENT_SOURCE_DIR}/*.frag)
set(octaray_layout_h ${PROJECT_SOURCE_DIR}/runtime/include/octaray/layout.h)
set(octaray_embed_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(octaray_embed_header ${octaray_embed_dir}/octaray_embedded_shaders.hpp)
set(octaray_embed_entries "octaray/layout.h=${octaray_layout_h}")
foreach(source IN LISTS OCTARAY_SHADER_SOURCES)
  get_filename_component(name ${source} NAME)
  string(APPEND octaray_embed_entries "|${name}=${source}")
endforeach()
add_custom_command(
  OUTPUT ${octaray_embed_header}
  COMMAND ${CMAKE_COMMAND} -DOUT=${octaray_embed_header} -DENTRIES=${octaray_embed_entries}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  DEPENDS ${OCTARAY_SHADER_SOURCES} ${octaray_layout_h} ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  COMMENT "Embedding shaders"
  VERBATIM)
add_custom_target(octaray_shaders_embed DEPENDS ${octaray_embed_header})
add_library(octaray_shaders_embedded INTERFACE)
target_include_directories(octaray_shaders_embedded INTERFACE ${octaray_embed_dir})
add_dependencies(octaray_shaders_embedded octaray_shaders_embed)
# ---- end of embedded shaders ----------------------------------------------
