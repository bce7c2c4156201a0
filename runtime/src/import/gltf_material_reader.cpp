#include "gltf_material_reader.hpp"

#include <cmath>

#include "octaray/log.hpp"
#include "tinygltf_config.hpp"

namespace octaray::import {
namespace {

bool known_wrap(int mode) {
  return mode == TINYGLTF_TEXTURE_WRAP_REPEAT || mode == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE ||
         mode == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT;
}

}  // namespace

MaterialReader::MaterialReader(const tinygltf::Model& gltf, MeshModel& out, std::string source)
    : gltf_(gltf), out_(out), source_(std::move(source)) {}

Result<std::uint32_t> MaterialReader::material(int index) {
  if (auto known = materials_.find(index); known != materials_.end()) return known->second;
  MeshMaterial m;
  if (index >= 0) {
    if (static_cast<std::size_t>(index) >= gltf_.materials.size()) {
      return fail("material " + std::to_string(index) + " does not exist");
    }
    std::string name = "material " + std::to_string(index);
    const tinygltf::PbrMetallicRoughness& pbr = gltf_.materials[static_cast<std::size_t>(index)].pbrMetallicRoughness;
    const std::vector<double>& factor = pbr.baseColorFactor;
    if (factor.size() != 4 || !std::isfinite(factor[0]) || !std::isfinite(factor[1]) || !std::isfinite(factor[2])) {
      return fail(name + ": baseColorFactor is not four finite numbers");
    }
    m.base_color = glm::clamp(glm::vec3(factor[0], factor[1], factor[2]), 0.0f, 1.0f);
    if (pbr.baseColorTexture.index >= 0) {
      auto tex = texture(pbr.baseColorTexture.index, name);
      if (!tex) return tex.error();
      m.texture = *tex;
      m.texcoord = pbr.baseColorTexture.texCoord;
      if (m.texcoord < 0) return fail(name + ": baseColorTexture.texCoord is negative");
      if (pbr.baseColorTexture.extensions.count("KHR_texture_transform")) {
        log(LogLevel::warning, source_ + ": " + name + ": KHR_texture_transform is ignored");
      }
    }
  }
  auto slot = static_cast<std::uint32_t>(out_.materials.size());
  out_.materials.push_back(m);
  materials_[index] = slot;
  return slot;
}

// Index into out.textures, or -1 when the texture has no image we can use
// (a source only an extension provides, e.g. KTX2): then the factor alone colours.
Result<int> MaterialReader::texture(int index, const std::string& user) {
  if (auto known = textures_.find(index); known != textures_.end()) return known->second;
  std::string name = user + ": texture " + std::to_string(index);
  if (static_cast<std::size_t>(index) >= gltf_.textures.size()) return fail(name + " does not exist");
  const tinygltf::Texture& tex = gltf_.textures[static_cast<std::size_t>(index)];
  if (tex.source < 0) {
    log(LogLevel::warning, source_ + ": " + name + " has no PNG or JPEG source; its base colour factor is used");
    return textures_[index] = -1;
  }
  if (static_cast<std::size_t>(tex.source) >= gltf_.images.size()) {
    return fail(name + ": image " + std::to_string(tex.source) + " does not exist");
  }
  const tinygltf::Image& img = gltf_.images[static_cast<std::size_t>(tex.source)];
  std::size_t texels =
      static_cast<std::size_t>(std::max(img.width, 0)) * static_cast<std::size_t>(std::max(img.height, 0));
  if (texels == 0 || img.component != 4 || img.bits != 8 || img.image.size() != texels * 4) {
    return fail(name + ": image " + std::to_string(tex.source) + (img.uri.empty() ? "" : " ('" + img.uri + "')") +
                " could not be loaded");
  }
  MeshTexture t{img.width, img.height, img.image};
  if (tex.sampler >= 0) {
    if (static_cast<std::size_t>(tex.sampler) >= gltf_.samplers.size()) {
      return fail(name + ": sampler " + std::to_string(tex.sampler) + " does not exist");
    }
    const tinygltf::Sampler& s = gltf_.samplers[static_cast<std::size_t>(tex.sampler)];
    if (known_wrap(s.wrapS)) t.wrap_s = s.wrapS;
    if (known_wrap(s.wrapT)) t.wrap_t = s.wrapT;
  }
  out_.textures.push_back(std::move(t));
  return textures_[index] = static_cast<int>(out_.textures.size() - 1);
}

}  // namespace octaray::import
