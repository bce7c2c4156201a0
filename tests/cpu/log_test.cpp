// The log channel: messages reach the callback in order, and a callback
// that logs again or replaces itself does not deadlock.
#include <gtest/gtest.h>

#include <future>
#include <string>
#include <vector>

#include "octaray/log.hpp"

namespace octaray {
namespace {

TEST(Log, CallbackMayLogAndReplaceItself) {
  std::vector<std::string> seen;
  set_log_callback([&](LogLevel, std::string_view m) {
    seen.emplace_back(m);
    if (m == "outer") log(LogLevel::info, "inner");
    if (m == "last") set_log_callback({});
  });
  // On a thread, so that a deadlock fails the test instead of hanging it.
  auto done = std::async(std::launch::async, [] {
    log(LogLevel::info, "outer");
    log(LogLevel::info, "last");
    log(LogLevel::debug, "after");  // the default sink: debug is dropped
  });
  ASSERT_EQ(done.wait_for(std::chrono::seconds(20)), std::future_status::ready) << "log() deadlocked";
  EXPECT_EQ(seen, (std::vector<std::string>{"outer", "inner", "last"}));
}

}  // namespace
}  // namespace octaray
