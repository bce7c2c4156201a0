# Install rules and the `octaray` CMake package (included from the top-level
# CMakeLists.txt when OCTARAY_INSTALL is on). After `cmake --install`,
# find_package(octaray) gives octaray::core, octaray::gl, octaray::import and
# octaray::procgen; the layout under the prefix:
#   include/octaray/**                  public headers (procgen's in octaray/procgen/)
#   lib/liboctaray_*.a                  the libraries
#   lib/octaray/liboctaray_oiio.so      the image codec octaray::import loads on first use
#   lib/cmake/octaray/                  octarayConfig.cmake, ConfigVersion, Targets
include(CMakePackageConfigHelpers)

set(octaray_package_dir ${CMAKE_INSTALL_LIBDIR}/cmake/octaray)
set(octaray_libraries octaray_core octaray_gl octaray_import octaray_procgen)
foreach(library IN LISTS octaray_libraries)
  string(REPLACE "octaray_" "" export_name ${library})
  set_target_properties(${library} PROPERTIES EXPORT_NAME ${export_name})
endforeach()

install(TARGETS ${octaray_libraries} EXPORT octarayTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET octaray_oiio)
  install(TARGETS octaray_oiio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/octaray)
endif()
# Only the two public include trees; runtime/src and the shaders stay private.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/runtime/include/ ${PROJECT_SOURCE_DIR}/procgen/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h" PATTERN "*.hpp")
install(EXPORT octarayTargets NAMESPACE octaray:: DESTINATION ${octaray_package_dir})

# The config recreates what the static libraries' link interface names
# (cmake/octaray_config.cmake.in). 0.x: a minor version may break the API.
set(OCTARAY_CODEC_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/octaray)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/octaray_config.cmake.in
                              ${PROJECT_BINARY_DIR}/package/octarayConfig.cmake
                              INSTALL_DESTINATION ${octaray_package_dir}
                              PATH_VARS OCTARAY_CODEC_INSTALL_DIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/package/octarayConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/package/octarayConfig.cmake
              ${PROJECT_BINARY_DIR}/package/octarayConfigVersion.cmake
        DESTINATION ${octaray_package_dir})
