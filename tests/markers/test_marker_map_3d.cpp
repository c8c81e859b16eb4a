// 3-D marker maps: the version-2 file format (sheets, markers placed by a full pose) as a property
// round trip and with bad input; the scene renderer against the single-sheet renderer; the camera's
// map pose from rendered photographs of a box in front of a wall against the rendered truth.
#include <gtest/gtest.h>

#include <iostream>
#include <random>
#include <set>

#include "armcal/core/error.hpp"
#include "armcal/markers/dictionary.hpp"
#include "armcal/markers/map_pose.hpp"
#include "armcal/markers/marker_detector.hpp"
#include "armcal/markers/marker_map.hpp"
#include "armcal/markers/marker_map_scene.hpp"
#include "armcal/sim/renderer.hpp"
#include "support/marker_scenes.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

Pose randomPose(std::mt19937& rng, double reach) {
  std::uniform_real_distribution<double> u(-1, 1);
  Pose T = Pose::Identity();
  // Angles up to the full range, and now and then exactly at gimbal lock (pitch ±π/2).
  const double pitch = u(rng) > 0.8 ? (u(rng) > 0 ? M_PI / 2 : -M_PI / 2) : M_PI / 2 * u(rng);
  T.linear() = fromRollPitchYaw(M_PI * u(rng), pitch, M_PI * u(rng));
  T.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng)) * reach;
  return T;
}

std::string errorOf(const std::string& body, int version = 2) {
  try {
    parseMarkerMap("format: armcal.marker_map\nformat_version: " + std::to_string(version) + "\n" + body, "test.yaml",
                   ".");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(MarkerMap3d, RoundTripKeepsEveryMarkerPose) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1, 1);
  const auto dir = test::scratchDir("map3d_roundtrip");
  for (int trial = 0; trial < 25; ++trial) {
    MarkerMap map;
    map.name = "map3d " + std::to_string(trial);
    map.dictionary_name = "DICT_4X4_250";
    map.dictionary = loadDictionary(map.dictionary_name);
    int id = trial % 7;
    const bool same = trial % 3 == 0;
    auto size = [&] { return same ? 0.04 : 0.02 + 0.02 * (u(rng) + 1); };
    // Markers on the map's plane, named sheets of a few markers, markers placed alone; sheets far
    // apart (1 m pitch) so that no two markers meet.
    const int n_plane = trial % 3, n_sheets = 1 + trial % 3, n_alone = trial % 4;
    for (int k = 0; k < n_plane; ++k) map.markers.push_back({id++, 0.1 * k, 0.01 * u(rng), u(rng) * M_PI, size(), -1});
    for (int s = 0; s < n_sheets + n_alone; ++s) {
      Pose T = randomPose(rng, 0.3);
      T.translation() += Eigen::Vector3d(1.0 * (s + 1), 0, 0);
      const bool alone = s >= n_sheets;
      map.sheets.push_back({alone ? "" : "sheet " + std::to_string(s), T});
      const int n = alone ? 1 : 1 + s % 3;
      for (int k = 0; k < n; ++k) {
        map.markers.push_back({id++, alone ? 0.0 : 0.1 * k, alone ? 0.0 : 0.01 * u(rng), alone ? 0.0 : u(rng) * M_PI,
                               size(), static_cast<int>(map.sheets.size()) - 1});
      }
    }
    ASSERT_NO_THROW(map.validate("random map"));
    const auto path = dir / ("m" + std::to_string(trial) + ".yaml");
    saveMarkerMap(path, map, Overwrite::kAllow);
    const MarkerMap back = loadMarkerMap(path);
    ASSERT_EQ(back.markers.size(), map.markers.size());
    EXPECT_EQ(back.sheets.size(), map.sheets.size());
    for (std::size_t i = 0; i < map.markers.size(); ++i) {
      const int j = back.indexOf(map.markers[i].id);
      ASSERT_GE(j, 0);
      const Pose a = map.mapTMarker(i), b = back.mapTMarker(static_cast<std::size_t>(j));
      EXPECT_LT((a.matrix() - b.matrix()).cwiseAbs().maxCoeff(), 1e-12) << trial << " id " << map.markers[i].id;
      EXPECT_EQ(back.markers[static_cast<std::size_t>(j)].size, map.markers[i].size);
      // The sheet membership survives: same sheet name (named sheets) or a sheet of its own.
      const auto& ms = map.markers[i];
      const auto& bs = back.markers[static_cast<std::size_t>(j)];
      ASSERT_EQ(ms.sheet < 0, bs.sheet < 0);
      if (ms.sheet >= 0) {
        EXPECT_EQ(back.sheets[static_cast<std::size_t>(bs.sheet)].name,
                  map.sheets[static_cast<std::size_t>(ms.sheet)].name);
      }
    }
  }
}

