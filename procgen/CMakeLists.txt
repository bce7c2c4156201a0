# octaray::procgen: pure, seeded generator functions (SDFs, CSG, noise
# terrain, fractals) and the built-in scenes. Uses core's public voxel types.
file(GLOB OCTARAY_PROCGEN_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(octaray_procgen ${OCTARAY_PROCGEN_SOURCES})
add_library(octaray::procgen ALIAS octaray_procgen)
target_include_directories(octaray_procgen PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> PRIVATE src)
target_link_libraries(octaray_procgen PUBLIC octaray::core PRIVATE $<BUILD_INTERFACE:octaray_options>)
