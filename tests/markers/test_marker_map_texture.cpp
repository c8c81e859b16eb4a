// MarkerMapTexture against OpenCV: sampled textures are decoded by cv::aruco::detectMarkers at the
// expected ids and corners, and compared pixel by pixel with OpenCV's own board drawing and with the
// real tutorial's printed sheet.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <opencv2/aruco.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "armcal/camera/camera_model.hpp"
#include "armcal/markers/dictionary.hpp"
#include "armcal/markers/marker_map.hpp"
#include "armcal/markers/marker_map_texture.hpp"
#include "armcal/sim/renderer.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

const std::filesystem::path kData = std::filesystem::path(ARMCAL_SOURCE_DIR) / "tests" / "data" / "markers";

/// The texture over its bounds at `ppm` pixels per metre (row 0 = max y), each pixel the mean of
/// ss × ss point samples (ss = 1: the pixel centre).
cv::Mat sample(const PlanarTexture& t, double ppm, int ss = 1) {
  const PlaneBounds b = t.bounds();
  const int w = static_cast<int>(std::lround((b.max_x - b.min_x) * ppm));
  const int h = static_cast<int>(std::lround((b.max_y - b.min_y) * ppm));
  cv::Mat img(h, w, CV_8UC1);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      double sum = 0;
      for (int j = 0; j < ss; ++j) {
        for (int i = 0; i < ss; ++i) {
          sum += t.reflectance(b.min_x + (u + (i + 0.5) / ss) / ppm, b.max_y - (v + (j + 0.5) / ss) / ppm);
        }
      }
      img.at<uchar>(v, u) = static_cast<uchar>(std::lround(255 * sum / (ss * ss)));
    }
  }
  return img;
}

/// Map point → pixel of `sample` (OpenCV pixel-centre convention).
cv::Point2d toPixel(const PlanarTexture& t, const Eigen::Vector3d& map_p, double ppm) {
  return {(map_p.x() - t.bounds().min_x) * ppm - 0.5, (t.bounds().max_y - map_p.y()) * ppm - 0.5};
}

/// Detects the markers of `map` in the sampled texture and checks every id and corner: each corner
/// within `corner_tol_px` (cornerSubPix is biased by ~0.3 px on a marker's L-shaped outer corners,
/// so this bound is OpenCV's accuracy, not ours) and each centre (mean of the 4 corners, where much
/// of that bias cancels) within `centre_tol_px`. The texture's own exactness is checked pixel by
/// pixel against OpenCV's drawing below; this test checks ids, corner order and geometry.
void expectDecodes(const MarkerMap& map, const MarkerMapTexture& texture, double ppm, double corner_tol_px,
                   double centre_tol_px) {
  const cv::Mat img = sample(texture, ppm, 16);  // anti-aliased (1/256 coverage steps), as a camera sees it
  auto params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  params->cornerRefinementMinAccuracy = 0.001;
  params->cornerRefinementMaxIterations = 100;
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(img, map.dictionary, corners, ids, params);
  ASSERT_EQ(ids.size(), map.markers.size()) << map.name;
  double worst = 0, worst_centre = 0;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const int index = map.indexOf(ids[k]);
    ASSERT_GE(index, 0) << "unexpected id " << ids[k];
    const auto truth = map.cornersInMap(static_cast<std::size_t>(index));
    cv::Point2d centre_err(0, 0);
    for (int c = 0; c < 4; ++c) {
      const cv::Point2d q = toPixel(texture, truth[c], ppm);
      const cv::Point2d d(corners[k][c].x - q.x, corners[k][c].y - q.y);
      worst = std::max(worst, std::hypot(d.x, d.y));
      centre_err += d / 4.0;
    }
    worst_centre = std::max(worst_centre, std::hypot(centre_err.x, centre_err.y));
  }
  EXPECT_LT(worst, corner_tol_px) << map.name;
  EXPECT_LT(worst_centre, centre_tol_px) << map.name;
  std::cout << map.name << ": worst corner " << worst << " px, worst centre " << worst_centre << " px\n";
}

TEST(MarkerMapTexture, PaperPresetsDecodeAtTheirIdsAndCorners) {
  for (const auto& name : markerMapPresetNames()) {
    const MarkerMap map = markerMapPreset(name);
    expectDecodes(map, MarkerMapTexture(map, MarkerMapTexture::sheetBounds(0.210, 0.297)), 1000.0, 0.5, 0.15);
  }
}

