// armcal/pipeline/pipeline.hpp — the paper's whole job, from one config file to one report.
//
// runPipeline executes these stages in order (docs/user_guide.md explains each for a real arm):
//
//   camera    calibrate the camera from chessboard images (or take an existing camera file)
//   validate  check the calibration on the marker map: the paper's Tables 1–3 (marker poses,
//             neighbour distances vs the printed truth, map distance)
//   poses     detect the map in every dataset image: cam_T_map per sample (paper eq. 14)
//   fk        hand-eye initialisation (ee_T_cam, base_T_map) and the nominal model's camera
//             positions P (forward kinematics at the readings) against the measured P_c
//   identify  kinematic identification on every corner of every sample; calibrated vs nominal
//   ik        closed-form IK of the calibrated model, all solutions (the paper's Table 5 target and
//             the held-out samples' measured poses)
//   estimate  joint angles from every image with the calibrated model, against the readings
//   report    report.html (self-contained), report.md, tables/*.csv, report.xlsx
//
// Each stage writes its outputs into OUTPUT/stages/<stage>/ (the report stage into OUTPUT/) and
// then a stamp (stage_stamp.hpp). A rerun skips every stage whose stamp matches its inputs; `from`
// recomputes from the named stage on. A stage whose inputs changed since its stamp is refused
// unless `force` is set, so a previous run's results are never silently replaced.
//
//   armcal::PipelineOptions opt;  opt.output_dir = "out";
//   opt.log = [](const std::string& line) { std::cerr << line << "\n"; };
//   armcal::PipelineResult r = armcal::runPipeline(armcal::loadRunConfig("run.yaml"), opt);
//   std::cout << r.report_html << "\n";
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "armcal/core/progress.hpp"
#include "armcal/pipeline/run_config.hpp"

namespace armcal {

/// The run folder's identity (OUTPUT/run.json).
inline constexpr const char* kRunFormat = "armcal.run";

/// The stage names, in execution order.
const std::vector<std::string>& pipelineStageNames();

/// How to run.
struct PipelineOptions {
  std::filesystem::path output_dir;  ///< The run folder (created if missing).
  /// Recompute stages whose inputs changed and overwrite earlier outputs. Default false.
  bool force = false;
  /// Recompute this stage and every later one even when up to date ("" = none).
  std::string from;
  /// Polled between work items; returning true stops the run with an Error of code kInterrupted
  /// (finished stages keep their outputs and stamps).
  std::function<bool()> cancelled;
  /// One line per event (stage start, skip, summary); the library never prints.
  std::function<void(const std::string& line)> log;
  /// Progress within a stage (done, total, what).
  ProgressCallback progress;
  std::string command_line;  ///< Shown in the report's header.
};

/// What happened to one stage.
struct StageOutcome {
  std::string name;      ///< Stage name.
  bool skipped = false;  ///< Up to date: reused from an earlier run.
  double seconds = 0;    ///< Wall time (0 when skipped).
  std::string summary;   ///< One line: the stage's key numbers.
};

/// The run's outcome.
struct PipelineResult {
  std::vector<StageOutcome> stages;   ///< In execution order.
  std::filesystem::path report_html;  ///< OUTPUT/report.html.
  std::filesystem::path report_md;    ///< OUTPUT/report.md.
  double seconds = 0;                 ///< Total wall time.
};

/// Runs the pipeline (see the header comment). Throws InputError for inconsistent inputs (named:
/// e.g. a camera whose size differs from the images', a map whose dictionary the images do not
/// use, a folder that is not an armcal run), NotFoundError when the map is not seen in enough
/// images, NotConvergedError when the identification fails, and Error(kInterrupted) when cancelled.
PipelineResult runPipeline(const RunConfig& config, const PipelineOptions& options);

/// Makes `out` a run folder, or checks that it is one, before anything is written into it:
/// a missing or empty folder is created and gets a run record `run.json` (format armcal.run,
/// format_version 1, a random 32-hex-digit `run_id`); a non-empty folder must already carry a valid
/// record of its own, else InputError (even with --force: a folder that is not a run is never
/// written into). Returns the run id. `demo` calls it before generating its inputs.
std::string claimRunFolder(const std::filesystem::path& out);

}  // namespace armcal
