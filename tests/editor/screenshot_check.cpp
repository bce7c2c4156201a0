// Checks an editor screenshot: the size, and that the viewport region (the
// middle of the window, below the menu and the collapsed panels) shows a
// scene: many distinct colours, and no single colour (the sky) everywhere.
//
//   editor_screenshot_check shot.png WIDTH HEIGHT
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "octaray/image_io.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s IMAGE WIDTH HEIGHT\n", argv[0]);
    return 2;
  }
  auto image = octaray::load_image(argv[1]);
  if (!image) {
    std::fprintf(stderr, "%s\n", image.error().message.c_str());
    return 1;
  }
  int want_w = std::atoi(argv[2]), want_h = std::atoi(argv[3]);
  if (image->width != want_w || image->height != want_h) {
    std::fprintf(stderr, "%s: %dx%d, expected %dx%d\n", argv[1], image->width, image->height, want_w, want_h);
    return 1;
  }
  // The middle half across, from a quarter down to near the bottom.
  int x0 = want_w / 4, x1 = want_w * 3 / 4, y0 = want_h / 4, y1 = want_h * 95 / 100;
  std::map<unsigned, int> counts;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      glm::vec3 c = image->rgb[static_cast<std::size_t>(y) * want_w + x];
      unsigned key = 0;
      for (int i = 0; i < 3; ++i) key = key * 256 + static_cast<unsigned>(std::lround(octaray::linear_to_srgb(c[i]) * 255.0f));
      ++counts[key];
    }
  }
  int total = (x1 - x0) * (y1 - y0);
  auto top = std::max_element(counts.begin(), counts.end(), [](auto& a, auto& b) { return a.second < b.second; });
  double top_share = static_cast<double>(top->second) / total;
  std::printf("%s: %zu distinct colours in the viewport region; the most common (#%06x) covers %.1f%%\n", argv[1],
              counts.size(), top->first, 100.0 * top_share);
  if (counts.size() < 200) {
    std::fprintf(stderr, "too few colours: the viewport shows no scene\n");
    return 1;
  }
  if (top_share > 0.6) {
    std::fprintf(stderr, "one colour covers %.1f%% of the viewport: sky (or blank) everywhere\n", 100.0 * top_share);
    return 1;
  }
  return 0;
}
