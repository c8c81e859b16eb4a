// Synthetic end-to-end accuracy of detection, single-marker poses and the map pose against the
// renderer's exact truth, side by side with OpenCV's plain pipeline on the same images (issue 3
// item 7): detectMarkers + CORNER_REFINE_SUBPIX, estimatePoseSingleMarkers, iterative solvePnP.
// The paper's geometry: its Basler camera, maps a and c at 1.0–1.2 m, blur σ 0.6–1.2 px, noise σ 2.
#include <gtest/gtest.h>

#include <iostream>
#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <random>

#include "armcal/markers/map_pose.hpp"
#include "armcal/markers/marker_detector.hpp"
#include "armcal/markers/marker_map_texture.hpp"
#include "armcal/sim/renderer.hpp"
#include "armcal/sim/view_poses.hpp"
#include "markers/corner_study.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

using study::Errors;
using study::View;

class DetectAccuracy : public ::testing::TestWithParam<std::string> {};

TEST_P(DetectAccuracy, BeatsOpenCvOnRenderedPaperViews) {
  const MarkerMap map = markerMapPreset(GetParam());
  const CameraModel cam = paperBaslerCamera();
  const auto views = study::renderViews(map, cam, 5, GetParam() == "paper_a" ? 11 : 12);
  Errors ours, cv_plain;
  for (const View& v : views) {
    // armcal (the asserted details first, then the shared accounting)
    const MarkerDetections d = detectMapMarkers(v.image, map, cam);
    const std::size_t in_view = study::markersInView(map, cam, v.cam_T_map);
    ASSERT_GE(in_view, 3u);
    ASSERT_EQ(d.markers.size(), in_view);
    EXPECT_TRUE(estimateMapPose(d.markers, map, cam).rejected.empty());
    study::runArmcal(map, cam, v, &ours);
    // OpenCV's plain pipeline on the same image
    study::runOpenCv(map, cam, v, &cv_plain);
    ASSERT_EQ(cv_plain.markers_found, cv_plain.markers_in_view) << "OpenCV missed markers";
  }
  study::finish(&ours);
  study::finish(&cv_plain);
  std::cout << "  " << GetParam() << " corner error: armcal " << ours.corner_px << " px, OpenCV subpix "
            << cv_plain.corner_px << " px\n  neighbour distance error: armcal " << ours.neighbour_pct << " %, OpenCV "
            << cv_plain.neighbour_pct << " %\n  camera position error: armcal " << ours.position_mm << " mm, OpenCV "
            << cv_plain.position_mm << " mm\n";
  EXPECT_LE(ours.corner_px, 0.05);
  EXPECT_LE(ours.neighbour_pct, 0.25 * cv_plain.neighbour_pct);
  EXPECT_LE(ours.position_mm, 0.25 * cv_plain.position_mm);
}

INSTANTIATE_TEST_SUITE_P(PaperMaps, DetectAccuracy, ::testing::Values("paper_a", "paper_c"));

}  // namespace
}  // namespace armcal
