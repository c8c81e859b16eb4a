// Uses the whole library through armcal::armcal: renders the paper's marker map "paper_a" through
// the paper's camera at a known pose (sim), finds its markers (markers), estimates the map pose
// and prints it as an armcal::Table (report). Exit code 0 when the pose is recovered to 1 mm.
#include <cstdio>
#include <iostream>

#include "armcal/camera/camera_model.hpp"
#include "armcal/core/version.hpp"
#include "armcal/markers/map_pose.hpp"
#include "armcal/markers/marker_detector.hpp"
#include "armcal/markers/marker_map.hpp"
#include "armcal/markers/marker_map_texture.hpp"
#include "armcal/report/table.hpp"
#include "armcal/sim/renderer.hpp"

int main() {
  const armcal::CameraModel camera = armcal::paperBaslerCamera();
  const armcal::MarkerMap map = armcal::markerMapPreset("paper_a");
  armcal::Pose cam_T_map = armcal::Pose::Identity();
  cam_T_map.linear() = Eigen::AngleAxisd(3.14159265358979323846 + 0.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  cam_T_map.translation() = Eigen::Vector3d(0.0, 0.0, 0.6);
  const cv::Mat image = armcal::renderPlanarTarget(camera, armcal::MarkerMapTexture(map), cam_T_map);
  const armcal::MarkerDetections found = armcal::detectMapMarkers(image, map, camera);
  const armcal::MapPose pose = armcal::estimateMapPose(found.markers, map, camera);
  const double err = (pose.cam_T_map.translation() - cam_T_map.translation()).norm();

  armcal::Table t;
  t.addColumn("markers")
      .addColumn("x", "mm", 2)
      .addColumn("y", "mm", 2)
      .addColumn("z", "mm", 2)
      .addColumn("error", "mm", 3);
  const Eigen::Vector3d p = pose.cam_T_map.translation() * 1e3;
  t.addRow({static_cast<double>(found.markers.size()), p.x(), p.y(), p.z(), err * 1e3});
  std::cout << armcal::generator() << ": cam_T_map of " << map.name << "\n" << t.toText();
  return found.markers.empty() || err > 1e-3 ? 1 : 0;
}
