// The `--help` layout of every command (docs/cli.md: console lines fit 120 columns): CLI11's
// formatter with option and subcommand descriptions word-wrapped in their column, so no line of
// a command's manual is wider than kConsoleColumns.
//
//   app.formatter(std::make_shared<armcal::cli::HelpFormatter>());   // before the subcommands
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace armcal::cli {

/// CLI11's default help layout with the descriptions word-wrapped to kConsoleColumns (the
/// name/option column keeps its width; a description continues under itself). Footers are
/// printed as written: their lines are kept within the limit by the commands (test CliConsole).
class HelpFormatter : public CLI::Formatter {
 public:
  /// An option's description, word-wrapped to the columns right of the name column.
  std::string make_option_desc(const CLI::Option* opt) const override;
  /// A subcommand's line in its parent's list, its description word-wrapped the same way.
  std::string make_subcommand(const CLI::App* sub) const override;
};

}  // namespace armcal::cli
