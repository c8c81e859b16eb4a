// armcal/core/output_set.hpp — a command's output files as one transaction.
//
// A command that writes several files (a camera file and its JSON report, an identified model and
// its tables, a tracking CSV, its overlay video and its JSON) must leave either all of them or none:
// a half set misleads the user, and a re-run is then refused because some outputs exist. An
// OutputSet makes that so without changing the writers: while one is active, `writeAtomically`
// (atomic_file.hpp) and `LineLog` write into hidden temporaries beside their destinations and hand
// them to the set; `commit()` renames them all into place, in the order they were written; when the
// set is destroyed without a commit (an exception, a failed write, a full disk) every temporary is
// removed and no destination has changed.
//
// The set also guards the inputs: an output that is, or resolves to, a declared input (the same
// path spelt differently, a symbolic link or a hard link to it) is refused, as are two outputs on
// one path. Refusals are InputErrors naming both paths.
//
//   armcal::OutputSet outputs;                       // becomes the active set
//   outputs.addInput("views/img_000.png");
//   outputs.checkDistinct({"camera.yaml", "report.json"});
//   armcal::writeTextAtomically("camera.yaml", text, armcal::Overwrite::kRefuse);  // staged
//   outputs.commit();                                // both files appear together
//
// The same checks hold without a set: `checkWritable` (atomic_file.hpp) refuses to replace
// anything but a regular file, even with --force.
//
// One set is active at a time per process (the CLI opens one per command); nested sets are refused.
// The set is not thread-safe against concurrent commit/rollback, but staging from several threads
// is (writers of parallel loops stage through a mutex).
#pragma once

#include <filesystem>
#include <mutex>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace armcal {

/// A fresh hidden temporary path beside `path` (".<stem>.tmp-<pid>-<n><ext>") for writers that
/// stream into a file themselves (videos, logs); finish it with finishTemporary.
std::filesystem::path temporaryFor(const std::filesystem::path& path);

/// Moves the complete temporary `tmp` onto `path`: at once, or at the active OutputSet's commit.
/// Throws InputError naming `path` when the rename fails (the temporary is then removed).
void finishTemporary(const std::filesystem::path& tmp, const std::filesystem::path& path);

/// The output files of one command, renamed into place together (see the header comment).
class OutputSet {
 public:
  /// Makes this set the active one; throws Error when another set is active.
  OutputSet();
  /// Removes every staged temporary unless commit() succeeded.
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  /// Declares an input: no output of this set may be it, resolve to it or be a hard link to it.
  /// A path that does not exist is remembered by its absolute, normalised spelling.
  void addInput(const std::filesystem::path& input);
  /// Declares several inputs (e.g. a command's positional image list).
  void addInputs(const std::vector<std::string>& inputs);

  /// Throws InputError when `output` is one of the declared inputs (see addInput).
  void checkNotInput(const std::filesystem::path& output) const;
  /// Throws InputError when two of `outputs` are the same file (after normalisation), naming both;
  /// also checks each against the inputs. Empty strings are ignored (an option not given).
  void checkDistinct(const std::vector<std::filesystem::path>& outputs) const;

  /// Takes a complete temporary file `tmp` (in the destination's folder) to rename onto `dest` at
  /// commit. Throws InputError when `dest` is already staged in this set (two outputs on one path).
  void adopt(const std::filesystem::path& tmp, const std::filesystem::path& dest);

  /// Renames every staged temporary onto its destination, in staging order. Throws Error naming the
  /// file when a rename fails (the remaining temporaries are removed).
  void commit();
  /// Removes every staged temporary; destinations are untouched.
  void rollback();
  /// Destinations staged so far, in order.
  std::vector<std::filesystem::path> staged() const;

  /// The active set, or nullptr when none is (writers then rename at once).
  static OutputSet* active();

 private:
  struct Identity {
    std::filesystem::path normal;  // absolute, weakly canonical
    bool exists = false;
    unsigned long long dev = 0, ino = 0;
  };
  static Identity identify(const std::filesystem::path& p);
  static bool same(const Identity& a, const Identity& b);

  mutable std::mutex mu_;
  std::vector<std::pair<std::filesystem::path, Identity>> inputs_;
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> staged_;  // tmp, dest
  std::set<std::string> staged_names_;                                           // normalised destinations
  bool done_ = false;
};

}  // namespace armcal
