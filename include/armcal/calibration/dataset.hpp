// armcal/calibration/dataset.hpp — a camera-on-arm capture: joint readings + images of a marker map.
//
// A dataset is a folder. Its `dataset.yaml` (docs/formats/dataset.md, format armcal.dataset v2)
// names the robot model, the camera and the target — a marker map file, or (version 2) a chessboard
// or ChArUco board by its fields (`target:`, calibration/pattern_spec.hpp) — and lists the
// samples: for each, the joint readings (in the file's declared `joint_units`) and the image file.
// Simulated datasets add per-sample ground truth (true joint angles, true base_T_cam) and a separate
// truth file (true robot model, true ee_T_cam, true base_T_map; format armcal.simulation_truth).
// Real captures and simulated ones look the same to every command. Joint readings may instead come
// from a CSV file `sample,image,q1..qn` (`joints_csv:` in dataset.yaml, or loadJointCsv()).
//
//   armcal::Dataset ds = armcal::loadDataset("capture/");          // or "capture/dataset.yaml"
//   armcal::validateJointCount(ds, 5);                               // names file+sample on mismatch
//   cv::Mat img = cv::imread(ds.resolve(ds.samples[0].image).string());
//   std::vector<double> q = ds.samples[0].q;                         // radians
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "armcal/calibration/hand_eye.hpp"
#include "armcal/camera/calibration_pattern.hpp"
#include "armcal/core/atomic_file.hpp"
#include "armcal/core/transform.hpp"

namespace armcal {

/// One sample: the arm at one joint configuration, one image of the map.
struct DatasetSample {
  std::string name;                           ///< Sample name (unique in the dataset), e.g. "s007".
  std::filesystem::path image;                ///< Image file, relative to the dataset folder.
  std::vector<double> q;                      ///< Joint readings, radians (metres for prismatic joints).
  bool held_out = false;                      ///< Reserved for validation (`role: held_out`), not fitted.
  std::optional<std::vector<double>> q_true;  ///< Ground truth joint angles (simulation), radians.
  std::optional<Pose> base_T_cam_true;        ///< Ground truth camera pose in the (true) base frame.
  /// Captured datasets: the camera's own timestamp of the image (device clock), nanoseconds.
  std::optional<std::int64_t> device_timestamp_ns;
  /// Captured datasets: host times of the joint readings taken just before and just after the
  /// exposure, seconds (the joint source's clock).
  std::optional<std::array<double, 2>> joints_time_s;
  /// Robot-reported pose of the tool (the frame whose pose the controller reports: flange or TCP)
  /// in the robot base frame, metres — datasets of robot poses (`base_T_tool`, or `tool_position`
  /// with `tool_quaternion`, `tool_rpy` or `tool_rotation_vector`; `armcal handeye`).
  std::optional<Pose> base_T_tool;
};

/// A dataset folder as described by its dataset.yaml.
struct Dataset {
  std::filesystem::path folder;       ///< The dataset folder (absolute or as given).
  std::filesystem::path robot_file;   ///< Robot model file, relative to `folder` (empty: none, only
                                      ///< allowed when every sample has a tool pose).
  std::filesystem::path camera_file;  ///< Camera file, relative to `folder`.
  std::filesystem::path map_file;     ///< Marker map file, relative to `folder` (empty when `target` is given).
  /// The board the images show instead of a map (file field `target`, format version 2): a chessboard
  /// or ChArUco board, sizes in metres; its frame and corner ids are calibration/board_observation.hpp's.
  std::optional<CalibrationPattern> target;
  std::filesystem::path truth_file;    ///< Simulation truth file (empty for real captures).
  std::filesystem::path joints_csv;    ///< CSV the joint readings came from (empty: inline).
  std::string joint_units = "rad";     ///< Units of joint values in the files: "rad" or "deg".
  double joint_resolution = 0;         ///< Step of the joint readings (encoder resolution), radians;
                                       ///< 0 = not stated. File field `joint_resolution` (joint_units).
  std::string description;             ///< Free text (how it was captured / simulated).
  std::string camera_source;           ///< Captured datasets: the camera's source spec (e.g. "aravis:…").
  std::string joint_source;            ///< Captured datasets: the joint source's spec (e.g. "dynamixel:…").
  std::vector<DatasetSample> samples;  ///< The samples, in capture order.
  HandEyeSetup setup = HandEyeSetup::kEyeInHand;  ///< `setup:`; default eye_in_hand.
  std::string pose_length_units = "m";            ///< Units of tool positions in the file: "m" or "mm".
  std::string pose_angle_units = "rad";           ///< Units of tool rpy / rotation vectors: "rad" or "deg".
  double pose_sigma_position = 0;  ///< Robot pose noise σ per axis, metres (`pose_sigma.position`); 0 = not stated.
  double pose_sigma_rotation = 0;  ///< Robot pose noise σ per axis, radians (`pose_sigma.rotation`); 0 = not stated.

