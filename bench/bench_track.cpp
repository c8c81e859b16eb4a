// bench_track — `armcal track`'s per-frame cost on 2430×1984 frames of a moving arm (the paper's
// Basler camera delivers 23 fps at 5 MP: the budget is 43 ms per frame on one core).
//
// Frames: the simulated study of the identification (true arm with DH deviations, camera mount,
// map on the floor 0.75 m below the base), the arm moving smoothly (every joint on a sinusoid of a
// few degrees), rendered with blur 0.8 px and noise σ 2 grey levels. Each benchmark processes the
// frames in order, cyclically, single-threaded:
//   BM_Track            ArmTracker: detection seeded by the previous frame, map pose, IK + refinement
//   BM_TrackNoHints     the same with the full candidate search on every frame
//   BM_DecodeJpeg5MP / BM_DecodePng5MP   decoding one frame (what reading a video or a folder adds)
//   BM_OpenCvArucoPnP   reference: cv::aruco::detectMarkers (full resolution, CORNER_REFINE_SUBPIX)
//                       + cv::solvePnP on all corners — OpenCV's own way to a camera pose
// Counters: fps (frames per CPU second, Google Benchmark's rate), cpu_ms (thread CPU time per frame:
// the one-core cost, also on a loaded machine), wall_ms, detect_ms / pose_ms / ik_ms (mean wall
// latency of each stage), estimated (share of frames with a joint estimate), hinted (share whose
// detection held at the predicted pose).
#include <benchmark/benchmark.h>

#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "armcal/calibration/simulation.hpp"
#include "armcal/estimation/arm_tracker.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/markers/marker_map_texture.hpp"
#include "armcal/sim/renderer.hpp"
#include "bench_sequence.hpp"

namespace {

using namespace armcal;

using bench::Sequence;
using bench::sequence;

void runTracker(benchmark::State& state, bool hints) {
  const Sequence& s = sequence();
  TrackerOptions opt;
  opt.use_hints = hints;
  ArmTracker tracker(s.setup, opt);
  double detect = 0, pose = 0, ik = 0, cpu = 0, wall = 0;
  std::size_t k = 0, frames = 0;
  for (auto _ : state) {
    const TrackedFrame t = tracker.process(s.frames[k % s.frames.size()], k, k / 23.0);
    benchmark::DoNotOptimize(t.estimate.q.data());
    detect += t.detect_seconds;
    pose += t.pose_seconds;
    ik += t.ik_seconds;
    cpu += t.cpu_seconds;
    wall += t.total_seconds;
    ++k;
    ++frames;
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["detect_ms"] = 1e3 * detect / frames;
  state.counters["pose_ms"] = 1e3 * pose / frames;
  state.counters["ik_ms"] = 1e3 * ik / frames;
  state.counters["cpu_ms"] = 1e3 * cpu / frames;
  state.counters["wall_ms"] = 1e3 * wall / frames;
  state.counters["estimated"] = static_cast<double>(tracker.counters().estimated) / frames;
  state.counters["hinted"] = static_cast<double>(tracker.counters().hinted) / frames;
}

void BM_Track(benchmark::State& state) { runTracker(state, true); }
void BM_TrackNoHints(benchmark::State& state) { runTracker(state, false); }

void BM_OpenCvArucoPnP(benchmark::State& state) {
  const Sequence& s = sequence();
  auto params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  const cv::Mat K = s.setup.camera.cameraMatrix(), dist = s.setup.camera.distCoeffs();
  std::size_t k = 0, frames = 0, found = 0;
  for (auto _ : state) {
    std::vector<std::vector<cv::Point2f>> corners;
    std::vector<int> ids;
    cv::aruco::detectMarkers(s.frames[k++ % s.frames.size()], s.setup.map.dictionary, corners, ids, params);
    std::vector<cv::Point3f> obj;
    std::vector<cv::Point2f> img;
    for (std::size_t i = 0; i < ids.size(); ++i) {
      const int idx = s.setup.map.indexOf(ids[i]);
      if (idx < 0) continue;
      const auto c3 = s.setup.map.cornersInMap(static_cast<std::size_t>(idx));
      for (int c = 0; c < 4; ++c) {
        obj.emplace_back(static_cast<float>(c3[c].x()), static_cast<float>(c3[c].y()), static_cast<float>(c3[c].z()));
        img.push_back(corners[i][c]);
      }
    }
    if (obj.size() >= 4) {
      cv::Vec3d rvec, tvec;
      cv::solvePnP(obj, img, K, dist, rvec, tvec, false, cv::SOLVEPNP_IPPE);
      cv::solvePnP(obj, img, K, dist, rvec, tvec, true, cv::SOLVEPNP_ITERATIVE);
      benchmark::DoNotOptimize(tvec);
      ++found;
    }
    ++frames;
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["estimated"] = static_cast<double>(found) / frames;
}

// What `armcal track` adds per frame before tracking: decoding a 5 MP frame (MJPG video frames and
// JPEG files are JPEG; PNG files for comparison).
void decode(benchmark::State& state, const std::string& ext) {
  std::vector<uchar> bytes;
  cv::imencode(ext, sequence().frames[0], bytes, {cv::IMWRITE_JPEG_QUALITY, 95});
  for (auto _ : state) {
    cv::Mat m = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
    benchmark::DoNotOptimize(m.data);
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
void BM_DecodeJpeg5MP(benchmark::State& state) { decode(state, ".jpg"); }
void BM_DecodePng5MP(benchmark::State& state) { decode(state, ".png"); }

BENCHMARK(BM_DecodeJpeg5MP)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_DecodePng5MP)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_Track)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_TrackNoHints)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_OpenCvArucoPnP)->Unit(benchmark::kMillisecond)->MinTime(3.0);

}  // namespace

BENCHMARK_MAIN();
