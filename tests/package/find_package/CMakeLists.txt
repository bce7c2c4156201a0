# Consumer of an installed octaray: cmake -DCMAKE_PREFIX_PATH=<install prefix>.
# No C++ standard set here: octaray::core asks for C++20 itself.
cmake_minimum_required(VERSION 3.25)
project(octaray_find_package_consumer LANGUAGES CXX)

find_package(octaray 0.1 REQUIRED)
message(STATUS "octaray ${octaray_VERSION} from ${octaray_DIR}")

add_executable(package_consumer main.cpp)
target_link_libraries(package_consumer PRIVATE octaray::core octaray::procgen octaray::gl octaray::import)
# A strict consumer: the public headers and the designated initialisers the
# README shows compile without a warning (GCC warns of members with no
# default initialiser that a designated list leaves out).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(package_consumer PRIVATE -Wall -Wextra -Werror)
endif()
