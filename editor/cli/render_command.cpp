// `octaray render`: a built-in scene, a scene file (.json), an .svo file or
// a glTF mesh -> a PNG/EXR image, with optional per-pixel hit data (--aov)
// and frame statistics (--stats-json). Command-line options override the
// scene file.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "commands.hpp"
#include "octaray/atomic_file.hpp"
#include "octaray/builder.hpp"
#include "octaray/camera_path.hpp"
#include "octaray/gl/headless_context.hpp"
#include "octaray/gl/renderer.hpp"
#include "octaray/image_io.hpp"
#include "octaray/render.hpp"
#include "octaray/svo_file.hpp"
#include "scene_file.hpp"
#include "scene_source.hpp"

namespace octaray::cli {
namespace {

struct RenderOptions {
  std::string scene{procgen::default_scene()};
  std::string output;
  std::optional<int> width, height, depth, max_iterations, threads_opt;
  std::optional<long> branching;
  std::optional<float> fov, lod_bias;
  std::optional<std::string> camera_pos, camera_target, mode;
  int shadows = -1;  // -1: as the scene says; 0 off; 1 on
  bool solid = false;
  bool allow_outside_uris = false;
  std::vector<std::string> params;
  std::string aov, stats_json;
  std::string backend = "auto";  // auto: gpu where a GL 4.5 context can be made, else cpu
  int threads = 0;
  std::optional<std::string> beam, reprojection, verify;  // on|off
  std::string path;                               // camera path (.json)
  int frames = 0;                                 // frames along the path
};

Result<glm::vec3> parse_vec3(const std::string& option, const std::string& text) {
  glm::vec3 v;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%f,%f,%f%c", &v.x, &v.y, &v.z, &tail) != 3 || !std::isfinite(v.x) ||
      !std::isfinite(v.y) || !std::isfinite(v.z)) {
    return Error{option + ": expected x,y,z (three finite numbers), got '" + text + "'"};
  }
  // As a scene file's camera: far enough for any view of the unit volume,
  // near enough that the view's basis stays finite.
  if (std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}) > 1e6f) {
    return Error{option + ": each coordinate must lie within -1e6..1e6, got '" + text + "'"};
  }
  return v;
}

// Where `octaray render model.glb` looks from: the whole unit cube in view.
constexpr glm::vec3 k_mesh_camera_position{1.55f, 1.15f, 1.85f};

// The scene the positional argument names: a .json file read as it is, or
// the defaults around a built-in scene name, an .svo or a mesh path.
Result<editor::SceneFile> base_scene(const RenderOptions& opt) {
  editor::SceneFile scene;
  if (editor::has_extension(opt.scene, ".json")) {
    auto loaded = editor::load_scene_file(opt.scene);
    if (!loaded) return loaded.error();
    scene = std::move(*loaded);
  } else if (editor::has_extension(opt.scene, ".svo")) {
    scene.svo = opt.scene;
    scene.generator.clear();
  } else if (editor::is_mesh_path(opt.scene)) {
    scene.mesh = opt.scene;
    scene.generator.clear();
    scene.camera_position = k_mesh_camera_position;  // the mesh is fitted around the cube's centre
    scene.camera_target = glm::vec3(0.5f);
  } else {
    scene.generator = opt.scene;
  }
  return scene;
}

