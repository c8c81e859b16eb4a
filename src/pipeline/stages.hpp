// Internal to the pipeline module: the context the stages share and the stage bodies.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "armcal/calibration/dataset.hpp"
#include "armcal/camera/camera_model.hpp"
#include "armcal/core/transform.hpp"
#include "armcal/kinematics/robot_model.hpp"
#include "armcal/markers/marker_map.hpp"
#include "armcal/pipeline/pipeline.hpp"
#include "armcal/report/detection_report.hpp"

namespace armcal::pipeline_detail {

/// What every stage may read.
struct Context {
  const RunConfig& cfg;
  const PipelineOptions& opt;
  std::filesystem::path out;                       ///< The run folder.
  Dataset dataset;                                 ///< The camera-on-arm dataset.
  MarkerMap map;                                   ///< The marker map.
  std::string map_source;                          ///< File or preset name of the map.
  RobotModel nominal;                              ///< The nominal robot model.
  std::string robot_source;                        ///< File or preset name of the robot.
  std::vector<std::filesystem::path> input_files;  ///< Dataset files (yaml, csv, images), map/robot files.

  /// OUTPUT/stages/<name>.
  std::filesystem::path stageDir(const std::string& name) const { return out / "stages" / name; }
  /// Throws Error(kInterrupted) when the user asked to stop.
  void checkCancelled() const;
  /// Progress within a stage.
  void progress(std::size_t done, std::size_t total, const std::string& what) const {
    if (opt.progress) opt.progress(done, total, what);
  }
  void log(const std::string& line) const {
    if (opt.log) opt.log(line);
  }
};

/// A stage's body: computes, writes its outputs into `dir` (atomically, overwriting) and returns
/// the output files (relative to `dir`) and a one-line summary.
struct StageRun {
  std::vector<std::string> outputs;
  std::string summary;
};

StageRun runCameraStage(const Context& c, const std::filesystem::path& dir);
StageRun runValidateStage(const Context& c, const std::filesystem::path& dir);
StageRun runPosesStage(const Context& c, const std::filesystem::path& dir);
StageRun runFkStage(const Context& c, const std::filesystem::path& dir);
StageRun runIdentifyStage(const Context& c, const std::filesystem::path& dir);
StageRun runIkStage(const Context& c, const std::filesystem::path& dir);
StageRun runEstimateStage(const Context& c, const std::filesystem::path& dir);
StageRun runReportStage(const Context& c, const std::filesystem::path& dir);

/// The validate stage's overlay of `image`: "overlays/<stem>.jpg" (relative to its folder).
std::string validationOverlayName(const std::string& image);
/// The calibrated (or given) camera of the camera stage.
CameraModel stageCamera(const Context& c);
/// The camera stage's calibration report (armcal.calibration_report), written when it calibrated.
inline constexpr const char* kCalibrationReportFile = "calibration_report.json";
/// The poses stage's map detections of every sample (armcal.detections, the document of `armcal detect`).
inline constexpr const char* kDetectionsFile = "detections.json";
/// The poses stage's detections, one per dataset sample in the dataset's order (checked).
std::vector<DetectionRecord> stageDetections(const Context& c);
/// The fk stage's hand-eye initialisation and nominal FK vs vision check (armcal.fk_check).
inline constexpr const char* kFkCheckFile = "fk_check.json";
/// The ik stage's list of targets (armcal.ik_targets), naming each target's armcal.ik document.
inline constexpr const char* kIkTargetsFile = "targets.json";

/// JSON of a vector; a pose from JSON (16 row-major numbers, checked, bit for bit).
nlohmann::json toJson(const Eigen::VectorXd& v);
nlohmann::json toJson(const Eigen::Vector3d& v);
Pose poseFromJson(const nlohmann::json& j, const std::string& what);

}  // namespace armcal::pipeline_detail
