// A small glTF 2.0 writer for the importer tests: one buffer, written as a
// .gltf with a base64 data: URI or as a .glb. The JSON is open (doc()) so a
// test can break any field on purpose.
#pragma once

#include <cstdint>
#include <cstring>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace octaray::test {

inline constexpr int k_gl_ubyte = 5121, k_gl_ushort = 5123, k_gl_uint = 5125, k_gl_float = 5126;

class GltfWriter {
 public:
  GltfWriter() { doc_ = {{"asset", {{"version", "2.0"}}}}; }

  nlohmann::json& doc() { return doc_; }
  std::vector<std::uint8_t>& buffer() { return bin_; }

  // Appends bytes (4-aligned) as a new buffer view; returns its index.
  int add_view(const void* data, std::size_t bytes, std::size_t stride = 0) {
    while (bin_.size() % 4 != 0) bin_.push_back(0);
    nlohmann::json view = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", bytes}};
    if (stride != 0) view["byteStride"] = stride;
    const auto* p = static_cast<const std::uint8_t*>(data);
    bin_.insert(bin_.end(), p, p + bytes);
    return push("bufferViews", view);
  }

  int add_accessor(int view, int component_type, std::size_t count, const std::string& type, std::size_t offset = 0,
                   bool normalized = false) {
    nlohmann::json a = {{"bufferView", view}, {"componentType", component_type}, {"count", count}, {"type", type}};
    if (offset != 0) a["byteOffset"] = offset;
    if (normalized) a["normalized"] = true;
    return push("accessors", a);
  }

  int add_vec3(const std::vector<glm::vec3>& v) {
    return add_accessor(add_view(v.data(), v.size() * sizeof(glm::vec3)), k_gl_float, v.size(), "VEC3");
  }
  int add_vec2(const std::vector<glm::vec2>& v) {
    return add_accessor(add_view(v.data(), v.size() * sizeof(glm::vec2)), k_gl_float, v.size(), "VEC2");
  }
  template <class T>
  int add_indices(const std::vector<T>& idx) {
    int type = sizeof(T) == 1 ? k_gl_ubyte : sizeof(T) == 2 ? k_gl_ushort : k_gl_uint;
    return add_accessor(add_view(idx.data(), idx.size() * sizeof(T)), type, idx.size(), "SCALAR");
  }

  // A mesh of one TRIANGLES primitive; `indices` < 0: not indexed.
  int add_mesh(int positions, int indices = -1, nlohmann::json extra_attributes = nlohmann::json::object()) {
    nlohmann::json prim = {{"attributes", extra_attributes}};
    prim["attributes"]["POSITION"] = positions;
    if (indices >= 0) prim["indices"] = indices;
    return push("meshes", {{"primitives", nlohmann::json::array({prim})}});
  }

  int add_node(nlohmann::json node) { return push("nodes", std::move(node)); }
  void set_scene(const std::vector<int>& roots) {
    doc_["scenes"] = nlohmann::json::array({{{"nodes", roots}}});
    doc_["scene"] = 0;
  }

  // .gltf text, the buffer inline as a data: URI.
  std::vector<std::uint8_t> gltf() const {
    nlohmann::json d = doc_;
    if (!bin_.empty() && !d.contains("buffers")) {
      d["buffers"] = {{{"byteLength", bin_.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin_)}}};
    }
    std::string text = d.dump();
    return {text.begin(), text.end()};
  }

  // .glb bytes: header, JSON chunk, BIN chunk.
  std::vector<std::uint8_t> glb() const {
    nlohmann::json d = doc_;
    if (!bin_.empty() && !d.contains("buffers")) d["buffers"] = {{{"byteLength", bin_.size()}}};
    std::string json = d.dump();
    while (json.size() % 4 != 0) json.push_back(' ');
    std::vector<std::uint8_t> bin = bin_;
    while (bin.size() % 4 != 0) bin.push_back(0);
    std::vector<std::uint8_t> out;
    auto u32 = [&](std::uint32_t v) {
      for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
    };
    std::uint32_t total = 12 + 8 + static_cast<std::uint32_t>(json.size()) +
                          (bin.empty() ? 0 : 8 + static_cast<std::uint32_t>(bin.size()));
    u32(0x46546C67), u32(2), u32(total);
    u32(static_cast<std::uint32_t>(json.size())), u32(0x4E4F534A);
    out.insert(out.end(), json.begin(), json.end());
    if (!bin.empty()) {
      u32(static_cast<std::uint32_t>(bin.size())), u32(0x004E4942);
      out.insert(out.end(), bin.begin(), bin.end());
    }
    return out;
  }

  static std::string base64(const std::vector<std::uint8_t>& bytes) {
    static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
      std::uint32_t v = bytes[i] << 16;
      if (i + 1 < bytes.size()) v |= bytes[i + 1] << 8;
      if (i + 2 < bytes.size()) v |= bytes[i + 2];
      out += k[v >> 18 & 63];
      out += k[v >> 12 & 63];
      out += i + 1 < bytes.size() ? k[v >> 6 & 63] : '=';
      out += i + 2 < bytes.size() ? k[v & 63] : '=';
    }
    return out;
  }

 private:
  int push(const char* key, nlohmann::json value) {
    if (!doc_.contains(key)) doc_[key] = nlohmann::json::array();
    doc_[key].push_back(std::move(value));
    return static_cast<int>(doc_[key].size() - 1);
  }

  nlohmann::json doc_;
  std::vector<std::uint8_t> bin_;
};

}  // namespace octaray::test