// The scene with the options over it (errors: bad option values).
Result<editor::SceneFile> scene_for(const RenderOptions& opt, editor::SceneFile scene) {
  // Options that do nothing here are said to, not silently dropped.
  if (!opt.path.empty() && (opt.camera_pos || opt.camera_target || opt.fov)) {
    std::fprintf(stderr, "octaray render: warning: --camera-pos, --camera-target and --fov are ignored: a --path sets "
                         "the camera of every frame\n");
  }
  if (!scene.svo.empty() && (opt.depth || !opt.params.empty())) {
    std::fprintf(stderr, "octaray render: warning: --depth and --param are ignored: %s is built already\n",
                 scene.svo.string().c_str());
  }
  if (opt.solid) {
    if (scene.mesh.empty()) return Error{"--solid applies to meshes (.gltf, .glb)"};
    scene.solid_fill = true;
  }
  if (opt.width) scene.width = *opt.width;
  if (opt.height) scene.height = *opt.height;
  if (opt.depth) scene.depth = *opt.depth;
  if (opt.branching) {
    auto b = branching_from_int(*opt.branching);
    if (!b) return Error{"--branching: " + b.error().message};
    scene.branching = *b;
  }
  // CLI11's range checks let NaN through (every comparison with it is false).
  if (opt.fov && !std::isfinite(*opt.fov)) return Error{"--fov: must be a number in 1..170"};
  if (opt.lod_bias && !std::isfinite(*opt.lod_bias)) return Error{"--lod-bias: must be a number in 0..64"};
  if (opt.fov) scene.fov_y_degrees = *opt.fov;
  if (opt.lod_bias) scene.render.lod_bias = *opt.lod_bias;
  if (opt.max_iterations) scene.render.max_iterations = *opt.max_iterations;
  if (opt.shadows >= 0) scene.render.shadows = opt.shadows == 1;
  if (opt.beam) scene.render.beam = *opt.beam == "on";
  if (opt.reprojection) scene.render.reprojection = *opt.reprojection == "on";
  if (opt.verify) scene.render.reprojection_verify = *opt.verify == "on";
  if (opt.mode) {
    auto m = render_mode_from_string(*opt.mode);
    if (!m) return Error{"--mode: " + m.error().message};
    scene.render.mode = *m;
  }
  if (opt.camera_pos) {
    auto v = parse_vec3("--camera-pos", *opt.camera_pos);
    if (!v) return v.error();
    scene.camera_position = *v;
  }
  if (opt.camera_target) {
    auto v = parse_vec3("--camera-target", *opt.camera_target);
    if (!v) return v.error();
    scene.camera_target = *v;
  }
  if (scene.camera_position == scene.camera_target) return Error{"--camera-target: must differ from the camera position"};
  return scene;
}

// The tree to render: loaded from the .svo, or built from the generator
// (scene-file parameters first, then --param overrides) or the mesh.
Result<Svo> tree_for(const editor::SceneFile& scene, const RenderOptions& opt, const SignalCancel& cancel, std::string& label) {
  if (!scene.svo.empty()) {
    label = scene.svo.string();
    Result<Svo> tree = load_svo(scene.svo);
    // --branching on a tree: the same voxels rebranched, not ignored (a DAG stays a DAG).
    if (!tree || !opt.branching || tree->branching() == scene.branching) return tree;
    return rebranch(*tree, {.branching = scene.branching, .dag = tree->shares_blocks(), .threads = opt.threads,
                            .cancel = cancel.flag()});
  }
  std::vector<std::string> assignments;
  std::string spec = scene.generator;
  if (!scene.mesh.empty()) {
    spec = scene.mesh.string();
    if (!editor::is_mesh_path(spec)) return Error{spec + ": a mesh must be a .gltf or .glb file"};
  } else if (const procgen::SceneDesc* desc = procgen::find_scene(scene.generator)) {
    for (const auto& [name, value] : scene.params) {
      for (const auto& p : desc->params) {
        if (p.name == name) assignments.push_back(name + "=" + editor::format_param_value(p, value));
      }
    }
  }
  assignments.insert(assignments.end(), opt.params.begin(), opt.params.end());
  auto source = editor::resolve_scene(spec, assignments, {.solid_fill = scene.solid_fill,
                                                            .allow_outside_folder = opt.allow_outside_uris});
  if (!source) return source.error();
  label = source->name + " " + std::to_string(1 << scene.depth) + "^3";
  ProgressBar bar("building " + label, stderr_is_terminal());
  BuildDesc desc{.depth = scene.depth, .branching = scene.branching, .dag = scene.dag, .threads = opt.threads,
                 .on_progress = [&bar](double f) { bar.update(f); }, .cancel = cancel.flag()};
  auto svo = build(*source->generator, desc);
  bar.finish();
  return svo;
}

// One frame on the GPU through a headless GL 4.5 context: the same shared
// traversal as the CPU; colour and counts are read back, and the hits where
// `hits_wanted` (--aov).
Result<CpuFrame> render_gpu(const Svo& svo, const editor::SceneFile& scene, bool hits_wanted) {
  auto context = gl::HeadlessContext::create();
  if (!context) return context.error();
  auto renderer = gl::Renderer::create({.write_hits = hits_wanted, .color_format = gl::ColorFormat::rgba32f});
  if (!renderer) return renderer.error();
  if (Status s = (*renderer)->upload(svo); !s) return s.error();
  Camera camera = editor::scene_camera(scene);
  // The first frame pays for shader compilation on some drivers; time the
  // second, cast in full (not reprojected from the first).
  RenderSettings settings = scene.render;
  settings.reprojection = false;  // each pass is cast in full: nothing to keep history for
  for (int pass = 0; pass < 2; ++pass) {
    if (Status s = (*renderer)->render(camera, settings, scene.width, scene.height); !s) return s.error();
  }
  CpuFrame frame{scene.width, scene.height, {}, {}, {}};
  auto color = (*renderer)->read_color();
  if (!color) return color.error();
  frame.color = std::move(*color);
  if (hits_wanted) {
    auto hits = (*renderer)->read_hits();
    if (!hits) return hits.error();
    frame.hits = std::move(*hits);
  }
  gl::RendererStats stats = (*renderer)->stats();
  frame.stats = stats.frame;
  return frame;
}

