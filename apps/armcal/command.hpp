// The armcal CLI's subcommand registry. Each cmd_<name>.cpp registers itself:
//
//   static const bool registered = armcal::cli::registerCommand(
//       "calibrate", "Calibrate a camera from chessboard or ChArUco images",
//       [](CLI::App& app) -> armcal::cli::Runner {
//         auto opts = std::make_shared<Options>();
//         app.add_option("-o,--output", opts->output, "...")->required();
//         return [opts]() { ...; return 0; };
//       });
//
// main() builds one CLI11 subcommand per registration, parses, and runs the chosen one. Errors
// thrown as armcal::Error become "armcal <cmd>: error: <message>" and the error's exit code.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace armcal::cli {

/// Runs a parsed subcommand; returns the process exit code.
using Runner = std::function<int()>;
/// Adds the subcommand's options to `app` and returns the runner bound to them.
using Setup = std::function<Runner(CLI::App& app)>;

struct CommandRegistration {
  std::string name;         ///< Subcommand name, e.g. "calibrate".
  std::string description;  ///< One line shown in `armcal --help`.
  Setup setup;              ///< Option set-up.
  int order = 100;          ///< Position in --help (data-flow order).
};

/// Registers a subcommand; returns true so it can initialise a static.
bool registerCommand(const std::string& name, const std::string& description, Setup setup, int order = 100);

/// All registered subcommands.
std::vector<CommandRegistration>& commands();

/// True after SIGINT (Ctrl-C) or SIGTERM; long loops check it, finish the current frame or stage
/// and stop cleanly (main then commits the completed outputs).
bool interrupted();

/// The exit code for the signal received: 130 for SIGINT, 143 for SIGTERM.
int interruptedExitCode();

/// Prints a progress line "\r[done/total] what" on stderr when stderr is a terminal,
/// and a plain line every ~10 % otherwise (so CI logs stay short).
void printProgress(const std::string& task, std::size_t done, std::size_t total, const std::string& what);

}  // namespace armcal::cli
