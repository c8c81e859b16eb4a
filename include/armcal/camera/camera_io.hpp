// armcal/camera/camera_io.hpp — camera files: OpenCV FileStorage YAML and ROS camera_info.
//
// The camera file is the one OpenCV's calibration sample writes and `cv::FileStorage` reads:
//
//   %YAML:1.0
//   armcal_format: "armcal.camera"        # armcal's own keys are extra; OpenCV ignores them
//   armcal_format_version: 1
//   image_width: 2430
//   image_height: 1984
//   camera_matrix: !!opencv-matrix { rows: 3, cols: 3, dt: d, data: [fx, 0, cx, 0, fy, cy, 0, 0, 1] }
//   distortion_coefficients: !!opencv-matrix { rows: 1, cols: 5, dt: d, data: [k1, k2, p1, p2, k3] }
//   avg_reprojection_error: 0.38
//
// docs/formats.md documents every key. loadCamera also reads files written by OpenCV's own tools
// (and ROS camera_info YAML), so existing calibrations can be used as they are.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "armcal/camera/camera_model.hpp"
#include "armcal/core/atomic_file.hpp"

namespace armcal {

/// Optional metadata stored beside the model in a camera file.
struct CameraFileInfo {
  std::optional<double> avg_reprojection_error;  ///< RMS reprojection error of the calibration, px.
  std::optional<int> views_used;                  ///< Number of views in the calibration.
  std::string camera_name = "camera";            ///< Name written to ROS camera_info.
};

/// Loads a camera: OpenCV FileStorage YAML/XML/JSON (keys image_width, image_height,
/// camera_matrix, distortion_coefficients) or ROS camera_info YAML (camera_matrix: {data: [...]}).
/// Throws InputError naming the file and the field that is missing or malformed.
CameraModel loadCamera(const std::filesystem::path& path, CameraFileInfo* info = nullptr);

/// Writes the camera as OpenCV FileStorage YAML (readable by cv::FileStorage), atomically.
void saveCamera(const std::filesystem::path& path, const CameraModel& camera,
                const CameraFileInfo& info, Overwrite policy);

/// The ROS sensor_msgs/CameraInfo YAML text (camera_calibration_parsers format, plumb_bob model).
std::string rosCameraInfoYaml(const CameraModel& camera, const CameraFileInfo& info);

}  // namespace armcal