// The frame on the chosen backend; "auto" falls back to the CPU where the
// GPU cannot give it (no GL 4.5 context, or the frame failed there: hit
// records over the storage block limit for --aov).
Result<CpuFrame> render_frame(const Svo& svo, const editor::SceneFile& scene, const RenderOptions& opt, std::string& used) {
  if (opt.backend != "cpu") {
    auto frame = render_gpu(svo, scene, !opt.aov.empty());
    if (frame || opt.backend == "gpu") {
      used = "gpu";
      return frame;
    }
    std::fprintf(stderr, "octaray render: the GPU could not render this frame (%s); using the CPU\n", frame.error().message.c_str());
  }
  used = "cpu";
  return render_cpu(svo, editor::scene_camera(scene), scene.render,
                    {.width = scene.width, .height = scene.height, .threads = opt.threads});
}

// The figures of one frame, as --stats-json writes them.
Json frame_json(const FrameStats& s, const editor::SceneFile& scene) {
  return Json{{"pixels", static_cast<std::uint64_t>(scene.width) * static_cast<std::uint64_t>(scene.height)},
              {"rays_cast", s.rays_cast},
              {"primary_rays", s.primary_rays},
              {"verified_rays", s.verified_rays},
              {"recast_fraction", s.recast_fraction},
              {"total_iterations", s.total_iterations},
              {"mean_iterations", s.mean_iterations},
              {"beam_steps", s.beam_steps},
              {"wall_ms", s.wall_ms},
              {"mrays_per_s", s.mrays_per_s}};
}

Status write_stats_json(const std::string& path, const editor::SceneFile& scene, const FrameStats& s,
                        const std::string& backend) {
  Json j{{"width", scene.width}, {"height", scene.height}, {"mode", std::string(to_string(scene.render.mode))},
         {"backend", backend}};
  j.update(frame_json(s, scene));
  return write_file_atomic(path, json_text(j));
}

// "frames/%04d.png" with frame number n; errors for a pattern without
// exactly one integer conversion.
Result<std::string> frame_name(const std::string& pattern, int n) {
  std::size_t at = pattern.find('%');
  std::size_t end = at == std::string::npos ? at : pattern.find_first_not_of("0123456789", at + 1);
  if (at == std::string::npos || end == std::string::npos || pattern[end] != 'd' ||
      pattern.find('%', end) != std::string::npos) {
    return Error{"-o " + pattern + ": a path needs one frame number in the name, e.g. frames/%04d.png"};
  }
  std::string spec = pattern.substr(at, end - at + 1);
  if (end - at > 4) return Error{"-o " + pattern + ": a frame number of at most 99 digits, e.g. %04d"};  // "%0NNd"
  char number[128];  // a width of at most 99
  std::snprintf(number, sizeof number, spec.c_str(), n);
  return pattern.substr(0, at) + number + pattern.substr(end + 1);
}

// Image formats -o may name (OpenImageIO writers every build has).
const std::vector<std::string> k_image_extensions{".png", ".exr", ".jpg", ".jpeg", ".tif", ".tiff", ".bmp", ".tga", ".hdr"};

// The image a single render writes: -o, or SCENE.png.
std::string image_output(const RenderOptions& opt) {
  return opt.output.empty() ? std::filesystem::path(opt.scene).stem().string() + ".png" : opt.output;
}

// The frame names of --path: -o, or frames/%04d.png.
std::string frame_pattern(const RenderOptions& opt) { return opt.output.empty() ? "frames/%04d.png" : opt.output; }

// Frames along --path without --frames.
constexpr int k_default_frames = 60;

