// armcal/pipeline/stage_stamp.hpp — "is this stage's output still the output of these inputs?"
//
// Every stage of `armcal run` ends by writing a stamp file (stamp.json, format armcal.stage_stamp, version kStageStampVersion)
// into its folder, after all of its outputs: the 64-bit FNV-1a hash of its inputs (the stage's
// options, the contents of every input file, the output hashes of the stages it reads) and the
// hash of every output file it wrote. A rerun recomputes the input hash; the stage is skipped when
// the stamp's input hash matches and every listed output still has its recorded hash. Because the
// stamp is written last, an interrupted stage has no stamp (or an old one that no longer matches)
// and is simply run again; its outputs are each written atomically, so none is ever half-written.
//
//   armcal::StampHasher h;  h.add("stage", "camera").addFile(image);
//   armcal::StageStamp s{"camera", h.hex(), {}};
//   s.outputs["camera.yaml"] = armcal::hashFile(dir / "camera.yaml");
//   armcal::writeStageStamp(dir, s);
//   bool fresh = armcal::stampIsFresh(dir, h.hex());
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

namespace armcal {

/// Version of the stage stamp, which is also the version of the stage folders' layout (1: every
/// stage wrote a private result.json; 2: the validate and identify stages write the documents of
/// `armcal validate` and `armcal identify`, validation.json and identification.json; 3: the
/// estimate stage's estimates.json, the file of `armcal estimate`, is its only result; 4: the camera
/// stage writes the files of `armcal calibrate`, camera.yaml and calibration_report.json; 5: the ik
/// stage writes one armcal.ik document per target, the file of `armcal ik --refine-idealised`, and
/// targets.json (armcal.ik_targets) instead of result.json — no stage writes a private result). A stamp
/// of another version is not read: runPipeline refuses such a folder (unless forced) instead of
/// misreading it.
inline constexpr int kStageStampVersion = 5;

/// Incremental FNV-1a (64 bit) over labelled strings and file contents.
class StampHasher {
 public:
  /// Adds a labelled value (label and value both enter the hash, with separators).
  StampHasher& add(const std::string& label, const std::string& value);
  /// Adds a file's name, size and content. Throws InputError when it cannot be read.
  StampHasher& addFile(const std::filesystem::path& path);
  /// The hash so far, 16 lowercase hex digits.
  std::string hex() const;

 private:
  void bytes(const char* data, std::size_t n);
  std::uint64_t h_ = 1469598103934665603ull;
};

/// FNV-1a hash of a file's content (16 hex digits). Throws InputError when it cannot be read.
std::string hashFile(const std::filesystem::path& path);

/// A stage's stamp.
struct StageStamp {
  std::string stage;                           ///< Stage name.
  std::string input_hash;                      ///< StampHasher::hex() of its inputs.
  std::map<std::string, std::string> outputs;  ///< Output file (relative to the stage folder) → hash.
  std::string summary;                         ///< The stage's one-line summary (shown when reused).
  /// One hash over every output (name and hash) — what downstream stages hash as their input.
  std::string outputHash() const;
};

/// The format_version of `dir/stamp.json` when it is a stage stamp of any version, else 0.
int storedStampVersion(const std::filesystem::path& dir);

/// Reads `dir/stamp.json` (version kStageStampVersion); empty when it is missing, unreadable or of
/// another version (a stale stamp is not an error).
std::optional<StageStamp> readStageStamp(const std::filesystem::path& dir);

/// Writes `dir/stamp.json` atomically (overwriting).
void writeStageStamp(const std::filesystem::path& dir, const StageStamp& stamp);

/// True when `dir` holds a stamp with `input_hash` whose every output file still exists with its hash.
bool stampIsFresh(const std::filesystem::path& dir, const std::string& input_hash);

}  // namespace armcal
