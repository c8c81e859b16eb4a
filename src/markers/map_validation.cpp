#include "armcal/markers/map_validation.hpp"

#include <cmath>
#include <map>

#include "armcal/core/error.hpp"

namespace armcal {
namespace {

DistanceSummary summarise(const std::vector<NeighbourMeasurement>& all, bool horizontal) {
  DistanceSummary s;
  for (const auto& n : all) {
    if (n.horizontal != horizontal) continue;
    ++s.pairs;
    s.mean_measured_m += n.measured_m;
    s.mean_true_m += n.true_m;
    s.mean_abs_error_m += std::abs(n.error_m);
  }
  if (s.pairs == 0) return s;
  s.mean_measured_m /= s.pairs;
  s.mean_true_m /= s.pairs;
  s.mean_abs_error_m /= s.pairs;
  s.error_m = s.mean_measured_m - s.mean_true_m;
  s.percent_error = 100 * std::abs(s.error_m) / s.mean_true_m;
  return s;
}

}  // namespace

MapValidation validateMap(const std::vector<ValidationImage>& images, const MarkerMap& map,
                          std::optional<double> true_distance_m) {
  MapValidation v;
  const std::vector<MarkerNeighbour> neighbours = markerNeighbours(map);
  double depth_sum = 0;
  int depth_n = 0;
  for (const ValidationImage& img : images) {
    std::map<int, const MarkerDetection*> by_id;
    for (const MarkerDetection& d : img.detections.markers) {
      by_id[d.id] = &d;
      MarkerCameraPose row;
      row.image = img.name;
      row.id = d.id;
      const Pose& cam_T_marker = d.pose.cam_T_marker[0];
      row.cam_p_marker = cam_T_marker.translation();
      const Pose marker_T_cam = cam_T_marker.inverse();  // R_c = Rᵀ, P_c = −Rᵀt (eq. 14)
      row.marker_p_cam = marker_T_cam.translation();
      row.marker_rpy_cam = rollPitchYaw(marker_T_cam.rotation());
      row.reprojection_rms_px = d.pose.reprojection_rms_px[0];
      row.ambiguous = d.pose.ambiguous;
      v.markers.push_back(row);
      depth_sum += row.cam_p_marker.z();
      ++depth_n;
    }
    for (const MarkerNeighbour& n : neighbours) {
      auto a = by_id.find(n.id_a), b = by_id.find(n.id_b);
      if (a == by_id.end() || b == by_id.end()) continue;
      NeighbourMeasurement m;
      m.image = img.name;
      m.id_a = n.id_a;
      m.id_b = n.id_b;
      m.horizontal = n.horizontal;
      m.measured_m =
          (a->second->pose.cam_T_marker[0].translation() - b->second->pose.cam_T_marker[0].translation()).norm();
      m.true_m = n.distance;
      m.error_m = m.measured_m - m.true_m;
      v.neighbours.push_back(m);
    }
    if (img.map_pose) {
      ++v.distance.images;
      v.distance.mean_map_distance_m += img.map_pose->map_p_cam.norm();
    }
  }
  if (depth_n == 0) throw NotFoundError("no marker of map '" + map.name + "' found in any image");
  v.horizontal = summarise(v.neighbours, true);
  v.vertical = summarise(v.neighbours, false);
  v.distance.mean_marker_depth_m = depth_sum / depth_n;
  if (v.distance.images > 0) v.distance.mean_map_distance_m /= v.distance.images;
  v.distance.true_m = true_distance_m;
  if (true_distance_m && *true_distance_m > 0 && v.distance.images > 0) {
    v.distance.error_m = v.distance.mean_map_distance_m - *true_distance_m;
    v.distance.percent_error = 100 * std::abs(v.distance.error_m) / *true_distance_m;
  }
  return v;
}

}  // namespace armcal
