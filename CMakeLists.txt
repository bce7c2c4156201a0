cmake_minimum_required(VERSION 3.25)
project(octaray VERSION 0.1.0 DESCRIPTION "Embeddable sparse voxel octree renderer" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# A parent project (add_subdirectory) picks its own build type.
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
include(GNUInstallDirs)

# Under add_subdirectory() only the four libraries build: tests, apps, samples
# and install rules default to on only when octaray is the top-level project.
option(OCTARAY_BUILD_TESTS "Build the test suite and benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(OCTARAY_BUILD_APPS "Build the octaray CLI (and the editor when its libraries exist)" ${PROJECT_IS_TOP_LEVEL})
option(OCTARAY_BUILD_SAMPLES "Build the embedding samples" ${PROJECT_IS_TOP_LEVEL})
option(OCTARAY_INSTALL "Install the libraries, headers and the octaray CMake package" ${PROJECT_IS_TOP_LEVEL})
option(OCTARAY_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(OCTARAY_FUZZ "Build the libFuzzer targets (clang only; see tests/fuzz/gltf_fuzz.cpp)" OFF)

if(OCTARAY_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(OCTARAY_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "OCTARAY_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  # Coverage instrumentation and ASan + UBSan for everything the fuzz targets
  # link; every sanitizer finding ends the run (UBSan would report and go on).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every dependency is a Debian package (.ci/debian-packages.txt).
find_package(glm REQUIRED)
find_package(TBB REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json REQUIRED)

# Warnings and float rules shared by the project's own targets. No FMA
# contraction: the CPU reference must round like the GPU shader does.
add_library(octaray_options INTERFACE)
target_compile_options(octaray_options INTERFACE -Wall -Wextra -Wpedantic -Wno-missing-field-initializers -ffp-contract=off)

if(OCTARAY_BUILD_TESTS)
  enable_testing()
endif()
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
  add_subdirectory(tests)
endif()
if(OCTARAY_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(OCTARAY_INSTALL)
  include(cmake/install.cmake)
endif()
