// load_gltf_generator*: bytes -> tinygltf model -> MeshModel -> binned octree.
#include <algorithm>
#include <chrono>
#include <climits>
#include <cstring>
#include <fstream>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <glm/geometric.hpp>
#include <tbb/parallel_invoke.h>

#include "gltf_image_decoder.hpp"
#include "gltf_scene_reader.hpp"
#include "mesh_generator_impl.hpp"
#include "mesh_topology.hpp"
#include "octaray/atomic_file.hpp"
#include "octaray/log.hpp"
#include "tinygltf_config.hpp"

namespace octaray {
namespace {

namespace fs = std::filesystem;

// Where a model's external buffers and images may come from: files in the
// model's folder (or below it, after every symlink), unless the caller
// allows any path. Models come from strangers (mods, downloads); a URI such
// as "../../etc/passwd" must not read the machine's files. The first
// refusal is kept so the error says why rather than "file not found".
struct UriPolicy {
  std::string base_dir;  // as handed to tinygltf: candidates it joins to it
  fs::path folder;       // the same, canonical; empty: a memory load, no files at all
  bool allow_outside = false;
  std::uint64_t max_bytes = 0;
  std::string refusal;

  // Whether tinygltf may read `candidate`: base_dir joined to a URI, or "./"
  // joined to it (tinygltf's second try, in the working directory: never ours).
  bool admits(const std::string& candidate) {
    if (folder.empty()) return refuse("external file '" + candidate + "' refused when loading from memory");
    // tinygltf joins with a '/' unless base_dir ends in one ("/" itself).
    const std::string prefix = !base_dir.empty() && base_dir.back() == '/' ? base_dir : base_dir + "/";
    if (candidate.compare(0, prefix.size(), prefix) != 0) return false;  // the second try, in "."
    std::string uri = candidate.substr(prefix.size());
    if (!uri.empty() && uri.front() == '/') {  // tinygltf would look for it below the folder
      return refuse("URI '" + uri + "' is an absolute path; glTF URIs are relative to the model's file");
    }
    std::error_code ec;
    fs::path resolved = fs::weakly_canonical(candidate, ec);
    if (ec) return false;
    auto [end, rest] = std::mismatch(folder.begin(), folder.end(), resolved.begin(), resolved.end());
    if (!allow_outside && end != folder.end()) {
      return refuse("URI '" + uri + "' names a file outside the model's folder " + folder.string() +
                    " (refused; MeshDesc::allow_outside_folder or --allow-outside-uris allows it)");
    }
    fs::file_status st = fs::status(resolved, ec);
    if (ec || !fs::exists(st)) return false;  // tinygltf says "File not found"
    if (fs::is_directory(st)) return refuse("URI '" + uri + "' names a directory, not a file");
    if (!fs::is_regular_file(st)) return refuse("URI '" + uri + "' names a pipe, socket or device, not a regular file");
    return true;
  }
  bool refuse(std::string why) {
    if (refusal.empty()) refusal = std::move(why);
    return false;
  }
};

tinygltf::FsCallbacks policy_files(UriPolicy& policy) {
  tinygltf::FsCallbacks fs{};
  fs.FileExists = [](const std::string& path, void* p) { return static_cast<UriPolicy*>(p)->admits(path); };
  fs.ExpandFilePath = [](const std::string& path, void*) { return path; };  // no ~ or $VAR expansion
  fs.ReadWholeFile = [](std::vector<unsigned char>* out, std::string* err, const std::string& path, void* p) {
    auto& policy = *static_cast<UriPolicy*>(p);
    if (!policy.admits(path)) return false;
    auto bytes = read_binary_file(path, policy.max_bytes);  // a regular file still, within the limit
    if (!bytes) {
      policy.refuse(bytes.error().message);
      if (err) *err += bytes.error().message;
      return false;
    }
    *out = std::move(*bytes);
    return true;
  };
  fs.WriteWholeFile = [](std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; };
  fs.user_data = &policy;
  return fs;
}

// tinygltf's messages end in newlines and may repeat; one line reads better.
std::string one_line(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  for (char& c : text) c = c == '\n' ? ';' : c;
  return text;
}

// tinygltf converts `extras` and `extensions` to its Value type
// recursively, so "[[[[...]]]]" deep enough overflows the stack. Real files
// nest a dozen levels; anything past this is refused before parsing.
constexpr int k_max_json_depth = 128;

// Deepest bracket nesting of JSON text, strings skipped (escapes included).
int json_depth(std::span<const std::uint8_t> text) {
  int depth = 0, deepest = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    char c = static_cast<char>(text[i]);
    if (in_string) {
      i += c == '\\';  // skip the escaped character
      in_string = c != '"';
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

// The JSON of a .glb (its first chunk, as far as the bytes go) or a .gltf.
std::span<const std::uint8_t> json_text(std::span<const std::uint8_t> bytes, bool binary) {
  if (!binary) return bytes;
  if (bytes.size() < 20) return {};
  std::uint32_t length = 0;
  std::memcpy(&length, bytes.data() + 12, 4);  // GLB is little-endian, as is every platform we build for
  return bytes.subspan(20, std::min<std::size_t>(length, bytes.size() - 20));
}

// `base_dir` empty: a memory load, no external files.
Result<tinygltf::Model> parse(std::span<const std::uint8_t> bytes, const std::string& source,
                              const std::string& base_dir, const MeshDesc& desc) {
  if (bytes.size() > UINT_MAX) return Error{source + ": larger than 4 GiB"};
  tinygltf::Model model;
  tinygltf::TinyGLTF gltf;
  import::ImageDecodeContext images{&model, desc.max_texture_pixels};
  gltf.SetImageLoader(import::decode_gltf_image, &images);
  UriPolicy policy{base_dir, {}, desc.allow_outside_folder, desc.max_file_bytes, {}};
  std::error_code ec;
  if (!base_dir.empty()) policy.folder = fs::weakly_canonical(base_dir, ec);
  if (ec) return Error{source + ": cannot resolve its folder " + base_dir + " (" + ec.message() + ")"};
  gltf.SetFsCallbacks(policy_files(policy));
  std::string err, warn;
  auto size = static_cast<unsigned int>(bytes.size());
  bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  // Data URIs live in the JSON and cost about five times their size to decode.
  std::span<const std::uint8_t> json = json_text(bytes, binary);
  if (json.size() > desc.max_json_bytes) {
    return Error{source + ": its JSON is " + std::to_string(json.size()) + " bytes, over the limit of " +
                 std::to_string(desc.max_json_bytes) + " (MeshDesc::max_json_bytes)"};
  }
  if (json_depth(json) > k_max_json_depth) {
    return Error{source + ": JSON nested deeper than " + std::to_string(k_max_json_depth) + " levels"};
  }
  bool ok = binary ? gltf.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), size, base_dir)
                   : gltf.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()), size,
                                              base_dir);
  if (!warn.empty()) log(LogLevel::warning, source + ": " + one_line(warn));
  if (!ok && !policy.refusal.empty()) return Error{source + ": " + policy.refusal};
  if (!ok) return Error{source + ": " + (err.empty() ? "not a glTF file" : one_line(err))};
  return model;
}

