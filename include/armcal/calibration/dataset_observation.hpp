// armcal/calibration/dataset_observation.hpp — what every image of a dataset gives a fit of the arm.
//
// `armcal identify`, `armcal handeye` and the run's poses stage all look at a dataset the same way:
// detect the map in each image with the project's detector (default options), estimate the robust
// map pose, and keep the corners of the markers that pose rests on (observationOfUsedMarkers). A
// sample whose image shows no map marker, whose pose fails (no consistent pose, an implausible
// scale, no convergence) or rests on fewer than 2 markers is skipped with a reason
// (identificationSkipReason) — one bad image does not stop a dataset. A dataset whose target is a
// board (its `target` field) is looked at the same way with the board detector
// (calibration/board_observation.hpp detectBoard): a view where too few corners are found is a
// skipped sample with the detector's reason.
//
//   const auto views = armcal::observeDataset(dataset, map, camera, [&](std::size_t done, std::size_t n,
//                                             const std::string& image) { /* progress, or throw to stop */ });
//   for (const auto& v : views) if (v.usable()) fit(v.observation, v.cam_T_map);
#pragma once

#include <cstddef>
#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "armcal/calibration/board_observation.hpp"
#include "armcal/calibration/dataset.hpp"
#include "armcal/calibration/map_observation.hpp"
#include "armcal/camera/camera_model.hpp"
#include "armcal/core/transform.hpp"
#include "armcal/markers/map_detection.hpp"
#include "armcal/markers/marker_map.hpp"

namespace armcal {

/// detectMapMarkers (default options) on an 8-bit image, then estimateMapPose when a marker was
/// found; *any* armcal::Error of the pose is kept as map_pose_error (unlike detectMapWithPose,
/// which keeps only a failed convergence): the way a dataset's images are taken, where one bad
/// image is a skipped sample, not a failed command. Errors of the detection itself (an image that
/// is not 8-bit or not the camera's size) propagate.
MapDetection detectMapInDatasetImage(const cv::Mat& image, const MarkerMap& map, const CameraModel& camera);

/// One dataset sample as a fit of the arm sees it.
struct DatasetSampleView {
  std::size_t index = 0;              ///< Index into Dataset::samples.
  std::string skip_reason;            ///< Why it cannot enter a fit (identificationSkipReason), "" when it can.
  Pose cam_T_map = Pose::Identity();  ///< The robust map pose, or the board's pose (camera ← target, metres);
                                      ///< identity when skipped.
  MapObservation observation;         ///< Corners of the markers the map pose rests on, or the board corners
                                      ///< found; empty when skipped.
  /// True when the sample can enter a fit (skip_reason is empty).
  bool usable() const { return skip_reason.empty(); }
};

/// What the map detection of one image gives a fit: the skip reason, the map pose and the
/// observation of the markers it rests on (the same rule for every caller).
DatasetSampleView viewOfDetection(std::size_t index, const MapDetection& detection, const MarkerMap& map);

/// What a board detection of one image gives a fit: the detector's rejection as the skip reason,
/// the board's pose and its corners.
DatasetSampleView viewOfBoardDetection(std::size_t index, const BoardDetection& detection);

/// Called after each image with (images done, images in all, the image's path as dataset.yaml
/// gives it). It may throw to stop the walk (an interruption); the exception propagates.
using DatasetProgress = std::function<void(std::size_t, std::size_t, const std::string&)>;

/// Every sample of `dataset`, in its order: each image read as 8-bit grey (readGrayImage: errors
/// name the file), detected with detectMapInDatasetImage and viewed with viewOfDetection.
std::vector<DatasetSampleView> observeDataset(const Dataset& dataset, const MarkerMap& map, const CameraModel& camera,
                                              const DatasetProgress& after_each = {});

/// The same walk for a board target: each image detected with detectBoard and viewed with
/// viewOfBoardDetection.
std::vector<DatasetSampleView> observeDataset(const Dataset& dataset, const CalibrationPattern& board,
                                              const CameraModel& camera, const DatasetProgress& after_each = {});

}  // namespace armcal
