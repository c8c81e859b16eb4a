// Marker detection + map pose on 2430×1984 frames of the paper's camera, armcal vs OpenCV's own
// pipelines on the same rendered frames, one thread (issue 3 items 7–8).
//
//   build/bench/bench_markers            # prints the Google Benchmark table, then the ratios
//   build/bench/bench_markers --write-frames DIR   # the frames as PNG (bench/bench_python_detect.py)
//
// Frames: maps paper_a and paper_c at 1.0–1.2 m, tilted up to ~15°, blur σ 0.6–1.2 px, noise σ 2.
// Pipelines (each = detection + map pose from all corners):
//   OpenCV/default  detectMarkers (default parameters + CORNER_REFINE_SUBPIX), solvePnP ITERATIVE
//   OpenCV/aruco3   the same with useAruco3Detection and minMarkerLengthRatioOriginalImg set from
//                   the smallest marker's expected size (OpenCV's fastest setting)
//   armcal/full     detectMapMarkers without hints (fast search: quadrilaterals on the 1/8 level,
//                   bits read and edge-line corners refined at full resolution, the map's other
//                   markers where the found ones predict them) + estimateMapPose (robust LM, covariance)
//   armcal/hinted   the same with hints predicted from the previous frame's pose (the frame before
//                   is up to 1.7 mm / 0.1° away, i.e. corners moved by up to ~15 px), which skips the candidate search
// Counters: corner_px = mean corner error against the renderer's truth, pos_mm = mean camera
// position error of the map pose, found = fraction of the in-view markers found, coarse_ok /
// hint_ok = fraction of frames the fast search / the hints accounted for (else the thorough search ran).
#include <benchmark/benchmark.h>

#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <random>

#include "armcal/camera/image_file.hpp"
#include "armcal/markers/map_pose.hpp"
#include "armcal/markers/marker_detector.hpp"
#include "armcal/markers/marker_map_texture.hpp"
#include "armcal/sim/renderer.hpp"
#include "armcal/sim/view_poses.hpp"

namespace {

using namespace armcal;

struct Frame {
  const MarkerMap* map;
  cv::Mat image;
  Pose cam_T_map;
  Pose previous_cam_T_map;  // the pose one frame earlier
  std::vector<int> in_view;
};

struct Scene {
  CameraModel cam = paperBaslerCamera();
  MarkerMap map_a = markerMapPreset("paper_a");
  MarkerMap map_c = markerMapPreset("paper_c");
  std::vector<Frame> frames;
  double min_marker_ratio = 1;

  Scene() {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < 8; ++i) {
      const MarkerMap* map = i % 2 ? &map_c : &map_a;
      const MarkerMapTexture texture(*map, MarkerMapTexture::sheetBounds(0.210, 0.297));
      Frame f;
      f.map = map;
      const Eigen::Matrix3d R = fromRollPitchYaw(M_PI + 0.25 * u(rng), 0.25 * u(rng), 0.17 * u(rng));
      f.cam_T_map = targetPoseAt(cam, Eigen::Vector3d::Zero(), {cam.cx + 150 * u(rng), cam.cy + 60 * u(rng)},
                                 1.1 + 0.1 * u(rng), R);
      Pose motion = Pose::Identity();
      motion.translate(Eigen::Vector3d(0.001 * u(rng), 0.001 * u(rng), 0.001 * u(rng)));
      motion.rotate(Eigen::AngleAxisd(0.00175, Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()));
      f.previous_cam_T_map = motion * f.cam_T_map;
      RenderOptions ro;
      ro.blur_sigma_px = 0.9 + 0.3 * u(rng);
      ro.noise_sigma = 2;
      ro.noise_seed = 100 + static_cast<std::uint64_t>(i);
      f.image = renderPlanarTarget(cam, texture, f.cam_T_map, ro);
      for (std::size_t k = 0; k < map->markers.size(); ++k) {
        bool in = true;
        double side = 1e9;
        const auto c = map->cornersInMap(k);
        for (int j = 0; j < 4; ++j) {
          const Eigen::Vector2d q = cam.project(f.cam_T_map * c[j]);
          const Eigen::Vector2d q2 = cam.project(f.cam_T_map * c[(j + 1) % 4]);
          side = std::min(side, (q2 - q).norm());
          in = in && q.x() > 2.5 && q.y() > 2.5 && q.x() < cam.width - 3.5 && q.y() < cam.height - 3.5;
        }
        if (in) {
          f.in_view.push_back(map->markers[k].id);
          min_marker_ratio = std::min(min_marker_ratio, side / std::max(cam.width, cam.height));
        }
      }
      frames.push_back(f);
    }
  }
};

