// armcal/capture/capture_dataset.hpp — a dataset folder written one sample at a time.
//
// `armcal capture` writes the existing dataset format (docs/formats/dataset.md, armcal.dataset v1)
// so that identify, estimate and run take a capture unchanged. It writes as it goes, so an
// interruption — Ctrl-C, a servo fault, a pulled cable — loses nothing already captured:
//   * create() writes robot.yaml, camera.yaml and map.yaml into the folder; dataset.yaml appears
//     with the first sample (a dataset with no samples is not a dataset);
//   * append() writes the sample's image (atomically, images/<name>.png), then rewrites
//     dataset.yaml atomically with the sample added: at every instant dataset.yaml lists exactly the
//     samples whose images are complete;
//   * resume() reopens an interrupted capture; `contains(name)` tells which poses are done, so a
//     planned capture continues with the first pose not yet in the dataset.
// The camera's device timestamp and the joint-reading times of each sample, and the camera and
// joint source specs, go into the format's optional fields (device_timestamp_ns, joints_time_s,
// camera_source, joint_source).
//
//   armcal::CaptureSetup setup{robot, camera, map};
//   setup.camera_source = "aravis:Basler-12345678";
//   auto ds = armcal::CaptureDataset::create("capture", setup, armcal::Overwrite::kRefuse);
//   armcal::DatasetSample s;  s.name = "s000";  s.q = {...};  s.device_timestamp_ns = frame.device_timestamp_ns;
//   ds.append(s, frame.image);     // capture/images/s000.png, then capture/dataset.yaml
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <set>
#include <string>

#include "armcal/calibration/dataset.hpp"
#include "armcal/camera/camera_model.hpp"
#include "armcal/kinematics/robot_model.hpp"
#include "armcal/markers/marker_map.hpp"

namespace armcal {

/// What a new capture records besides its samples.
struct CaptureSetup {
  RobotModel robot;                 ///< Nominal robot model (written as robot.yaml, in its file units).
  CameraModel camera;               ///< Calibrated camera (camera.yaml).
  MarkerMap map;                    ///< The marker map the camera sees (map.yaml).
  std::string joint_units = "deg";  ///< Units of joint values in dataset.yaml: "deg" or "rad".
  double joint_resolution = 0;      ///< Step of the readings (encoder resolution), radians; 0 = unknown.
  std::string description;          ///< Free text, e.g. "captured by armcal capture (planned, plan.csv)".
  std::string camera_source;        ///< Camera source spec.
  std::string joint_source;         ///< Joint source spec.
};

/// A capture folder that grows one complete sample at a time (see the header comment).
class CaptureDataset {
 public:
  /// Starts a capture in `dir` (created if missing). Refuses a folder that already holds a
  /// dataset.yaml unless `policy` is kAllow (then its samples are dropped as new ones are written).
  /// Throws InputError naming the folder when it cannot be written.
  static CaptureDataset create(const std::filesystem::path& dir, const CaptureSetup& setup, Overwrite policy);
  /// Reopens the capture in `dir`; InputError when it has no dataset.yaml (nothing to resume) or
  /// the file does not load.
  static CaptureDataset resume(const std::filesystem::path& dir);

  /// The dataset as written so far.
  const Dataset& dataset() const { return ds_; }
  /// The robot, camera and map of the capture (from the folder's files when resumed).
  const RobotModel& robot() const { return robot_; }
  const CameraModel& camera() const { return camera_; }
  const MarkerMap& map() const { return map_; }
  /// True when a sample of this name has been written.
  bool contains(const std::string& name) const { return names_.count(name) > 0; }
  /// Samples written.
  std::size_t size() const { return ds_.samples.size(); }
  /// Writes `image` as images/<sample.name>.png (sample.image is set to it), then dataset.yaml
  /// with the sample appended. Throws InputError for an empty or duplicate name, a joint vector
  /// of the wrong size or an image of the wrong size; nothing is changed then.
  void append(DatasetSample sample, const cv::Mat& image);

 private:
  CaptureDataset() = default;
  Dataset ds_;
  RobotModel robot_;
  CameraModel camera_;
  MarkerMap map_;
  std::set<std::string> names_;
};

}  // namespace armcal
