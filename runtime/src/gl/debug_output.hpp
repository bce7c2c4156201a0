// GL debug output (KHR_debug, core in 4.3) forwarded into octaray::log, and
// debug groups that name the renderer's passes in GL debuggers.
#pragma once

#include <epoxy/gl.h>

namespace octaray::gl {

// Installs the forwarding callback in the current context and enables
// GL_DEBUG_OUTPUT (synchronous: messages arrive inside the offending call).
// This replaces any callback the context had.
void forward_debug_output();

// A named debug group for the length of a scope.
class DebugGroup {
 public:
  explicit DebugGroup(const char* name) { glPushDebugGroup(GL_DEBUG_SOURCE_APPLICATION, 0, -1, name); }
  ~DebugGroup() { glPopDebugGroup(); }
  DebugGroup(const DebugGroup&) = delete;
  DebugGroup& operator=(const DebugGroup&) = delete;
};

}  // namespace octaray::gl
