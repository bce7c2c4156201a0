#include "cli_support.hpp"

#include <algorithm>
#include <cctype>
#include <iterator>
#include <csignal>
#include <cstdio>
#include <signal.h>
#include <unistd.h>

#include "octaray/atomic_file.hpp"
#include "scene_source.hpp"

namespace octaray::cli {
namespace {

// Written by the signal handler: must be lock-free atomics to be async-signal-safe.
std::atomic<bool> g_cancel{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);
constexpr int k_cancel_signals[] = {SIGINT, SIGTERM, SIGHUP};
struct sigaction g_previous[std::size(k_cancel_signals)] {};

extern "C" void on_cancel_signal(int signal) {
  int none = 0;
  g_signal.compare_exchange_strong(none, signal);
  g_cancel.store(true);
}

bool looks_numeric(const std::string& s) {
  return !s.empty() && (std::isdigit(static_cast<unsigned char>(s.front())) || s.front() == '-' || s.front() == '+');
}

}  // namespace

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ea, eb;
  std::filesystem::path pa = std::filesystem::weakly_canonical(a, ea), pb = std::filesystem::weakly_canonical(b, eb);
  return !ea && !eb && pa == pb;
}

Status check_extension(const std::string& what, const std::string& path, const std::vector<std::string>& extensions) {
  auto named = [&](const std::string& ext) { return editor::has_extension(std::filesystem::path(path).filename().string(), ext); };
  if (extensions.empty() || std::any_of(extensions.begin(), extensions.end(), named)) return {};
  std::string list;
  for (const std::string& e : extensions) list += (list.empty() ? "" : ", ") + e;
  return Error{what + " must end in " + list};
}

Status check_outputs(const std::vector<OutputFile>& outputs, const std::vector<std::string>& inputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const OutputFile& o = outputs[i];
    std::string what = o.option + " " + o.path;
    if (o.path.empty()) return Error{o.option + ": an output file name is required"};
    if (Status s = check_output_path(o.path); !s) return Error{o.option + " " + s.error().message};
    if (Status s = check_extension(what + ": the file name", o.path, o.extensions); !s) return s;
    for (const std::string& in : inputs) {
      if (!in.empty() && same_file(o.path, in)) return Error{what + ": is the input " + in + " (it would be replaced)"};
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (same_file(o.path, outputs[j].path)) return Error{what + ": is also the " + outputs[j].option + " file"};
    }
  }
  return {};
}

int fail(std::string_view command, std::string_view message, int code) {
  std::fflush(stdout);
  // Whole, whatever it quotes: lines stay lines, other control bytes are escaped.
  std::string text;
  for (std::size_t at = 0; at <= message.size();) {
    std::size_t end = std::min(message.find('\n', at), message.size());
    if (at > 0) text.push_back('\n');
    text.append(printable(message.substr(at, end - at)));
    at = end + 1;
  }
  std::fprintf(stderr, "octaray %.*s: error: %s\n", static_cast<int>(command.size()), command.data(), text.c_str());
  return code;
}

bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

