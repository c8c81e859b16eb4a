// armcal/estimation/arm_overlay.hpp — what the tracker saw and concluded, drawn into the frame.
//
// drawTrackingOverlay turns one tracked frame into a colour image for the overlay video:
//   * the detected markers (green outlines, ids) — yellow when the detection was seeded by hints;
//   * the map's axes at its origin under the free map pose (x red, y green, z blue);
//   * the map corners *predicted by the estimated arm*, cam_T_map(q) = (base_T_ee(q)·ee_T_cam)⁻¹·
//     base_T_map, as magenta crosses: where they sit on the detected corners the arm explains the
//     image;
//   * the estimated arm itself: its FK frames base_T_i(q) projected into the image through
//     cam_T_base = cam_T_map(q)·base_T_map⁻¹ (joint origins joined by links, each with a small triad),
//     drawn where they lie in front of the camera — and, because a camera on the arm rarely sees the
//     arm, also as an inset side view (orthographic, in the arm's vertical plane) in the top-left;
//   * a status line: frame, time, status, joint angles in degrees.
// Line widths scale with the image size so a 2430×1984 frame stays legible when shrunk.
//
//   cv::Mat bgr = armcal::drawTrackingOverlay(gray, setup, tracked);
//   writer.write(bgr);
#pragma once

#include <opencv2/core.hpp>

#include "armcal/estimation/arm_tracker.hpp"

namespace armcal {

/// What drawTrackingOverlay draws (defaults in brackets).
struct OverlayOptions {
  bool markers = true;         ///< Detected markers [true].
  bool map_axes = true;        ///< Map axes [true].
  bool predicted = true;       ///< Corners predicted by the estimated arm [true].
  bool arm = true;             ///< The arm's frames and the inset [true].
  bool text = true;            ///< Status line [true].
  double axis_length = 0.05;   ///< Map axes length [m] [0.05].
  double triad_length = 0.02;  ///< Arm frame triads [m] [0.02].
};

/// The overlay of `frame` on `image` (8-bit grey or BGR, the camera's size) as an 8-bit BGR image.
cv::Mat drawTrackingOverlay(const cv::Mat& image, const CameraOnArm& setup, const TrackedFrame& frame,
                            const OverlayOptions& options = {});

}  // namespace armcal
