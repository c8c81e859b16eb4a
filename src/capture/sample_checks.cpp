#include "armcal/capture/sample_checks.hpp"
#include "armcal/core/units.hpp"

#include <cmath>
#include <cstdio>

namespace armcal {

namespace {
using armcal::units::kRadPerDeg;
}

CheckVerdict jointsUnchanged(const Eigen::VectorXd& before, const Eigen::VectorXd& after, double tolerance_rad) {
  CheckVerdict v;
  if (before.size() != after.size() || before.size() == 0) {
    v.reason = "joint readings before and after the exposure have different sizes (" + std::to_string(before.size()) +
               " and " + std::to_string(after.size()) + ")";
    return v;
  }
  Eigen::Index j = 0;
  const double d = (after - before).cwiseAbs().maxCoeff(&j);
  char buf[200];
  if (d > tolerance_rad) {
    std::snprintf(buf, sizeof(buf), "joint %d moved %.3f deg during the exposure (tolerance %.3f deg)",
                  static_cast<int>(j) + 1, d / kRadPerDeg, tolerance_rad / kRadPerDeg);
    v.reason = buf;
    return v;
  }
  std::snprintf(buf, sizeof(buf), "joints unchanged during the exposure (largest change %.3f deg)", d / kRadPerDeg);
  v.ok = true;
  v.reason = buf;
  return v;
}

MapViewCheck checkMapView(const MarkerDetections& detections, const CameraModel& camera,
                          const MapViewCriteria& criteria) {
  MapViewCheck v;
  v.detected = static_cast<int>(detections.markers.size());
  const double m = criteria.margin_px;
  for (const auto& d : detections.markers) {
    bool inside = true;
    for (const auto& c : d.corners_px) {
      inside = inside && c.x() >= m && c.y() >= m && c.x() <= camera.width - 1 - m && c.y() <= camera.height - 1 - m;
    }
    v.in_view += inside ? 1 : 0;
  }
  char buf[200];
  std::snprintf(buf, sizeof(buf), "%d map marker%s fully in view with a %.0f px margin", v.in_view,
                v.in_view == 1 ? "" : "s", m);
  v.reason = buf;
  if (v.in_view < criteria.min_markers) {
    v.reason += ", need " + std::to_string(criteria.min_markers);
    if (v.detected > v.in_view) v.reason += " (" + std::to_string(v.detected - v.in_view) + " more near the border)";
    return v;
  }
  v.ok = true;
  return v;
}

}  // namespace armcal
