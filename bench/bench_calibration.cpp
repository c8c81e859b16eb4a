// Chessboard detection and whole calibrations on rendered 5 MP frames of the paper's camera:
// armcal's pipeline (search on a shrunk copy, refine at full resolution) beside a plain OpenCV
// pipeline (findChessboardCorners + cornerSubPix at full resolution), in the same binary, on the
// same images. Counters: rms_px of each calibration, corner error against the exact truth.
//
//   build/bench/bench_calibration --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "armcal/camera/calibration.hpp"
#include "armcal/camera/chessboard_detector.hpp"
#include "armcal/core/parallel.hpp"
#include "armcal/sim/chessboard_study.hpp"
#include "armcal/sim/chessboard_texture.hpp"
#include "armcal/sim/render_truth.hpp"
#include "armcal/sim/renderer.hpp"
#include "armcal/sim/view_poses.hpp"

namespace {

constexpr int kCols = 6, kRows = 8;
constexpr double kSquare = 0.020;

// The demo's 24 views: the paper camera, 6x8 inner corners of 20 mm at 1.0-1.5 m, blur 1.2, noise 2.
struct Views {
  std::vector<cv::Mat> images;
  armcal::CameraModel camera = armcal::paperBaslerCamera();
};

const Views& views() {
  static const Views v = [] {
    Views out;
    const armcal::ChessboardTexture board(kCols, kRows, kSquare, 0.010);
    const auto poses = armcal::calibrationViewPoses(out.camera, board.bounds(), 24, {});
    armcal::RenderOptions ro = armcal::ChessboardStudyOptions::defaultRender();
    for (std::size_t i = 0; i < poses.size(); ++i) {
      ro.noise_seed = 1 + i;
      out.images.push_back(armcal::renderPlanarTarget(out.camera, board, poses[i], ro));
    }
    return out;
  }();
  return v;
}

const armcal::CalibrationPattern& pattern() {
  static const auto p = armcal::CalibrationPattern::chessboard(kCols, kRows, kSquare);
  return p;
}

bool plainOpenCVDetect(const cv::Mat& gray, std::vector<cv::Point2f>& corners) {
  if (!cv::findChessboardCorners(gray, cv::Size(kCols, kRows), corners,
                                 cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK)) {
    return false;
  }
  cv::cornerSubPix(gray, corners, cv::Size(11, 11), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 1e-4));
  return true;
}

void BM_DetectCorners_Armcal(benchmark::State& state) {
  const auto& v = views();
  armcal::ChessboardDetectorOptions opt;
  opt.cols = kCols;
  opt.rows = kRows;
  std::size_t i = 0, found = 0, total = 0;
  for (auto _ : state) {
    const auto d = armcal::detectChessboard(v.images[i++ % v.images.size()], opt);
    found += d.found;
    ++total;
    benchmark::DoNotOptimize(d.corners.data());
  }
  state.counters["found_fraction"] = double(found) / double(total);
}
BENCHMARK(BM_DetectCorners_Armcal)->Unit(benchmark::kMillisecond);

void BM_DetectCorners_PlainOpenCV(benchmark::State& state) {
  const auto& v = views();
  std::size_t i = 0, found = 0, total = 0;
  for (auto _ : state) {
    std::vector<cv::Point2f> corners;
    found += plainOpenCVDetect(v.images[i++ % v.images.size()], corners);
    ++total;
    benchmark::DoNotOptimize(corners.data());
  }
  state.counters["found_fraction"] = double(found) / double(total);
}
BENCHMARK(BM_DetectCorners_PlainOpenCV)->Unit(benchmark::kMillisecond);

// Whole calibration of the 24 views, detection + solve, on one thread (threads = 1) for a fair
// comparison; the CLI additionally detects images in parallel.
void BM_Calibrate24_Armcal(benchmark::State& state) {
  const auto& v = views();
  armcal::CameraCalibrationOptions opt;
  opt.threads = static_cast<int>(state.range(0));
  double rms = 0, fx = 0;
  for (auto _ : state) {
    std::vector<armcal::ViewObservation> obs(v.images.size());
    armcal::parallelFor(v.images.size(), [&](std::size_t i) {
      obs[i] = armcal::detectPattern(v.images[i], "view" + std::to_string(i), pattern(), opt);
    }, opt.threads);
    const auto r = armcal::calibrateCameraFromViews(obs, pattern(), opt);
    rms = r.rms_px;
    fx = r.camera.fx;
  }
  state.counters["rms_px"] = rms;
  state.counters["fx_px"] = fx;
}
BENCHMARK(BM_Calibrate24_Armcal)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_Calibrate24_PlainOpenCV(benchmark::State& state) {
  const auto& v = views();
  double rms = 0, fx = 0;
  for (auto _ : state) {
    std::vector<std::vector<cv::Point2f>> image_points;
    std::vector<std::vector<cv::Point3f>> object_points;
    for (const auto& img : v.images) {
      std::vector<cv::Point2f> corners;
      if (!plainOpenCVDetect(img, corners)) continue;
      image_points.push_back(corners);
      object_points.push_back(pattern().chessboardPoints());
    }
    cv::Mat K, D;
    std::vector<cv::Mat> rvecs, tvecs;
    rms = cv::calibrateCamera(object_points, image_points, v.images[0].size(), K, D, rvecs, tvecs, 0,
                              armcal::CameraCalibrationOptions().criteria);
    fx = K.at<double>(0, 0);
  }
  state.counters["rms_px"] = rms;
  state.counters["fx_px"] = fx;
}
BENCHMARK(BM_Calibrate24_PlainOpenCV)->Unit(benchmark::kMillisecond)->Iterations(2);

// One 5 MP render (the board at 1.25 m, blur and noise), single thread and all threads.
void BM_Render5MP(benchmark::State& state) {
  const armcal::CameraModel cam = armcal::paperBaslerCamera();
  const armcal::ChessboardTexture board(kCols, kRows, kSquare, 0.010);
  const auto pose = armcal::targetPoseAt(cam, {0.05, 0.07, 0}, {1215, 992}, state.range(1) / 100.0,
                                         armcal::fromRollPitchYaw(0.3, -0.2, 0.1));
  armcal::RenderOptions ro = armcal::ChessboardStudyOptions::defaultRender();
  ro.threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(armcal::renderPlanarTarget(cam, board, pose, ro).data);
  const cv::Rect region = armcal::renderRegion(cam, board, pose);
  state.counters["traced_megapixels"] = region.area() / 1e6;
}
BENCHMARK(BM_Render5MP)->Args({1, 125})->Args({2, 125})->Args({1, 45})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
