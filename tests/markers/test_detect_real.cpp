// Golden real-photo tests of the marker detector (issue 3 item 9): OpenCV's tutorial photos with
// the gold corners of OpenCV's own tests (tolerance 1 px), and the ids OpenCV finds in the same run.
// The gold corners are OpenCV's unrefined contour corners; how armcal's sub-pixel corners are held
// to them at 1 px (a measured convention inset, and the grid board's layout as the arbiter) is
// explained at kContourInsetPx and GridboardCustomDictionary.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <iostream>
#include <map>
#include <numeric>
#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "armcal/core/atomic_file.hpp"
#include "armcal/markers/map_pose.hpp"
#include "armcal/markers/marker_detector.hpp"
#include "armcal/markers/marker_map_texture.hpp"
#include "armcal/sim/renderer.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

using CornerMap = std::map<int, MarkerCorners>;

// OpenCV 4.6's GridBoard frame in the 5×7 map of makeGridMap: origin at the board's top-left
// corner, x right, y down the board, z into it: board = map·Trans(−0.12, 0.17, 0)·Rx(π).
Pose gridboardMapTBoard() {
  Pose map_T_board = Pose::Identity();
  map_T_board.translate(Eigen::Vector3d(-0.12, 0.17, 0));  // 5x7 markers of 0.04 with 0.01 gaps
  map_T_board.rotate(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  return map_T_board;
}

// Reads `markers: [{id, corners: [x0 y0 ... x3 y3]}]` under `section` (or the root).
CornerMap readGold(const std::filesystem::path& file, const std::string& section = {}) {
  std::string text = readTextFile(file);
  if (text.rfind("%YAML:1.0", 0) == 0) text = text.substr(text.find('\n') + 1);  // OpenCV's directive
  YAML::Node root = YAML::Load(text);
  YAML::Node node = section.empty() ? root : root[section];
  CornerMap gold;
  for (const auto& m : node["markers"]) {
    MarkerCorners c;
    for (int i = 0; i < 4; ++i) c[i] = {m["corners"][2 * i].as<double>(), m["corners"][2 * i + 1].as<double>()};
    gold[m["id"].as<int>()] = c;
  }
  return gold;
}

CameraModel readTutorialCamera(const std::filesystem::path& file, int width, int height) {
  cv::FileStorage fs(file.string(), cv::FileStorage::READ);
  cv::Mat K, D;
  fs["camera_matrix"] >> K;
  fs["distortion_coefficients"] >> D;
  return CameraModel::fromOpenCV(K, D, width, height, file.string());
}

// A map holding exactly `ids` (side `size`), laid out on a loose grid: enough for detection.
MarkerMap mapOfIds(const std::string& name, const std::string& dictionary, const std::vector<int>& ids, double size) {
  MarkerMap map;
  map.name = name;
  map.dictionary_name = dictionary;
  map.dictionary = loadDictionary(dictionary);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    MarkerPlacement p;
    p.id = ids[i];
    p.x = static_cast<double>(i) * 2 * size;
    p.size = size;
    map.markers.push_back(p);
  }
  return map;
}

std::vector<int> openCvIds(const cv::Mat& img, const cv::Ptr<cv::aruco::Dictionary>& dict) {
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(img, dict, corners, ids, cv::aruco::DetectorParameters::create());
  std::sort(ids.begin(), ids.end());
  return ids;
}

// The gold corners are OpenCV's own *unrefined* corners (its test checks its own output against
// them at 1 px): vertices of the thresholded contour, whose boundary runs on the centres of the
// dark pixels, so every edge of a gold marker lies inside the marker's true (50 %) edge. The inset
// is measured, not assumed: on a render of the grid board at the photo's pose OpenCV's corners'
// edges lie 0.39–0.42 px inside the truth's, armcal's within 0.1 px of it
// (ContourCornersSitInsideTheEdges); on the photos armcal's edges lie 0.35–0.45 px outside the
// gold's. So armcal's default (edge-line) corners are compared with the gold corners whose two
// edges are moved outward by this inset, at OpenCV's 1 px per coordinate.
constexpr double kContourInsetPx = 0.4;

CornerMap cornersOf(const MarkerDetections& d) {
  CornerMap m;
  for (const auto& x : d.markers) m[x.id] = x.corners_px;
  return m;
}