TEST(MarkerMapTexture, RandomRotationsKeepTheCornerOrder) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ang(-M_PI, M_PI);
  MarkerMap map;
  map.name = "rotated";
  map.dictionary_name = "DICT_5X5_100";
  map.dictionary = loadDictionary(map.dictionary_name);
  for (int k = 0; k < 9; ++k) {
    map.markers.push_back({k * 11, (k % 3) * 0.08, (k / 3) * 0.08, k == 0 ? M_PI : ang(rng), 0.04});
  }
  expectDecodes(map, MarkerMapTexture(map, 0.02), 1500.0, 0.5, 0.15);
}

TEST(MarkerMapTexture, MarkerLookupAgreesWithCornerPolygonsOnRandomMaps) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ang(-M_PI, M_PI), size(0.01, 0.035), unit(0, 1);
  for (int trial = 0; trial < 5; ++trial) {
    MarkerMap map;
    map.dictionary_name = "DICT_4X4_250";
    map.dictionary = loadDictionary(map.dictionary_name);
    for (int k = 0; k < 100; ++k) {  // 10 x 10 cells of 5 cm, markers at most 3.5 cm: no overlap
      map.markers.push_back({k, (k % 10) * 0.05 + 0.005 * unit(rng), (k / 10) * 0.05, ang(rng), size(rng)});
    }
    const MarkerMapTexture t(map, 0.01);
    const PlaneBounds b = t.bounds();
    for (int s = 0; s < 20000; ++s) {
      const Eigen::Vector2d p(b.min_x + (b.max_x - b.min_x) * unit(rng), b.min_y + (b.max_y - b.min_y) * unit(rng));
      int expected = -1;
      for (std::size_t i = 0; i < map.markers.size() && expected < 0; ++i) {
        const auto c = map.cornersInMap(i);  // clockwise seen from +z: inside = right of every edge
        bool inside = true;
        for (int e = 0; e < 4; ++e) {
          const Eigen::Vector2d a = c[e].head<2>(), d = c[(e + 1) % 4].head<2>() - a, r = p - a;
          inside = inside && d.x() * r.y() - d.y() * r.x() < 0;
        }
        if (inside) expected = static_cast<int>(i);
      }
      ASSERT_EQ(t.markerAt(p.x(), p.y()), expected) << "trial " << trial << " point " << p.transpose();
    }
  }
}

TEST(MarkerMapTexture, CellEdgesAreExact) {
  const MarkerMap map = markerMapPreset("paper_a");
  const MarkerMapTexture t(map);
  const MarkerPlacement& m = map.markers[0];  // 8 cm, 8 cells of 1 cm; border black
  const double h = m.size / 2, eps = 1e-9;
  EXPECT_EQ(t.reflectance(m.x - h + eps, m.y), 0.0);
  EXPECT_EQ(t.reflectance(m.x - h - eps, m.y), 1.0);
  EXPECT_EQ(t.reflectance(m.x, m.y + h - eps), 0.0);
  EXPECT_EQ(t.reflectance(m.x, m.y + h + eps), 1.0);
  EXPECT_EQ(t.markerAt(m.x, m.y), 0);
  EXPECT_EQ(t.markerAt(0, 0), -1);
  // Inner cells follow the dictionary bits, and change exactly on the cell boundary.
  const cv::Mat bits = markerBits(*map.dictionary, m.id);
  const double cell = map.cellSize(0);
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) {
      const double x0 = m.x - h + (c + 1) * cell, y0 = m.y + h - (r + 1) * cell;
      for (const auto& [dx, dy] :
           {std::pair{eps, -eps}, {cell - eps, -eps}, {eps, -cell + eps}, {cell - eps, -cell + eps}}) {
        EXPECT_EQ(t.reflectance(x0 + dx, y0 + dy), bits.at<uchar>(r, c) ? 1.0 : 0.0) << r << "," << c;
      }
    }
  }
  const PlaneBounds b = t.bounds();  // default sheet: extent + one cell
  EXPECT_NEAR(b.max_x - b.min_x, 0.1935 + 2 * cell, 1e-12);
  EXPECT_NEAR(b.max_y - b.min_y, 0.269 + 2 * cell, 1e-12);
}

