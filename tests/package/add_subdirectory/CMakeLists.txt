# Consumer that builds octaray from source as a subproject:
# cmake -DOCTARAY_SOURCE_DIR=<octaray checkout>. Same program as find_package/.
cmake_minimum_required(VERSION 3.25)
project(octaray_add_subdirectory_consumer LANGUAGES CXX)

set(OCTARAY_SOURCE_DIR "" CACHE PATH "The octaray source tree")
if(NOT EXISTS ${OCTARAY_SOURCE_DIR}/CMakeLists.txt)
  message(FATAL_ERROR "OCTARAY_SOURCE_DIR='${OCTARAY_SOURCE_DIR}' is not an octaray source tree")
endif()
add_subdirectory(${OCTARAY_SOURCE_DIR} octaray)

# Not the top-level project: only the libraries, no tests, apps, samples or
# install rules.
foreach(target octaray_cpu_tests octaray_gl_tests octaray_bench octaray octaray-editor
               octaray_editor_common 00_headless_png)
  if(TARGET ${target})
    message(FATAL_ERROR "octaray under add_subdirectory() defined '${target}'")
  endif()
endforeach()
foreach(option OCTARAY_BUILD_TESTS OCTARAY_BUILD_APPS OCTARAY_BUILD_SAMPLES OCTARAY_INSTALL)
  if(${option})
    message(FATAL_ERROR "octaray under add_subdirectory(): ${option} is on")
  endif()
endforeach()

add_executable(package_consumer ${CMAKE_CURRENT_SOURCE_DIR}/../find_package/main.cpp)
target_link_libraries(package_consumer PRIVATE octaray::core octaray::procgen octaray::gl octaray::import)
# A strict consumer: the public headers and the designated initialisers the
# README shows compile without a warning (GCC warns of members with no
# default initialiser that a designated list leaves out).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(package_consumer PRIVATE -Wall -Wextra -Werror)
endif()
