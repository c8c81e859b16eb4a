#include "armcal/estimation/camera_on_arm.hpp"

#include <algorithm>

#include "armcal/camera/camera_io.hpp"
#include "armcal/core/error.hpp"
#include "armcal/estimation/hand_eye_file.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"

namespace armcal {

void CameraOnArm::validate(const std::string& where) const {
  robot.validate(where + ": robot");
  camera.validate(where + ": camera");
  map.validate(where + ": map");
}

MarkerMap markerMapByName(const std::string& name_or_path) {
  if (!std::filesystem::exists(name_or_path)) {
    const auto names = markerMapPresetNames();
    if (std::find(names.begin(), names.end(), name_or_path) != names.end()) return markerMapPreset(name_or_path);
  }
  return loadMarkerMap(name_or_path);
}

CameraOnArm loadCameraOnArm(const std::string& robot, const std::filesystem::path& camera, const std::string& map,
                            const std::filesystem::path& hand_eye) {
  CameraOnArm s;
  s.robot = robotModelByName(robot);
  s.camera = loadCamera(camera);
  s.map = markerMapByName(map);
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
