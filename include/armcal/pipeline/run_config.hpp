// armcal/pipeline/run_config.hpp — the one file that describes a whole arm calibration.
//
// `armcal run CONFIG.yaml` runs the paper's pipeline from a single YAML file (format
// armcal.run_config, version 1; docs/formats/run_config.md). It names the inputs — chessboard
// images or an existing camera file, the marker map, the nominal robot model and the camera-on-arm
// dataset (joint readings + images) — and the options of each stage. Every path is relative to the
// config file's folder, so a capture folder can be moved or mailed as a whole.
//
//   format: armcal.run_config
//   format_version: 1
//   name: reactor-lab
//   camera:
//     chessboard: {images: [calib/], cols: 6, rows: 8, square: 0.020}   # or  file: camera.yaml
//   map: paper_a            # a map file or a preset name
//   robot: phantomx_reactor # a robot file or a preset name (default: the dataset's robot file)
//   dataset: capture        # the dataset folder (capture/dataset.yaml)
//
//   armcal::RunConfig cfg = armcal::loadRunConfig("run.yaml");
//   cfg.dataset_dir;   // absolute: <folder of run.yaml>/capture
//
// loadRunConfig checks what can be checked without reading images: the format, every field's type
// and range, and that every named file exists (InputError naming the config file and the field).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/core/types.hpp>
#include <optional>
#include <string>
#include <vector>

#include "armcal/camera/camera_model.hpp"

namespace armcal {

/// The config format's identity.
inline constexpr const char* kRunConfigFormat = "armcal.run_config";
inline constexpr int kRunConfigFormatVersion = 1;

/// How the camera is obtained.
struct RunCameraConfig {
  /// An existing camera file (OpenCV YAML or ROS camera_info); empty when calibrating.
  std::filesystem::path file;
  /// Chessboard images (resolved, sorted; directories and `*`/`?` patterns expanded).
  std::vector<std::filesystem::path> chessboard_images;
  int cols = 6;           ///< Inner corners along a row. Default 6 (the paper's 7 × 9 squares).
  int rows = 8;           ///< Inner corners along a column. Default 8.
  double square = 0.020;  ///< Square side, metres. Default 0.020.
  /// Lens model to calibrate (`chessboard.model`: brown, rational, rational+prism, fisheye). Default brown.
  LensModel model = LensModel::kBrown;
  /// Image size (px) of a camera `file` without one (`image_size: [W, H]`, OpenCV's tutorial files).
  std::optional<cv::Size> image_size;
  /// A known camera to compare the calibration with (simulation truth); empty when none.
  std::filesystem::path truth_file;
  /// True when the camera is calibrated from chessboard images.
  bool calibrate() const { return file.empty(); }
};

/// Options of the map validation (paper Tables 1–3).
struct RunValidationConfig {
  /// Images of the map taken with the calibrated camera; empty = the dataset's images.
  std::vector<std::filesystem::path> images;
  /// Measured camera-to-map distance, metres, for Table 3's distance error (optional).
  std::optional<double> true_distance;
  /// Most images used when they come from the dataset (evenly spread). Default 12.
  int max_dataset_images = 12;
};

/// Options of the kinematic identification.
struct RunIdentificationConfig {
  std::string loss = "huber";  ///< "none", "huber" or "cauchy". Default huber.
  double loss_scale_px = 1.0;  ///< Robust loss scale, px. Default 1.
  double pixel_sigma = 0.2;    ///< Corner noise σ, px. Default 0.2.
  /// Joint reading noise σ, radians; < 0 = derived from the dataset's joint_resolution (step/√12),
  /// 0 = readings exact. Default −1 (derive).
  double joint_sigma = -1;
  bool refine_intrinsics = false;  ///< Also refine fx, fy, cx, cy. Default false.
  std::vector<std::string> fixed;  ///< Parameter names held at their nominal values.
  int max_iterations = 100;        ///< Levenberg–Marquardt iterations. Default 100.
};

/// Everything `armcal run` needs.
struct RunConfig {
  std::filesystem::path file;              ///< The config file (absolute).
  std::filesystem::path folder;            ///< Its folder (absolute); paths are relative to it.
  std::string name;                        ///< Run name shown in the report (default: the file stem).
  RunCameraConfig camera;                  ///< Camera calibration or file.
  std::string map;                         ///< Map file (absolute) or preset name; empty = the dataset's map.
  std::string robot;                       ///< Robot file (absolute) or preset name; empty = the dataset's robot.
  std::filesystem::path dataset_dir;       ///< Dataset folder or dataset.yaml (absolute).
  RunValidationConfig validation;          ///< Map validation options.
  RunIdentificationConfig identification;  ///< Identification options.
  bool paper_ik_target = true;             ///< Include the paper's Table 5 target in the IK check. Default true.
  int report_thumbnails = 6;               ///< Detection overlays shown in the report. Default 6.
  /// The config as read, with every path absolute (for stamps and the report).
  nlohmann::json resolved;
};

/// Reads and checks a run config (see the header comment). Throws InputError naming the file and
/// the field for a wrong format/version, a bad value, or a named file that does not exist.
RunConfig loadRunConfig(const std::filesystem::path& path);

/// Expands image entries relative to `folder`: a directory → its .png/.jpg/.jpeg/.bmp/.tif files;
/// a name with `*` or `?` → the matching files of its folder; a file → itself. Sorted by name
/// within each entry. Throws InputError naming `where` for an entry that matches nothing.
std::vector<std::filesystem::path> expandImageList(const std::vector<std::string>& entries,
                                                   const std::filesystem::path& folder, const std::string& where);

}  // namespace armcal