// Outward unit normal of edge e (corner e → e + 1) of a marker whose corners run clockwise in the image.
Eigen::Vector2d outwardNormal(const MarkerCorners& c, int e) {
  const Eigen::Vector2d dir = (c[(e + 1) % 4] - c[e]).normalized();
  return {dir.y(), -dir.x()};
}

// The corners of `c` after moving each of its edges outward by `inset_px`.
MarkerCorners grownBy(const MarkerCorners& c, double inset_px) {
  MarkerCorners out;
  for (int k = 0; k < 4; ++k) {
    Eigen::Matrix2d A;
    A.row(0) = outwardNormal(c, (k + 3) % 4).transpose();
    A.row(1) = outwardNormal(c, k).transpose();
    out[k] = c[k] + A.inverse() * Eigen::Vector2d(inset_px, inset_px);
  }
  return out;
}

// Mean distance (px) by which the edges of `other` lie outside those of `ref` at the corners.
double meanOutwardOffset(const CornerMap& ref, const CornerMap& other) {
  double sum = 0;
  int n = 0;
  for (const auto& [id, r] : ref) {
    auto it = other.find(id);
    if (it == other.end()) continue;
    for (int k = 0; k < 4; ++k)
      for (int e : {(k + 3) % 4, k}) {
        sum += (it->second[k] - r[k]).dot(outwardNormal(r, e));
        ++n;
      }
  }
  return sum / std::max(1, n);
}

struct CornerDeviation {
  int id, corner;
  double px;  // max(|dx|, |dy|): OpenCV's test measure
};

// Checks the ids against OpenCV's (same run) and the gold's, and returns each corner's deviation
// from `expected`.
std::vector<CornerDeviation> deviations(const MarkerDetections& d, const CornerMap& expected,
                                        const std::vector<int>& opencv_ids) {
  std::vector<int> ids;
  for (const auto& m : d.markers) ids.push_back(m.id);
  EXPECT_EQ(ids, opencv_ids) << "armcal and OpenCV found different markers";
  EXPECT_EQ(d.markers.size(), expected.size());
  std::vector<CornerDeviation> out;
  for (const auto& m : d.markers) {
    auto it = expected.find(m.id);
    if (it == expected.end()) {
      ADD_FAILURE() << "unexpected id " << m.id;
      continue;
    }
    for (int k = 0; k < 4; ++k) out.push_back({m.id, k, (m.corners_px[k] - it->second[k]).cwiseAbs().maxCoeff()});
  }
  return out;
}

double meanPx(const std::vector<CornerDeviation>& v) {
  double s = 0;
  for (const auto& x : v) s += x.px;
  return s / std::max<std::size_t>(1, v.size());
}

double maxPx(const std::vector<CornerDeviation>& v) {
  double m = 0;
  for (const auto& x : v) m = std::max(m, x.px);
  return m;
}

// A grid board's corners predicted by the homography from board coordinates (pitch units; marker
// side r pitches, r fitted too: the printed ratio is not documented) that fits `c` best.
struct BoardFit {
  double rms_px = 1e300;
  double side_ratio = 0;
  CornerMap predicted;
};

BoardFit fitGridBoard(const CornerMap& c, int columns) {
  BoardFit best;
  for (double r = 0.70; r <= 0.90; r += 0.001) {
    std::vector<cv::Point2f> board, img;
    for (const auto& [id, q] : c) {
      const double x0 = id % columns + 0.5 - r / 2, y0 = id / columns + 0.5 - r / 2;
      const double bx[4] = {x0, x0 + r, x0 + r, x0}, by[4] = {y0, y0, y0 + r, y0 + r};
      for (int k = 0; k < 4; ++k) {
        board.emplace_back(static_cast<float>(bx[k]), static_cast<float>(by[k]));
        img.emplace_back(static_cast<float>(q[k].x()), static_cast<float>(q[k].y()));
      }
    }
    const cv::Mat H = cv::findHomography(board, img, 0);
    std::vector<cv::Point2f> pr;
    cv::perspectiveTransform(board, pr, H);
    double s = 0;
    for (std::size_t i = 0; i < img.size(); ++i) s += std::pow(pr[i].x - img[i].x, 2) + std::pow(pr[i].y - img[i].y, 2);
    s = std::sqrt(s / static_cast<double>(img.size()));
    if (s < best.rms_px) {
      best.rms_px = s;
      best.side_ratio = r;
      best.predicted.clear();
      std::size_t i = 0;
      for (const auto& [id, q] : c) {
        MarkerCorners p;
        for (int k = 0; k < 4; ++k, ++i) p[k] = {pr[i].x, pr[i].y};
        best.predicted[id] = p;
      }
    }
  }
  return best;
}

