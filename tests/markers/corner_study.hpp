// Marker-corner accuracy at the paper's geometry under a chosen image-formation model, armcal's
// edge-line corners beside OpenCV's detectMarkers + CORNER_REFINE_SUBPIX on the same images
// (issue 18 item 2). Shared by tests/markers (test_detect_accuracy, test_corner_models) and
// bench/bench_image_models (the full sweep behind docs/markers_detection.md's table).
//
// Views: the paper's Basler camera, a map facing it at 1.0–1.2 m, tilted by up to ~15°, turned by
// up to ±10°, Gaussian blur σ 0.6–1.2 px, Gaussian noise σ 2 grey levels — and on top of that the
// model's own settings (a model may replace the noise, e.g. by shot noise). Truth: the exact
// projection through renderedCamera (the whole-image shift included).
//
// Errors: corner = |detected − true| px; edge bias / spread = mean / standard deviation of the
// signed displacement of each marker edge along its outward normal (the mean of its two corners'
// errors projected on the normal; + = the edge found outside the true one); neighbour distance %
// from single-marker poses; camera position of the map pose, mm.
#pragma once

#include <cmath>
#include <map>
#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <random>
#include <string>
#include <vector>

#include "armcal/markers/map_pose.hpp"
#include "armcal/markers/marker_detector.hpp"
#include "armcal/markers/marker_map_texture.hpp"
#include "armcal/sim/renderer.hpp"
#include "armcal/sim/view_poses.hpp"

namespace armcal::study {

struct View {
  cv::Mat image;
  Pose cam_T_map;
  CameraModel truth_camera;  // the camera the image follows (shifted when the model shifts)
};

/// `count` views of `map` (seeded), rendered with `model` plus the paper's blur and noise. A model
/// whose noise_sigma is negative keeps no Gaussian noise (it brings its own).
inline std::vector<View> renderViews(const MarkerMap& map, const CameraModel& cam, int count, std::uint64_t seed,
                                     const RenderOptions& model = {}) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const MarkerMapTexture texture(map, MarkerMapTexture::sheetBounds(0.210, 0.297));
  std::vector<View> views;
  for (int i = 0; i < count; ++i) {
    const double distance = 1.1 + 0.1 * u(rng);
    const Eigen::Matrix3d R = fromRollPitchYaw(M_PI + 0.25 * u(rng), 0.25 * u(rng), 0.17 * u(rng));
    const Eigen::Vector2d q(cam.cx + 150 * u(rng), cam.cy + 60 * u(rng));
    View v;
    v.cam_T_map = targetPoseAt(cam, Eigen::Vector3d::Zero(), q, distance, R);
    RenderOptions ro = model;
    ro.blur_sigma_px = 0.9 + 0.3 * u(rng);
    ro.noise_sigma = model.noise_sigma < 0 ? 0.0 : 2.0;
    ro.noise_seed = seed * 1000 + static_cast<std::uint64_t>(i);
    v.truth_camera = renderedCamera(cam, ro);
    v.image = renderPlanarTarget(cam, texture, v.cam_T_map, ro);
    views.push_back(v);
  }
  return views;
}

/// True when the four corners of marker `index` project at least 3 px inside the image.
inline bool markerInView(const MarkerMap& map, const CameraModel& cam, const Pose& cam_T_map, std::size_t index) {
  bool in = true;
  for (const auto& p : map.cornersInMap(index)) {
    const Eigen::Vector2d q = cam.project(cam_T_map * p);
    in = in && q.x() > 2.5 && q.y() > 2.5 && q.x() < cam.width - 3.5 && q.y() < cam.height - 3.5;
  }
  return in;
}

/// Markers whose four corners project at least 3 px inside the image.
inline std::size_t markersInView(const MarkerMap& map, const CameraModel& cam, const Pose& cam_T_map) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < map.markers.size(); ++i) n += markerInView(map, cam, cam_T_map, i);
  return n;
}

struct Errors {
  double corner_px = 0;  // mean |detected − truth| over corners
  int corners = 0;
  double edge_bias_px = 0;    // mean signed edge displacement along the outward normal
  double edge_spread_px = 0;  // its standard deviation
  int edges = 0;
  double neighbour_pct = 0;  // mean |measured − true| / true · 100 over neighbour pairs and views
  int pairs = 0;
  double position_mm = 0;  // mean |map_p_cam − truth| over views
  int views = 0;
  int markers_found = 0;
  int markers_in_view = 0;
};