TEST(MarkerMap3d, FlatMapsStayVersion1AndOldFilesReadAsBefore) {
  const MarkerMap a = markerMapPreset("paper_a");
  const std::string text = markerMapYaml(a, ".");
  EXPECT_NE(text.find("format_version: 1\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("sheets"), std::string::npos);
  EXPECT_TRUE(a.isFlat());
  const MarkerMap box = test::boxAndWallMap();
  EXPECT_FALSE(box.isFlat());
  EXPECT_NE(markerMapYaml(box, ".").find("format_version: 2\n"), std::string::npos);
  // A version-1 file reads exactly as it did: no sheets, every marker on the map's plane.
  const MarkerMap v1 = parseMarkerMap(
      "format: armcal.marker_map\nformat_version: 1\nmarker_size: 0.05\nmarkers:\n  - {id: 1, x: 0.1, y: 0.2, "
      "rotation: 0.5}\n",
      "v1.yaml", ".");
  EXPECT_TRUE(v1.sheets.empty());
  EXPECT_EQ(v1.markers[0].sheet, -1);
  EXPECT_EQ(v1.mapTMarker(0).translation(), Eigen::Vector3d(0.1, 0.2, 0));
}

TEST(MarkerMap3d, SheetsAndPosesInFileUnits) {
  const MarkerMap m = parseMarkerMap(
      "format: armcal.marker_map\nformat_version: 2\nunits: cm\nmarker_size: 5\n"
      "markers:\n  - {id: 1, x: 0, y: 0}\n  - {id: 2, position: [10, 0, 20], rpy_deg: [0, 90, 0]}\n"
      "  - {id: 3, map_T_marker: [1, 0, 0, 0,  0, 0, -1, -30,  0, 1, 0, 0,  0, 0, 0, 1]}\n"
      "sheets:\n  - name: top\n    position: [0, 50, 0]\n    rpy_deg: [-90, 0, 0]\n    marker_size: 4\n"
      "    grid: {cols: 2, rows: 1, first_id: 10, pitch: [6, 0]}\n",
      "units.yaml", ".");
  ASSERT_EQ(m.markers.size(), 5u);
  EXPECT_TRUE((m.mapTMarker(1).translation() - Eigen::Vector3d(0.1, 0, 0.2)).norm() < 1e-15);
  // Pitch +90°: marker x turns to map -z, marker z (its face) to map +x.
  EXPECT_LT((m.mapTMarker(1).linear().col(2) - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_LT((m.mapTMarker(2).translation() - Eigen::Vector3d(0, -0.3, 0)).norm(), 1e-15);
  const int i10 = m.indexOf(10), i11 = m.indexOf(11);
  EXPECT_DOUBLE_EQ(m.markers[static_cast<std::size_t>(i10)].size, 0.04);
  // Roll -90°: the sheet's y runs along map -z... its face (z) looks along map +y.
  EXPECT_LT((m.mapTMarker(static_cast<std::size_t>(i10)).linear().col(2) - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  EXPECT_LT((m.mapTMarker(static_cast<std::size_t>(i11)).translation() - Eigen::Vector3d(0.03, 0.5, 0)).norm(), 1e-12);
  EXPECT_EQ(m.sheets.size(), 3u);             // two markers placed alone + "top"
  EXPECT_EQ(markerNeighbours(m).size(), 1u);  // 10-11 on "top"; nothing across sheets
}

TEST(MarkerMap3d, BadInputNamesTheFileAndField) {
  const auto has = [](const std::string& msg, const std::string& part) { return msg.find(part) != std::string::npos; };
  std::string e;
  e = errorOf("marker_size: 0.05\nsheets:\n  - {name: a, position: [0, 0, 0], markers: [{id: 1, x: 0, y: 0}]}\n", 1);
  EXPECT_TRUE(has(e, "test.yaml") && has(e, "field 'sheets'") && has(e, "format_version: 2")) << e;
  e = errorOf("marker_size: 0.05\nmarkers:\n  - {id: 1, position: [0, 0, 0]}\n", 1);
  EXPECT_TRUE(has(e, "markers[0]") && has(e, "format_version: 2")) << e;
  e = errorOf("marker_size: 0.05\nsheets:\n  - {position: [0, 0, 0], markers: [{id: 1, x: 0, y: 0}]}\n");
  EXPECT_TRUE(has(e, "sheets[0]") && has(e, "missing field 'name'")) << e;
  e = errorOf("marker_size: 0.05\nsheets:\n  - {name: a, markers: [{id: 1, x: 0, y: 0}]}\n");
  EXPECT_TRUE(has(e, "sheets[0]") && has(e, "missing field 'position'")) << e;
  e = errorOf("marker_size: 0.05\nsheets:\n  - {name: a, position: [0, 0], markers: [{id: 1, x: 0, y: 0}]}\n");
  EXPECT_TRUE(has(e, "field 'position'") && has(e, "expected 3 numbers")) << e;
  e = errorOf(
      "marker_size: 0.05\nsheets:\n  - {name: a, position: [0, 0, 0], markers: [{id: 1, position: [0, 0, 0]}]}\n");
  EXPECT_TRUE(has(e, "sheets[0]: markers[0]") && has(e, "a sheet is flat")) << e;
  e = errorOf("marker_size: 0.05\nmarkers:\n  - {id: 1, position: [0, 0, 0], rpy: [0, 0, 0], rpy_deg: [0, 0, 0]}\n");
  EXPECT_TRUE(has(e, "markers[0]") && has(e, "'rpy' (rad) or 'rpy_deg'")) << e;
  e = errorOf("marker_size: 0.05\nmarkers:\n  - {id: 1, position: [0, 0, 0], x: 0}\n");
  EXPECT_TRUE(has(e, "markers[0]") && has(e, "unknown field 'x'")) << e;
  e = errorOf(
      "marker_size: 0.05\nmarkers:\n  - {id: 1, map_T_marker: [2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}\n");
  EXPECT_TRUE(has(e, "markers[0]") && has(e, "map_T_marker")) << e;
  e = errorOf(
      "marker_size: 0.05\nmarkers:\n  - {id: 1, position: [0, 0, 0]}\n  - {id: 2, position: [0.01, 0, 0], rpy: [1, 0, "
      "0]}\n");
  EXPECT_TRUE(has(e, "id 1") && has(e, "id 2") && has(e, "different sheets")) << e;
  e = errorOf(
      "marker_size: 0.05\nsheets:\n  - {name: a, position: [0, 0, 0], markers: [{id: 1, x: 0, y: 0}]}\n"
      "  - {name: a, position: [1, 0, 0], markers: [{id: 2, x: 0, y: 0}]}\n");
  EXPECT_TRUE(has(e, "sheets[1]") && has(e, "duplicate sheet name")) << e;
  e = errorOf(
      "marker_size: 0.05\nsheets:\n  - {name: a, position: [0, 0, 0], markers: [{id: 1, x: 0, y: 0}, {id: 2, x: 0.01, "
      "y: 0}]}\n");
  EXPECT_TRUE(has(e, "overlaps") && has(e, "id 2")) << e;
  e = errorOf("marker_size: 0.05\nsheets:\n  - {name: a, position: [0, 0, 1e9], markers: [{id: 1, x: 0, y: 0}]}\n");
  EXPECT_TRUE(has(e, "sheets[0]") && has(e, "1 km")) << e;
  e = errorOf("marker_size: 0.05\nsheets: {name: a}\n");
  EXPECT_TRUE(has(e, "field 'sheets'") && has(e, "expected a list")) << e;
  e = errorOf("marker_size: 0.05\nmarkers:\n  - {id: 1, position: [0, 0, 0], rpy: [1e300, 0, 0]}\n");
  EXPECT_TRUE(has(e, "markers[0]") && has(e, "rpy")) << e;
  EXPECT_TRUE(has(errorOf("marker_size: 0.05\nmarkers: []\n", 3), "field 'format_version'"));
}

TEST(SceneRenderer, OneSheetEqualsTheSingleSheetRendererAndSheetsOcclude) {
  CameraModel cam = paperBaslerCamera();
  // A quarter-size camera keeps the test fast.
  cam.width = 608, cam.height = 496, cam.fx /= 4, cam.fy /= 4, cam.cx = 304, cam.cy = 248;
  const MarkerMap a = markerMapPreset("paper_a");
  const MarkerMapTexture tex(a);
  const Pose cam_T_map = test::lookAt({0.1, 0.05, 2.5}, {0, 0, 0});
  RenderOptions ro;
  ro.blur_sigma_px = 0.7;
  ro.noise_sigma = 1.0;
  ro.threads = 1;
  const cv::Mat one = renderPlanarTarget(cam, tex, cam_T_map, ro);
  const cv::Mat scene = renderPlanarScene(cam, {{&tex, cam_T_map}}, ro);
  EXPECT_EQ(cv::norm(one, scene, cv::NORM_INF), 0.0);
  // A second sheet in front of the first hides it where it covers it; behind, it is hidden.
  const MarkerMap c = markerMapPreset("paper_c");
  const MarkerMapTexture tex_c(c);
  Pose in_front = cam_T_map * Eigen::Translation3d(0, 0, 0.2);
  Pose behind = cam_T_map * Eigen::Translation3d(0, 0, -0.2);
  ro.noise_sigma = 0;
  ro.blur_sigma_px = 0;
  const cv::Mat only_c = renderPlanarTarget(cam, tex_c, in_front, ro);
  const cv::Mat front = renderPlanarScene(cam, {{&tex, cam_T_map}, {&tex_c, in_front}}, ro);
  const cv::Mat back = renderPlanarScene(cam, {{&tex, cam_T_map}, {&tex_c, behind}}, ro);
  const cv::Mat only_a = renderPlanarTarget(cam, tex, cam_T_map, ro);
  const cv::Rect inner = renderRegion(cam, tex_c, in_front);
  const cv::Rect core(inner.x + 12, inner.y + 12, inner.width - 24, inner.height - 24);
  EXPECT_EQ(cv::norm(front(core), only_c(core), cv::NORM_INF), 0.0);
  // Behind the paper_a sheet, paper_c shows only outside paper_a's rectangle.
  const cv::Rect ra = renderRegion(cam, tex, cam_T_map);
  const cv::Rect core_a(ra.x + 12, ra.y + 12, ra.width - 24, ra.height - 24);
  EXPECT_EQ(cv::norm(back(core_a), only_a(core_a), cv::NORM_INF), 0.0);
}

TEST(MapPose3d, CameraPoseFromRenderedBoxAndWallMatchesTheTruth) {
  const CameraModel cam = paperBaslerCamera();
  const MarkerMap map = test::boxAndWallMap();
  const MarkerMapScene scene(map);
  RenderOptions ro;
  ro.blur_sigma_px = 1.0;
  ro.noise_sigma = 2.0;
  // Aimed at the box: its faces, the wall's lower rows and a stand are in view.
  const std::vector<Pose> views = {test::lookAt({0.55, 0.45, 1.2}, {0.05, -0.15, 0.08}),
                                   test::lookAt({-0.6, 0.1, 1.2}, {-0.05, -0.15, 0.08}, 0.2),
                                   test::lookAt({0.1, 0.8, 1.0}, {0, -0.15, 0.08}, -0.1)};
  for (std::size_t v = 0; v < views.size(); ++v) {
    ro.noise_seed = 100 + v;
    const cv::Mat img = scene.render(cam, views[v], ro);
    const MarkerDetections d = detectMapMarkers(img, map, cam);
    // Markers on at least two non-parallel sheets: a genuinely 3-D point set.
    std::set<int> sheets;
    for (const auto& m : d.markers) sheets.insert(map.markers[static_cast<std::size_t>(m.map_index)].sheet);
    ASSERT_GE(d.markers.size(), 6u) << "view " << v;
    ASSERT_GE(sheets.size(), 3u) << "view " << v;
    const MapPose mp = estimateMapPose(d.markers, map, cam);
    EXPECT_TRUE(mp.rejected.empty()) << "view " << v << ": " << (mp.rejected.empty() ? "" : mp.rejected[0].reason);
    const Pose map_T_cam_truth = views[v].inverse();
    const double dp = (mp.map_p_cam - map_T_cam_truth.translation()).norm();
    const double da = rotationAngleBetween(mp.cam_T_map.rotation(), views[v].rotation()) * 180 / M_PI;
    const Eigen::Vector3d sigma = mp.map_p_cam_covariance.diagonal().cwiseSqrt();
    std::cout << "[ map pose 3-D ] view " << v << ": " << d.markers.size() << " markers on " << sheets.size()
              << " sheets, position error " << dp * 1e3 << " mm (sigma " << sigma.norm() * 1e3 << " mm), angle error "
              << da << " deg, rms " << mp.rms_px << " px\n";
    EXPECT_LT(dp, 0.2e-3) << "view " << v;
    EXPECT_LT(da, 0.01) << "view " << v;
    // The covariance describes the error: within 5 sigma (3-D).
    EXPECT_LT(dp, 5 * sigma.norm() + 1e-5) << "view " << v;
  }
}

}  // namespace
}  // namespace armcal
