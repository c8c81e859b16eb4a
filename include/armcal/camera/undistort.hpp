// armcal/camera/undistort.hpp — removing lens distortion from images.
//
// An Undistorter precomputes OpenCV's remap tables (cv::initUndistortRectifyMap) once for a camera
// and applies them to any number of images (cv::remap, bilinear). The output camera is the input
// camera without distortion; its camera matrix is the same K by default, or, with alpha in [0, 1],
// cv::getOptimalNewCameraMatrix's: alpha = 0 keeps only valid pixels (zoomed in), alpha = 1 keeps
// every source pixel (black corners appear). A fisheye camera goes through cv::fisheye's
// initUndistortRectifyMap, alpha through estimateNewCameraMatrixForUndistortRectify (its balance:
// 0 the valid centre, 1 the whole field, of which a wide lens keeps little at the image's size).
//
//   armcal::Undistorter u(armcal::loadCamera("camera.yaml"));
//   cv::Mat straight = u.apply(armcal::readGrayImage("view.png"));
//   armcal::CameraModel pinhole = u.outputCamera();   // dist = 0
#pragma once

#include <opencv2/core.hpp>
#include <optional>

#include "armcal/camera/camera_model.hpp"

namespace armcal {

/// Undistorts images of one camera.
class Undistorter {
 public:
  /// @param camera the calibrated camera (validated; throws InputError naming "camera").
  /// @param alpha  nullopt: keep K; otherwise free scaling in [0, 1] (InputError outside).
  explicit Undistorter(const CameraModel& camera, std::optional<double> alpha = std::nullopt);
  /// The undistorted image (same size and type). Throws InputError when the image size differs
  /// from the camera's.
  cv::Mat apply(const cv::Mat& image) const;
  /// The distortion-free camera of the output images.
  const CameraModel& outputCamera() const { return output_; }

 private:
  CameraModel input_, output_;
  cv::Mat map1_, map2_;
};

}  // namespace armcal
