// `octaray build`: scene -> .svo file, with a progress bar, Ctrl-C cancel and
// build statistics (a table, or JSON with --json).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "commands.hpp"
#include "octaray/builder.hpp"
#include "octaray/svo_file.hpp"
#include "scene_source.hpp"

namespace octaray::cli {
namespace {

struct BuildOptions {
  std::string scene{procgen::default_scene()};
  std::string output;
  std::optional<int> depth;  // default 10
  std::optional<long> branching;  // default 8; a tree's own for an .svo
  bool dag = false;
  int threads = 0;
  std::uint64_t max_memory_mib = 0;  // 0: the builder's default (3/4 of physical memory)
  bool json = false;
  bool solid = false;
  bool allow_outside_uris = false;
  std::vector<std::string> params;
};

// "sphere  radius=0.375 color=1,0.5,0" ; the scene help footer lists these.
// A mesh: "12 triangles, 3 primitives, closed, filled".
std::string params_text(const editor::SceneSource& scene) {
  if (scene.mesh) {
    const MeshStats& m = *scene.mesh;
    return std::to_string(m.triangles) + " triangles, " + std::to_string(m.primitives) + " primitives, " +
           (m.closed ? "closed" : "open") + (m.solid_filled ? ", solid" : ", surface");
  }
  std::string out;
  for (const procgen::ParamDesc& p : scene.desc->params) {
    auto it = scene.params.find(p.name);
    if (it == scene.params.end()) continue;
    out += (out.empty() ? "" : " ") + p.name + "=" + editor::format_param_value(p, it->second);
  }
  return out.empty() ? "(no parameters)" : out;
}

std::string scenes_footer() {
  std::string out = "A glTF 2.0 mesh (.gltf, .glb) is scaled into the unit cube and voxelised exactly.\n"
                    "Built-in scenes (--param NAME=VALUE; colours as r,g,b):\n";
  for (const procgen::SceneDesc& s : procgen::scenes()) {
    out += "  " + s.name + (s.name == procgen::default_scene() ? " (default)" : "") + ": " + s.help + "\n";
    for (const procgen::ParamDesc& p : s.params) {
      out += "      " + p.name + " (" + std::string(editor::param_type_name(p.type)) + ", default " +
             editor::format_param_value(p, p.default_value) + "): " + p.help + "\n";
    }
  }
  return out;
}

std::uint64_t total(const std::vector<std::uint64_t>& v) { return std::accumulate(v.begin(), v.end(), std::uint64_t{0}); }

std::string bytes_per_leaf(const BuildStats& stats) {
  std::uint64_t leaves = total(stats.leaves_per_level);
  return leaves == 0 ? "-" : fixed(static_cast<double>(stats.bytes) / static_cast<double>(leaves), 2);
}

// The "scene" object of --json: the generator and its parameters, or the mesh.
Json source_json(const editor::SceneSource& scene, const BuildOptions& opt) {
  Json source = {{"name", scene.name}};
  if (scene.mesh) {
    source["mesh"] = {{"path", opt.scene}, {"triangles", scene.mesh->triangles}, {"primitives", scene.mesh->primitives},
                      {"closed", scene.mesh->closed}, {"solid_filled", scene.mesh->solid_filled},
                      {"load_ms", scene.mesh->load_ms}, {"read_ms", scene.mesh->read_ms},
                      {"bin_ms", scene.mesh->bin_ms}, {"octree_nodes", scene.mesh->octree_nodes},
                      {"octree_references", scene.mesh->octree_references}};
  } else {
    Json params = Json::object();
    for (const procgen::ParamDesc& p : scene.desc->params) {
      if (auto it = scene.params.find(p.name); it != scene.params.end()) params[p.name] = param_json(p, it->second);
    }
    source["params"] = params;
  }
  return source;
}

Json stats_json(Json source, const BuildOptions& opt, const Svo& svo, const BuildStats& stats, std::uint64_t file_bytes) {
  std::uint64_t leaves = total(stats.leaves_per_level);
  return Json{
      {"scene", source},
      {"build", {{"depth", svo.depth()}, {"branching", static_cast<std::uint32_t>(svo.branching())},
                 {"levels", svo.levels()}, {"dag", opt.dag}, {"threads", opt.threads}}},
      {"output", {{"path", opt.output}, {"file_bytes", file_bytes}}},
      {"stats",
       {{"nodes", stats.nodes},
        {"bytes", stats.bytes},
        {"leaves", leaves},
        {"bytes_per_leaf", leaves == 0 ? Json(nullptr) : Json(static_cast<double>(stats.bytes) / leaves)},
        {"nodes_per_level", stats.nodes_per_level},
        {"leaves_per_level", stats.leaves_per_level},
        {"sample_calls", stats.sample_calls},
        {"classify_calls", stats.classify_calls},
        {"shared_blocks", stats.shared_blocks},
        {"wall_ms", stats.wall_ms},
        {"peak_builder_bytes", stats.peak_builder_bytes},
        {"peak_rss_bytes", stats.peak_rss_bytes}}},
  };
}

// `scene`: what the tree was made from; `load`: how long reading it took.
void print_stats(const std::string& scene, const std::string& load, const BuildOptions& opt, const Svo& svo,
                 const BuildStats& stats, std::uint64_t file_bytes) {
  std::uint64_t grid = 1ull << svo.depth();
  print_fields(stdout, {
      {"scene", scene},
      {"load", load},
      {"grid", std::to_string(grid) + "^3 voxels (depth " + std::to_string(svo.depth()) + ")"},
      {"branching", branching_text(svo.branching())},
      {"levels", std::to_string(svo.levels()) + " below the root"},
      {"dag", opt.dag ? "on (" + std::to_string(stats.shared_blocks) + " child blocks shared)" : "off"},
      {"threads", opt.threads == 0 ? "all cores" : std::to_string(opt.threads)},
      {"output", opt.output + "  " + bytes_with_human(file_bytes)},
      {"nodes", std::to_string(stats.nodes)},
      {"node bytes", bytes_with_human(stats.bytes)},
      {"leaves", std::to_string(total(stats.leaves_per_level))},
      {"bytes/leaf", bytes_per_leaf(stats)},
      {"sample() calls", std::to_string(stats.sample_calls)},
      {"classify() calls", std::to_string(stats.classify_calls)},
      {"wall", fixed(stats.wall_ms, 1) + " ms"},
      {"peak builder", bytes_with_human(stats.peak_builder_bytes)},
      {"peak RSS", bytes_with_human(stats.peak_rss_bytes)},
  });
  std::printf("\n");
  Table table{{"level", "voxel edge", "nodes", "solid leaves"}, {}};
  int bits = svo.bits();
  for (std::size_t level = 0; level < stats.nodes_per_level.size(); ++level) {
    int log2_edge = (svo.levels() - static_cast<int>(level)) * bits;
    table.rows.push_back({std::to_string(level), std::to_string(1ull << log2_edge), std::to_string(stats.nodes_per_level[level]),
                          level < stats.leaves_per_level.size() ? std::to_string(stats.leaves_per_level[level]) : "0"});
  }
  table.print(stdout);
}

// An error, with the option that sets the limit it names.
std::string memory_hint(const std::string& message) {
  bool memory = message.find("memory passed its limit") != std::string::npos;
  return message + (memory ? " (--max-memory MIB sets it)" : "");
}

// Saves the tree and prints what was made (a table, or JSON). A signal
// before the rename leaves nothing written.
int save_and_report(const BuildOptions& opt, const Svo& svo, const BuildStats& stats, Json source, const std::string& scene,
                    const std::string& load, const SignalCancel& cancel) {
  std::filesystem::path output(opt.output);
  Status saved = save_svo(svo, output, cancel.flag());
  if (cancel.requested() && !saved) return fail("build", "cancelled", cancel.exit_code());
  if (!saved) return fail("build", saved.error().message, k_exit_error);
  std::error_code ec;
  std::uint64_t file_bytes = std::filesystem::file_size(output, ec);
  if (ec) file_bytes = 0;
  if (opt.json) {
    std::fputs(json_text(stats_json(std::move(source), opt, svo, stats, file_bytes)).c_str(), stdout);
  } else {
    print_stats(scene, load, opt, svo, stats, file_bytes);
  }
  return k_exit_ok;
}

// `build tree.svo`: the tree at another branching, as a DAG or expanded
// from one, without sampling its generator again (rebranch()).
int run_rebranch(const BuildOptions& opt, std::optional<Branching> branching) {
  constexpr std::string_view k_cmd = "build";
  if (opt.depth || opt.solid || !opt.params.empty()) {
    std::fprintf(stderr, "octaray build: warning: --depth, --solid and --param are ignored: %s is built already\n",
                 opt.scene.c_str());
  }
  SignalCancel cancel;
  auto t0 = std::chrono::steady_clock::now();
  Result<Svo> tree = load_svo(opt.scene);
  if (!tree) return fail(k_cmd, tree.error().message, k_exit_error);
  double load_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  BuildStats stats;
  Result<Svo> svo = rebranch(*tree, {.branching = branching.value_or(tree->branching()), .dag = opt.dag, .threads = opt.threads,
                                     .cancel = cancel.flag(), .max_bytes = opt.max_memory_mib << 20}, &stats);
  if (cancel.requested()) return fail(k_cmd, "cancelled", cancel.exit_code());
  if (!svo) return fail(k_cmd, memory_hint(svo.error().message), k_exit_error);
  std::string from = "branching " + std::to_string(static_cast<int>(tree->branching()));
  Json source = {{"name", opt.scene}, {"svo", {{"path", opt.scene}, {"branching", static_cast<int>(tree->branching())},
                                               {"load_ms", load_ms}}}};
  return save_and_report(opt, *svo, stats, std::move(source), opt.scene + "  (rebranched from " + from + ")",
                         fixed(load_ms, 1) + " ms (read and validate)", cancel);
}

int run_build(const BuildOptions& opt) {
  constexpr std::string_view k_cmd = "build";
  std::optional<Branching> chosen;
  if (opt.branching) {
    Result<Branching> b = branching_from_int(*opt.branching);
    if (!b) return fail(k_cmd, "--branching: " + b.error().message, k_exit_usage);
    chosen = *b;
  }

  if (Status s = check_outputs({{"-o", opt.output, {".svo"}}}, {opt.scene}); !s) return fail(k_cmd, s.error().message, k_exit_usage);

  if (editor::has_extension(opt.scene, ".svo")) return run_rebranch(opt, chosen);
  if (opt.solid && !editor::is_mesh_path(opt.scene)) return fail(k_cmd, "--solid applies to meshes (.gltf, .glb)", k_exit_usage);
  const int depth = opt.depth.value_or(10);
  Result<editor::SceneSource> scene = editor::resolve_scene(opt.scene, opt.params,
                                                               {.solid_fill = opt.solid, .allow_outside_folder = opt.allow_outside_uris});
  if (!scene) return fail(k_cmd, scene.error().message, k_exit_error);

  SignalCancel cancel;
  BuildStats stats;
  Result<Svo> svo = Error{"not built"};
  {
    ProgressBar bar(scene->name + " " + std::to_string(1 << depth) + "^3", stderr_is_terminal());
    BuildDesc desc{
        .depth = depth,
        .branching = chosen.value_or(Branching::b8),
        .dag = opt.dag,
        .threads = opt.threads,
        .on_progress = [&bar](double fraction) { bar.update(fraction); },
        .cancel = cancel.flag(),
        .max_bytes = opt.max_memory_mib << 20,
    };
    svo = build(*scene->generator, desc, &stats);
  }
  if (cancel.requested()) return fail(k_cmd, "cancelled", cancel.exit_code());
  if (!svo) return fail(k_cmd, memory_hint(svo.error().message), k_exit_error);

  std::string load = scene->mesh ? fixed(scene->mesh->load_ms, 1) + " ms (read " + fixed(scene->mesh->read_ms, 1) +
                                       ", bin " + fixed(scene->mesh->bin_ms, 1) + ")"
                                 : "-";
  return save_and_report(opt, *svo, stats, source_json(*scene, opt), scene->name + "  " + params_text(*scene), load, cancel);
}

}  // namespace

Command add_build_command(CLI::App& app) {
  auto opt = std::make_shared<BuildOptions>();
  CLI::App* sub = app.add_subcommand("build", "Build a sparse voxel octree from a scene and save it as an .svo file");
  sub->add_option("scene", opt->scene,
                  "Built-in scene name (see below), a glTF mesh (.gltf, .glb), or a tree (.svo) to rebranch: the "
                  "same voxels at --branching, as a --dag or expanded from one, without its generator")
      ->capture_default_str();
  sub->add_option("-o,--output", opt->output, "Output .svo file")->required();
  sub->add_option("--depth", opt->depth, "2^depth voxels per axis, whatever the branching (default 10)")
      ->check(CLI::Range(1, OCTARAY_MAX_DEPTH));
  sub->add_option("--branching", opt->branching, "Children per node: 8, 64 or 512 (default 8; an .svo's own)");
  sub->add_flag("--dag", opt->dag, "Share identical child blocks (a DAG)");
  sub->add_option("--threads", opt->threads, "Worker threads; 0 = all cores, 1 = serial")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  sub->add_option("--max-memory", opt->max_memory_mib,
                  "Stop with an error when the builder's memory passes this many MiB (default: 3/4 of physical memory)")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 40));
  sub->add_flag("--json", opt->json, "Print the statistics as JSON");
  sub->add_flag("--solid", opt->solid, "Mesh: fill the inside of a closed mesh (an open one stays a surface)");
  sub->add_flag("--allow-outside-uris", opt->allow_outside_uris,
                "Mesh: let buffer and image URIs name files outside the model's folder (trusted models only)");
  sub->add_option("-p,--param", opt->params, "Scene parameter NAME=VALUE (repeatable)")->allow_extra_args(false);
  sub->footer(scenes_footer());
  return {sub, [opt] { return run_build(*opt); }};
}

}  // namespace octaray::cli
