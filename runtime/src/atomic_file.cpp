#include "octaray/atomic_file.hpp"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <utility>

namespace octaray {
namespace {

namespace fs = std::filesystem;

// Symlinks followed before a chain counts as a loop (as the kernel's ELOOP).
constexpr int k_max_links = 40;
// Writes go to the disk in blocks this large, with a cancel check between.
constexpr std::size_t k_write_block = std::size_t{8} << 20;

// The end of `path`'s symlink chain, which need not exist: "" for a loop.
fs::path follow_links(const fs::path& path) {
  fs::path p = path;
  for (int hops = 0; hops < k_max_links; ++hops) {
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(p, ec))) return p;
    fs::path next = fs::read_symlink(p, ec);
    if (ec) return p;
    p = next.is_absolute() ? next : p.parent_path() / next;
  }
  return {};
}

// "a pipe (FIFO)" for the file kinds a save must not replace.
const char* kind_of(mode_t mode) {
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a pipe (FIFO)";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Flushes a file (or a folder's entries) to the disk; best effort.
void sync_to_disk(const fs::path& path) {
  int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return;
  (void)::fsync(fd);
  ::close(fd);
}

// The pid of a temporary that temporary_path_for() named for `stem` and
// `ext` ("stem.tmp<pid>-<n>ext"), or 0 when `name` is not one.
long temporary_pid(const std::string& name, const std::string& stem, const std::string& ext) {
  std::string prefix = stem + ".tmp";
  if (name.size() <= prefix.size() + ext.size() || name.compare(0, prefix.size(), prefix) != 0 ||
      name.compare(name.size() - ext.size(), ext.size(), ext) != 0) {
    return 0;
  }
  std::string middle = name.substr(prefix.size(), name.size() - prefix.size() - ext.size());
  std::size_t dash = middle.find('-');
  auto digits = [](const std::string& s) {
    return !s.empty() && s.size() <= 18 && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  if (dash == std::string::npos || !digits(middle.substr(0, dash)) || !digits(middle.substr(dash + 1))) return 0;
  return std::stol(middle.substr(0, dash));
}

// Removes the temporaries of saves to `target` whose process has ended (a
// SIGKILL, a power cut); those of running processes stay.
void remove_stale_temporaries(const fs::path& target, const std::string& stem, const std::string& ext) {
  fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    long pid = temporary_pid(it->path().filename().string(), stem, ext);
    if (pid <= 0 || pid == ::getpid() || pid > INT32_MAX) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // still running, or not ours to judge
    std::error_code ignored;
    if (fs::is_regular_file(fs::symlink_status(it->path(), ignored))) fs::remove(it->path(), ignored);
  }
}

Status refuse(const fs::path& path, const fs::path& target, const std::string& why) {
  std::string name = path.string();
  if (target != path) name += " (a link to " + target.string() + ")";
  return Error{name + ": " + why};
}

}  // namespace

fs::path save_target(const fs::path& path) {
  fs::path target = follow_links(path);
  return target.empty() ? path : target;
}

Status check_output_path(const fs::path& path) {
  if (path.empty()) return Error{"an output file name is required"};
  fs::path target = follow_links(path);
  if (target.empty()) return Error{path.string() + ": too many levels of symbolic links"};
  struct stat st {};
  if (::stat(target.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) return refuse(path, target, "is a directory, not a file");
    if (!S_ISREG(st.st_mode)) {
      return refuse(path, target, std::string("is ") + kind_of(st.st_mode) + "; octaray replaces only regular files");
    }
    if ((st.st_mode & S_IWUSR) == 0 || ::access(target.c_str(), W_OK) != 0) {
      return refuse(path, target, "is read-only; not replaced (make it writable to replace it)");
    }
  } else if (errno != ENOENT) {
    return refuse(path, target, std::string("cannot be checked (") + std::strerror(errno) + ")");
  }
  fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return refuse(path, target, "directory " + dir.string() + " does not exist");
  if (::access(dir.c_str(), W_OK | X_OK) != 0) return refuse(path, target, "directory " + dir.string() + " is not writable");
  return {};
}

fs::path temporary_path_for(const fs::path& path) {
  // Beside the file replaced (a rename cannot cross file systems), named for
  // `path` (a writer that picks its format by extension sees the one asked for).
  // The process and a count: two threads saving one file write apart, and
  // the later rename wins whole.
  static std::atomic<unsigned> count{0};
  fs::path tmp = save_target(path);
  std::string stem = path.stem().string(), ext = path.extension().string();
  remove_stale_temporaries(tmp, stem, ext);
  tmp.replace_filename(stem + ".tmp" + std::to_string(::getpid()) + "-" + std::to_string(count++) + ext);
  return tmp;
}

Status replace_with(const fs::path& tmp, const fs::path& path, const std::atomic<bool>* cancel) {
  auto give_up = [&](Status why) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    return why;
  };
  if (cancel && cancel->load()) return give_up(Error{path.string() + ": not saved: cancelled"});
  // What was a file when the work began may be a device or pipe now.
  if (Status s = check_output_path(path); !s) return give_up(s);
  fs::path target = save_target(path);
  std::error_code ec;
  // A file replaced keeps its permissions (a private 0600 file stays private).
  fs::file_status old = fs::status(target, ec);
  if (!ec && fs::is_regular_file(old)) fs::permissions(tmp, old.permissions(), fs::perm_options::replace, ec);
  sync_to_disk(tmp);  // the bytes reach the disk before the name does
  if (cancel && cancel->load()) return give_up(Error{path.string() + ": not saved: cancelled"});
  fs::rename(tmp, target, ec);
  if (ec) return give_up(Error{path.string() + ": cannot replace the file (" + ec.message() + ")"});
  sync_to_disk(target.parent_path().empty() ? fs::path(".") : target.parent_path());
  return {};
}