/// Adds one view's errors of a pipeline given its corners and cam_T_marker per id and its map pose.
/// Corner and edge errors count markers fully in view only (a marker cut by the image border has
/// no true corner to compare with; OpenCV reports such markers, armcal does not).
inline void accumulate(const MarkerMap& map, const View& v, const std::map<int, MarkerCorners>& corners,
                       const std::map<int, Pose>& cam_T_marker, const Pose& cam_T_map, Errors* e) {
  for (const auto& [id, c] : corners) {
    const auto index = static_cast<std::size_t>(map.indexOf(id));
    if (!markerInView(map, v.truth_camera, v.cam_T_map, index)) continue;
    const auto obj = map.cornersInMap(index);
    std::array<Eigen::Vector2d, 4> t, err;
    for (int k = 0; k < 4; ++k) {
      t[k] = v.truth_camera.project(v.cam_T_map * obj[k]);
      err[k] = c[k] - t[k];
      e->corner_px += err[k].norm();
      ++e->corners;
    }
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d d = (t[(k + 1) % 4] - t[k]).normalized();
      const Eigen::Vector2d outward(d.y(), -d.x());  // corners run clockwise in the y-down image
      const double s = 0.5 * (err[k] + err[(k + 1) % 4]).dot(outward);
      e->edge_bias_px += s;
      e->edge_spread_px += s * s;
      ++e->edges;
    }
  }
  e->markers_found += static_cast<int>(corners.size());
  for (const MarkerNeighbour& n : markerNeighbours(map)) {
    auto a = cam_T_marker.find(n.id_a), b = cam_T_marker.find(n.id_b);
    if (a == cam_T_marker.end() || b == cam_T_marker.end()) continue;
    const double measured = (a->second.translation() - b->second.translation()).norm();
    e->neighbour_pct += std::abs(measured - n.distance) / n.distance * 100;
    ++e->pairs;
  }
  e->position_mm += (cam_T_map.inverse().translation() - v.cam_T_map.inverse().translation()).norm() * 1000;
  ++e->views;
}

/// Turns the sums into means (and the spread into a standard deviation).
inline void finish(Errors* e) {
  e->corner_px /= std::max(1, e->corners);
  const int n = std::max(1, e->edges);
  e->edge_bias_px /= n;
  e->edge_spread_px = std::sqrt(std::max(0.0, e->edge_spread_px / n - e->edge_bias_px * e->edge_bias_px));
  e->neighbour_pct /= std::max(1, e->pairs);
  e->position_mm /= std::max(1, e->views);
}

/// armcal's pipeline on one view: detectMapMarkers + estimateMapPose.
inline void runArmcal(const MarkerMap& map, const CameraModel& cam, const View& v, Errors* e) {
  const MarkerDetections d = detectMapMarkers(v.image, map, cam);
  e->markers_in_view += static_cast<int>(markersInView(map, cam, v.cam_T_map));
  std::map<int, MarkerCorners> corners;
  std::map<int, Pose> poses;
  for (const auto& m : d.markers) {
    corners[m.id] = m.corners_px;
    poses[m.id] = m.pose.cam_T_marker[0];
  }
  Pose cam_T_map = Pose::Identity();
  if (!d.markers.empty()) cam_T_map = estimateMapPose(d.markers, map, cam).cam_T_map;
  accumulate(map, v, corners, poses, cam_T_map, e);
}

/// OpenCV's plain pipeline on one view: detectMarkers + CORNER_REFINE_SUBPIX,
/// estimatePoseSingleMarkers, iterative solvePnP on all corners.
inline void runOpenCv(const MarkerMap& map, const CameraModel& cam, const View& v, Errors* e) {
  const cv::Mat K = cam.cameraMatrix(), D = cam.distCoeffs();
  auto params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  std::vector<std::vector<cv::Point2f>> cvc;
  std::vector<int> ids;
  cv::aruco::detectMarkers(v.image, map.dictionary, cvc, ids, params);
  e->markers_in_view += static_cast<int>(markersInView(map, cam, v.cam_T_map));
  std::vector<cv::Vec3d> rvecs, tvecs;
  if (!cvc.empty())
    cv::aruco::estimatePoseSingleMarkers(cvc, static_cast<float>(map.markers[0].size), K, D, rvecs, tvecs);
  std::map<int, MarkerCorners> corners;
  std::map<int, Pose> poses;
  std::vector<cv::Point3d> obj;
  std::vector<cv::Point2d> img;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const int idx = map.indexOf(ids[i]);
    if (idx < 0) continue;
    MarkerCorners c;
    const auto o = map.cornersInMap(static_cast<std::size_t>(idx));
    for (int k = 0; k < 4; ++k) {
      c[k] = {cvc[i][k].x, cvc[i][k].y};
      obj.emplace_back(o[k].x(), o[k].y(), o[k].z());
      img.emplace_back(cvc[i][k].x, cvc[i][k].y);
    }
    corners[ids[i]] = c;
    poses[ids[i]] = fromRvecTvec(rvecs[i], tvecs[i]);
  }
  Pose cam_T_map = Pose::Identity();
  if (obj.size() >= 4) {
    cv::Vec3d rvec, tvec;
    cv::solvePnP(obj, img, K, D, rvec, tvec, false, cv::SOLVEPNP_ITERATIVE);
    cam_T_map = fromRvecTvec(rvec, tvec);
  }
  accumulate(map, v, corners, poses, cam_T_map, e);
}

