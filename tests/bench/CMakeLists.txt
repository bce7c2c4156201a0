# Benchmarks (Google Benchmark): timings go here, never into test assertions.
find_package(benchmark REQUIRED)
add_executable(octaray_bench bench_main.cpp)
target_link_libraries(octaray_bench PRIVATE octaray::core octaray::procgen benchmark::benchmark octaray_options)
