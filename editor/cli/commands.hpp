// octaray CLI: the subcommands. Each command file adds its CLI11 subcommand
// and returns how to run it once parsed; main.cpp only lists them.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace octaray::cli {

// Process exit codes shared by every command.
inline constexpr int k_exit_ok = 0;
inline constexpr int k_exit_error = 1;       // bad input: unknown scene, unreadable or corrupt file
inline constexpr int k_exit_usage = 2;       // bad arguments
inline constexpr int k_exit_cancelled = 130;  // Ctrl-C (128 + SIGINT); SignalCancel::exit_code() gives 143 for SIGTERM

// A registered subcommand: its parser and what to do when it was chosen.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

// `octaray build SCENE -o FILE.svo ...` (build_command.cpp).
Command add_build_command(CLI::App& app);
// `octaray info FILE.svo ...` (info_command.cpp).
Command add_info_command(CLI::App& app);
// `octaray render SCENE -o FILE.png ...` (render_command.cpp).
Command add_render_command(CLI::App& app);
// `octaray bench ...` (bench_command.cpp).
Command add_bench_command(CLI::App& app);

}  // namespace octaray::cli
