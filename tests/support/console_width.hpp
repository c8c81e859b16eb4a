// docs/cli.md's console rule, for the tests that run the built tool: no line a command prints is
// wider than 120 columns (UTF-8 code points, not bytes; a progress line's '\r' starts a new line),
// but two kinds docs/cli.md allows: its error line ("armcal <command>: error: ..." is one line
// however long) and a line holding a single word (a long file path is printed whole).
//
//   const CliRun r = runArmcalCli("demo --quick -o d");
//   armcal::test::expectConsoleFits(r.output, "armcal demo --quick");
#pragma once

#include <gtest/gtest.h>

#include <cstddef>
#include <string>

namespace armcal::test {

/// The console limit of docs/cli.md.
inline constexpr std::size_t kConsoleLimit = 120;

/// Columns of a terminal line: UTF-8 code points (continuation bytes 10xxxxxx do not count).
inline std::size_t consoleColumns(const std::string& line) {
  std::size_t n = 0;
  for (char c : line) n += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  return n;
}

/// True for the one-line error of docs/cli.md: "armcal <command>: error: ...".
inline bool isErrorLine(const std::string& line) {
  return line.rfind("armcal ", 0) == 0 && line.find(": error: ") != std::string::npos &&
         line.find(": error: ") == line.find(':');
}

/// True for a line of one word after its indentation (a path too long for any line).
inline bool isSingleWordLine(const std::string& line) {
  const std::size_t start = line.find_first_not_of(' ');
  return start != std::string::npos && line.find(' ', start) == std::string::npos;
}

/// The widest line of `text` but error and single-word lines (lines end at '\n'; a progress line's
/// '\r' starts a new one).
inline std::string widestConsoleLine(const std::string& text) {
  std::string widest, line;
  for (char c : text + "\n") {
    if (c == '\n' || c == '\r') {
      const bool allowed = isErrorLine(line) || isSingleWordLine(line);
      if (!allowed && consoleColumns(line) > consoleColumns(widest)) widest = line;
      line.clear();
    } else {
      line += c;
    }
  }
  return widest;
}

/// Expects every line of `text` (what `what` printed) but error and single-word lines within
/// kConsoleLimit columns.
inline void expectConsoleFits(const std::string& text, const std::string& what) {
  const std::string w = widestConsoleLine(text);
  EXPECT_LE(consoleColumns(w), kConsoleLimit) << what << " printed a line of " << consoleColumns(w) << " columns:\n"
                                              << w;
}

}  // namespace armcal::test