TEST(MarkerMapTexture, GridBoardMapMatchesOpenCvGridBoard) {
  const MarkerMap map = loadMarkerMap(kData / "aruco_gridboard_map.yaml");
  ASSERT_EQ(map.markers.size(), 35u);
  // The tutorial dictionary copied beside the map is the OpenCV one.
  const auto board = cv::aruco::GridBoard::create(5, 7, 0.04f, 0.01f, map.dictionary);
  for (std::size_t k = 0; k < board->ids.size(); ++k) {
    const int index = map.indexOf(board->ids[k]);
    ASSERT_GE(index, 0);
    const auto ours = map.cornersInMap(static_cast<std::size_t>(index));
    for (int c = 0; c < 4; ++c) {  // map_T_board = Rx(pi): board (x, y, 0) is map (x, -y, 0)
      const cv::Point3f p = board->objPoints[k][c];
      EXPECT_NEAR((ours[c] - Eigen::Vector3d(p.x, -p.y, 0)).norm(), 0, 1e-7) << "id " << board->ids[k];
    }
  }
  // OpenCV's drawing of the board (1 px per mm, 5 px cells) equals our texture at pixel centres.
  cv::Mat drawn;
  cv::aruco::drawPlanarBoard(board, cv::Size(240, 340), drawn, 0, 1);
  const MarkerMapTexture texture(map, PlaneBounds{0.0, -0.34, 0.24, 0.0});
  const cv::Mat ours = sample(texture, 1000.0);
  ASSERT_EQ(ours.size(), drawn.size());
  EXPECT_EQ(cv::countNonZero(ours != drawn), 0);
}

TEST(MarkerMapTexture, SingleMarkersMapMatchesThePrintedTutorialSheet) {
  ARMCAL_REQUIRE_SHARED_DATA(data);
  const cv::Mat sheet = cv::imread((data / "aruco-single-markers" / "singlemarkerssource_printed_sheet.png").string(),
                                   cv::IMREAD_GRAYSCALE);
  ASSERT_EQ(sheet.size(), cv::Size(2200, 1700));
  const MarkerMap map = loadMarkerMap(kData / "aruco_single_markers_map.yaml");
  const double ppm = 1.0 / 0.00025;  // the file's scale: 0.25 mm per sheet pixel
  const MarkerMapTexture texture(map, MarkerMapTexture::sheetBounds(2200 / ppm, 1700 / ppm));
  const cv::Mat ours = sample(texture, ppm);
  ASSERT_EQ(ours.size(), sheet.size());
  cv::Mat sheet_bw = sheet > 127;
  EXPECT_EQ(cv::countNonZero(ours != sheet_bw), 0);
}

TEST(MarkerMapTexture, RenderedByTheSimRendererDecodesAtTheProjectedCorners) {
  // The paper's camera sees the A4 sheet of map a from 1.3 m, tilted; OpenCV finds every marker
  // where the camera model projects the map's corners.
  const CameraModel cam = paperBaslerCamera();
  const MarkerMap map = markerMapPreset("paper_a");
  const MarkerMapTexture sheet(map, MarkerMapTexture::sheetBounds(0.210, 0.297));
  Pose cam_T_map = Pose::Identity();
  cam_T_map.linear() = fromRollPitchYaw(M_PI + 0.15, -0.12, 0.05);  // Rx(pi): map z toward the camera
  cam_T_map.translation() = Eigen::Vector3d(0.01, -0.005, 1.3);
  RenderOptions opt;
  opt.blur_sigma_px = 0.8;
  opt.noise_sigma = 1.5;
  const cv::Mat img = renderPlanarTarget(cam, sheet, cam_T_map, opt);
  auto params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(img, map.dictionary, corners, ids, params);
  ASSERT_EQ(ids.size(), 6u);
  double worst = 0, worst_centre = 0;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const int index = map.indexOf(ids[k]);
    ASSERT_GE(index, 0);
    const auto truth = map.cornersInMap(static_cast<std::size_t>(index));
    Eigen::Vector2d centre_err = Eigen::Vector2d::Zero();
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector2d q = cam.project(cam_T_map * truth[c]);
      const Eigen::Vector2d d(corners[k][c].x - q.x(), corners[k][c].y - q.y());
      worst = std::max(worst, d.norm());
      centre_err += d / 4;
    }
    worst_centre = std::max(worst_centre, centre_err.norm());
  }
  std::cout << "rendered paper_a: worst corner " << worst << " px, worst centre " << worst_centre << " px\n";
  EXPECT_LT(worst, 0.5);
  EXPECT_LT(worst_centre, 0.15);
}

}  // namespace
}  // namespace armcal
