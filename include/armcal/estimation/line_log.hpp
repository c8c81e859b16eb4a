// armcal/estimation/line_log.hpp — a text file written line by line that is complete after every line.
//
// A tracking run may last hours and end by Ctrl-C, a camera unplugged or a killed process. Its CSV of
// joint angles must then still be usable up to the last frame. LineLog creates a file that did not
// exist before (or, with Overwrite::kAllow, truncates one), and appends each line with a single
// write() of the whole line followed by a flush to the kernel, so the file on disk always ends with
// a complete line: a reader never sees half a row, whatever stops the writer. (The atomic
// temp-and-rename of atomic_file.hpp suits outputs written once; a log that must survive an
// interruption is better appended to.) A write that fails half-way (disk full) is cut back to the
// last complete line before the error is thrown. While an OutputSet is active (output_set.hpp), the
// log grows in a hidden temporary that the set renames with the command's other outputs.
//
//   armcal::LineLog log("track.csv", armcal::Overwrite::kRefuse);   // InputError if it exists
//   log.writeLine("t,q1,q2");
//   log.writeLine("0.000,0.1,0.2");
#pragma once

#include <filesystem>
#include <string>

#include "armcal/core/atomic_file.hpp"

namespace armcal {

/// An append-only text file, complete after every writeLine (see the header comment).
class LineLog {
 public:
  /// Creates `path` (its folder must exist). Throws InputError naming the file when it exists and
  /// `policy` is kRefuse, or when it cannot be created.
  LineLog(const std::filesystem::path& path, Overwrite policy);
  ~LineLog();
  LineLog(const LineLog&) = delete;
  LineLog& operator=(const LineLog&) = delete;
  /// Appends `line` and a newline ('\n' inside `line` is allowed: it is written as given) in one
  /// write; throws InputError naming the file on a write error (e.g. disk full), after cutting off
  /// any part of the line already written, so the file still ends with a complete line.
  void writeLine(const std::string& line);
  /// Lines written so far.
  std::size_t lines() const { return lines_; }
  /// The file.
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::size_t lines_ = 0;
  std::size_t bytes_ = 0;  // size of the complete lines on disk
};

}  // namespace armcal
