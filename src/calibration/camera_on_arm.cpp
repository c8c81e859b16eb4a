#include "armcal/calibration/camera_on_arm.hpp"

#include <algorithm>

#include "armcal/calibration/hand_eye_file.hpp"
#include "armcal/camera/camera_io.hpp"
#include "armcal/core/error.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"

namespace armcal {

void CameraOnArm::validate(const std::string& where) const {
  robot.validate(where + ": robot");
  camera.validate(where + ": camera");
  map.validate(where + ": map");
}

CameraOnArm loadCameraOnArm(const std::string& robot, const std::filesystem::path& camera, const std::string& map,
                            const std::filesystem::path& hand_eye, const std::string& base, const std::string& tip,
                            const std::optional<cv::Size>& image_size) {
  CameraOnArm s;
  s.robot = robotModelByName(robot, base, tip);
  s.camera = loadCamera(camera, nullptr, image_size);
  s.map = markerMapFileOrPreset(map);
  const HandEye he = loadHandEye(hand_eye);
  s.ee_T_cam = he.ee_T_cam;
  s.base_T_map = he.base_T_map;
  s.model_covariance = he.model_covariance;
  s.validate("camera-on-arm setup");
  return s;
}

Pose camTMapAt(const CameraOnArm& setup, const Eigen::VectorXd& q) {
  return (forwardKinematics(setup.robot, q) * setup.ee_T_cam).inverse() * setup.base_T_map;
}

}  // namespace armcal
