# octaray::core: SVO format, Morton builder, CPU raycaster, camera, file I/O.
# Depends on the C++ standard library, GLM and oneTBB only.
add_library(octaray_core
  src/payload.cpp
  src/morton.cpp
  src/log.cpp
  src/svo.cpp
  src/svo_file.cpp
  src/svo_file_v1.cpp
  src/surface_voxels.cpp
  src/builder.cpp
  src/child_blocks.cpp
  src/rebranch.cpp
  src/camera.cpp
  src/camera_path.cpp
  src/frame_params.cpp
  src/cpu_raycaster.cpp
  src/fly_camera.cpp
  src/atomic_file.cpp
  src/json_check.cpp
  src/world.cpp
  src/world_draw.cpp
  src/world_raycaster.cpp
  src/chunk_streamer.cpp
)
add_library(octaray::core ALIAS octaray_core)
# Build-only helpers (warnings, shader sources, header-only JSON) are linked
# through $<BUILD_INTERFACE:>, so the installed package does not need them
# (cmake/install.cmake).
target_include_directories(octaray_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> PRIVATE src)
target_link_libraries(octaray_core PUBLIC glm::glm TBB::tbb Threads::Threads
                      PRIVATE $<BUILD_INTERFACE:octaray_options> $<BUILD_INTERFACE:octaray_shaders>
                              $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
target_compile_definitions(octaray_core PUBLIC GLM_FORCE_XYZW_ONLY)
target_compile_features(octaray_core PUBLIC cxx_std_20)

# octaray::import: images and glTF meshes (tinygltf, stb_image: header-only).
# Image files go through OpenImageIO in a module, liboctaray_oiio.so, that
# octaray::import loads on the first image read or write: OpenImageIO's ~260
# shared libraries cost every process ~0.3 s and ~120 MB at start
# (src/import/image_codec.hpp). Whatever links octaray::import gets the
# module's folder as its RUNPATH (here: the build tree's lib/octaray; after
# install: the package's, see cmake/octaray_config.cmake.in).
# Debian's OpenImageIO CMake config wants optional tools and OpenCV; pkg-config does not.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OpenImageIO REQUIRED IMPORTED_TARGET OpenImageIO)
# Under the sanitizers the codec is linked in instead: LeakSanitizer's exit
# scan crashed now and then ("Tracer caught signal 11") in processes that
# had dlopen()ed OpenImageIO's libraries.
if(OCTARAY_SANITIZE OR OCTARAY_FUZZ)
  set(OCTARAY_CODEC_ON_DEMAND OFF)
else()
  set(OCTARAY_CODEC_ON_DEMAND ON)
endif()
set(OCTARAY_CODEC_ON_DEMAND ${OCTARAY_CODEC_ON_DEMAND} PARENT_SCOPE)
set(OCTARAY_CODEC_DIR ${PROJECT_BINARY_DIR}/lib/octaray)
if(OCTARAY_CODEC_ON_DEMAND)
  add_library(octaray_oiio MODULE src/import/oiio_codec.cpp)
  set_target_properties(octaray_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${OCTARAY_CODEC_DIR}
                                                CXX_VISIBILITY_PRESET hidden)
  target_link_libraries(octaray_oiio PRIVATE PkgConfig::OpenImageIO octaray_options)
endif()
add_library(octaray_import
  src/import/image_io.cpp
  src/import/accessor_view.cpp
  src/import/gltf_image_decoder.cpp
  src/import/gltf_loader.cpp
  src/import/gltf_material_reader.cpp
  src/import/gltf_scene_reader.cpp
  src/import/mesh_generator.cpp
  src/import/mesh_texture.cpp
  src/import/mesh_topology.cpp
  src/import/path_parity.cpp
  src/import/tinygltf_impl.cpp
  src/import/triangle_octree.cpp
)
add_library(octaray::import ALIAS octaray_import)
target_include_directories(octaray_import PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> PRIVATE src)
target_link_libraries(octaray_import PUBLIC octaray::core ${CMAKE_DL_LIBS} PRIVATE $<BUILD_INTERFACE:octaray_options>)
if(OCTARAY_CODEC_ON_DEMAND)
  target_link_options(octaray_import INTERFACE $<BUILD_INTERFACE:-Wl,-rpath,${OCTARAY_CODEC_DIR}>)
  add_dependencies(octaray_import octaray_oiio)
else()
  target_sources(octaray_import PRIVATE src/import/oiio_codec.cpp)
  target_link_libraries(octaray_import PRIVATE PkgConfig::OpenImageIO)
  target_compile_definitions(octaray_import PRIVATE OCTARAY_CODEC_LINKED=1)
endif()

# ---- octaray::gl: GPU raycaster, GPU stats, headless EGL context -----------
# GL calls live only in this target. It is part of the runtime, so it shares
# core's private frame setup (src/frame_params.hpp) with the CPU reference,
# and the shaders embedded by shaders/embed.cmake. libepoxy loads GL and EGL.
pkg_check_modules(octaray_epoxy REQUIRED IMPORTED_TARGET GLOBAL epoxy)
add_library(octaray_gl
  src/gl/debug_output.cpp
  src/gl/gl_object.cpp
  src/gl/gl_state.cpp
  src/gl/gpu_timeline.cpp
  src/gl/headless_context.cpp
  src/gl/node_pages.cpp
  src/gl/node_pool.cpp
  src/gl/renderer.cpp
  src/gl/shader_files.cpp
  src/gl/shader_program.cpp
  src/gl/shader_source.cpp
)
add_library(octaray::gl ALIAS octaray_gl)
target_include_directories(octaray_gl PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> PRIVATE src)
target_link_libraries(octaray_gl PUBLIC octaray::core
                      PRIVATE PkgConfig::octaray_epoxy $<BUILD_INTERFACE:octaray_options> $<BUILD_INTERFACE:octaray_shaders>
                              $<BUILD_INTERFACE:octaray_shaders_embedded>)
# ---- end of octaray::gl -----------------------------------------------------