std::string json_text(const Json& j) { return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n"; }

std::string fixed(double value, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

std::string human_bytes(std::uint64_t bytes) {
  static constexpr const char* k_units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  double v = static_cast<double>(bytes);
  int unit = 0;
  while (v >= 1024.0 && unit < 4) {
    v /= 1024.0;
    ++unit;
  }
  return unit == 0 ? std::to_string(bytes) + " B" : fixed(v, v < 10.0 ? 2 : 1) + " " + k_units[unit];
}

std::string bytes_with_human(std::uint64_t bytes) {
  return std::to_string(bytes) + " (" + human_bytes(bytes) + ")";
}

std::string branching_text(Branching b) {
  int bits = bits_per_axis(b);
  return std::to_string(static_cast<std::uint32_t>(b)) + " (" + std::to_string(bits) + " bit" + (bits == 1 ? "" : "s") +
         " per axis per level)";
}

void print_fields(std::FILE* out, const std::vector<std::pair<std::string, std::string>>& fields) {
  std::size_t width = 0;
  for (const auto& [label, value] : fields) width = std::max(width, label.size());
  for (const auto& [label, value] : fields) {
    std::fprintf(out, "%-*s  %s\n", static_cast<int>(width), label.c_str(), value.c_str());
  }
}

void Table::print(std::FILE* out) const {
  std::vector<std::size_t> width(header.size(), 0);
  for (std::size_t c = 0; c < header.size(); ++c) width[c] = header[c].size();
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size() && c < width.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  auto line = [&](const std::vector<std::string>& cells, bool is_header) {
    std::string text;
    for (std::size_t c = 0; c < width.size(); ++c) {
      const std::string cell = c < cells.size() ? cells[c] : "";
      std::string pad(width[c] - cell.size(), ' ');
      text += c == 0 ? "" : "  ";
      bool right = is_header ? !rows.empty() && c < rows[0].size() && looks_numeric(rows[0][c]) : looks_numeric(cell);
      text += right ? pad + cell : cell + pad;
    }
    while (!text.empty() && text.back() == ' ') text.pop_back();
    std::fprintf(out, "%s\n", text.c_str());
  };
  line(header, true);
  for (const auto& row : rows) line(row, false);
}

Json param_json(const procgen::ParamDesc& desc, glm::vec3 value) {
  switch (desc.type) {
    case procgen::ParamType::integer: return static_cast<long long>(value.x);
    case procgen::ParamType::boolean: return value.x != 0.0f;
    case procgen::ParamType::color: return Json::array({value.x, value.y, value.z});
    case procgen::ParamType::real: break;
  }
  return value.x;
}

ProgressBar::ProgressBar(std::string label, bool enabled) : label_(std::move(label)), enabled_(enabled) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(double fraction) {
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  Clock::time_point now = Clock::now();
  if (drawn_ && fraction < 1.0 && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  drawn_ = true;
  fraction = std::clamp(fraction, 0.0, 1.0);
  constexpr int k_width = 30;
  int filled = static_cast<int>(fraction * k_width);
  double elapsed = std::chrono::duration<double>(now - start_).count();
  std::string eta = fraction > 0.02 && fraction < 1.0 ? "  eta " + fixed(elapsed * (1.0 - fraction) / fraction, 1) + " s" : "";
  std::fprintf(stderr, "\r\033[K%s [%s%s] %5.1f%%  %.1f s%s", label_.c_str(), std::string(filled, '#').c_str(),
               std::string(k_width - filled, '.').c_str(), fraction * 100.0, elapsed, eta.c_str());
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  if (drawn_) std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  drawn_ = false;
  enabled_ = false;
}

SignalCancel::SignalCancel() {
  g_cancel.store(false);
  g_signal.store(0);
  struct sigaction action {};
  action.sa_handler = on_cancel_signal;
  sigemptyset(&action.sa_mask);
  for (std::size_t i = 0; i < std::size(k_cancel_signals); ++i) {
    // A second Ctrl-C ends the process at once; SIGTERM and SIGHUP may come
    // twice for one request (timeout signals the child and its group).
    action.sa_flags = k_cancel_signals[i] == SIGINT ? SA_RESETHAND : 0;
    sigaction(k_cancel_signals[i], &action, &g_previous[i]);
  }
}

SignalCancel::~SignalCancel() {
  for (std::size_t i = 0; i < std::size(k_cancel_signals); ++i) sigaction(k_cancel_signals[i], &g_previous[i], nullptr);
}

const std::atomic<bool>* SignalCancel::flag() const { return &g_cancel; }

bool SignalCancel::requested() const { return g_cancel.load(); }

int SignalCancel::exit_code() const { return 128 + (g_signal.load() > 0 ? g_signal.load() : SIGINT); }

}  // namespace octaray::cli
