// `octaray bench --streaming`: a fly-through over the streamed terrain.
#pragma once

#include <cstdint>
#include <string>

namespace octaray::cli {

struct StreamBenchOptions {
  int width = 640, height = 360;
  int frames = 600;                 // simulated frames at 60 Hz
  std::uint64_t budget_mib = 256;   // resident chunk trees
  int threads = 2;                  // streaming workers
  std::string backend = "all";      // all (GPU if there is one), cpu, gpu
  std::string json = "octaray-bench.json";
};

int run_stream_bench(const StreamBenchOptions& opt);

}  // namespace octaray::cli
