#include "armcal/core/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <sstream>

#include "armcal/core/error.hpp"
#include "armcal/core/output_set.hpp"

namespace armcal {
namespace fs = std::filesystem;

namespace {
fs::path parentOf(const fs::path& path) {
  fs::path dir = path.parent_path();
  return dir.empty() ? fs::path(".") : dir;
}

fs::path temporaryBeside(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  std::ostringstream name;
  name << "." << path.stem().string() << ".tmp-" << ::getpid() << "-" << counter++ << path.extension().string();
  return parentOf(path) / name.str();
}
}  // namespace

void checkWritable(const fs::path& path, Overwrite policy) {
  std::error_code ec;
  const fs::path dir = parentOf(path);
  if (!fs::is_directory(dir, ec)) {
    throw InputError(path.string() + ": cannot write: directory '" + dir.string() + "' does not exist");
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw InputError(path.string() + ": cannot write: directory '" + dir.string() + "' is not writable");
  }
  if (const OutputSet* set = OutputSet::active()) set->checkNotInput(path);  // before "exists": the real problem
  const fs::file_status st = fs::symlink_status(path, ec);
  if (fs::exists(st)) {
    if (fs::is_directory(st)) {
      throw InputError(path.string() + ": cannot write: it is a directory");
    }
    if (!fs::is_regular_file(st)) {
      throw InputError(path.string() + ": exists and is not a regular file (" +
                       (fs::is_symlink(st) ? "a symbolic link" : "a device, pipe or socket") +
                       "); --force replaces only regular files");
    }
    if (policy == Overwrite::kRefuse) {
      throw InputError(path.string() + ": already exists; refusing to overwrite (use --force)");
    }
  }
}

fs::path temporaryFor(const fs::path& path) { return temporaryBeside(path); }

void finishTemporary(const fs::path& tmp, const fs::path& path) {
  if (OutputSet* set = OutputSet::active()) {
    set->adopt(tmp, path);
    return;
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(path.string() + ": cannot write: " + ec.message());
  }
}

void writeAtomically(const fs::path& path, const std::function<void(const fs::path& tmp)>& writer, Overwrite policy) {
  checkWritable(path, policy);
  const fs::path tmp = temporaryBeside(path);
  try {
    writer(tmp);
    if (!fs::exists(tmp)) {
      throw Error(path.string() + ": internal error: writer produced no file");
    }
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  finishTemporary(tmp, path);
}

void writeTextAtomically(const fs::path& path, const std::string& content, Overwrite policy) {
  writeAtomically(
      path,
      [&](const fs::path& tmp) {
        std::ofstream out(tmp, std::ios::binary);
        if (!out) throw InputError(path.string() + ": cannot open for writing");
        out << content;
        out.close();
        if (!out) throw InputError(path.string() + ": write failed (disk full?); nothing was written");
      },
      policy);
}

std::string readTextFile(const fs::path& path) {
  if (OutputSet* set = OutputSet::active()) set->addInput(path);  // no output of this command may replace it
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw InputError(path.string() + ": no such file");
    throw InputError(path.string() + ": cannot read");
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string readPlainTextFile(const fs::path& path) {
  std::string text = readTextFile(path);
  const auto nul = text.find('\0');
  if (nul != std::string::npos) {
    throw InputError(path.string() + ": not a text file (NUL byte at offset " + std::to_string(nul) + ")");
  }
  return text;
}

bool hasLateYamlDirective(const std::string& text) {
  std::size_t start = text.find('\n');
  while (start != std::string::npos) {
    std::size_t i = start + 1;
    const bool document_start = text.compare(i, 3, "---") == 0;
    if (document_start) i += 3;
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
    if (i < text.size() && text[i] == '%') return true;
    // "---" carries nothing but blanks or a comment (anything else there can hang the parser too).
    if (document_start && i < text.size() && text[i] != '\n' && text[i] != '\r' && text[i] != '#') return true;
    start = text.find('\n', i);
  }
  return false;
}

}  // namespace armcal
