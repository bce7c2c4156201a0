// load_gltf_generator*: bytes -> tinygltf model -> MeshModel -> binned octree.
#include <algorithm>
#include <chrono>
#include <climits>
#include <cstring>
#include <fstream>
#include <glm/geometric.hpp>

#include "gltf_image_decoder.hpp"
#include "gltf_scene_reader.hpp"
#include "mesh_generator_impl.hpp"
#include "mesh_topology.hpp"
#include "octaray/log.hpp"
#include "tinygltf_config.hpp"

namespace octaray {
namespace {

// File callbacks for memory loads: every external URI is refused.
tinygltf::FsCallbacks no_files() {
  tinygltf::FsCallbacks fs{};
  fs.FileExists = [](const std::string&, void*) { return false; };
  fs.ExpandFilePath = [](const std::string& path, void*) { return path; };
  fs.ReadWholeFile = [](std::vector<unsigned char>*, std::string* err, const std::string& path, void*) {
    if (err) *err += "external file '" + path + "' refused when loading from memory";
    return false;
  };
  fs.WriteWholeFile = [](std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; };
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
  if (base_dir.empty()) gltf.SetFsCallbacks(no_files());
  std::string err, warn;
  auto size = static_cast<unsigned int>(bytes.size());
  bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  if (json_depth(json_text(bytes, binary)) > k_max_json_depth) {
    return Error{source + ": JSON nested deeper than " + std::to_string(k_max_json_depth) + " levels"};
  }
  bool ok = binary ? gltf.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), size, base_dir)
                   : gltf.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()), size,
                                              base_dir);
  if (!warn.empty()) log(LogLevel::warning, source + ": " + one_line(warn));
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
    glm::vec3 c = mat.base_color * (a.color[0] + a.color[1] + a.color[2]) / 3.0f;
    if (mat.texture >= 0) c *= texture_mean[static_cast<std::size_t>(mat.texture)];
    sum += w * glm::dvec3(c);
    area += w;
  }
  return area > 0.0 && std::isfinite(area) ? glm::vec3(sum / area) : glm::vec3(1.0f);
}

Result<std::unique_ptr<MeshGenerator>> make_generator(import::MeshModel model, const MeshDesc& desc,
                                                      const std::string& source,
                                                      std::chrono::steady_clock::time_point start) {
  auto impl = std::make_unique<MeshGenerator::Impl>();
  impl->model = std::move(model);
  MeshStats& stats = impl->model.stats;
  stats.closed = import::is_closed(impl->model.triangles);
  impl->fill = desc.solid_fill && stats.closed;
  if (desc.solid_fill && !stats.closed) {
    log(LogLevel::warning, source +
                               ": the mesh has boundary edges (it is not closed); solid_fill is ignored and "
                               "only its surface is voxelised");
  }
  stats.solid_filled = impl->fill;
  impl->interior = make_interior_payload(mean_surface_color(impl->model));
  impl->octree = import::TriangleOctree(impl->model.triangles, {.label_inside = impl->fill});
  stats.octree_nodes = static_cast<std::uint32_t>(impl->octree.node_count());
  stats.octree_levels = impl->octree.levels();
  stats.octree_references = impl->octree.reference_count();
  if (impl->octree.unresolved_labels() > 0) {
    log(LogLevel::warning, source + ": " + std::to_string(impl->octree.unresolved_labels()) +
                               " inside labels could not be decided robustly; the fill may be wrong near them");
  }
  stats.load_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return std::make_unique<MeshGenerator>(std::move(impl));
}

Result<std::unique_ptr<MeshGenerator>> load(std::span<const std::uint8_t> bytes, const std::string& source,
                                            const std::string& base_dir, const MeshDesc& desc) {
  auto start = std::chrono::steady_clock::now();
  try {
    auto gltf = parse(bytes, source, base_dir, desc);
    if (!gltf) return gltf.error();
    auto model = import::read_gltf_scene(*gltf, desc, source);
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
  if (!std::filesystem::is_regular_file(desc.path, ec)) {
    return Error{source + (std::filesystem::exists(desc.path, ec) ? ": not a regular file" : ": no such file")};
  }
  std::uintmax_t size = std::filesystem::file_size(desc.path, ec);
  if (ec || size > UINT_MAX) return Error{source + (ec ? ": cannot read the file size" : ": larger than 4 GiB")};
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  std::ifstream in(desc.path, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()))) {
    return Error{source + ": cannot read the file"};
  }
  std::string base_dir = desc.path.parent_path().string();
  return load(bytes, source, base_dir.empty() ? "." : base_dir, desc);
}

Result<std::unique_ptr<MeshGenerator>> load_gltf_generator_from_memory(std::span<const std::uint8_t> bytes,
                                                                       const MeshDesc& desc) {
  return load(bytes, "glTF in memory", "", desc);
}

}  // namespace octaray
