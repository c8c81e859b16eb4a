// Chessboard detection and whole calibrations on rendered 5 MP frames of the paper's camera:
// armcal's pipeline (search on a power-of-two pyramid level, refine at full resolution; the OpenCV
// solve with LU steps) beside a plain OpenCV pipeline (findChessboardCorners + cornerSubPix at full
// resolution, calibrateCamera with its default SVD steps), in the same binary, on the same images.
// BM_Calibrate24_PlainOpenCV_LU is the plain pipeline with CALIB_USE_LU (as OpenCV's calibration
// samples call it), to show how much of the difference is the solver and how much the detection.
// Counters: RMS and intrinsics of each calibration. OpenCV runs single-threaded (cv::setNumThreads(0),
// as in the CLI) so that the one-thread figures mean one core.
//
//   taskset -c 1 build/bench/bench_calibration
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
    cv::setNumThreads(0);  // OpenCV's own pool would spin on a pinned core and blur the figures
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
  if (!cv::findChessboardCorners(
          gray, cv::Size(kCols, kRows), corners,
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
void setCounters(benchmark::State& state, double rms, const cv::Mat& K, const cv::Mat& D) {
  state.counters["rms_px"] = rms;
  state.counters["fx_px"] = K.at<double>(0, 0);
  state.counters["fy_px"] = K.at<double>(1, 1);
  state.counters["cx_px"] = K.at<double>(0, 2);
  state.counters["cy_px"] = K.at<double>(1, 2);
  state.counters["k2"] = D.at<double>(1);
  state.counters["k3"] = D.at<double>(4);
}

// Whole calibration of the 24 views, detection + solve; threads = 1 is the fair comparison, 2
// detects the images on both cores as the CLI does.
void BM_Calibrate24_Armcal(benchmark::State& state) {
  const auto& v = views();
  armcal::CameraCalibrationOptions opt;
  opt.threads = static_cast<int>(state.range(0));
  armcal::CameraCalibrationResult r;
  for (auto _ : state) {
    std::vector<armcal::ViewObservation> obs(v.images.size());
    armcal::parallelFor(
        v.images.size(),
        [&](std::size_t i) { obs[i] = armcal::detectPattern(v.images[i], "view" + std::to_string(i), pattern(), opt); },
        opt.threads);
    r = armcal::calibrateCameraFromViews(obs, pattern(), opt);
  }
  setCounters(state, r.rms_px, r.camera.cameraMatrix(), r.camera.distCoeffs());
}
BENCHMARK(BM_Calibrate24_Armcal)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(1.0);

// The plain pipeline: full-resolution detection, then calibrateCamera with standard deviations and
// per-view errors (the same outputs armcal reports) and the same stopping rule; `flags` 0 is
// OpenCV's default solver, CALIB_USE_LU the one its samples pass.
void plainCalibrate24(benchmark::State& state, int flags) {
  const auto& v = views();
  double rms = 0;
  cv::Mat K, D;
  for (auto _ : state) {
    std::vector<std::vector<cv::Point2f>> image_points;
    std::vector<std::vector<cv::Point3f>> object_points;
    for (const auto& img : v.images) {
      std::vector<cv::Point2f> corners;
      if (!plainOpenCVDetect(img, corners)) continue;
      image_points.push_back(corners);
      object_points.push_back(pattern().chessboardPoints());
    }
    cv::Mat std_intrinsics, std_extrinsics, per_view;
    std::vector<cv::Mat> rvecs, tvecs;
    K.release();
    D.release();
    rms = cv::calibrateCamera(object_points, image_points, v.images[0].size(), K, D, rvecs, tvecs, std_intrinsics,
                              std_extrinsics, per_view, flags, armcal::CameraCalibrationOptions().criteria);
  }
  setCounters(state, rms, K, D);
}
void BM_Calibrate24_PlainOpenCV(benchmark::State& state) { plainCalibrate24(state, 0); }
BENCHMARK(BM_Calibrate24_PlainOpenCV)->Unit(benchmark::kMillisecond)->Iterations(2);
void BM_Calibrate24_PlainOpenCV_LU(benchmark::State& state) { plainCalibrate24(state, cv::CALIB_USE_LU); }
BENCHMARK(BM_Calibrate24_PlainOpenCV_LU)->Unit(benchmark::kMillisecond)->MinTime(1.0);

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
