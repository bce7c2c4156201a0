// `octaray info`: validate an .svo file and describe it (header, per-level
// nodes/leaves/bytes, solid volume), as a table or JSON.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "cli_support.hpp"
#include "commands.hpp"
#include "octaray/svo_file.hpp"

namespace octaray::cli {
namespace {

struct InfoOptions {
  std::string file;
  bool json = false;
};

// One row per tree level; bytes are what that level's child blocks occupy
// in the node buffer (level 0: the root's child word at branching 8).
struct LevelRow {
  int level = 0;
  std::uint64_t edge = 0;  // voxels along one edge of a node at this level
  std::uint64_t blocks = 0, nodes = 0, leaves = 0, bytes = 0;
};

std::vector<LevelRow> level_rows(const Svo& svo, const LevelCounts& counts) {
  int bits = svo.bits();
  std::vector<LevelRow> rows;
  for (std::size_t level = 0; level < counts.nodes.size(); ++level) {
    LevelRow row;
    row.level = static_cast<int>(level);
    row.edge = 1ull << ((svo.levels() - row.level) * bits);
    row.blocks = counts.blocks[level];
    row.nodes = counts.nodes[level];
    row.leaves = counts.leaves[level];
    row.bytes = 4ull * counts.words[level];
    rows.push_back(row);
  }
  return rows;
}

std::string vec_text(glm::vec3 v) { return "(" + fixed(v.x, 3) + ", " + fixed(v.y, 3) + ", " + fixed(v.z, 3) + ")"; }

double solid_percent(const Svo& svo, std::uint64_t solid) {
  double grid = static_cast<double>(1ull << svo.depth());
  return 100.0 * static_cast<double>(solid) / (grid * grid * grid);
}

// What info prints besides the per-level rows.
struct Figures {
  std::uint32_t version = 0;
  std::uint64_t file_bytes = 0, solid = 0;
  std::optional<std::uint64_t> surface;  // empty: too many tiles to count
};

std::string per(std::uint64_t bytes, std::uint64_t count) {
  return count == 0 ? "-" : fixed(static_cast<double>(bytes) / static_cast<double>(count), 2);
}

Json info_json(const InfoOptions& opt, const Svo& svo, const Figures& f, const std::vector<LevelRow>& rows) {
  const SvoHeader& h = svo.header();
  Json levels = Json::array();
  for (const LevelRow& r : rows) {
    levels.push_back({{"level", r.level}, {"voxel_edge", r.edge}, {"blocks", r.blocks}, {"nodes", r.nodes},
                      {"leaves", r.leaves}, {"bytes", r.bytes}});
  }
  return Json{
      {"file", opt.file},
      {"file_bytes", f.file_bytes},
      {"version", f.version},
      {"branching", static_cast<std::uint32_t>(svo.branching())},
      {"depth", svo.depth()},
      {"levels", svo.levels()},
      {"bounds", {{"min", {h.bounds_min.x, h.bounds_min.y, h.bounds_min.z}},
                  {"max", {h.bounds_max.x, h.bounds_max.y, h.bounds_max.z}}}},
      {"node_count", svo.node_count()},
      {"bytes", svo.byte_size()},
      {"solid_voxels", f.solid},
      {"surface_voxels", f.surface ? Json(*f.surface) : Json(nullptr)},
      {"bytes_per_surface_voxel", f.surface && *f.surface > 0 ? Json(static_cast<double>(svo.byte_size()) / static_cast<double>(*f.surface))
                                                             : Json(nullptr)},
      {"per_level", levels},
  };
}

void print_info(const InfoOptions& opt, const Svo& svo, const Figures& f, const std::vector<LevelRow>& rows) {
  const std::uint32_t version = f.version;  // named in the version line below
  const SvoHeader& h = svo.header();
  std::uint64_t grid = 1ull << svo.depth();
  print_fields(stdout, {
      {"file", opt.file + "  " + bytes_with_human(f.file_bytes) + ", valid"},
      {"version", version == OCTARAY_FORMAT_VERSION
                      ? std::to_string(version)
                      : std::to_string(version) + " (converted on load: `octaray build " + opt.file + " -o NEW.svo` writes version " +
                            std::to_string(OCTARAY_FORMAT_VERSION) + ")"},
      {"branching", branching_text(svo.branching())},
      {"depth", std::to_string(svo.depth()) + " (" + std::to_string(grid) + "^3 voxels)"},
      {"levels", std::to_string(svo.levels()) + " below the root"},
      {"bounds", vec_text(h.bounds_min) + " - " + vec_text(h.bounds_max)},
      {"nodes", std::to_string(svo.node_count()) + " (root included)"},
      {"node bytes", bytes_with_human(svo.byte_size())},
      {"solid voxels", std::to_string(f.solid) + " (" + fixed(solid_percent(svo, f.solid), 2) + "% of the grid)"},
      {"surface voxels", f.surface ? std::to_string(*f.surface) + " (solid, a face open), " + per(svo.byte_size(), *f.surface) +
                                         " node bytes each"
                                   : "not counted (more than " + std::to_string(k_max_surface_tiles) + " tiles of 32^3 voxels)"},
  });
  std::printf("\n");
  Table table{{"level", "voxel edge", "blocks", "nodes", "solid leaves", "bytes"}, {}};
  for (const LevelRow& r : rows) {
    table.rows.push_back({std::to_string(r.level), std::to_string(r.edge), std::to_string(r.blocks), std::to_string(r.nodes),
                          std::to_string(r.leaves), std::to_string(r.bytes)});
  }
  table.print(stdout);
}

int run_info(const InfoOptions& opt) {
  Result<Svo> svo = load_svo(opt.file);
  if (!svo) return fail("info", svo.error().message, k_exit_error);
  std::error_code ec;
  std::uint64_t file_bytes = std::filesystem::file_size(opt.file, ec);
  if (ec) file_bytes = 0;
  Result<std::uint32_t> version = svo_file_version(opt.file);
  if (!version) return fail("info", version.error().message, k_exit_error);
  const LevelCounts counts = svo->level_counts();
  Figures f{*version, file_bytes, svo->solid_voxels(counts), surface_voxels(*svo)};
  std::vector<LevelRow> rows = level_rows(*svo, counts);
  if (opt.json) {
    std::fputs(json_text(info_json(opt, *svo, f, rows)).c_str(), stdout);
  } else {
    print_info(opt, *svo, f, rows);
  }
  return k_exit_ok;
}

}  // namespace

Command add_info_command(CLI::App& app) {
  auto opt = std::make_shared<InfoOptions>();
  CLI::App* sub = app.add_subcommand("info", "Validate an .svo file and describe it");
  sub->add_option("file", opt->file, "The .svo file")->required();
  sub->add_flag("--json", opt->json, "Print as JSON");
  return {sub, [opt] { return run_info(*opt); }};
}

}  // namespace octaray::cli