// Refinement "none" (OpenCV's algorithm on the candidate search) reproduces OpenCV's own test:
// every corner within 1 px of the gold. Returns the deviations of the default (edge-line) corners
// from the inset-corrected gold; the caller asserts them.
std::vector<CornerDeviation> checkImage(const cv::Mat& img, const MarkerMap& map, const CameraModel& cam,
                                        const CornerMap& gold, CornerMap* refined = nullptr) {
  const std::vector<int> opencv_ids = openCvIds(img, map.dictionary);
  MarkerDetectorOptions none;
  none.refinement = CornerRefinement::kNone;
  const auto raw = deviations(detectMapMarkers(img, map, cam, none), gold, opencv_ids);
  for (const auto& x : raw) EXPECT_LE(x.px, 1.0) << "refinement none: id " << x.id << " corner " << x.corner;
  std::cout << "  [none]  deviation from gold: mean " << meanPx(raw) << " px, max " << maxPx(raw) << " px\n";

  const MarkerDetections d = detectMapMarkers(img, map, cam);
  for (const auto& m : d.markers) {
    EXPECT_GE(m.edge_rms_px, 0) << "id " << m.id << " was not refined by edge fitting";
    EXPECT_LT(m.edge_rms_px, 0.3) << "id " << m.id;
  }
  const CornerMap ours = cornersOf(d);
  const double inset = meanOutwardOffset(gold, ours);
  std::cout << "  [edges] edges lie " << inset << " px outside the gold's\n";
  EXPECT_GT(inset, kContourInsetPx - 0.1);
  EXPECT_LT(inset, kContourInsetPx + 0.1);
  CornerMap expected;
  for (const auto& [id, g] : gold) expected[id] = grownBy(g, kContourInsetPx);
  const auto dev = deviations(d, expected, opencv_ids);
  std::cout << "  [edges] deviation from the gold grown by " << kContourInsetPx << " px: mean " << meanPx(dev)
            << " px, max " << maxPx(dev) << " px\n";
  if (refined) *refined = ours;
  return dev;
}

