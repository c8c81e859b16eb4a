// Shared by `armcal run` and `armcal demo`: pipeline options wired to the terminal, and the
// closing lines that say what was done and where the report is.
#pragma once

#include <cstdio>
#include <iostream>
#include <string>

#include "armcal/pipeline/pipeline.hpp"
#include "armcal/report/table.hpp"
#include "command.hpp"

namespace armcal::cli {

/// Options that log stage lines and progress on stderr and stop on Ctrl-C.
inline PipelineOptions terminalPipelineOptions(const std::string& output, bool force, const std::string& from,
                                               const std::string& command_line) {
  PipelineOptions o;
  o.output_dir = output;
  o.force = force;
  o.from = from;
  o.command_line = command_line;
  o.cancelled = [] { return interrupted(); };
  o.log = [](const std::string& line) { std::cerr << wrapText(line, kConsoleColumns, "    ") << "\n"; };
  o.progress = [](std::size_t done, std::size_t total, const std::string& what) {
    printProgress("  ", done, total, what);
  };
  return o;
}

/// Prints the stage table (each summary word-wrapped under itself) and the report's location on stdout.
inline void printPipelineResult(const PipelineResult& r) {
  std::cout << "\nstages:\n";
  for (const auto& s : r.stages) {
    char t[32];
    std::snprintf(t, sizeof t, "%6.1f s", s.seconds);
    const std::string head = "  " + s.name + std::string(s.name.size() < 9 ? 9 - s.name.size() : 1, ' ') +
                             (s.skipped ? "reused  " : t) + "  ";
    std::string summary = wrapText(s.summary, kConsoleColumns - head.size());
    for (std::size_t at = summary.find('\n'); at != std::string::npos; at = summary.find('\n', at + 1))
      summary.insert(at + 1, head.size(), ' ');
    std::cout << head << summary << "\n";
  }
  char t[32];
  std::snprintf(t, sizeof t, "%.1f s", r.seconds);
  std::cout << "\ntotal " << t << "\nreport: " << r.report_html.string() << "\n        " << r.report_md.string()
            << "\n";
}

}  // namespace armcal::cli
