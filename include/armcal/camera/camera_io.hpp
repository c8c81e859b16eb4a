// armcal/camera/camera_io.hpp — camera files: OpenCV FileStorage YAML and ROS camera_info.
//
// The camera file is the one OpenCV's calibration sample writes and `cv::FileStorage` reads:
//
//   %YAML:1.0
//   armcal_format: "armcal.camera"        # armcal's own keys are extra; OpenCV ignores them
//   armcal_format_version: 2
//   image_width: 2430
//   image_height: 1984
//   distortion_model: brown                # brown, rational, rational+prism, fisheye (version 2)
//   fisheye_model: 0                       # OpenCV's calibration sample key: 1 for cv::fisheye
//   camera_matrix: !!opencv-matrix { rows: 3, cols: 3, dt: d, data: [fx, 0, cx, 0, fy, cy, 0, 0, 1] }
//   distortion_coefficients: !!opencv-matrix { rows: 1, cols: 5, dt: d, data: [k1, k2, p1, p2, k3] }
//   avg_reprojection_error: 0.38
//
// docs/formats/camera.md documents every key. loadCamera also reads files written by OpenCV's own
// tools (the model from `fisheye_model` or the number of coefficients, as OpenCV decides it) and ROS
// camera_info YAML (`distortion_model` plumb_bob, rational_polynomial or equidistant; any other
// model is refused), so existing calibrations can be used as they are. A file without image size
// (OpenCV's tutorial files) needs the size from the caller (`--image-size`).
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
  std::optional<int> views_used;                 ///< Number of views in the calibration.
  std::string camera_name = "camera";            ///< Name written to ROS camera_info.
};

/// Loads a camera: OpenCV FileStorage YAML/XML/JSON (keys image_width, image_height,
/// camera_matrix, distortion_coefficients, optional distortion_model / fisheye_model) or ROS
/// camera_info YAML (camera_matrix: {data: [...]}, distortion_model). Throws InputError naming the
/// file and the field that is missing or malformed, or the distortion model that is not supported.
/// A file without image_width/image_height is refused (use the overload with `image_size`).
CameraModel loadCamera(const std::filesystem::path& path, CameraFileInfo* info = nullptr);

/// As loadCamera(path, info), with the image size (px) for files that have none; a file whose
/// own size differs from `image_size` is refused (InputError naming both).
CameraModel loadCamera(const std::filesystem::path& path, CameraFileInfo* info,
                       const std::optional<cv::Size>& image_size);

/// Writes the camera as OpenCV FileStorage YAML (readable by cv::FileStorage), atomically.
void saveCamera(const std::filesystem::path& path, const CameraModel& camera, const CameraFileInfo& info,
                Overwrite policy);

/// ROS camera_info's distortion_model of a lens: plumb_bob, rational_polynomial, equidistant;
/// InputError for rational+prism (ROS has no thin prism model).
std::string rosDistortionModel(LensModel model);

/// The ROS sensor_msgs/CameraInfo YAML text (camera_calibration_parsers format) with the camera's
/// distortion_model and its coefficients; InputError for a lens ROS cannot describe.
std::string rosCameraInfoYaml(const CameraModel& camera, const CameraFileInfo& info);

}  // namespace armcal
