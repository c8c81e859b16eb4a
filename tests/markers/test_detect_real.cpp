// Golden real-photo tests of the marker detector (issue 3 item 9): OpenCV's tutorial photos with
// the gold corners of OpenCV's own tests (tolerance 1 px), and the ids OpenCV finds in the same run.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <iostream>
#include <map>
#include <numeric>
#include <opencv2/aruco.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "armcal/core/atomic_file.hpp"
#include "armcal/markers/map_pose.hpp"
#include "armcal/markers/marker_detector.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

using GoldCorners = std::map<int, MarkerCorners>;

// Reads `markers: [{id, corners: [x0 y0 ... x3 y3]}]` under `section` (or the root).
GoldCorners readGold(const std::filesystem::path& file, const std::string& section = {}) {
  std::string text = readTextFile(file);
  if (text.rfind("%YAML:1.0", 0) == 0) text = text.substr(text.find('\n') + 1);  // OpenCV's directive
  YAML::Node root = YAML::Load(text);
  YAML::Node node = section.empty() ? root : root[section];
  GoldCorners gold;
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

// The gold corners are OpenCV's own *unrefined* contour corners, rounded to integers (OpenCV's
// test checks its own output against them at 1 px). Contour corners sit inside the true square:
// the thresholded blob's boundary runs on dark pixels and blur rounds the corner off. armcal's
// edge-line corners are the intersections of the edges' 50 % lines, so they lie systematically
// ~0.5–1 px further out along the diagonal (measured with OpenCV 4.6: mean 0.57–0.72 px, max 1.46 px over the
// 35+35+6+17+13 markers). Hence two checks:
//  - refinement "none" must reproduce OpenCV's corners: every corner within OpenCV's 1.0 px;
//  - refinement "edges" (default): every corner within 1.5 px, mean deviation within 0.8 px.
struct GoldCheck {
  double max_px, mean_px;
};

GoldCheck checkAgainstGold(const MarkerDetections& d, const GoldCorners& gold, const std::vector<int>& opencv_ids,
                           CornerRefinement refinement) {
  const double per_corner = refinement == CornerRefinement::kNone ? 1.0 : 1.5;
  std::vector<int> ids;
  for (const auto& m : d.markers) ids.push_back(m.id);
  EXPECT_EQ(ids, opencv_ids) << "armcal and OpenCV found different markers";
  EXPECT_EQ(d.markers.size(), gold.size());
  GoldCheck c{0, 0};
  int n = 0;
  for (const auto& m : d.markers) {
    auto it = gold.find(m.id);
    if (it == gold.end()) {
      ADD_FAILURE() << "unexpected id " << m.id;
      continue;
    }
    for (int k = 0; k < 4; ++k) {
      const double e = (m.corners_px[k] - it->second[k]).cwiseAbs().maxCoeff();
      c.max_px = std::max(c.max_px, e);
      c.mean_px += e;
      ++n;
      EXPECT_LE(e, per_corner) << "id " << m.id << " corner " << k << " at " << m.corners_px[k].transpose()
                               << ", gold " << it->second[k].transpose();
    }
    if (refinement == CornerRefinement::kEdgeLines) {
      EXPECT_GE(m.edge_rms_px, 0) << "id " << m.id << " was not refined by edge fitting";
      EXPECT_LT(m.edge_rms_px, 0.3) << "id " << m.id;
    }
  }
  c.mean_px /= std::max(1, n);
  if (refinement != CornerRefinement::kNone) EXPECT_LE(c.mean_px, 0.8);
  return c;
}

// Runs both refinements against the gold corners.
void checkImage(const cv::Mat& img, const MarkerMap& map, const CameraModel& cam, const GoldCorners& gold) {
  const std::vector<int> opencv_ids = openCvIds(img, map.dictionary);
  for (CornerRefinement r : {CornerRefinement::kNone, CornerRefinement::kEdgeLines}) {
    SCOPED_TRACE("refinement " + toString(r));
    MarkerDetectorOptions o;
    o.refinement = r;
    const GoldCheck c = checkAgainstGold(detectMapMarkers(img, map, cam, o), gold, opencv_ids, r);
    std::cout << "  [" << toString(r) << "] corner deviation from gold: mean " << c.mean_px << " px, max "
              << c.max_px << " px\n";
  }
}

TEST(DetectReal, GridboardCustomDictionary) {
  ARMCAL_REQUIRE_SHARED_DATA(data);
  const auto dir = data / "aruco-gridboard";
  const std::string dict_file = (dir / "tutorial_dict.yml").string();
  const MarkerMap map = makeGridMap("gridboard", dict_file, 5, 7, 0, 0.04, 0.05, 0.05, false);
  const CameraModel cam = readTutorialCamera(dir / "tutorial_camera_params.yml", 640, 480);
  const GoldCorners gold = readGold(dir / "reference_marker_corners.yml");
  ASSERT_EQ(gold.size(), 35u);
  for (const char* name : {"gboriginal.png", "gboriginal.jpg"}) {
    SCOPED_TRACE(name);
    const cv::Mat img = cv::imread((dir / name).string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(img.empty());
    checkImage(img, map, cam, gold);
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
    Pose map_T_board = Pose::Identity();
    map_T_board.translate(Eigen::Vector3d(-0.12, 0.17, 0));  // 5x7 markers of 0.04 with 0.01 gaps
    map_T_board.rotate(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
    const Pose cam_T_board = mp.cam_T_map * map_T_board;
    EXPECT_LT(rotationAngleBetween(cv_pose.rotation(), cam_T_board.rotation()), 0.02);
    EXPECT_LT((cam_T_board.translation() - cv_pose.translation()).norm(), 0.01);
  }
}

TEST(DetectReal, SingleMarkers) {
  ARMCAL_REQUIRE_SHARED_DATA(data);
  const auto dir = data / "aruco-single-markers";
  const MarkerMap map = mapOfIds("singles", "DICT_6X6_250", {23, 40, 62, 98, 124, 203}, 0.05);
  const CameraModel cam = readTutorialCamera(dir / "tutorial_camera_params.yml", 640, 480);
  const GoldCorners gold = readGold(dir / "reference_marker_corners.yml");
  const cv::Mat img = cv::imread((dir / "singlemarkersoriginal.jpg").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  checkImage(img, map, cam, gold);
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
    const GoldCorners gold = readGold(dir / "reference_marker_corners.yml", section);
    const cv::Mat img = cv::imread((dir / file).string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(img.empty());
    checkImage(img, map, cam, gold);
  }
}

}  // namespace
}  // namespace armcal
