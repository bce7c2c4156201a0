// octaray: the one log channel. Library messages (and later GL debug output)
// go to a user-settable callback; by default warnings and errors go to stderr.
#pragma once

#include <functional>
#include <string_view>

namespace octaray {

enum class LogLevel { debug, info, warning, error };

// Receives every library message. Called from any thread, serialised; it
// may itself call log() or set_log_callback().
using LogCallback = std::function<void(LogLevel, std::string_view message)>;

// Replaces the log callback; an empty function restores the stderr default.
void set_log_callback(LogCallback callback);
// Sends a message through the current callback. Thread-safe.
void log(LogLevel level, std::string_view message);

}  // namespace octaray
