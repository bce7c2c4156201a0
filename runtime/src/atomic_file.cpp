#include "octaray/atomic_file.hpp"

#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace octaray {

std::filesystem::path temporary_path_for(const std::filesystem::path& path) {
  std::filesystem::path tmp = path;
  tmp.replace_filename(path.stem().string() + ".tmp" + std::to_string(::getpid()) + path.extension().string());
  return tmp;
}

Status replace_with(const std::filesystem::path& tmp, const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (!ec) return {};
  std::error_code ignored;
  std::filesystem::remove(tmp, ignored);
  return Error{path.string() + ": cannot replace the file (" + ec.message() + ")"};
}

Status write_file_atomic(const std::filesystem::path& path, std::string_view bytes) {
  std::filesystem::path tmp = temporary_path_for(path);
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) return Error{path.string() + ": cannot open for writing"};
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!f.flush()) {
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      return Error{path.string() + ": write failed"};
    }
  }
  return replace_with(tmp, path);
}

Status check_regular_file(const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) return Error{path.string() + ": cannot open (missing or unreadable)"};
  if (std::filesystem::is_directory(st)) return Error{path.string() + ": is a directory"};
  if (!std::filesystem::is_regular_file(st)) return Error{path.string() + ": is not a regular file"};
  return {};
}

Result<std::string> read_file(const std::filesystem::path& path) {
  if (Status s = check_regular_file(path); !s) return s.error();
  std::ifstream f(path, std::ios::binary);
  if (!f) return Error{path.string() + ": cannot open (missing or unreadable)"};
  std::stringstream text;
  text << f.rdbuf();
  if (f.bad()) return Error{path.string() + ": read error"};
  return text.str();
}

}  // namespace octaray
