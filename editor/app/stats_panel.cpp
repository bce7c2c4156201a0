// The Stats panel: frame time with a plot, GPU time per pass, rays and
// iterations from the GPU counters, tree and memory figures.
#include <algorithm>
#include <cstdio>
#include <numeric>
#include <imgui.h>

#include "panels.hpp"

namespace octaray::editor {
namespace {

double mib(std::uint64_t bytes) { return static_cast<double>(bytes) / (1024.0 * 1024.0); }

void frame_time_plot(const EditorStats& stats) {
  const std::vector<float>& ms = stats.frame_ms;
  if (ms.empty()) {
    ImGui::TextDisabled("no frames yet");
    return;
  }
  // The mean of the latest second or so keeps the number readable.
  std::size_t n = std::min<std::size_t>(ms.size(), 60);
  double mean = std::accumulate(ms.end() - static_cast<long>(n), ms.end(), 0.0) / static_cast<double>(n);
  float peak = *std::max_element(ms.begin(), ms.end());
  char overlay[64];
  std::snprintf(overlay, sizeof overlay, "%.1f fps  %.2f ms", mean > 0 ? 1000.0 / mean : 0.0, mean);
  ImGui::PlotLines("##frame ms", ms.data(), static_cast<int>(ms.size()), 0, overlay, 0.0f, std::max(peak, 1.0f) * 1.1f,
                   ImVec2(ImGui::GetContentRegionAvail().x, 60.0f));
}

void gpu_figures(const EditorStats& stats) {
  const gl::RendererStats& g = stats.gpu;
  ImGui::Text("viewport  %d x %d", stats.viewport_width, stats.viewport_height);
  if (!g.valid) {
    ImGui::TextDisabled("GPU figures: waiting for a finished frame");
    return;
  }
  ImGui::Text("raycast   %.3f ms GPU (frame %llu)", g.raycast_ms, static_cast<unsigned long long>(g.frame_index));
  double pixels = static_cast<double>(stats.viewport_width) * static_cast<double>(stats.viewport_height);
  ImGui::Text("beam      %.3f ms GPU, %.3f steps/pixel", g.beam_ms,
              pixels > 0.0 ? static_cast<double>(g.frame.beam_steps) / pixels : 0.0);
  ImGui::Text("reproject %.3f ms GPU", g.reproject_ms);
  ImGui::Text("present   %.3f ms GPU", g.present_ms);
  ImGui::Text("rays      %llu (all kinds)", static_cast<unsigned long long>(g.frame.rays_cast));
  item_help("Primary, shadow and the short rays that confirm reprojected pixels");
  ImGui::Text("re-cast   %.1f%% in full, %.1f%% short", 100.0 * g.frame.recast_fraction,
              pixels > 0.0 ? 100.0 * static_cast<double>(g.frame.verified_rays) / pixels : 0.0);
  item_help("Pixels cast in full, and pixels reprojected from the previous frame and confirmed by a short ray");
  // Some drivers (llvmpipe) time a compute dispatch as ~0 ms; then the
  // frame time gives a lower bound instead.
  if (g.raycast_ms > 1e-3) {
    ImGui::Text("speed     %.2f Mrays/s", g.frame.mrays_per_s);
  } else if (!stats.frame_ms.empty() && stats.frame_ms.back() > 0.0f) {
    ImGui::Text("speed     >= %.2f Mrays/s (per frame time)",
                static_cast<double>(g.frame.rays_cast) / (stats.frame_ms.back() * 1000.0));
  }
  ImGui::Text("per ray   %.2f iterations", g.frame.mean_iterations);
  ImGui::Text("GPU mem   %.2f MiB nodes + %.2f MiB frame", mib(g.node_buffer_bytes), mib(g.frame_buffer_bytes));
  if (g.node_pages > 1) {
    ImGui::Text("          the tree in %u %s", g.node_pages, g.node_textures ? "buffer textures" : "storage pages");
  }
}

void tree_figures(const BuildInfo& info) {
  ImGui::Text("tree      %s", info.label.empty() ? "-" : info.label.c_str());
  ImGui::Text("nodes     %llu (%.2f MiB)", static_cast<unsigned long long>(info.stats.nodes), mib(info.stats.bytes));
  ImGui::Text("%s %.1f ms, builder peak %.1f MiB", info.rebranched ? "rebranch " : "build    ", info.stats.wall_ms,
              mib(info.stats.peak_builder_bytes));
  if (info.stats.shared_blocks > 0) {
    ImGui::Text("DAG       %llu child blocks shared", static_cast<unsigned long long>(info.stats.shared_blocks));
  }
}

}  // namespace

void draw_stats_panel(EditorState& state, UiState& ui) {
  if (!ui.show_stats) return;
  place_panel(true, 1, 0.62f, 1.0f, 330.0f);
  if (!ImGui::Begin("Stats", &ui.show_stats)) {
    ImGui::End();
    return;
  }
  frame_time_plot(state.stats());
  gpu_figures(state.stats());
  tree_figures(state.build_info());
  ImGui::End();
}

}  // namespace octaray::editor