// No frame of `pattern` 1..count may be one of `files` (an input, the
// --stats-json file): frames are many, so names are compared first.
Status check_frames(const std::string& pattern, int count, const std::vector<std::string>& files) {
  for (const std::string& f : files) {
    if (f.empty()) continue;
    std::string name = std::filesystem::path(f).filename().string();
    for (int n = 1; n <= count; ++n) {
      std::string frame = *frame_name(pattern, n);
      if (std::filesystem::path(frame).filename().string() == name && same_file(frame, f)) {
        return Error{"-o " + pattern + ": frame " + std::to_string(n) + " would replace " + f};
      }
    }
  }
  return {};
}

// Renders every frame of a camera path: on the GPU through one renderer,
// so reprojection carries from frame to frame; on the CPU each frame in full.
int run_path(const RenderOptions& opt, const CameraPath& path, const editor::SceneFile& scene, const Svo& svo,
             const std::string& label, const SignalCancel& cancel) {
  constexpr std::string_view k_cmd = "render";
  std::string pattern = frame_pattern(opt);
  std::vector<Camera> cameras = sample_camera_path(path, opt.frames);
  for (Camera& c : cameras) c.near_plane = scene.near_plane, c.far_plane = scene.far_plane;
  std::unique_ptr<gl::HeadlessContext> context;
  std::unique_ptr<gl::Renderer> renderer;
  std::string backend = "cpu";
  if (opt.backend != "cpu") {
    auto made = gl::HeadlessContext::create();
    Result<std::unique_ptr<gl::Renderer>> r = Error{"no context"};
    if (made) r = gl::Renderer::create({.color_format = gl::ColorFormat::rgba32f});
    Status uploaded = made && r ? (*r)->upload(svo) : Status(Error{made ? r.error().message : made.error().message});
    if (uploaded) {
      context = std::move(*made);
      renderer = std::move(*r);
      backend = "gpu";
    } else if (opt.backend == "gpu") {
      return fail(k_cmd, uploaded.error().message, k_exit_error);
    } else {
      std::fprintf(stderr, "octaray render: no GPU backend (%s); using the CPU (no reprojection)\n",
                   uploaded.error().message.c_str());
    }
  }
  Json frames = Json::array();
  double recast = 0.0;
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    if (cancel.requested()) return fail(k_cmd, "cancelled after " + std::to_string(i) + " frames", cancel.exit_code());
    CpuFrame frame{scene.width, scene.height, {}, {}, {}};
    Json passes;  // GPU time per pass
    if (renderer) {
      if (Status s = renderer->render(cameras[i], scene.render, scene.width, scene.height); !s) return fail(k_cmd, s.error().message, k_exit_error);
      auto color = renderer->read_color();
      if (!color) return fail(k_cmd, color.error().message, k_exit_error);
      frame.color = std::move(*color);
      renderer->finish();
      gl::RendererStats g = renderer->stats();
      frame.stats = g.frame;
      passes = {{"beam", g.beam_ms}, {"reproject", g.reproject_ms}, {"raycast", g.raycast_ms}};
    } else {
      auto f = render_cpu(svo, cameras[i], scene.render, {.width = scene.width, .height = scene.height, .threads = opt.threads});
      if (!f) return fail(k_cmd, f.error().message, k_exit_error);
      frame = std::move(*f);
    }
    std::string name = *frame_name(pattern, static_cast<int>(i) + 1);
    // The pattern may number folders too ("run%d/frame.png").
    std::filesystem::path dir = std::filesystem::path(name).parent_path();
    std::error_code ec;
    if (!dir.empty()) std::filesystem::create_directories(dir, ec);
    if (ec) return fail(k_cmd, "cannot create " + dir.string() + ": " + ec.message(), k_exit_error);
    if (Status s = save_image(name, frame.width, frame.height, frame.color); !s) return fail(k_cmd, s.error().message, k_exit_error);
    const FrameStats& st = frame.stats;
    if (i > 0) recast += st.recast_fraction;
    std::printf("%s: frame %zu/%zu, %s, %.1f%% cast in full, %llu verified, %llu rays, %.2f iterations/ray, %.2f ms\n",
                name.c_str(), i + 1, cameras.size(), backend.c_str(), 100.0 * st.recast_fraction,
                static_cast<unsigned long long>(st.verified_rays), static_cast<unsigned long long>(st.rays_cast),
                st.mean_iterations, st.wall_ms);
    Json j = frame_json(st, scene);
    if (!passes.is_null()) j["gpu_pass_ms"] = passes;
    j["file"] = name;
    frames.push_back(j);
  }
  double mean_recast = cameras.size() > 1 ? recast / static_cast<double>(cameras.size() - 1) : 1.0;
  if (cameras.size() > 1) {
    std::printf("%zu frames of %s (%s): %.1f%% of the pixels cast in full per frame after the first\n", cameras.size(),
                label.c_str(), backend.c_str(), 100.0 * mean_recast);
  } else {
    std::printf("1 frame of %s (%s)\n", label.c_str(), backend.c_str());
  }
  if (!opt.stats_json.empty()) {
    Json j{{"path", opt.path}, {"backend", backend}, {"width", scene.width}, {"height", scene.height},
           {"mean_recast_fraction", mean_recast}, {"frames", frames}};
    if (Status s = write_file_atomic(opt.stats_json, json_text(j)); !s) return fail(k_cmd, s.error().message, k_exit_error);
  }
  return k_exit_ok;
}

