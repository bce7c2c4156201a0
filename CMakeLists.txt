cmake_minimum_required(VERSION 3.25)
project(octaray VERSION 0.1.0 DESCRIPTION "Embeddable sparse voxel octree renderer" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(OCTARAY_BUILD_TESTS "Build the test suite and benchmarks" ON)
option(OCTARAY_BUILD_APPS "Build the octaray CLI (and the editor when its libraries exist)" ON)
option(OCTARAY_BUILD_SAMPLES "Build the embedding samples" ON)
option(OCTARAY_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(OCTARAY_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every dependency is a Debian package (.ci/debian-packages.txt).
find_package(glm REQUIRED)
find_package(TBB REQUIRED)
find_package(Threads REQUIRED)

# Warnings and float rules shared by the project's own targets. No FMA
# contraction: the CPU reference must round like the GPU shader does.
add_library(octaray_options INTERFACE)
target_compile_options(octaray_options INTERFACE -Wall -Wextra -Wpedantic -Wno-missing-field-initializers -ffp-contract=off)

add_subdirectory(shaders)
add_subdirectory(runtime)
add_subdirectory(procgen)
if(OCTARAY_BUILD_APPS)
  add_subdirectory(editor)
endif()
if(OCTARAY_BUILD_SAMPLES)
  add_subdirectory(samples)
endif()
if(OCTARAY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
