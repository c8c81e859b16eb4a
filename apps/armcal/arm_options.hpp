// Options shared by the camera-on-arm commands (simulate, plan-poses, identify): camera and map
// choice, poses given as "x,y,z,roll,pitch,yaw" (metres, degrees).
#pragma once

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "armcal/camera/camera_io.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/transform.hpp"
#include "armcal/core/units.hpp"
#include "armcal/markers/marker_map.hpp"

namespace armcal::cli {

/// "x,y,z,roll,pitch,yaw" (metres, degrees; R = Rz(yaw)·Ry(pitch)·Rx(roll)) → pose.
inline Pose parsePoseOption(const std::string& text, const std::string& option) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double d = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(d)) {
      throw InputError(option + ": expected 6 numbers 'x,y,z,roll,pitch,yaw' (m, deg), got '" + text + "'");
    }
    v.push_back(d);
  }
  if (v.size() != 6)
    throw InputError(option + ": expected 6 numbers 'x,y,z,roll,pitch,yaw' (m, deg), got '" + text + "'");
  Pose T = Pose::Identity();
  T.linear() = fromRollPitchYaw(units::radiansFromDegrees(v[3]), units::radiansFromDegrees(v[4]),
                                units::radiansFromDegrees(v[5]));
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return T;
}

/// "x,y,z,roll,pitch,yaw" text of a pose (metres, degrees).
inline std::string poseOptionText(const Pose& T) {
  const Eigen::Vector3d rpy = rollPitchYaw(T.linear()).unaryExpr(&units::degreesFromRadians);
  std::ostringstream os;
  os.precision(6);
  os << T.translation().x() << "," << T.translation().y() << "," << T.translation().z() << "," << rpy.x() << ","
     << rpy.y() << "," << rpy.z();
  return os.str();
}

/// The camera from a file or the 'paper' preset, optionally scaled (a smaller sensor with the same
/// field of view: size, focal lengths and principal point × scale).
inline CameraModel cameraOption(const std::string& file, const std::string& preset, double scale) {
  if (file.empty() == preset.empty()) throw InputError("give exactly one of --camera FILE or --camera-preset paper");
  CameraModel cam;
  if (!preset.empty()) {
    if (preset != "paper") throw InputError("--camera-preset: unknown preset '" + preset + "' (known: paper)");
    cam = paperBaslerCamera();
  } else {
    cam = loadCamera(file);
  }
  if (!(scale > 0 && scale <= 1))
    throw InputError("--camera-scale: expected a value in (0, 1], got " + std::to_string(scale));
  if (scale != 1) {
    cam.width = static_cast<int>(std::lround(cam.width * scale));
    cam.height = static_cast<int>(std::lround(cam.height * scale));
    cam.fx *= scale;
    cam.fy *= scale;
    cam.cx = (cam.cx + 0.5) * scale - 0.5;
    cam.cy = (cam.cy + 0.5) * scale - 0.5;
  }
  return cam;
}

/// The marker map from a file or a preset name.
inline MarkerMap mapOption(const std::string& file, const std::string& preset) {
  if (file.empty() == preset.empty()) throw InputError("give exactly one of --map FILE or --map-preset NAME");
  if (!preset.empty()) {
    try {
      return markerMapPreset(preset);
    } catch (const InputError& e) {
      throw InputError(std::string("--map-preset: ") + e.what());
    }
  }
  return loadMarkerMap(file);
}

}  // namespace armcal::cli