const Scene& scene() {
  static const Scene s;
  return s;
}

struct Accuracy {
  double corner_sum = 0;
  int corners = 0;
  double pos_sum = 0;
  int poses = 0;
  int found = 0, expected = 0;
  int hinted = 0, coarse = 0, frames = 0;
  void add(const Frame& f, const CameraModel& cam, const std::map<int, MarkerCorners>& c, const Pose& cam_T_map) {
    for (const auto& [id, q] : c) {
      const auto obj = f.map->cornersInMap(static_cast<std::size_t>(f.map->indexOf(id)));
      for (int k = 0; k < 4; ++k) {
        corner_sum += (q[k] - cam.project(f.cam_T_map * obj[k])).norm();
        ++corners;
      }
    }
    found += static_cast<int>(c.size());
    expected += static_cast<int>(f.in_view.size());
    pos_sum += (cam_T_map.inverse().translation() - f.cam_T_map.inverse().translation()).norm() * 1000;
    ++poses;
  }
  void report(benchmark::State& state) const {
    state.counters["corner_px"] = corner_sum / std::max(1, corners);
    state.counters["pos_mm"] = pos_sum / std::max(1, poses);
    state.counters["found"] = static_cast<double>(found) / std::max(1, expected);
    if (frames && hinted) state.counters["hint_ok"] = static_cast<double>(hinted) / frames;
    if (frames && !hinted) state.counters["coarse_ok"] = static_cast<double>(coarse) / frames;
  }
};

void openCvPipeline(benchmark::State& state, bool aruco3) {
  const Scene& s = scene();
  cv::setNumThreads(1);
  const cv::Mat K = s.cam.cameraMatrix(), D = s.cam.distCoeffs();
  auto params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  if (aruco3) {
    params->useAruco3Detection = true;
    params->minMarkerLengthRatioOriginalImg = static_cast<float>(0.9 * s.min_marker_ratio);
  }
  Accuracy acc;
  std::size_t i = 0;
  for (auto _ : state) {
    const Frame& f = s.frames[i++ % s.frames.size()];
    std::vector<std::vector<cv::Point2f>> corners;
    std::vector<int> ids;
    cv::aruco::detectMarkers(f.image, f.map->dictionary, corners, ids, params);
    std::vector<cv::Point3d> obj;
    std::vector<cv::Point2d> img;
    std::map<int, MarkerCorners> found;
    for (std::size_t m = 0; m < ids.size(); ++m) {
      const int idx = f.map->indexOf(ids[m]);
      if (idx < 0) continue;
      const auto o = f.map->cornersInMap(static_cast<std::size_t>(idx));
      MarkerCorners c;
      for (int k = 0; k < 4; ++k) {
        obj.emplace_back(o[k].x(), o[k].y(), o[k].z());
        img.emplace_back(corners[m][k].x, corners[m][k].y);
        c[k] = {corners[m][k].x, corners[m][k].y};
      }
      found[ids[m]] = c;
    }
    cv::Vec3d rvec, tvec;
    if (!obj.empty()) cv::solvePnP(obj, img, K, D, rvec, tvec, false, cv::SOLVEPNP_ITERATIVE);
    benchmark::DoNotOptimize(tvec);
    if (i <= s.frames.size()) acc.add(f, s.cam, found, fromRvecTvec(rvec, tvec));
  }
  acc.report(state);
}

void armcalPipeline(benchmark::State& state, bool hinted) {
  const Scene& s = scene();
  cv::setNumThreads(1);
  MarkerDetectorOptions opt;
  Accuracy acc;
  std::size_t i = 0;
  // Predicting the hints is part of the tracking pipeline, so it is timed too.
  for (auto _ : state) {
    const Frame& f = s.frames[i++ % s.frames.size()];
    std::vector<MarkerHint> hints;
    if (hinted) hints = predictMarkerHints(*f.map, s.cam, f.previous_cam_T_map);
    const MarkerDetections d = detectMapMarkers(f.image, *f.map, s.cam, opt, hints);
    const MapPose mp = estimateMapPose(d.markers, *f.map, s.cam);
    benchmark::DoNotOptimize(mp.cam_T_map);
    if (i <= s.frames.size()) {
      std::map<int, MarkerCorners> found;
      for (const auto& m : d.markers) found[m.id] = m.corners_px;
      acc.add(f, s.cam, found, mp.cam_T_map);
      acc.hinted += d.used_hints;
      acc.coarse += d.used_coarse_search;
      ++acc.frames;
    }
  }
  acc.report(state);
}