// The grid board's known layout arbitrates where the default corners and the gold disagree: a
// corner may miss the inset-corrected gold by more than 1 px only where the gold corner is itself
// more than 1 px off the board (the homography from board coordinates that fits the gold best)
// and further off it than ours are off theirs. Measured (PNG / JPEG): 5 / 4 of 140 corners
// (1.00–1.30 px), whose gold is 1.0–1.6 px off the board; the default corners fit the board at
// 0.36 px RMS, the gold at 0.68 px. (On the render of ContourCornersSitInsideTheEdges OpenCV's
// unrefined corners are up to 1.6–2.1 px from the truth, armcal's within 0.14–0.52 px.)
TEST(DetectReal, GridboardCustomDictionary) {
  ARMCAL_REQUIRE_SHARED_DATA(data);
  const auto dir = data / "aruco-gridboard";
  const std::string dict_file = (dir / "tutorial_dict.yml").string();
  const MarkerMap map = makeGridMap("gridboard", dict_file, 5, 7, 0, 0.04, 0.05, 0.05, false);
  const CameraModel cam = readTutorialCamera(dir / "tutorial_camera_params.yml", 640, 480);
  const CornerMap gold = readGold(dir / "reference_marker_corners.yml");
  ASSERT_EQ(gold.size(), 35u);
  CornerMap grown_gold;
  for (const auto& [id, g] : gold) grown_gold[id] = grownBy(g, kContourInsetPx);
  const BoardFit gold_fit = fitGridBoard(grown_gold, 5);
  for (const char* name : {"gboriginal.png", "gboriginal.jpg"}) {
    SCOPED_TRACE(name);
    const cv::Mat img = cv::imread((dir / name).string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(img.empty());
    CornerMap ours;
    const auto dev = checkImage(img, map, cam, gold, &ours);
    ASSERT_EQ(ours.size(), 35u);
    const BoardFit our_fit = fitGridBoard(ours, 5);
    std::cout << "  board fit: default corners " << our_fit.rms_px << " px RMS, gold " << gold_fit.rms_px
              << " px RMS\n";
    EXPECT_LT(our_fit.rms_px, 0.6 * gold_fit.rms_px) << "the refined corners should fit the board better than the gold";
    int off_board_gold = 0;
    for (const auto& x : dev) {
      if (x.px <= 1.0) continue;
      const double gold_off = (grown_gold.at(x.id)[x.corner] - gold_fit.predicted.at(x.id)[x.corner]).norm();
      const double ours_off = (ours.at(x.id)[x.corner] - our_fit.predicted.at(x.id)[x.corner]).norm();
      EXPECT_GT(gold_off, 1.0) << "id " << x.id << " corner " << x.corner << " is " << x.px << " px from the gold";
      EXPECT_GT(gold_off, ours_off) << "id " << x.id << " corner " << x.corner;
      ++off_board_gold;
    }
    std::cout << "  corners > 1 px from the gold where the gold is off the board: " << off_board_gold << " of "
              << dev.size() << "\n";
    EXPECT_LE(off_board_gold, 7);  // at most 5 % of the corners
    // The board pose from all 35 markers agrees with OpenCV's. The printed board is not flat (or the
    // tutorial camera is not this camera): OpenCV's own corners fit the rigid board at 2.3 px RMS,
    // so the outlier threshold is opened here.
    const MarkerDetections d = detectMapMarkers(img, map, cam);
    MapPoseOptions mo;
    mo.outlier_threshold_px = 10;
    const MapPose mp = estimateMapPose(d.markers, map, cam, mo);
    EXPECT_EQ(mp.used_ids.size(), 35u);
    // OpenCV's board pose for this photo (SOURCE.md). OpenCV 4.6's GridBoard frame has its origin at
    // the board's top-left corner, x right, y down the board, z into it: board = map·Trans(-0.12, 0.17, 0)·Rx(π).
    const Pose cv_pose = fromRvecTvec(cv::Vec3d(-0.7045, 0.0994, 0.2947), cv::Vec3d(-0.0799, -0.2111, 0.7216));
    const Pose cam_T_board = mp.cam_T_map * gridboardMapTBoard();
    EXPECT_LT(rotationAngleBetween(cv_pose.rotation(), cam_T_board.rotation()), 0.02);
    EXPECT_LT((cam_T_board.translation() - cv_pose.translation()).norm(), 0.01);
  }
}

// The measurement behind kContourInsetPx: the grid board rendered at the photo's pose (OpenCV's
// board pose, the tutorial camera, blur σ 0.7–1.4 px, noise σ 2): OpenCV's unrefined corners'
// edges lie 0.3–0.5 px inside the true edges, armcal's default corners' within 0.1 px of them.
TEST(DetectReal, ContourCornersSitInsideTheEdges) {
  ARMCAL_REQUIRE_SHARED_DATA(data);
  const auto dir = data / "aruco-gridboard";
  const MarkerMap map =
      makeGridMap("gridboard", (dir / "tutorial_dict.yml").string(), 5, 7, 0, 0.04, 0.05, 0.05, false);
  const CameraModel cam = readTutorialCamera(dir / "tutorial_camera_params.yml", 640, 480);
  const Pose cv_pose = fromRvecTvec(cv::Vec3d(-0.7045, 0.0994, 0.2947), cv::Vec3d(-0.0799, -0.2111, 0.7216));
  const Pose cam_T_map = cv_pose * gridboardMapTBoard().inverse();
  const MarkerMapTexture texture(map, 0.02);
  CornerMap truth;
  for (std::size_t i = 0; i < map.markers.size(); ++i) {
    const auto obj = map.cornersInMap(i);
    for (int k = 0; k < 4; ++k) truth[map.markers[i].id][k] = cam.project(cam_T_map * obj[k]);
  }
  for (double blur : {0.7, 1.0, 1.4}) {
    SCOPED_TRACE("blur " + std::to_string(blur));
    RenderOptions ro;
    ro.blur_sigma_px = blur;
    ro.noise_sigma = 2;
    ro.black_level = 40;
    ro.white_level = 190;
    ro.background = 90;
    const cv::Mat img = renderPlanarTarget(cam, texture, cam_T_map, ro);
    std::vector<std::vector<cv::Point2f>> corners;
    std::vector<int> ids;
    cv::aruco::detectMarkers(img, map.dictionary, corners, ids, cv::aruco::DetectorParameters::create());
    ASSERT_GE(ids.size(), 20u);
    CornerMap opencv;
    for (std::size_t m = 0; m < ids.size(); ++m)
      for (int k = 0; k < 4; ++k) opencv[ids[m]][k] = {corners[m][k].x, corners[m][k].y};
    const double opencv_inset = meanOutwardOffset(opencv, truth);
    const CornerMap ours = cornersOf(detectMapMarkers(img, map, cam));
    EXPECT_GE(ours.size(), ids.size());  // the blurrier renders lose some of the 35-px markers in both
    const double our_offset = meanOutwardOffset(truth, ours);
    std::cout << "  blur " << blur << ": OpenCV's edges " << opencv_inset << " px inside the truth, armcal's "
              << our_offset << " px outside\n";
    EXPECT_GT(opencv_inset, kContourInsetPx - 0.1);
    EXPECT_LT(opencv_inset, kContourInsetPx + 0.1);
    EXPECT_LT(std::abs(our_offset), 0.1);
  }
}

TEST(DetectReal, SingleMarkers) {
  ARMCAL_REQUIRE_SHARED_DATA(data);
  const auto dir = data / "aruco-single-markers";
  const MarkerMap map = mapOfIds("singles", "DICT_6X6_250", {23, 40, 62, 98, 124, 203}, 0.05);
  const CameraModel cam = readTutorialCamera(dir / "tutorial_camera_params.yml", 640, 480);
  const CornerMap gold = readGold(dir / "reference_marker_corners.yml");
  const cv::Mat img = cv::imread((dir / "singlemarkersoriginal.jpg").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  for (const auto& x : checkImage(img, map, cam, gold))
    EXPECT_LE(x.px, 1.0) << "id " << x.id << " corner " << x.corner << " vs the inset-corrected gold";
  const MarkerDetections d = detectMapMarkers(img, map, cam);
  // OpenCV's pose of id 40 (SOURCE.md, markerLength 0.05): tvec (0.0642, 0.0744, 0.6825), from its
  // unrefined corners; 1 px on a 45-px marker is 1.5 cm at this distance, hence 2 cm.
  for (const auto& m : d.markers)
    if (m.id == 40) {
      EXPECT_LT((m.pose.cam_T_marker[0].translation() - Eigen::Vector3d(0.0642, 0.0744, 0.6825)).norm(), 0.02);
    }
}

TEST(DetectReal, SingleMarkersIgnoresIdsNotInTheMap) {
  ARMCAL_REQUIRE_SHARED_DATA(data);
  const auto dir = data / "aruco-single-markers";
  const MarkerMap map = mapOfIds("two", "DICT_6X6_250", {40, 98}, 0.05);
  const CameraModel cam = readTutorialCamera(dir / "tutorial_camera_params.yml", 640, 480);
  const cv::Mat img = cv::imread((dir / "singlemarkersoriginal.jpg").string(), cv::IMREAD_GRAYSCALE);
  const MarkerDetections d = detectMapMarkers(img, map, cam);
  ASSERT_EQ(d.markers.size(), 2u);
  EXPECT_EQ(d.markers[0].id, 40);
  EXPECT_EQ(d.markers[1].id, 98);
  EXPECT_EQ(d.foreign_ids, (std::vector<int>{23, 62, 124, 203}));
}

TEST(DetectReal, CharucoBoardMarkers) {
  ARMCAL_REQUIRE_SHARED_DATA(data);
  const auto dir = data / "charuco-board";
  std::vector<int> ids(17);
  std::iota(ids.begin(), ids.end(), 0);
  const MarkerMap map = mapOfIds("charuco", "DICT_6X6_250", ids, 0.02);
  cv::FileStorage fs((dir / "tutorial_camera_charuco.yml").string(), cv::FileStorage::READ);
  cv::Mat K, D;
  fs["camera_matrix"] >> K;
  fs["distortion_coefficients"] >> D;
  const CameraModel cam = CameraModel::fromOpenCV(K, D, 640, 480, "tutorial_camera_charuco.yml");
  for (const auto& [section, file] : std::vector<std::pair<std::string, std::string>>{
           {"choriginal", "choriginal.jpg"}, {"chocclusion_original", "chocclusion_original.jpg"}}) {
    SCOPED_TRACE(file);
    const CornerMap gold = readGold(dir / "reference_marker_corners.yml", section);
    const cv::Mat img = cv::imread((dir / file).string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(img.empty());
    for (const auto& x : checkImage(img, map, cam, gold))
      EXPECT_LE(x.px, 1.0) << "id " << x.id << " corner " << x.corner << " vs the inset-corrected gold";
  }
}

}  // namespace
}  // namespace armcal
