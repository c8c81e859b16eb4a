// The armcal.detections writer: statuses, the map pose block and the console line, from
// hand-made detections (every expected value is stated here, not taken from the writer).
#include <gtest/gtest.h>

#include "armcal/core/error.hpp"
#include "armcal/core/json_document.hpp"
#include "armcal/report/detection_report.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

MarkerDetection oneMarker(int id) {
  MarkerDetection m;
  m.id = id;
  m.corners_px = {Eigen::Vector2d(10, 20), Eigen::Vector2d(30, 20), Eigen::Vector2d(30, 40), Eigen::Vector2d(10, 40)};
  m.pose.cam_T_marker[0] = m.pose.cam_T_marker[1] = Pose::Identity();
  m.pose.cam_T_marker[0].translation() = Eigen::Vector3d(0, 0, 2);
  m.pose.cam_T_marker[1].translation() = Eigen::Vector3d(0, 0, 2);
  return m;
}

TEST(DetectionReport, StatusesPoseBlockAndConsoleLine) {
  const MarkerMap map = markerMapPreset("paper_a");
  MapDetection none;
  const nlohmann::json jn = mapDetectionJson("a.png", none);
  EXPECT_EQ(jn.at("status"), "map_not_found");
  EXPECT_TRUE(jn.at("cam_T_map").is_null());
  EXPECT_FALSE(jn.contains("map_pose_error"));
  EXPECT_EQ(mapDetectionText("a.png", none, map, DisplayUnits{}),
            "a.png: 0/" + std::to_string(map.markers.size()) + " markers of map " + map.name);

  MapDetection failed;
  failed.detections.markers.push_back(oneMarker(map.markers[0].id));
  failed.map_pose_error = "did not converge";
  const nlohmann::json jf = mapDetectionJson("b.png", failed);
  EXPECT_EQ(jf.at("status"), "no_map_pose");
  EXPECT_EQ(jf.at("map_pose_error"), "did not converge");
  EXPECT_EQ(jf.at("markers").size(), 1u);
  EXPECT_EQ(jf.at("markers")[0].at("corners_px")[2], nlohmann::json({30.0, 40.0}));
  // The camera 2 m in front of the marker: the marker sees it at (0, 0, −2).
  EXPECT_EQ(jf.at("markers")[0].at("marker_p_cam"), nlohmann::json({0.0, 0.0, -2.0}));
  EXPECT_NE(mapDetectionText("b.png", failed, map, DisplayUnits{}).find(", no map pose: did not converge"),
            std::string::npos);

  MapDetection ok = failed;
  ok.map_pose_error.clear();
  MapPose mp;
  mp.cam_T_map = Pose::Identity();
  mp.cam_T_map.translation() = Eigen::Vector3d(0.1, -0.2, 1.5);
  mp.map_p_cam = Eigen::Vector3d(0.3, 0.4, 1.2);  // distance 1.3 m
  mp.rms_px = 0.25;
  ok.map_pose = mp;
  const nlohmann::json jo = mapDetectionJson("c.png", ok);
  EXPECT_EQ(jo.at("status"), "ok");
  const nlohmann::json& p = jo.at("cam_T_map");
  EXPECT_EQ(p.at("matrix"),
            nlohmann::json({1.0, 0.0, 0.0, 0.1, 0.0, 1.0, 0.0, -0.2, 0.0, 0.0, 1.0, 1.5, 0.0, 0.0, 0.0, 1.0}));
  EXPECT_DOUBLE_EQ(p.at("distance_m").get<double>(), 1.3);
  // The console's units: metres by default, millimetres with --mm, named (docs/cli.md).
  const std::string si = mapDetectionText("c.png", ok, map, DisplayUnits{});
  EXPECT_NE(si.find("camera at (0.3000, 0.4000, 1.2000) m in the map frame, distance 1.3000 m"), std::string::npos)
      << si;
  const std::string mm = mapDetectionText("c.png", ok, map, DisplayUnits{LengthUnit::kMm, AngleUnit::kDeg});
  EXPECT_NE(mm.find("camera at (300.0, 400.0, 1200.0) mm in the map frame, distance 1300.0 mm"), std::string::npos)
      << mm;

  DetectionsDocument doc{"cam.yaml", "paper_a", &map, "edges", 2.0, {{"a.png", none}, {"c.png", ok}}, {"a.png"}};
  const nlohmann::json all = detectionsJson(doc);
  EXPECT_EQ(all.at("format"), "armcal.detections");
  EXPECT_EQ(all.at("format_version"), kDetectionsFormatVersion);
  EXPECT_EQ(all.at("map").at("dictionary"), map.dictionary_name);
  EXPECT_EQ(all.at("images").size(), 2u);
  EXPECT_EQ(all.at("images_without_map"), nlohmann::json({"a.png"}));
}

