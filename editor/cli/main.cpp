// octaray: the headless command-line tool. Each subcommand lives in its own
// file (build_command.cpp, info_command.cpp, ...) and registers itself through
// commands.hpp; this file only parses and dispatches.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "commands.hpp"

namespace {

int run(int argc, char** argv) {
  CLI::App app{"octaray: build, inspect and render sparse voxel octrees", "octaray"};
  app.set_version_flag("--version", "octaray " OCTARAY_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);

  std::vector<octaray::cli::Command> commands;
  commands.push_back(octaray::cli::add_build_command(app));
  commands.push_back(octaray::cli::add_info_command(app));
  commands.push_back(octaray::cli::add_render_command(app));
  commands.push_back(octaray::cli::add_bench_command(app));

  // CLI11 only says "a subcommand is required" for a misspelt one: name it.
  if (argc > 1 && argv[1][0] != '-' &&
      std::none_of(commands.begin(), commands.end(), [&](const auto& c) { return c.app->get_name() == argv[1]; })) {
    std::string names;
    for (const octaray::cli::Command& c : commands) names += (names.empty() ? "" : ", ") + c.app->get_name();
    std::fprintf(stderr, "octaray: error: unknown command '%s' (commands: %s)\nRun with --help for more information.\n",
                 argv[1], names.c_str());
    return octaray::cli::k_exit_usage;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);  // prints help, the version or the error
    return code == 0 ? octaray::cli::k_exit_ok : octaray::cli::k_exit_usage;
  }
  for (const octaray::cli::Command& command : commands) {
    if (command.app->parsed()) return command.run();
  }
  return octaray::cli::k_exit_usage;  // require_subcommand(1) makes this unreachable
}

}  // namespace

int main(int argc, char** argv) {
  // Nothing may escape as a crash: every failure ends in a message and a code.
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "octaray: internal error: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "octaray: internal error (unknown exception)\n");
  }
  return octaray::cli::k_exit_error;
}
