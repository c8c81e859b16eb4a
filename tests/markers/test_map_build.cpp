// armcal map build's library core against rendered truth: a box in front of a wall (20 markers of
// 6-7 cm on 7 planes) photographed from many places through the paper's camera with blur and
// noise; the built map against the true marker poses after a similarity alignment, and against the
// baseline of chaining single-marker PnP poses on the same images; bad input.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <iostream>
#include <map>
#include <queue>
#include <random>
#include <set>

#include "armcal/core/error.hpp"
#include "armcal/markers/dictionary.hpp"
#include "armcal/markers/free_markers.hpp"
#include "armcal/markers/map_builder.hpp"
#include "armcal/markers/map_pose.hpp"
#include "armcal/markers/marker_detector.hpp"
#include "armcal/markers/marker_map_scene.hpp"
#include "support/marker_scenes.hpp"

namespace armcal {
namespace {

MarkerSizes boxSizes() {
  MarkerSizes s;
  s.default_side = 0.07;
  for (int id : {14, 15, 18, 19}) s.per_id[id] = 0.06;
  return s;
}

// The paper's camera binned 2x2 (1215x992 px, the same lens and field of view at half the
// resolution): a quarter of the rendering time, and a harder case for the accuracy targets.
CameraModel binnedPaperCamera() {
  CameraModel cam = paperBaslerCamera();
  cam.width /= 2;
  cam.height /= 2;
  cam.fx /= 2;
  cam.fy /= 2;
  cam.cx = (cam.cx + 0.5) / 2 - 0.5;
  cam.cy = (cam.cy + 0.5) / 2 - 0.5;
  return cam;
}

// Renders and detects the views once for all tests of this file.
const std::vector<MapBuildView>& renderedViews() {
  static const std::vector<MapBuildView> views = [] {
    const auto t0 = std::chrono::steady_clock::now();
    const CameraModel cam = binnedPaperCamera();
    const MarkerMap truth = test::boxAndWallMap();
    const MarkerMapScene scene(truth);
    const auto dict = loadDictionary("DICT_6X6_250");
    RenderOptions ro;
    ro.blur_sigma_px = 1.0;
    ro.noise_sigma = 2.0;
    ro.edge_samples = 8;
    std::vector<MapBuildView> out;
    const auto poses = test::boxAndWallViews(40, 7);
    for (std::size_t v = 0; v < poses.size(); ++v) {
      ro.noise_seed = 1000 + v;
      const cv::Mat img = scene.render(cam, poses[v], ro);
      out.push_back({"view_" + std::to_string(v) + ".png", detectFreeMarkers(img, *dict, boxSizes(), cam)});
    }
    std::cout << "[ map build ] rendered and detected " << poses.size() << " views in "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s\n";
    return out;
  }();
  return views;
}

// The ids detected in any of `views`.
std::set<int> all_ids(const std::vector<MapBuildView>& views) {
  std::set<int> ids;
  for (const auto& v : views)
    for (const auto& m : v.detections.markers) ids.insert(m.id);
  return ids;
}

// Similarity (Umeyama) of built marker centres onto the true ones; RMS centre error and the largest
// orientation error after it.
struct Alignment {
  double rms_m = 0, max_angle_deg = 0, rms_angle_deg = 0;
};

Alignment align(const std::map<int, Pose>& built, const MarkerMap& truth) {
  Eigen::Matrix3Xd a(3, built.size()), b(3, built.size());
  int c = 0;
  for (const auto& [id, T] : built) {
    a.col(c) = T.translation();
    b.col(c) = truth.mapTMarker(static_cast<std::size_t>(truth.indexOf(id))).translation();
    ++c;
  }
  const Eigen::Matrix4d S = Eigen::umeyama(a, b, true);
  const double scale = S.topLeftCorner<3, 3>().col(0).norm();
  const Eigen::Matrix3d R = S.topLeftCorner<3, 3>() / scale;
  Alignment out;
  double s2 = 0, a2 = 0;
  c = 0;
  for (const auto& [id, T] : built) {
    const Eigen::Vector3d p = scale * R * T.translation() + S.topRightCorner<3, 1>();
    s2 += (p - b.col(c)).squaredNorm();
    const double ang =
        rotationAngleBetween(R * T.linear(), truth.mapTMarker(static_cast<std::size_t>(truth.indexOf(id))).linear()) *
        180 / M_PI;
    out.max_angle_deg = std::max(out.max_angle_deg, ang);
    a2 += ang * ang;
    ++c;
  }
  out.rms_m = std::sqrt(s2 / c);
  out.rms_angle_deg = std::sqrt(a2 / c);
  return out;
}

// The baseline: chain single-marker poses (best IPPE candidate) outward from the reference over a
// breadth-first spanning tree of the co-observation graph, each edge from the image where both
// markers look largest.
std::map<int, Pose> chainedPnp(const std::vector<MapBuildView>& views, int reference) {
  std::map<int, Pose> placed{{reference, Pose::Identity()}};
  std::queue<int> todo;
  todo.push(reference);
  while (!todo.empty()) {
    const int i = todo.front();
    todo.pop();
    std::map<int, std::pair<double, Pose>> best;  // j -> (score, map_T_j)
    for (const auto& v : views) {
      const FreeMarker* mi = nullptr;
      for (const auto& m : v.detections.markers)
        if (m.id == i) mi = &m;
      if (!mi) continue;
      for (const auto& m : v.detections.markers) {
        if (m.id == i || placed.count(m.id)) continue;
        const double score =
            1.0 / (mi->pose.cam_T_marker[0].translation().z() * m.pose.cam_T_marker[0].translation().z());
        const Pose map_T_j = placed[i] * mi->pose.cam_T_marker[0].inverse() * m.pose.cam_T_marker[0];
        if (!best.count(m.id) || score > best[m.id].first) best[m.id] = {score, map_T_j};
      }
    }
    for (const auto& [j, sp] : best) {
      placed[j] = sp.second;
      todo.push(j);
    }
  }
  return placed;
}

TEST(MapBuild, BoxAndWallMeetsTheAccuracyTargets) {
  const auto& views = renderedViews();
  const MarkerMap truth = test::boxAndWallMap();
  MapBuildOptions o;
  o.reference_id = 5;
  const MapBuildResult r = buildMarkerMap(views, binnedPaperCamera(), "DICT_6X6_250", "built", o);
  ASSERT_EQ(r.markers.size(), truth.markers.size());
  EXPECT_TRUE(r.disconnected_ids.empty());
  std::map<int, Pose> built;
  for (const auto& m : r.markers) built[m.id] = m.map_T_marker;
  const Alignment a = align(built, truth);
  const Alignment chain = align(chainedPnp(views, 5), truth);
  int used = 0;
  for (const auto& v : r.views) used += v.used;
  double max_sigma = 0;
  for (const auto& m : r.markers) max_sigma = std::max(max_sigma, m.position_sigma.norm());
  std::cout << "[ map build ] " << r.markers.size() << " markers, " << used << "/" << views.size() << " views, rms "
            << r.rms_px << " px (sigma " << r.sigma_px << " px); centre error " << a.rms_m * 1e3
            << " mm RMS, orientation " << a.rms_angle_deg << " deg RMS (max " << a.max_angle_deg
            << "); chained PnP: " << chain.rms_m * 1e3 << " mm, " << chain.rms_angle_deg
            << " deg RMS; largest position sigma " << max_sigma * 1e3 << " mm; init " << r.init_seconds << " s, solve "
            << r.solve_seconds << " s\n";
  EXPECT_EQ(used, 40);
  EXPECT_LT(a.rms_m, 0.1e-3);
  EXPECT_LT(a.rms_angle_deg, 0.05);
  EXPECT_LT(a.rms_m, chain.rms_m / 4);
  // The reported σ describe the error: the RMS error is within 3x the RMS σ.
  double s2 = 0;
  for (const auto& m : r.markers) s2 += m.position_sigma.squaredNorm();
  EXPECT_LT(a.rms_m, 3 * std::sqrt(s2 / r.markers.size()) + 1e-6);
  // The built map is a valid 3-D map file and reads back.
  const std::string text = markerMapYaml(r.map, ".");
  const MarkerMap back = parseMarkerMap(text, "built.yaml", ".");
  EXPECT_EQ(back.markers.size(), truth.markers.size());
}

TEST(MapBuild, HeldOutCameraPosesFromTheBuiltMapMatchThoseFromTheTrueMap) {
  const CameraModel cam = binnedPaperCamera();
  const MarkerMap truth = test::boxAndWallMap();
  MapBuildOptions o;
  o.reference_id = 5;
  const MapBuildResult r = buildMarkerMap(renderedViews(), cam, "DICT_6X6_250", "built", o);
  // The built map's frame is marker 5's; expressed in the true map's frame through marker 5's true
  // pose (no fitting), camera poses from both maps compare directly with the truth.
  MarkerMap built = r.map;
  const Pose map_T_ref = truth.mapTMarker(static_cast<std::size_t>(truth.indexOf(5)));
  for (auto& sh : built.sheets) sh.map_T_sheet = map_T_ref * sh.map_T_sheet;
  const MarkerMapScene scene(truth);
  RenderOptions ro;
  ro.blur_sigma_px = 1.0;
  ro.noise_sigma = 2.0;
  ro.edge_samples = 8;
  double e_true = 0, e_built = 0;
  int n = 0;
  const auto held_out = test::boxAndWallViews(8, 99, 0.9, 1.5);
  for (std::size_t v = 0; v < held_out.size(); ++v) {
    ro.noise_seed = 5000 + v;
    const cv::Mat img = scene.render(cam, held_out[v], ro);
    const MarkerDetections dt = detectMapMarkers(img, truth, cam), db = detectMapMarkers(img, built, cam);
    if (dt.markers.size() < 2 || db.markers.size() < 2) continue;
    const Eigen::Vector3d p = held_out[v].inverse().translation();
    e_true += (estimateMapPose(dt.markers, truth, cam).map_p_cam - p).squaredNorm();
    e_built += (estimateMapPose(db.markers, built, cam).map_p_cam - p).squaredNorm();
    ++n;
  }
  ASSERT_GE(n, 6);
  e_true = std::sqrt(e_true / n);
  e_built = std::sqrt(e_built / n);
  std::cout << "[ map build ] held-out camera positions over " << n << " views: " << e_true * 1e3
            << " mm RMS from the true map, " << e_built * 1e3 << " mm from the built map\n";
  EXPECT_LT(e_built, 1.25 * e_true);
}

TEST(MapBuild, BadInputIsNamed) {
  const auto& all = renderedViews();
  const CameraModel cam = binnedPaperCamera();
  // Two disconnected groups: the wall's top row (ids 0-3) and the box (12-17) seen only apart.
  std::vector<MapBuildView> split;
  for (const auto& v : all) {
    MapBuildView a{v.image + "#wall", {}}, b{v.image + "#box", {}};
    for (const auto& m : v.detections.markers) {
      if (m.id <= 3) a.detections.markers.push_back(m);
      if (m.id >= 12 && m.id <= 17) b.detections.markers.push_back(m);
    }
    split.push_back(a);
    split.push_back(b);
  }
  MapBuildOptions o;
  o.reference_id = 1;
  const MapBuildResult r = buildMarkerMap(split, cam, "DICT_6X6_250", "split", o);
  EXPECT_FALSE(r.disconnected_ids.empty());
  for (const int id : r.disconnected_ids) EXPECT_TRUE(id >= 12 && id <= 17) << id;
  bool named = false;
  for (const auto& w : r.warnings) named = named || w.find("marker 12 is never seen together") != std::string::npos;
  EXPECT_TRUE(named);
  // A marker seen in one view only: warned, naming the marker and the image.
  std::vector<MapBuildView> once = all;
  bool kept = false;
  std::string where;
  for (auto& v : once) {
    auto& ms = v.detections.markers;
    const auto it = std::find_if(ms.begin(), ms.end(), [](const FreeMarker& m) { return m.id == 18; });
    if (it == ms.end()) continue;
    if (!kept && ms.size() >= 3) {
      kept = true;
      where = v.image;
      continue;
    }
    ms.erase(it);
  }
  ASSERT_TRUE(kept);
  const MapBuildResult r1 = buildMarkerMap(once, cam, "DICT_6X6_250", "once", o);
  ASSERT_EQ(r1.single_view_ids, std::vector<int>{18});
  bool warned = false;
  for (const auto& w : r1.warnings)
    warned = warned || (w.find("marker 18") != std::string::npos && w.find(where) != std::string::npos);
  EXPECT_TRUE(warned);
  // ... and when that one view is wrong (a corner 20 px off, as a marker cut by the image border or
  // half hidden gives), no observation of it survives: left out of the map, named with the image,
  // and the other markers' covariance is still there.
  for (auto& v : once) {
    if (v.image != where) continue;
    for (auto& m : v.detections.markers) {
      if (m.id != 18) continue;
      m.corners_px[0] += Eigen::Vector2d(20, 12);
      m.pose = estimateSingleMarkerPose(m.corners_px, m.side, cam);
    }
  }
  const MapBuildResult r2 = buildMarkerMap(once, cam, "DICT_6X6_250", "once_wrong", o);
  ASSERT_EQ(r2.unused_ids, std::vector<int>{18});
  EXPECT_EQ(r2.map.indexOf(18), -1);
  EXPECT_EQ(r2.markers.size(), all_ids(all).size() - 1);
  bool left_out = false;
  for (const auto& w : r2.warnings)
    left_out = left_out || (w.find("marker 18 disagrees") != std::string::npos && w.find(where) != std::string::npos &&
                            w.find("left out of the map") != std::string::npos);
  EXPECT_TRUE(left_out);
  for (const auto& m : r2.markers) {
    if (!m.reference) {
      EXPECT_GT(m.position_sigma.norm(), 0) << m.id;
    }
  }
  // A marker declared with the wrong side (7 cm declared for a printed 6 cm marker): warned.
  std::vector<MapBuildView> wrong = all;
  const auto wrong_sizes = [] {
    MarkerSizes s;
    s.default_side = 0.07;
    for (int id : {14, 18, 19}) s.per_id[id] = 0.06;  // 15 is taken as 7 cm
    return s;
  }();
  for (auto& v : wrong) {
    for (auto& m : v.detections.markers) {
      if (m.id != 15) continue;
      m.side = 0.07;
      m.pose = estimateSingleMarkerPose(m.corners_px, 0.07, cam);
    }
  }
  const MapBuildResult rw = buildMarkerMap(wrong, cam, "DICT_6X6_250", "wrong", o);
  bool size_warned = false;
  for (const auto& w : rw.warnings) size_warned = size_warned || w.find("marker 15 disagrees") != std::string::npos;
  EXPECT_TRUE(size_warned);
  (void)wrong_sizes;
  // The same id twice in one image: the detector drops both copies and says why; the builder
  // passes the reason on with the image's name.
  std::vector<MapBuildView> dup = all;
  dup[0].detections.rejected.push_back({3, {}, "id 3 seen 2 times in the image; ..."});
  const MapBuildResult rd = buildMarkerMap(dup, cam, "DICT_6X6_250", "dup", o);
  bool dup_named = false;
  for (const auto& w : rd.warnings)
    dup_named = dup_named || w.find(dup[0].image + ": id 3 seen 2 times") != std::string::npos;
  EXPECT_TRUE(dup_named);
  // No image with two markers; an unseen reference.
  std::vector<MapBuildView> lonely(1);
  lonely[0].image = "one.png";
  lonely[0].detections.markers.push_back(all[0].detections.markers[0]);
  EXPECT_THROW(buildMarkerMap(lonely, cam, "DICT_6X6_250", "x"), NotFoundError);
  o.reference_id = 200;
  EXPECT_THROW(buildMarkerMap(all, cam, "DICT_6X6_250", "x", o), InputError);
  o.reference_id = 5;
  o.max_view_angle_deg = 0;
  EXPECT_THROW(buildMarkerMap(all, cam, "DICT_6X6_250", "x", o), InputError);
}

// Markers seen more than 80 degrees off their normal are not used: every one listed is that
// oblique in truth, every other one is not (within a degree: the test reads the true poses, the
// builder the detected ones).
TEST(MapBuild, ObliqueViewsOfAMarkerAreLeftOut) {
  const auto& views = renderedViews();
  const MarkerMap truth = test::boxAndWallMap();
  const auto poses = test::boxAndWallViews(40, 7);
  MapBuildOptions o;
  o.reference_id = 5;
  const MapBuildResult r = buildMarkerMap(views, binnedPaperCamera(), "DICT_6X6_250", "built", o);
  int oblique = 0;
  for (std::size_t v = 0; v < views.size(); ++v) {
    const auto& listed = r.views[v].oblique_ids;
    for (const auto& m : views[v].detections.markers) {
      const Pose cam_T_marker = poses[v] * truth.mapTMarker(static_cast<std::size_t>(truth.indexOf(m.id)));
      const double angle_deg =
          std::acos(std::abs(cam_T_marker.linear().col(2).dot(cam_T_marker.translation().normalized()))) * 180 / M_PI;
      const bool is_listed = std::find(listed.begin(), listed.end(), m.id) != listed.end();
      oblique += is_listed;
      if (is_listed) {
        EXPECT_GT(angle_deg, 79.0) << views[v].image << " marker " << m.id;
      } else {
        EXPECT_LT(angle_deg, 81.0) << views[v].image << " marker " << m.id;
      }
    }
  }
  std::cout << "[ map build ] " << oblique << " observations more than 80 deg off their marker's normal left out\n";
  EXPECT_GE(oblique, 1);
  EXPECT_EQ(mapBuildReportJson(r)["views"][0].count("oblique_ids"), 1u);
}

}  // namespace
}  // namespace armcal
