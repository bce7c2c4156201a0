#include "octaray/log.hpp"

#include <cstdio>
#include <mutex>

namespace octaray {
namespace {

// The one process-wide sink. It is configuration, not a context: libraries
// and renderers stay independent objects; only their messages meet here.
std::mutex g_log_mutex;
LogCallback g_log_callback;
std::recursive_mutex g_call_mutex;

const char* level_name(LogLevel level) {
  switch (level) {
    case LogLevel::debug: return "debug";
    case LogLevel::info: return "info";
    case LogLevel::warning: return "warning";
    case LogLevel::error: return "error";
  }
  return "?";
}

}  // namespace

void set_log_callback(LogCallback callback) {
  std::lock_guard lock(g_log_mutex);
  g_log_callback = std::move(callback);
}

// Calls are serialised by a recursive lock of their own, and the callback
// runs on a copy taken under the callback's lock, so a callback may itself
// log or replace the callback.
void log(LogLevel level, std::string_view message) {
  LogCallback callback;
  {
    std::lock_guard lock(g_log_mutex);
    callback = g_log_callback;
  }
  std::lock_guard calling(g_call_mutex);
  if (callback) {
    callback(level, message);
  } else if (level >= LogLevel::warning) {
    std::fprintf(stderr, "octaray %s: %.*s\n", level_name(level), static_cast<int>(message.size()),
                 message.data());
  }
}

}  // namespace octaray