// readDetections gives back what detectionsJson wrote: statuses, every marker's corners, the map
// pose bit for bit (an irrational rotation), used ids and the pose error; a malformed file is
// refused naming the file and the field.
TEST(DetectionReport, ReadsBackWhatItWrote) {
  const MarkerMap map = markerMapPreset("paper_a");
  MapDetection none, failed, ok;
  failed.detections.markers.push_back(oneMarker(map.markers[0].id));
  failed.map_pose_error = "did not converge";
  ok.detections.markers = {oneMarker(map.markers[0].id), oneMarker(map.markers[1].id)};
  ok.detections.markers[1].corners_px[3] = Eigen::Vector2d(1.0 / 3.0, 2.0 / 7.0);
  ok.detections.foreign_ids = {99};
  MapPose mp;
  mp.cam_T_map = Pose(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  mp.cam_T_map.translation() = Eigen::Vector3d(0.1, -0.2, 1.5);
  mp.used_ids = {map.markers[1].id};
  ok.map_pose = mp;
  DetectionsDocument doc{"cam.yaml", "paper_a", &map, "edges", 2.0, {{"a.png", none}, {"b.png", failed}, {"c.png", ok}},
                         {"a.png"}};
  const std::filesystem::path file = test::scratchDir("detections_reader") / "det.json";
  writeJsonAtomically(file, detectionsJson(doc), Overwrite::kAllow);
  const DetectionsFile back = readDetections(file);
  EXPECT_EQ(back.camera_file, "cam.yaml");
  EXPECT_EQ(back.map_source, "paper_a");
  EXPECT_EQ(back.images_without_map, std::vector<std::string>({"a.png"}));
  ASSERT_EQ(back.images.size(), 3u);
  EXPECT_EQ(back.images[0].status, "map_not_found");
  EXPECT_TRUE(back.images[0].markers.empty());
  EXPECT_FALSE(back.images[0].cam_T_map);
  EXPECT_EQ(back.images[1].status, "no_map_pose");
  EXPECT_EQ(back.images[1].map_pose_error, "did not converge");
  EXPECT_FALSE(back.images[1].cam_T_map);
  const DetectionRecord& c = back.images[2];
  EXPECT_EQ(c.file, "c.png");
  EXPECT_EQ(c.status, "ok");
  ASSERT_EQ(c.markers.size(), 2u);
  EXPECT_EQ(c.markers[1].first, map.markers[1].id);
  EXPECT_EQ(c.markers[1].second[3], Eigen::Vector2d(1.0 / 3.0, 2.0 / 7.0));  // exact
  EXPECT_EQ(c.foreign_ids, std::vector<int>({99}));
  ASSERT_TRUE(c.cam_T_map);
  EXPECT_TRUE(c.cam_T_map->matrix() == mp.cam_T_map.matrix());  // bit for bit
  EXPECT_EQ(c.used_ids, mp.used_ids);

  nlohmann::json broken = detectionsJson(doc);
  broken["images"][2]["cam_T_map"].erase("used_ids");
  writeJsonAtomically(file, broken, Overwrite::kAllow);
  try {
    (void)readDetections(file);
    ADD_FAILURE() << "a detections file without used_ids was read";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(file.string()), std::string::npos) << m;
    EXPECT_NE(m.find("images[2]: cam_T_map: field 'used_ids' missing"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace armcal