// Area-weighted mean colour of the surface (material factor x mean texel x
// mean vertex colour): what the hidden interior shows at coarse levels.
glm::vec3 mean_surface_color(const import::MeshModel& m) {
  glm::dvec3 sum(0.0);
  double area = 0.0;
  std::vector<glm::vec3> texture_mean(m.textures.size());
  for (std::size_t i = 0; i < m.textures.size(); ++i) texture_mean[i] = m.textures[i].mean();
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const MeshTriangle& tri = m.triangles[t];
    const import::TriangleAttributes& a = m.attributes[t];
    const import::MeshMaterial& mat = m.materials[a.material];
    double w = 0.5 * glm::length(glm::cross(tri.corner[1] - tri.corner[0], tri.corner[2] - tri.corner[0]));
    glm::vec3 c = mat.base_color;
    if (a.flags & import::TriangleAttributes::has_colors) {
      c *= (m.colors[a.vertex[0]] + m.colors[a.vertex[1]] + m.colors[a.vertex[2]]) / 3.0f;
    }
    if (mat.texture >= 0) c *= texture_mean[static_cast<std::size_t>(mat.texture)];
    sum += w * glm::dvec3(c);
    area += w;
  }
  return area > 0.0 && std::isfinite(area) ? glm::vec3(sum / area) : glm::vec3(1.0f);
}

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

