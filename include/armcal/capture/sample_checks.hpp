// armcal/capture/sample_checks.hpp — is a captured sample good enough to keep?
//
// Two checks a capture makes before it writes a sample:
//   * the joints did not move during the exposure: the readings taken just before the frames were
//     grabbed and just after agree within a tolerance (jointsUnchanged);
//   * the map is well in view: at least `min_markers` of its markers were detected with every
//     corner at least `margin_px` inside the image (checkMapView). Markers cut by the border or
//     touching it give biased corners; a view of one or two markers gives a weak pose.
// Both return a verdict with a sentence saying why, for the status line and the capture log.
//
//   const auto det = armcal::detectMapMarkers(frame, map, camera);
//   const armcal::MapViewCheck v = armcal::checkMapView(det, camera, {4, 20.0});
//   if (!v.ok) log(v.reason);    // "3 markers fully in view with a 20 px margin, need 4 (1 near the border)"
#pragma once

#include <Eigen/Core>
#include <string>

#include "armcal/camera/camera_model.hpp"
#include "armcal/markers/marker_detector.hpp"

namespace armcal {

/// Result of a check: ok, or not with the reason.
struct CheckVerdict {
  bool ok = false;     ///< The sample passes.
  std::string reason;  ///< Why it failed (or a short summary when ok).
};

/// True when every joint of `before` and `after` (radians, same size) differs by at most
/// `tolerance_rad`; the reason names the joint that moved most, in degrees. Different sizes → not ok.
CheckVerdict jointsUnchanged(const Eigen::VectorXd& before, const Eigen::VectorXd& after, double tolerance_rad);

/// Thresholds of checkMapView (defaults in brackets).
struct MapViewCriteria {
  int min_markers = 3;    ///< Markers needed fully in view [3].
  double margin_px = 10;  ///< Every corner at least this far inside the image, px [10].
};

/// The outcome of checkMapView.
struct MapViewCheck : CheckVerdict {
  int detected = 0;  ///< Map markers detected.
  int in_view = 0;   ///< ... with every corner inside the margin.
};

/// Counts the detected markers whose four corners lie at least `criteria.margin_px` inside the
/// camera's image (camera.width × camera.height); ok when that count ≥ criteria.min_markers.
MapViewCheck checkMapView(const MarkerDetections& detections, const CameraModel& camera,
                          const MapViewCriteria& criteria);

}  // namespace armcal