int run_render(const RenderOptions& opt) {
  constexpr std::string_view k_cmd = "render";
  if (opt.path.empty() && opt.frames != 0) return fail(k_cmd, "--frames needs --path", k_exit_usage);
  if (!opt.path.empty() && !opt.aov.empty()) return fail(k_cmd, "--aov writes one frame; not with --path", k_exit_usage);
  auto base = base_scene(opt);  // a missing, unreadable or malformed scene file: bad input
  if (!base) return fail(k_cmd, base.error().message, k_exit_error);
  auto scene = scene_for(opt, std::move(*base));
  if (!scene) return fail(k_cmd, scene.error().message, k_exit_usage);
  // Before the build: a frame past the limits would fail after it.
  if (Status s = check_frame_size(scene->width, scene->height); !s) return fail(k_cmd, s.error().message, k_exit_usage);
  // Everything that can be checked before the build and the render.
  Result<CameraPath> path = Error{"no --path"};
  std::vector<OutputFile> outputs;
  if (!opt.path.empty()) {
    path = load_camera_path(opt.path);
    if (!path) return fail(k_cmd, path.error().message, k_exit_error);
    auto first = frame_name(frame_pattern(opt), 1);
    if (!first) return fail(k_cmd, first.error().message, k_exit_usage);
    // The frames' format (their folders are made as they are written).
    if (Status s = check_extension("-o " + frame_pattern(opt) + ": frame names", *first, k_image_extensions); !s) {
      return fail(k_cmd, s.error().message, k_exit_usage);
    }
  } else {
    outputs.push_back({"-o", image_output(opt), k_image_extensions});
  }
  if (!opt.aov.empty()) outputs.push_back({"--aov", opt.aov, {".exr"}});
  if (!opt.stats_json.empty()) outputs.push_back({"--stats-json", opt.stats_json, {}});
  std::vector<std::string> inputs{opt.scene, scene->svo.string(), scene->mesh.string(), opt.path};
  if (Status s = check_outputs(outputs, inputs); !s) return fail(k_cmd, s.error().message, k_exit_usage);
  if (!opt.path.empty()) {
    inputs.push_back(opt.stats_json);
    if (Status s = check_frames(frame_pattern(opt), opt.frames > 0 ? opt.frames : k_default_frames, inputs); !s) {
      return fail(k_cmd, s.error().message, k_exit_usage);
    }
  }
  SignalCancel cancel;
  std::string label;
  auto svo = tree_for(*scene, opt, cancel, label);
  if (cancel.requested()) return fail(k_cmd, "cancelled", cancel.exit_code());
  if (!svo) return fail(k_cmd, svo.error().message, k_exit_error);
  if (!opt.path.empty()) {
    RenderOptions with_frames = opt;
    if (with_frames.frames == 0) with_frames.frames = k_default_frames;
    return run_path(with_frames, *path, *scene, *svo, label, cancel);
  }

  std::string backend;
  auto frame = render_frame(*svo, *scene, opt, backend);
  if (!frame) return fail(k_cmd, frame.error().message, k_exit_error);
  if (cancel.requested()) return fail(k_cmd, "cancelled", cancel.exit_code());  // nothing written yet
  std::string output = image_output(opt);
  if (Status s = save_image(output, frame->width, frame->height, frame->color); !s) return fail(k_cmd, s.error().message, k_exit_error);
  if (!opt.aov.empty()) {
    if (Status s = save_aov_exr(opt.aov, frame->width, frame->height, frame->hits); !s) return fail(k_cmd, s.error().message, k_exit_error);
  }
  if (!opt.stats_json.empty()) {
    if (Status s = write_stats_json(opt.stats_json, *scene, frame->stats, backend); !s) return fail(k_cmd, s.error().message, k_exit_error);
  }
  const FrameStats& st = frame->stats;
  std::printf("%s: %dx%d %s, %s, %s, %llu rays, %.2f iterations/ray, %.1f ms, %.2f Mrays/s\n", output.c_str(),
              frame->width, frame->height, std::string(to_string(scene->render.mode)).c_str(), label.c_str(), backend.c_str(),
              static_cast<unsigned long long>(st.rays_cast), st.mean_iterations, st.wall_ms, st.mrays_per_s);
  return k_exit_ok;
}

}  // namespace

