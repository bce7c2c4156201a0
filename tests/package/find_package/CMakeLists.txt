# Consumer of an installed octaray: cmake -DCMAKE_PREFIX_PATH=<install prefix>.
# No C++ standard set here: octaray::core asks for C++20 itself.
cmake_minimum_required(VERSION 3.25)
project(octaray_find_package_consumer LANGUAGES CXX)

find_package(octaray 0.1 REQUIRED)
message(STATUS "octaray ${octaray_VERSION} from ${octaray_DIR}")

add_executable(package_consumer main.cpp)
target_link_libraries(package_consumer PRIVATE octaray::core octaray::procgen octaray::gl octaray::import)