/// One named image-formation model of the study.
struct Model {
  std::string name;
  RenderOptions render;  // noise_sigma < 0: no Gaussian noise (the model brings its own)
};

/// The study's models: each alone on top of the paper's blur + noise, then combinations.
inline std::vector<Model> studyModels() {
  std::vector<Model> m;
  auto add = [&](const std::string& name, auto set) {
    RenderOptions r;
    set(r);
    m.push_back({name, r});
  };
  add("plain (armcal's area sampling)", [](RenderOptions&) {});
  add("grid sampling 4x4", [](RenderOptions& r) {
    r.sampling = TextureSampling::kGridArea;
    r.edge_samples = 4;
  });
  add("point sampling", [](RenderOptions& r) { r.sampling = TextureSampling::kPoint; });
  add("raster texture 0.2 mm, point", [](RenderOptions& r) {
    r.sampling = TextureSampling::kPoint;
    r.raster_texel_m = 2e-4;
  });
  add("defocus disk r 1.5 px", [](RenderOptions& r) {
    r.psf.kind = PsfKind::kDisk;
    r.psf.radius_px = 1.5;
  });
  add("motion 3 px at 30 deg", [](RenderOptions& r) {
    r.psf.kind = PsfKind::kMotion;
    r.psf.length_px = 3;
    r.psf.angle_rad = M_PI / 6;
  });
  add("vignetting 0.4", [](RenderOptions& r) { r.vignetting.strength = 0.4; });
  add("Bayer RGGB, bilinear", [](RenderOptions& r) { r.bayer.pattern = BayerPattern::kRGGB; });
  add("Bayer RGGB, VNG", [](RenderOptions& r) {
    r.bayer.pattern = BayerPattern::kRGGB;
    r.bayer.demosaic = Demosaic::kVng;
  });
  add("shot noise 0.05 DN/e, read 5 e", [](RenderOptions& r) {
    r.noise_sigma = -1;
    r.shot_noise.gain = 0.05;
    r.shot_noise.read_noise_e = 5;
  });
  add("gamma 2.2", [](RenderOptions& r) { r.response.gamma = 2.2; });
  add("gain 1.15, saturation 240", [](RenderOptions& r) {
    r.response.gain = 1.15;
    r.response.saturation = 240;
  });
  add("shift (0.5, 0.25) px", [](RenderOptions& r) {
    r.shift_u_px = 0.5;
    r.shift_v_px = 0.25;
  });
  add("JPEG q 95", [](RenderOptions& r) { r.jpeg.quality = 95; });
  add("JPEG q 90", [](RenderOptions& r) { r.jpeg.quality = 90; });
  add("mixed: defocus 1 + vignetting 0.3 + Bayer + shot + gamma 2.2", [](RenderOptions& r) {
    r.psf.kind = PsfKind::kDisk;
    r.psf.radius_px = 1.0;
    r.vignetting.strength = 0.3;
    r.bayer.pattern = BayerPattern::kRGGB;
    r.noise_sigma = -1;
    r.shot_noise.gain = 0.05;
    r.shot_noise.read_noise_e = 5;
    r.response.gamma = 2.2;
  });
  add("mixed + JPEG q 90", [](RenderOptions& r) {
    r.psf.kind = PsfKind::kDisk;
    r.psf.radius_px = 1.0;
    r.vignetting.strength = 0.3;
    r.bayer.pattern = BayerPattern::kRGGB;
    r.noise_sigma = -1;
    r.shot_noise.gain = 0.05;
    r.shot_noise.read_noise_e = 5;
    r.response.gamma = 2.2;
    r.jpeg.quality = 90;
  });
  return m;
}

}  // namespace armcal::study
