// Options renamed for docs/cli.md's unit rule (an option named ...-deg is in degrees whatever
// --deg says; other angle options follow --deg): the old name stays known, hidden from --help, and
// is refused (exit 2) with the new name in the message, before the command runs.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace armcal::cli {

/// The message of the first renamed option given on the command line ("" when none): main prints
/// it as the command's error after parsing and exits 2.
inline std::string& renamedOptionError() {
  static std::string message;
  return message;
}

/// Adds the hidden option `old_name` (one value); giving it sets renamedOptionError() to
/// "<old_name> is now <new_name> <value> (<why>)".
inline CLI::Option* addRenamedOption(CLI::App& app, const std::string& old_name, const std::string& new_name,
                                     const std::string& why) {
  return app
      .add_option_function<std::string>(old_name,
                                        [old_name, new_name, why](const std::string& value) {
                                          if (renamedOptionError().empty())
                                            renamedOptionError() =
                                                old_name + " is now " + new_name + " " + value + " (" + why + ")";
                                        })
      ->group("");
}

}  // namespace armcal::cli