AtomicFileWriter::AtomicFileWriter(fs::path path, fs::path tmp, int fd, const std::atomic<bool>* cancel)
    : path_(std::move(path)), tmp_(std::move(tmp)), fd_(fd), cancel_(cancel) {}

AtomicFileWriter::AtomicFileWriter(AtomicFileWriter&& other) noexcept
    : path_(std::move(other.path_)), tmp_(std::move(other.tmp_)), fd_(std::exchange(other.fd_, -1)), cancel_(other.cancel_) {
  other.tmp_.clear();
}

AtomicFileWriter::~AtomicFileWriter() {
  if (fd_ >= 0) ::close(fd_);
  std::error_code ignored;
  if (!tmp_.empty()) fs::remove(tmp_, ignored);
}

Result<AtomicFileWriter> AtomicFileWriter::open(const fs::path& path, const std::atomic<bool>* cancel) {
  if (Status s = check_output_path(path); !s) return s.error();
  fs::path tmp = temporary_path_for(path);
  // O_EXCL: a name planted at the temporary (a link) is never followed.
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) return Error{path.string() + ": cannot open for writing (" + std::strerror(errno) + ")"};
  return AtomicFileWriter(path, tmp, fd, cancel);
}

Status AtomicFileWriter::fail(const std::string& why) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  std::error_code ignored;
  fs::remove(tmp_, ignored);
  tmp_.clear();
  return Error{path_.string() + ": " + why};
}

Status AtomicFileWriter::write(std::string_view bytes) {
  if (fd_ < 0) return Error{path_.string() + ": not open for writing"};
  for (std::size_t done = 0; done < bytes.size();) {
    if (cancel_ && cancel_->load()) return fail("not saved: cancelled");
    std::size_t n = std::min(k_write_block, bytes.size() - done);
    ssize_t wrote = ::write(fd_, bytes.data() + done, n);
    if (wrote < 0 && errno == EINTR) continue;
    if (wrote <= 0) return fail(std::string("write failed (") + std::strerror(wrote < 0 ? errno : ENOSPC) + ")");
    done += static_cast<std::size_t>(wrote);
  }
  return {};
}

Status AtomicFileWriter::commit() {
  if (fd_ < 0) return Error{path_.string() + ": not open for writing"};
  int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0) return fail(std::string("write failed (") + std::strerror(errno) + ")");
  fs::path tmp = std::exchange(tmp_, fs::path());
  return replace_with(tmp, path_, cancel_);  // removes the temporary on failure
}

Status write_file_atomic(const fs::path& path, std::string_view bytes, const std::atomic<bool>* cancel) {
  auto file = AtomicFileWriter::open(path, cancel);
  if (!file) return file.error();
  if (Status s = file->write(bytes); !s) return s;
  return file->commit();
}

Status check_regular_file(const fs::path& path) {
  std::error_code ec;
  fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) return Error{path.string() + ": cannot open (missing or unreadable)"};
  if (fs::is_directory(st)) return Error{path.string() + ": is a directory"};
  if (!fs::is_regular_file(st)) return Error{path.string() + ": is not a regular file"};
  return {};
}

namespace {

// Reads a regular file of at most `max_bytes` into `out` (a std::string or
// byte vector): the error names the file and the fault.
template <class Bytes>
Status read_whole(const fs::path& path, std::uint64_t max_bytes, Bytes& out) {
  if (Status s = check_regular_file(path); !s) return s;
  int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return Error{path.string() + ": cannot open (missing or unreadable)"};
  struct stat st {};
  std::string fault;
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    fault = "is not a regular file";
  } else if (static_cast<std::uint64_t>(st.st_size) > max_bytes) {
    fault = std::to_string(st.st_size) + " bytes, over the limit of " + std::to_string(max_bytes) + " bytes for this kind of file";
  } else {
    out.resize(static_cast<std::size_t>(st.st_size));
    std::size_t done = 0;
    while (done < out.size()) {
      ssize_t got = ::read(fd, reinterpret_cast<char*>(out.data()) + done, out.size() - done);
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) break;
      done += static_cast<std::size_t>(got);
    }
    if (done != out.size()) fault = "read error";
  }
  ::close(fd);
  if (!fault.empty()) return Error{path.string() + ": " + fault};
  return {};
}

}  // namespace

Result<std::string> read_file(const fs::path& path, std::uint64_t max_bytes) {
  std::string text;
  if (Status s = read_whole(path, max_bytes, text); !s) return s.error();
  return text;
}

Result<std::vector<std::uint8_t>> read_binary_file(const fs::path& path, std::uint64_t max_bytes) {
  std::vector<std::uint8_t> bytes;
  if (Status s = read_whole(path, max_bytes, bytes); !s) return s.error();
  return bytes;
}

}  // namespace octaray
