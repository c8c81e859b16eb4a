// armcal/core/atomic_file.hpp — write outputs so that a user never sees a half-written file.
//
// Every output armcal writes goes through `writeAtomically`: the content is written to a temporary
// file in the destination's directory, flushed, and renamed over the destination only when complete.
// An existing destination is refused unless the caller passes `Overwrite::kAllow` (the CLI's --force).
//
//   armcal::writeTextAtomically("out/camera_info.yaml", text, armcal::Overwrite::kRefuse);
//   armcal::writeAtomically("out/camera.yaml", [&](const std::filesystem::path& tmp) {
//     cv::FileStorage fs(tmp.string(), cv::FileStorage::WRITE); ...  // write into `tmp`
//   }, armcal::Overwrite::kAllow);
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace armcal {

/// What to do when the destination file already exists.
enum class Overwrite { kRefuse, kAllow };

/// Throws InputError if `path` cannot be written: its directory is missing or not writable, or it
/// exists and `policy` is kRefuse. Call it before long work so the user learns early.
void checkWritable(const std::filesystem::path& path, Overwrite policy);

/// Calls `writer(tmp)` to produce the content in a temporary file beside `path` (same extension, so
/// format-sniffing writers such as cv::FileStorage work), then renames it onto `path`. On any
/// exception the temporary file is removed and the exception rethrown; `path` is untouched.
void writeAtomically(const std::filesystem::path& path,
                     const std::function<void(const std::filesystem::path& tmp)>& writer, Overwrite policy);

/// Writes `content` to `path` atomically (see writeAtomically).
void writeTextAtomically(const std::filesystem::path& path, const std::string& content, Overwrite policy);

/// Reads a whole text file; throws InputError naming the file when it cannot be read.
std::string readTextFile(const std::filesystem::path& path);

/// As readTextFile, and refuses binary content: InputError "<file>: not a text file (NUL byte at
/// offset N)". For text handed to parsers that cannot take NUL bytes (OpenCV's FileStorage).
std::string readPlainTextFile(const std::filesystem::path& path);

/// True when a YAML `%` directive follows the first line (a line whose first non-blank character is
/// `%`), or a document start `---` carries anything but blanks or a comment on its line. OpenCV
/// 4.6's FileStorage loops forever on some of these (fuzz/regressions/camera/), so its readers
/// refuse them first.
bool hasLateYamlDirective(const std::string& text);

}  // namespace armcal
