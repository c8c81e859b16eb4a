#include "armcal/sim/chessboard_study.hpp"

#include <cmath>
#include <cstdio>
#include <mutex>

#include "armcal/camera/image_file.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/parallel.hpp"
#include "armcal/sim/chessboard_texture.hpp"
#include "armcal/sim/render_truth.hpp"

namespace armcal {

RenderOptions ChessboardStudyOptions::defaultRender() {
  RenderOptions r;
  r.blur_sigma_px = 1.2;
  r.noise_sigma = 2.0;
  return r;
}

ChessboardStudyResult runChessboardStudy(const ChessboardStudyOptions& o, const ProgressCallback& progress) {
  o.camera.validate("study camera");
  if (o.views < 3) throw InputError("study: need at least 3 views, got " + std::to_string(o.views));
  const ChessboardTexture board(o.cols, o.rows, o.square, o.margin);
  const CalibrationPattern pattern = CalibrationPattern::chessboard(o.cols, o.rows, o.square);
  ChessboardStudyResult result;
  result.truth = renderedCamera(o.camera, o.render);  // a whole-image shift moves the principal point
  result.cam_T_target = calibrationViewPoses(o.camera, board.bounds(), o.views, o.poses);
  if (!o.output_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.output_dir, ec);
    if (ec) throw InputError(o.output_dir.string() + ": cannot create directory (" + ec.message() + ")");
  }

  const std::size_t n = result.cam_T_target.size();
  std::vector<ViewObservation> views(n);
  std::vector<RenderTruth> truths(n);
  result.image_files.resize(o.output_dir.empty() ? 0 : n);
  std::mutex progress_mutex;
  std::size_t done = 0;
  parallelFor(
      n,
      [&](std::size_t i) {
        RenderOptions ro = o.render;
        ro.noise_seed = o.render.noise_seed + i;  // independent noise per view
        ro.threads = 1;                           // the views are the parallel work
        const Pose& pose = result.cam_T_target[i];
        const cv::Mat img = renderPlanarTarget(o.camera, board, pose, ro);
        char name[32];
        std::snprintf(name, sizeof name, "view_%03zu", i);
        truths[i] = computeRenderTruth(result.truth, pose, board.corners());
        truths[i].options = ro;
        truths[i].image_file = std::string(name) + ".png";
        truths[i].target = {
            {"kind", "chessboard"}, {"cols", o.cols}, {"rows", o.rows}, {"square", o.square}, {"margin", o.margin}};
        if (!o.output_dir.empty()) {
          const auto png = o.output_dir / (std::string(name) + ".png");
          writeImage(png, img, o.overwrite);
          writeRenderTruth(o.output_dir / (std::string(name) + ".json"), truths[i], o.overwrite);
          result.image_files[i] = png.string();
        }
        views[i] = detectPattern(img, name, pattern, o.calibration);
        if (progress) {
          std::lock_guard<std::mutex> lock(progress_mutex);
          progress(++done, n, name);
        }
      },
      o.calibration.threads);

  // Detector accuracy against the exact projections (either corner order: a board with an odd
  // number of squares both ways is symmetric under a half turn).
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!views[i].usable) continue;
    const auto& pts = truths[i].points;
    const std::size_t m = pts.size();
    double best = 1e300, best_max = 0;
    for (int reversed = 0; reversed < 2; ++reversed) {
      double s = 0, mx = 0;
      for (std::size_t j = 0; j < m; ++j) {
        const cv::Point2f& f = views[i].image_points[reversed ? m - 1 - j : j];
        const double e = std::hypot(f.x - pts[j].q_px.x(), f.y - pts[j].q_px.y());
        s += e;
        mx = std::max(mx, e);
      }
      if (s < best) {
        best = s;
        best_max = mx;
      }
    }
    sum += best;
    count += m;
    result.max_corner_error_px = std::max(result.max_corner_error_px, best_max);
  }
  result.mean_corner_error_px = count ? sum / count : 0;
  result.calibration = calibrateCameraFromViews(views, pattern, o.calibration);
  result.views = std::move(views);
  return result;
}

}  // namespace armcal