Result<std::unique_ptr<MeshGenerator>> make_generator(import::MeshModel model, const MeshDesc& desc,
                                                      const std::string& source,
                                                      std::chrono::steady_clock::time_point start) {
  auto impl = std::make_unique<MeshGenerator::Impl>();
  impl->model = std::move(model);
  MeshStats& stats = impl->model.stats;
  stats.read_ms = ms_since(start);
  const auto binning = std::chrono::steady_clock::now();
  // A surface bins the triangles while the weld runs (the two share
  // nothing); a fill needs to know first whether the mesh is closed. A
  // filled octree splits at 8 triangles, not 12: inside labels are then
  // decided along shorter paths, among fewer faces. A fill given up falls
  // back to the very octree (and so the voxels) of a surface load.
  const std::span<const MeshTriangle> triangles = impl->model.triangles;
  if (desc.solid_fill) {
    stats.closed = import::is_closed(impl->model);
  } else {
    tbb::parallel_invoke([&] { stats.closed = import::is_closed(impl->model); },
                         [&] { impl->octree = import::TriangleOctree(triangles, {}); });
  }
  impl->model.vertices = {};  // only the weld needs them
  impl->fill = desc.solid_fill && stats.closed;
  if (desc.solid_fill && !stats.closed) {
    log(LogLevel::warning, source +
                               ": the mesh has boundary edges (it is not closed); solid_fill is ignored and "
                               "only its surface is voxelised");
    impl->octree = import::TriangleOctree(triangles, {});
  }
  impl->interior = make_interior_payload(mean_surface_color(impl->model));
  if (impl->fill) {
    impl->octree = import::TriangleOctree(triangles, {.split_above = 8, .label_inside = true});
    const std::size_t unresolved = impl->octree.unresolved_labels();
    if (unresolved >= import::TriangleOctree::Desc{}.max_unresolved) {
      impl->fill = false;
      impl->octree = import::TriangleOctree(triangles, {});
      log(LogLevel::warning, source + ": " + std::to_string(unresolved) +
                                 " inside labels could not be decided robustly (faces that coincide or cross); "
                                 "solid_fill is ignored and only its surface is voxelised");
    } else if (unresolved > 0) {
      log(LogLevel::warning, source + ": " + std::to_string(unresolved) +
                                 " inside labels could not be decided robustly; the fill may be wrong near them");
    }
  }
  stats.solid_filled = impl->fill;
  stats.bin_ms = ms_since(binning);
  stats.octree_nodes = static_cast<std::uint32_t>(impl->octree.node_count());
  stats.octree_levels = impl->octree.levels();
  stats.octree_references = impl->octree.reference_count();
#if defined(__GLIBC__)
  // The import's transients (the tinygltf model, the weld, the binning
  // lists) leave freed heap that glibc keeps: 57 MB for 810k triangles,
  // which the build's peak RSS then carried. Hand it back (~1 ms).
  malloc_trim(0);
#endif
  stats.load_ms = ms_since(start);
  return std::make_unique<MeshGenerator>(std::move(impl));
}

// The scene's triangles and attributes; the tinygltf model (a copy of
// every buffer) is gone when this returns, before the octree is built.
Result<import::MeshModel> read_model(std::span<const std::uint8_t> bytes, const std::string& source,
                                     const std::string& base_dir, const MeshDesc& desc) {
  auto gltf = parse(bytes, source, base_dir, desc);
  if (!gltf) return gltf.error();
  return import::read_gltf_scene(*gltf, desc, source);
}

// `read` gives the model (and frees what it read it from); then the octree.
template <class Read>
Result<std::unique_ptr<MeshGenerator>> load(const std::string& source, const MeshDesc& desc, Read read) {
  auto start = std::chrono::steady_clock::now();
  try {
    Result<import::MeshModel> model = read();
    if (!model) return model.error();
    return make_generator(std::move(*model), desc, source, start);
  } catch (const std::bad_alloc&) {
    return Error{source + ": out of memory while loading"};
  } catch (const std::exception& e) {  // tinygltf's JSON layer may throw on malformed input
    return Error{source + ": " + e.what()};
  }
}

}  // namespace

Result<std::unique_ptr<MeshGenerator>> load_gltf_generator(const MeshDesc& desc) {
  std::string source = desc.path.string();
  std::error_code ec;
  if (!fs::exists(desc.path, ec)) return Error{source + ": no such file"};
  std::string base_dir = desc.path.parent_path().string();
  if (base_dir.empty()) base_dir = ".";
  return load(source, desc, [&]() -> Result<import::MeshModel> {
    auto bytes = read_binary_file(desc.path, std::min<std::uint64_t>(desc.max_file_bytes, UINT_MAX));
    if (!bytes) return bytes.error();
    return read_model(*bytes, source, base_dir, desc);  // the file's bytes are freed on return
  });
}

Result<std::unique_ptr<MeshGenerator>> load_gltf_generator_from_memory(std::span<const std::uint8_t> bytes,
                                                                       const MeshDesc& desc) {
  const std::string source = "glTF in memory";
  return load(source, desc, [&] { return read_model(bytes, source, "", desc); });
}

}  // namespace octaray
