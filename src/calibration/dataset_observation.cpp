#include "armcal/calibration/dataset_observation.hpp"

#include "armcal/camera/image_file.hpp"
#include "armcal/core/error.hpp"
#include "armcal/markers/map_pose.hpp"
#include "armcal/markers/marker_detector.hpp"

namespace armcal {

MapDetection detectMapInDatasetImage(const cv::Mat& image, const MarkerMap& map, const CameraModel& camera) {
  MapDetection d;
  d.detections = detectMapMarkers(image, map, camera);
  if (d.detections.markers.empty()) return d;
  try {
    d.map_pose = estimateMapPose(d.detections.markers, map, camera);
  } catch (const Error& e) {
    d.map_pose_error = e.what();
  }
  return d;
}

DatasetSampleView viewOfDetection(std::size_t index, const MapDetection& d, const MarkerMap& map) {
  DatasetSampleView v;
  v.index = index;
  v.skip_reason = identificationSkipReason(d.detections.markers.size(), d.map_pose_error,
                                           d.map_pose ? d.map_pose->used_ids.size() : 0);
  if (!v.usable()) return v;
  v.cam_T_map = d.map_pose->cam_T_map;
  v.observation = observationOfUsedMarkers(d.detections.markers, map, d.map_pose->used_ids);
  return v;
}

DatasetSampleView viewOfBoardDetection(std::size_t index, const BoardDetection& d) {
  DatasetSampleView v;
  v.index = index;
  v.skip_reason = d.rejection;
  if (!v.usable()) return v;
  v.cam_T_map = *d.cam_T_target;
  v.observation = d.observation;
  return v;
}

namespace {

/// Every sample of `dataset` in order: its image read as 8-bit grey and viewed by `view_of(i, gray)`.
template <typename ViewOf>
std::vector<DatasetSampleView> walkDataset(const Dataset& dataset, const DatasetProgress& after_each,
                                           const ViewOf& view_of) {
  std::vector<DatasetSampleView> out;
  out.reserve(dataset.samples.size());
  for (std::size_t i = 0; i < dataset.samples.size(); ++i) {
    const cv::Mat gray = readGrayImage(dataset.resolve(dataset.samples[i].image));
    out.push_back(view_of(i, gray));
    if (after_each) after_each(i + 1, dataset.samples.size(), dataset.samples[i].image.string());
  }
  return out;
}

}  // namespace

std::vector<DatasetSampleView> observeDataset(const Dataset& dataset, const MarkerMap& map, const CameraModel& camera,
                                              const DatasetProgress& after_each) {
  return walkDataset(dataset, after_each, [&](std::size_t i, const cv::Mat& gray) {
    return viewOfDetection(i, detectMapInDatasetImage(gray, map, camera), map);
  });
}

std::vector<DatasetSampleView> observeDataset(const Dataset& dataset, const CalibrationPattern& board,
                                              const CameraModel& camera, const DatasetProgress& after_each) {
  return walkDataset(dataset, after_each, [&](std::size_t i, const cv::Mat& gray) {
    return viewOfBoardDetection(i, detectBoard(gray, board, camera));
  });
}

}  // namespace armcal