// The map pose alone (robust seed + Ceres LM + covariance) on precomputed detections.
void BM_Armcal_MapPoseOnly(benchmark::State& state) {
  const Scene& s = scene();
  std::vector<MarkerDetections> dets;
  for (const auto& f : s.frames) dets.push_back(detectMapMarkers(f.image, *f.map, s.cam));
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % s.frames.size();
    benchmark::DoNotOptimize(estimateMapPose(dets[k].markers, *s.frames[k].map, s.cam).cam_T_map);
  }
}
BENCHMARK(BM_Armcal_MapPoseOnly)->Unit(benchmark::kMillisecond);

void BM_OpenCV_Default(benchmark::State& s) { openCvPipeline(s, false); }
void BM_OpenCV_Aruco3(benchmark::State& s) { openCvPipeline(s, true); }
void BM_Armcal_Full(benchmark::State& s) { armcalPipeline(s, false); }
void BM_Armcal_Hinted(benchmark::State& s) { armcalPipeline(s, true); }

BENCHMARK(BM_OpenCV_Default)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_OpenCV_Aruco3)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_Armcal_Full)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_Armcal_Hinted)->Unit(benchmark::kMillisecond)->MinTime(1.0);

// Records each run's time and counters to print the ratios after the table.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const auto& r : runs) {
      Result& x = results_[r.benchmark_name()];
      x.ms = r.GetAdjustedCPUTime();  // CPU time: one thread, robust to other load on the machine
      for (const auto& [k, v] : r.counters) x.counters[k] = v.value;
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    auto get = [&](const std::string& n) -> const Result* {
      for (const auto& [name, r] : results_)
        if (name.rfind(n, 0) == 0) return &r;
      return nullptr;
    };
    const Result* def = get("BM_OpenCV_Default");
    const Result* a3 = get("BM_OpenCV_Aruco3");
    std::cout << std::fixed << std::setprecision(2)
              << "\nRatios (OpenCV time / armcal time; accuracy OpenCV error / armcal error):\n";
    for (const char* name : {"BM_Armcal_Full", "BM_Armcal_Hinted"}) {
      const Result* r = get(name);
      if (!r) continue;
      std::cout << "  " << name << ": " << r->ms << " ms";
      if (def) std::cout << "  speed vs OpenCV default " << def->ms / r->ms << "x";
      if (a3) std::cout << ", vs OpenCV aruco3 " << a3->ms / r->ms << "x";
      if (def) {
        std::cout << "; corner error " << def->counters.at("corner_px") / r->counters.at("corner_px")
                  << "x smaller, position error " << def->counters.at("pos_mm") / r->counters.at("pos_mm")
                  << "x smaller; found " << r->counters.at("found") * 100 << " % (OpenCV "
                  << def->counters.at("found") * 100 << " %)";
      }
      std::cout << "\n";
    }
  }

 private:
  struct Result {
    double ms = 0;
    std::map<std::string, double> counters;
  };
  std::map<std::string, Result> results_;
};

}  // namespace

// `bench_markers --write-frames DIR` writes the rendered frames (frame_N.png, and frames.txt with
// each frame's map preset) instead of benchmarking: bench/bench_python_detect.py times the Python
// API on exactly these frames beside BM_Armcal_Full.
int writeFrames(const std::string& dir) {
  const Scene& s = scene();
  std::ofstream list(dir + "/frames.txt");
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    const std::string name = "frame_" + std::to_string(i) + ".png";
    writeImage(dir + "/" + name, s.frames[i].image, Overwrite::kAllow);
    list << name << " " << (s.frames[i].map == &s.map_a ? "paper_a" : "paper_c") << "\n";
  }
  return list ? 0 : 1;
}

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--write-frames") return writeFrames(argv[2]);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  scene();  // render before timing
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
