// Marker corners across image-formation models (issue 18 item 2): maps a and c at the paper's
// geometry (corner_study.hpp), one view each per model, armcal's edge-line corners and OpenCV's
// detectMarkers + CORNER_REFINE_SUBPIX on the same images. The full sweep (more views, every model,
// the chessboard calibration) is bench/bench_image_models; its table is in docs/markers_detection.md.
//
// Asserted: what holds — every marker found; corners ≤ 0.02 px mean (issue 18's target) under the
// models that keep the edge profile symmetric and linear (PSFs, vignetting, shot noise, a sub-pixel
// shift) and ≤ 0.04 px with JPEG ≥ 90, there ≥ 5× closer than OpenCV's subpix; elsewhere no worse
// than OpenCV.
// Not asserted, because it does not hold (the table says so): the 0.02 px target under a non-linear
// response (gamma, saturation), point sampling, a bilinear raster texture, and the Bayer demosaic.
// Those models' measured bias is printed and recorded as test properties.
#include <gtest/gtest.h>

#include <iostream>

#include "markers/corner_study.hpp"

namespace armcal {
namespace {

struct Case {
  const char* model;     // study::studyModels() name
  double max_corner_px;  // the asserted bound on armcal's mean corner error; 0 = report only
};

class CornerModels : public ::testing::TestWithParam<Case> {};

TEST_P(CornerModels, HoldWhereTheProfileStaysSymmetric) {
  const Case c = GetParam();
  const CameraModel cam = paperBaslerCamera();
  study::Model model;
  for (const auto& m : study::studyModels())
    if (m.name == c.model) model = m;
  ASSERT_FALSE(model.name.empty()) << c.model;
  study::Errors ours, opencv;
  for (const char* name : {"paper_a", "paper_c"}) {
    const MarkerMap map = markerMapPreset(name);
    const auto views = study::renderViews(map, cam, 1, std::string(name) == "paper_a" ? 21 : 22, model.render);
    for (const study::View& v : views) {
      study::runArmcal(map, cam, v, &ours);
      study::runOpenCv(map, cam, v, &opencv);
    }
  }
  EXPECT_EQ(ours.markers_found, ours.markers_in_view);
  study::finish(&ours);
  study::finish(&opencv);
  std::cout << "  " << c.model << ": armcal " << ours.corner_px << " px (edge bias " << ours.edge_bias_px << ", spread "
            << ours.edge_spread_px << "), OpenCV " << opencv.corner_px << " px (bias " << opencv.edge_bias_px << ")\n";
  RecordProperty("armcal_corner_px", std::to_string(ours.corner_px));
  RecordProperty("armcal_edge_bias_px", std::to_string(ours.edge_bias_px));
  RecordProperty("opencv_corner_px", std::to_string(opencv.corner_px));
  if (c.max_corner_px > 0) {
    EXPECT_LE(ours.corner_px, c.max_corner_px);
    EXPECT_LE(ours.corner_px, 0.2 * opencv.corner_px);
  } else {
    EXPECT_LE(ours.corner_px, opencv.corner_px);  // biased, but no worse than OpenCV's
  }
}

INSTANTIATE_TEST_SUITE_P(Study, CornerModels,
                         ::testing::Values(Case{"plain (armcal's area sampling)", 0.02},
                                           Case{"defocus disk r 1.5 px", 0.02}, Case{"motion 3 px at 30 deg", 0.02},
                                           Case{"vignetting 0.4", 0.02}, Case{"shot noise 0.05 DN/e, read 5 e", 0.02},
                                           Case{"shift (0.5, 0.25) px", 0.02}, Case{"JPEG q 90", 0.04},
                                           Case{"gamma 2.2", 0}, Case{"Bayer RGGB, bilinear", 0}));

}  // namespace
}  // namespace armcal