  /// The robot model file resolved against `folder`. Throws InputError naming dataset.yaml when
  /// the dataset names none (a dataset of tool poses only), saying what needs one.
  std::filesystem::path robotPath() const;
  /// The marker map file resolved against `folder`. Throws InputError naming dataset.yaml when the
  /// dataset's target is a board (field 'target'), saying what needs a map.
  std::filesystem::path mapPath() const;
  /// True when every sample has a robot-reported tool pose.
  bool hasToolPoses() const;

  /// `folder / relative` (an absolute path is returned unchanged).
  std::filesystem::path resolve(const std::filesystem::path& relative) const;
  /// Indices of samples with held_out == false / true.
  std::vector<std::size_t> calibrationIndices() const;
  std::vector<std::size_t> heldOutIndices() const;
};

/// Reads `dir/dataset.yaml` (or the given .yaml file). Joint values are converted to radians.
/// Errors name the file and the field (e.g. "ds/dataset.yaml: samples[3]: field 'q': ...").
Dataset loadDataset(const std::filesystem::path& dir_or_yaml);

/// Writes `ds.folder/dataset.yaml` atomically; joint values are written in `ds.joint_units`.
void saveDataset(const Dataset& ds, Overwrite policy);

/// Throws InputError naming the dataset file (or CSV) and the sample when any sample's joint vector
/// (readings or truth) does not have `n_joints` values.
void validateJointCount(const Dataset& ds, std::size_t n_joints);

/// Reads joint readings from a CSV file with header `sample,image,q1,...,qn` (values in `units`,
/// "rad" or "deg"; '#' lines are comments). Returns samples with name, image and q (radians).
std::vector<DatasetSample> loadJointCsv(const std::filesystem::path& csv, const std::string& units);

/// Writes samples as CSV `sample,image,q1..qn` in `units`.
void saveJointCsv(const std::filesystem::path& csv, const std::vector<std::vector<double>>& q,
                  const std::vector<std::string>& names, const std::vector<std::string>& images,
                  const std::string& units, Overwrite policy);

/// Ground truth of a simulated dataset (format armcal.simulation_truth v1).
struct SimulationTruth {
  std::filesystem::path robot_file;    ///< True robot model file, relative to the dataset folder.
  Pose ee_T_cam = Pose::Identity();    ///< True camera mount on the end-effector.
  Pose base_T_map = Pose::Identity();  ///< True map placement in the (true) base frame.
  double joint_quantum = 0;            ///< Joint reading quantisation step, radians (0: none).
  double floor_mean_m = 0;             ///< Quantisation floor on held-out samples: mean camera
                                       ///< position error of the true model at the readings, metres.
  double floor_max_m = 0;              ///< ... and its maximum, metres.
  double floor_all_mean_m = 0;         ///< The same mean over all samples, metres.
};

/// Reads a truth file; errors name file and field.
SimulationTruth loadSimulationTruth(const std::filesystem::path& path);
/// Writes a truth file atomically.
void saveSimulationTruth(const std::filesystem::path& path, const SimulationTruth& truth, Overwrite policy);

/// Factor from the named joint unit to radians ("rad" → 1, "deg" → π/180); InputError otherwise.
double jointUnitToRadians(const std::string& units, const std::string& where);

}  // namespace armcal