Command add_render_command(CLI::App& app) {
  auto opt = std::make_shared<RenderOptions>();
  CLI::App* sub = app.add_subcommand("render", "Render a scene (built-in name, scene .json, .svo or glTF mesh) to a PNG or EXR");
  sub->add_option("scene", opt->scene, "Built-in scene name, scene file (.json), tree (.svo) or mesh (.gltf, .glb)")
      ->capture_default_str();
  sub->add_option("-o,--output", opt->output, "Output image (.png 8-bit sRGB, .exr float); default SCENE.png");
  sub->add_option("--width", opt->width, "Image width in pixels (default 1280)")->check(CLI::Range(1, 16384));
  sub->add_option("--height", opt->height, "Image height in pixels (default 720)")->check(CLI::Range(1, 16384));
  sub->add_option("--camera-pos", opt->camera_pos, "Camera position x,y,z (world; the volume is the unit cube)");
  sub->add_option("--camera-target", opt->camera_target, "Point the camera looks at, x,y,z");
  sub->add_option("--fov", opt->fov, "Vertical field of view in degrees (default 50)")->check(CLI::Range(1.0f, 170.0f));
  sub->add_option("--mode", opt->mode, "shaded, normals, iterations, depth or lod");
  sub->add_option("--branching", opt->branching, "Children per node when building, or to rebranch an .svo to: 8, 64 or 512");
  sub->add_option("--depth", opt->depth, "Build depth: 2^depth voxels per axis (default 10)")
      ->check(CLI::Range(1, OCTARAY_MAX_DEPTH));
  sub->add_option("--lod-bias", opt->lod_bias, "Stop at nodes smaller than this many pixels; 0 = off (default 1)")
      ->check(CLI::Range(0.0f, 64.0f));
  sub->add_option("--max-iterations", opt->max_iterations, "Loop steps per ray (default 4096)")->check(CLI::Range(1, 1 << 20));
  sub->add_flag_callback("--shadows", [opt] { opt->shadows = 1; }, "Hard shadows from the sun (the default)");
  sub->add_flag_callback("--no-shadows", [opt] { opt->shadows = 0; }, "No shadow rays");
  sub->add_flag("--solid", opt->solid, "Mesh: fill the inside of a closed mesh");
  sub->add_flag("--allow-outside-uris", opt->allow_outside_uris,
                "Mesh: let buffer and image URIs name files outside the model's folder (trusted models only)");
  sub->add_option("--threads", opt->threads, "Worker threads; 0 = all cores")->check(CLI::Range(0, 1024));
  sub->add_option("--backend", opt->backend, "gpu (headless OpenGL 4.5), cpu, or auto: gpu where it works")
      ->check(CLI::IsMember({"auto", "gpu", "cpu"}))
      ->capture_default_str();
  sub->add_option("--aov", opt->aov, "Also write hit data as a float EXR (channels t, x, y, z, level, iterations)");
  sub->add_option("--stats-json", opt->stats_json, "Write rays, iterations, ms and Mrays/s as JSON");
  sub->add_option("--beam", opt->beam, "Beam pre-pass: on (default) or off")->check(CLI::IsMember({"on", "off"}));
  sub->add_option("--reprojection", opt->reprojection, "Reuse the previous frame along a --path (GPU): on (default) or off")
      ->check(CLI::IsMember({"on", "off"}));
  sub->add_option("--reprojection-verify", opt->verify,
                  "Confirm each reused surface with a short ray: on (default) or off (reuse without a ray)")
      ->check(CLI::IsMember({"on", "off"}));
  sub->add_option("--path", opt->path, "Render a camera path (.json): -o takes a frame pattern, e.g. frames/%04d.png");
  sub->add_option("--frames", opt->frames, "Frames along --path (default 60)")->check(CLI::Range(1, 100000));
  sub->add_option("-p,--param", opt->params, "Scene parameter NAME=VALUE (repeatable)")->allow_extra_args(false);
  return {sub, [opt] { return run_render(*opt); }};
}

}  // namespace octaray::cli
