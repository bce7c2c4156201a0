// octaray CLI: helpers every command uses: error reporting, number and byte
// formatting, aligned tables, the stderr progress bar and cancelling signals.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "octaray/procgen/scenes.hpp"
#include "octaray/result.hpp"
#include "octaray/svo.hpp"

namespace octaray::cli {

// JSON with keys in insertion order, so output reads like the table.
using Json = nlohmann::ordered_json;

// A file a command will write, checked before any work: `option` names it
// in errors ("-o", "--aov"); `extensions` lists the accepted endings (empty:
// any).
struct OutputFile {
  std::string option;
  std::string path;
  std::vector<std::string> extensions;
};
// Errors: an output that is empty, a directory, in a folder that does not
// exist, of an extension not accepted, the same file as an input (which it
// would replace) or as another output (one would overwrite the other).
Status check_outputs(const std::vector<OutputFile>& outputs, const std::vector<std::string>& inputs);

// `what` + " must end in .png, .exr, ..." unless `path`'s file name ends in
// one of `extensions` (any name when it is empty).
Status check_extension(const std::string& what, const std::string& path, const std::vector<std::string>& extensions);

// Two names of one file: compared after resolving ".", ".." and links (the
// file need not exist yet).
bool same_file(const std::string& a, const std::string& b);

// Prints "octaray <command>: error: <message>" to stderr and returns `code`.
int fail(std::string_view command, std::string_view message, int code);

// True when stderr is a terminal (progress bars only go there).
bool stderr_is_terminal();

// "1.50 MiB"-style size; exact bytes are printed beside it where it matters.
std::string human_bytes(std::uint64_t bytes);
// "123456 (120.6 KiB)".
std::string bytes_with_human(std::uint64_t bytes);
// Fixed-point number with `decimals` digits.
std::string fixed(double value, int decimals);
// JSON text, indented, with a newline: bytes that are not UTF-8 (a file
// name in another encoding) become U+FFFD rather than an exception.
std::string json_text(const Json& j);
// Human names of a branching: "8 (1 bit per axis per level)".
std::string branching_text(Branching b);

// Left column of labels, right column of values.
void print_fields(std::FILE* out, const std::vector<std::pair<std::string, std::string>>& fields);

// A table with a header row; numeric-looking cells are right-aligned.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  void print(std::FILE* out) const;
};

// A scene parameter as JSON: number, integer, boolean or [r,g,b].
Json param_json(const procgen::ParamDesc& desc, glm::vec3 value);

// A one-line progress bar on stderr, redrawn at most ~10 times a second.
// Disabled (every call a no-op) when `enabled` is false, e.g. not a tty.
// Thread-safety: update() may be called from any thread.
class ProgressBar {
 public:
  ProgressBar(std::string label, bool enabled);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // Shows `fraction` (0..1) done.
  void update(double fraction);
  // Erases the bar so that later output starts on a clean line.
  void finish();

 private:
  using Clock = std::chrono::steady_clock;
  std::string label_;
  bool enabled_ = false;
  bool drawn_ = false;
  std::mutex mutex_;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_draw_{};
};

// While alive, SIGINT (Ctrl-C), SIGTERM (kill, timeout) and SIGHUP (the
// terminal closed) set flag() instead of ending the process, so the work
// stops at its next check and nothing half-made is left; a second Ctrl-C
// gets the default action (exit at once; SIGKILL does so for the others:
// timeout sends SIGTERM to a child twice). The destructor
// restores the previous handlers. One instance at a time.
class SignalCancel {
 public:
  SignalCancel();
  ~SignalCancel();
  SignalCancel(const SignalCancel&) = delete;
  SignalCancel& operator=(const SignalCancel&) = delete;

  // For BuildDesc::cancel and save_svo().
  const std::atomic<bool>* flag() const;
  // True once a signal arrived.
  bool requested() const;
  // 128 + the first signal's number, as shells report it (130 for Ctrl-C).
  int exit_code() const;
};

}  // namespace octaray::cli
