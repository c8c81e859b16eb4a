// armcal/calibration/camera_on_arm.hpp — everything fixed about a camera carried by an arm.
//
// A CameraOnArm bundles the (calibrated) robot model, the camera, the marker map fixed in the world
// and the two rigid transforms ee_T_cam and base_T_map (hand_eye_file.hpp). With it the map's pose
// in the camera is a function of the joint angles alone (docs/conventions.md, "Kinematics"):
//
//   cam_T_map(q) = (base_T_ee(q) · ee_T_cam)⁻¹ · base_T_map.
//
//   armcal::CameraOnArm setup = armcal::loadCameraOnArm("calibrated.yaml", "camera.yaml", "map.yaml",
//                                                       "identified.yaml");
//   armcal::Pose cam_T_map = armcal::camTMapAt(setup, q);
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <opencv2/core/types.hpp>
#include <optional>
#include <string>

#include "armcal/calibration/hand_eye_file.hpp"
#include "armcal/camera/camera_model.hpp"
#include "armcal/core/transform.hpp"
#include "armcal/kinematics/robot_model.hpp"
#include "armcal/markers/marker_map.hpp"

namespace armcal {

/// Everything fixed about a camera-on-arm setup.
struct CameraOnArm {
  RobotModel robot;                    ///< The (calibrated) arm.
  CameraModel camera;                  ///< The calibrated camera.
  MarkerMap map;                       ///< The marker map fixed in the world.
  Pose ee_T_cam = Pose::Identity();    ///< Camera → end-effector (metres).
  Pose base_T_map = Pose::Identity();  ///< Map → base (metres).
  /// The calibrated model's uncertainty (robot DH, ee_T_cam, base_T_map, intrinsics), propagated
  /// into the joint estimates' covariance when not empty (joint_estimator.hpp).
  ModelCovariance model_covariance;
  /// Throws InputError (naming `where`) when the robot, camera or map is unusable.
  void validate(const std::string& where) const;
};

/// Loads a setup: `robot` is a preset name, a robot YAML file or a URDF (chain from link `base`
/// to link `tip`, see robotModelByName), `camera` a camera file, `map` a map file or a preset name
/// (paper_a, ...), `hand_eye` a file with ee_T_cam and base_T_map (loadHandEye; its
/// model_covariance is kept), `image_size` the image size (px) of a camera file without one
/// (loadCamera). Errors name the file and the field.
CameraOnArm loadCameraOnArm(const std::string& robot, const std::filesystem::path& camera, const std::string& map,
                            const std::filesystem::path& hand_eye, const std::string& base = "",
                            const std::string& tip = "", const std::optional<cv::Size>& image_size = std::nullopt);

/// cam_T_map(q) = (base_T_ee(q) · ee_T_cam)⁻¹ · base_T_map.
Pose camTMapAt(const CameraOnArm& setup, const Eigen::VectorXd& q);

}  // namespace armcal
