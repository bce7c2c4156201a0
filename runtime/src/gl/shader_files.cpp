#include "gl/shader_files.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "octaray_embedded_shaders.hpp"

namespace octaray::gl {
namespace {

const embedded::File* find_embedded(std::string_view name) {
  for (const embedded::File& f : embedded::k_files) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

}  // namespace

Result<std::string> ShaderFiles::read(std::string_view name) const {
  if (!dir_.empty()) {
    std::filesystem::path path = std::filesystem::path(dir_) / name;
    std::error_code ec;
    if (std::filesystem::is_regular_file(path, ec)) {
      std::ifstream in(path, std::ios::binary);
      std::ostringstream text;
      text << in.rdbuf();
      if (!in) return Error{path.string() + ": cannot read"};
      return text.str();
    }
  }
  if (const embedded::File* f = find_embedded(name)) return std::string(f->text);
  std::string where = dir_.empty() ? "among the embedded shaders" : "in " + dir_ + " nor among the embedded shaders";
  return Error{"shader file '" + std::string(name) + "' not found " + where};
}

std::vector<std::string_view> ShaderFiles::embedded_names() {
  std::vector<std::string_view> names;
  for (const embedded::File& f : embedded::k_files) names.push_back(f.name);
  return names;
}

}  // namespace octaray::gl
