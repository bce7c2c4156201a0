#include "octaray/atomic_file.hpp"

#include <atomic>
#include <fcntl.h>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace octaray {
namespace {

// The file a save replaces: a symlink's target (the link stays a link, and
// the file it names gets the new bytes), else `path` itself.
std::filesystem::path save_target(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_symlink(path, ec)) return path;
  std::filesystem::path target = std::filesystem::weakly_canonical(path, ec);
  return ec ? path : target;
}

// Flushes a file (or a folder's entries) to the disk; best effort.
void sync_to_disk(const std::filesystem::path& path) {
  int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return;
  (void)::fsync(fd);
  ::close(fd);
}

}  // namespace

std::filesystem::path temporary_path_for(const std::filesystem::path& path) {
  // Beside the file replaced (a rename cannot cross file systems), named for
  // `path` (a writer that picks its format by extension sees the one asked for).
  // The process and a count: two threads saving one file write apart, and
  // the later rename wins whole.
  static std::atomic<unsigned> count{0};
  std::filesystem::path tmp = save_target(path);
  tmp.replace_filename(path.stem().string() + ".tmp" + std::to_string(::getpid()) + "-" + std::to_string(count++) +
                       path.extension().string());
  return tmp;
}

Status replace_with(const std::filesystem::path& tmp, const std::filesystem::path& path) {
  std::filesystem::path target = save_target(path);
  std::error_code ec;
  // A file replaced keeps its permissions (a private 0600 file stays private).
  std::filesystem::file_status old = std::filesystem::status(target, ec);
  if (!ec && std::filesystem::is_regular_file(old)) {
    std::filesystem::permissions(tmp, old.permissions(), std::filesystem::perm_options::replace, ec);
  }
  sync_to_disk(tmp);  // the bytes reach the disk before the name does
  std::filesystem::rename(tmp, target, ec);
  if (!ec) {
    sync_to_disk(target.parent_path().empty() ? std::filesystem::path(".") : target.parent_path());
    return {};
  }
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
