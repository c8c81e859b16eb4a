// Renderer: anti-aliasing against exact area coverage, chessboard corners against the analytic
// projection (tier 3: synthetic against rendered ground truth), determinism, truth file round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "armcal/camera/chessboard_detector.hpp"
#include "armcal/core/error.hpp"
#include "armcal/sim/chessboard_texture.hpp"
#include "armcal/sim/render_truth.hpp"
#include "armcal/sim/renderer.hpp"
#include "armcal/sim/view_poses.hpp"
#include "support/pinhole_camera.hpp"
#include "support/test_support.hpp"

using namespace armcal;

namespace {

// Black for x < edge_x (and, when `diagonal`, for x + 0.3·y < edge_x), white elsewhere.
class HalfPlane : public PlanarTexture {
 public:
  HalfPlane(double edge_x, double slope) : edge_x_(edge_x), slope_(slope) {}
  double reflectance(double x, double y) const override { return x + slope_ * y < edge_x_ ? 0.0 : 1.0; }
  PlaneBounds bounds() const override { return {-1, -1, 1, 1}; }

 private:
  double edge_x_, slope_;
};

CameraModel pinhole(int w, int h, double f) { return test::pinholeCamera(w, h, f); }

Pose poseAt(double roll, double pitch, double yaw, const Eigen::Vector3d& t) {
  Pose p = Pose::Identity();
  p.linear() = fromRollPitchYaw(roll, pitch, yaw);
  p.translation() = t;
  return p;
}

// Mean distance between detected corners and truth, trying both corner orders (a board with an odd
// number of squares both ways is symmetric under a half turn, so OpenCV may report either order).
double meanCornerError(const std::vector<cv::Point2f>& found, const RenderTruth& truth, double* worst) {
  const std::size_t n = truth.points.size();
  double best = 1e300;
  for (int reversed = 0; reversed < 2; ++reversed) {
    double sum = 0, w = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const cv::Point2f& f = found[reversed ? n - 1 - i : i];
      const double e = std::hypot(f.x - truth.points[i].q_px.x(), f.y - truth.points[i].q_px.y());
      sum += e;
      w = std::max(w, e);
    }
    if (sum / n < best) {
      best = sum / n;
      *worst = w;
    }
  }
  return best;
}

}  // namespace

TEST(Renderer, EdgePixelsHoldTheExactAreaFraction) {
  // A frontal plane at 1 m through a distortion-free camera: pixel u covers plane x in
  // [(u − 0.5 − cx)/f, (u + 0.5 − cx)/f], so the expected grey is known in closed form.
  const CameraModel cam = pinhole(64, 48, 500);
  RenderOptions opt;
  opt.black_level = 0;
  opt.white_level = 255;
  for (double phase : {0.0, 0.1, 0.237, 0.5, 0.81}) {
    const double edge_px = 30 + phase;  // edge position in pixels
    const double edge_x = (edge_px - cam.cx) / cam.fx;
    const HalfPlane tex(edge_x, 0.0);
    const cv::Mat img = renderPlanarTarget(cam, tex, poseAt(0, 0, 0, {0, 0, 1}), opt);
    for (int u = 25; u < 36; ++u) {
      const double white = std::clamp(u + 0.5 - edge_px, 0.0, 1.0);
      EXPECT_NEAR(img.at<uchar>(20, u), 255 * white, 1.5) << "phase " << phase << " u " << u;
    }
  }
}

TEST(Renderer, SlantedEdgeIntegratesToItsPosition) {
  // For a slanted edge the row sum of (1 − grey/255) over a row is the edge's x position in that row.
  const CameraModel cam = pinhole(80, 60, 400);
  RenderOptions opt;
  opt.black_level = 0;
  opt.white_level = 255;
  const double slope = 0.3;  // x + 0.3 y = edge
  const HalfPlane tex(0.01, slope);
  const cv::Mat img = renderPlanarTarget(cam, tex, poseAt(0, 0, 0, {0, 0, 1}), opt);
  double worst = 0;
  for (int v = 5; v < 55; ++v) {
    double black = 0;
    for (int u = 0; u < cam.width; ++u) black += 1.0 - img.at<uchar>(v, u) / 255.0;
    // Plane coordinates of row v: y = (v − cy)/f; edge x = 0.01 − slope·y; pixel column of it.
    const double y = (v - cam.cy) / cam.fx;
    const double edge_px = (0.01 - slope * y) * cam.fx + cam.cx;
    worst = std::max(worst, std::abs(black - (edge_px + 0.5)));
  }
  EXPECT_LT(worst, 0.02);  // the average over the row's pixels (rounding to 8 bits included)
}

TEST(Renderer, ChessboardCornersMatchAnalyticProjection) {
  // Noise-free renders of the paper's board through the paper's camera (strong distortion) at
  // several poses; corners found by the detector agree with the projection to < 0.02 px on average.
  const CameraModel cam = paperBaslerCamera();
  const ChessboardTexture board(6, 8, 0.020, 0.015);
  RenderOptions opt;
  opt.blur_sigma_px = 1.5;  // a slightly soft lens; sharper images leave cornerSubPix ~0.02 px of scatter
  ChessboardDetectorOptions det;
  det.cols = board.cols();
  det.rows = board.rows();
  // Board centre at the image centre, near the corners and edges, frontal and tilted by up to 35°.
  const Eigen::Vector3d centre(0.05, 0.07, 0);
  const std::vector<Pose> poses = {
      targetPoseAt(cam, centre, {1215, 992}, 1.2, Eigen::Matrix3d::Identity()),
      targetPoseAt(cam, centre, {1100, 900}, 1.1, fromRollPitchYaw(0.45, -0.1, 0.2)),
      targetPoseAt(cam, centre, {1500, 1100}, 1.4, fromRollPitchYaw(-0.3, 0.4, -0.6)),
      targetPoseAt(cam, centre, {600, 560}, 1.3, fromRollPitchYaw(0.2, 0.35, 0.3)),
      targetPoseAt(cam, centre, {1850, 1420}, 1.35, fromRollPitchYaw(-0.35, -0.25, 0.1)),
  };
  double sum = 0, worst = 0;
  int n = 0;
  for (const Pose& p : poses) {
    const cv::Mat img = renderPlanarTarget(cam, board, p, opt);
    const RenderTruth truth = computeRenderTruth(cam, p, board.corners());
    for (const auto& pt : truth.points)
      ASSERT_TRUE(pt.visible) << pt.in_front << pt.in_image << pt.facing << pt.unfolded << " " << pt.q_px.transpose();
    const ChessboardDetection d = detectChessboard(img, det);
    ASSERT_TRUE(d.found) << "pose " << n;
    double w = 0;
    const double mean = meanCornerError(d.corners, truth, &w);
    EXPECT_LT(mean, 0.02) << "pose " << n;
    sum += mean;
    worst = std::max(worst, w);
    ++n;
  }
  RecordProperty("mean_corner_error_px", std::to_string(sum / n));
  RecordProperty("worst_corner_error_px", std::to_string(worst));
  std::cout << "renderer vs analytic corners: mean " << sum / n << " px, worst " << worst << " px\n";
  EXPECT_LT(sum / n, 0.02);
}

TEST(Renderer, NoiseIsSeededAndBackgroundIsOutsideTheSheet) {
  const CameraModel cam = pinhole(120, 90, 300);
  const ChessboardTexture board(3, 3, 0.05, 0.02);
  RenderOptions opt;
  opt.noise_sigma = 3;
  opt.noise_seed = 42;
  opt.background = 100;
  const Pose p = poseAt(0, 0, 0, {-0.05, -0.05, 1.0});
  const cv::Mat a = renderPlanarTarget(cam, board, p, opt), b = renderPlanarTarget(cam, board, p, opt);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  opt.noise_seed = 43;
  const cv::Mat c = renderPlanarTarget(cam, board, p, opt);
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0.0);
  // A corner region far from the sheet: mean ≈ background, spread ≈ noise σ.
  cv::Scalar mean, sd;
  cv::meanStdDev(a(cv::Rect(0, 0, 15, 15)), mean, sd);
  EXPECT_NEAR(mean[0], 100, 1.0);
  EXPECT_NEAR(sd[0], 3, 0.6);
  // The sheet's white margin at white_level, a black square at black_level (noise-free).
  opt.noise_sigma = 0;
  const cv::Mat clean = renderPlanarTarget(cam, board, p, opt);
  const Eigen::Vector2d margin_px = cam.project(p * Eigen::Vector3d(-0.06, 0.05, 0));
  const Eigen::Vector2d black_px = cam.project(p * Eigen::Vector3d(-0.025, -0.025, 0));
  EXPECT_EQ(clean.at<uchar>(int(std::lround(margin_px.y())), int(std::lround(margin_px.x()))), 225);
  EXPECT_EQ(clean.at<uchar>(int(std::lround(black_px.y())), int(std::lround(black_px.x()))), 25);
}

TEST(Renderer, TargetBehindOrOutOfViewGivesBackground) {
  const CameraModel cam = pinhole(60, 40, 200);
  const ChessboardTexture board(3, 3, 0.05, 0.0);
  RenderOptions opt;
  opt.background = 77;
  for (const Pose& p : {poseAt(0, 0, 0, {0, 0, -1.0}), poseAt(0, 0, 0, {5, 0, 1.0})}) {
    const cv::Mat img = renderPlanarTarget(cam, board, p, opt);
    double lo, hi;
    cv::minMaxLoc(img, &lo, &hi);
    EXPECT_EQ(lo, 77);
    EXPECT_EQ(hi, 77);
  }
  // Seen from behind: truth says not facing, not visible.
  const RenderTruth t = computeRenderTruth(cam, poseAt(M_PI, 0, 0, {0, 0, 1.0}), board.corners());
  EXPECT_FALSE(t.points[0].facing);
  EXPECT_FALSE(t.points[0].visible);
}

TEST(Renderer, RejectsBadOptions) {
  const CameraModel cam = pinhole(60, 40, 200);
  const ChessboardTexture board(3, 3, 0.05, 0.0);
  RenderOptions opt;
  opt.blur_sigma_px = -1;
  EXPECT_THROW(renderPlanarTarget(cam, board, Pose::Identity(), opt), InputError);
  opt = {};
  opt.white_level = 300;
  EXPECT_THROW(renderPlanarTarget(cam, board, Pose::Identity(), opt), InputError);
  EXPECT_THROW(ChessboardTexture(1, 3, 0.05, 0), InputError);
  EXPECT_THROW(ChessboardTexture(3, 3, 0.0, 0), InputError);
  EXPECT_THROW(ChessboardTexture(3, 3, -0.02, 0), InputError);
}

TEST(RenderTruth, JsonRoundTripAndVisibility) {
  const CameraModel cam = paperBaslerCamera();
  const ChessboardTexture board(6, 8, 0.020, 0.01);
  const Pose p = poseAt(0.1, -0.2, 0.3, {0.16, 0.0, 1.2});  // partly out of the image
  RenderTruth t = computeRenderTruth(cam, p, board.corners());
  t.image_file = "view.png";
  t.target = {{"kind", "chessboard"}, {"cols", 6}, {"rows", 8}};
  int visible = 0;
  for (const auto& pt : t.points) {
    EXPECT_EQ(pt.visible, pt.in_image);  // in front, facing and unfolded everywhere here
    visible += pt.visible;
    if (pt.in_front) {
      EXPECT_LT((cam.project(p * pt.target_p) - pt.q_px).norm(), 1e-12);
    }
  }
  EXPECT_GT(visible, 0);
  EXPECT_LT(visible, 48);
  const auto dir = test::scratchDir("truth");
  writeRenderTruth(dir / "view.json", t, Overwrite::kRefuse);
  EXPECT_THROW(writeRenderTruth(dir / "view.json", t, Overwrite::kRefuse), InputError);
  const RenderTruth back = readRenderTruth(dir / "view.json");
  EXPECT_EQ(back.image_file, "view.png");
  EXPECT_EQ(back.points.size(), t.points.size());
  EXPECT_LT((back.cam_T_target.matrix() - p.matrix()).norm(), 1e-12);
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    EXPECT_EQ(back.points[i].visible, t.points[i].visible);
    EXPECT_LT((back.points[i].q_px - t.points[i].q_px).norm(), 1e-9);
  }
  EXPECT_EQ(back.camera.fx, cam.fx);
  EXPECT_EQ(back.target["kind"], "chessboard");
}

TEST(ChessboardDetector, SearchLevelHalvesUntilTheImageFits) {
  EXPECT_EQ(chessboardSearchLevel({2430, 1984}, 640), 2);  // 2430 → 1215 → 607
  EXPECT_EQ(chessboardSearchLevel({2430, 1984}, 1280), 1);
  EXPECT_EQ(chessboardSearchLevel({640, 480}, 640), 0);
  EXPECT_EQ(chessboardSearchLevel({641, 480}, 640), 1);
  EXPECT_EQ(chessboardSearchLevel({480, 641}, 640), 1);
  EXPECT_EQ(chessboardSearchLevel({4000, 3000}, 640), 3);  // 4000 → 2000 → 1000 → 500
  EXPECT_EQ(chessboardSearchLevel({2430, 1984}, 0), 0);
  EXPECT_EQ(chessboardSearchLevel({2430, 1984}, -5), 0);
  EXPECT_EQ(chessboardSearchLevel({64000, 15}, 10), 0);  // never below 8 px
  EXPECT_EQ(chessboardSearchLevel({64000, 16}, 10), 1);
}

namespace {

// A demo-like frame of the paper's board (6x8 inner corners of 20 mm) through the paper's camera
// (blur 1.2 px, noise 2 grey levels), its exact corner projections (all asserted visible) and
// detector options for the board.
struct DemoFrame {
  cv::Mat image;
  RenderTruth truth;
  ChessboardDetectorOptions detector;
};

DemoFrame renderDemoFrame(const Eigen::Vector2d& centre_px, double distance, const Eigen::Matrix3d& cam_R_target) {
  const CameraModel cam = paperBaslerCamera();
  const ChessboardTexture board(6, 8, 0.020, 0.010);
  const Pose pose = targetPoseAt(cam, {0.05, 0.07, 0}, centre_px, distance, cam_R_target);
  RenderOptions opt;
  opt.blur_sigma_px = 1.2;
  opt.noise_sigma = 2;
  DemoFrame f{renderPlanarTarget(cam, board, pose, opt), computeRenderTruth(cam, pose, board.corners()), {}};
  for (const auto& pt : f.truth.points) EXPECT_TRUE(pt.visible) << pt.q_px.transpose();
  f.detector.cols = board.cols();
  f.detector.rows = board.rows();
  return f;
}

}  // namespace

TEST(ChessboardDetector, PyramidSearchGivesTheFullResolutionCorners) {
  // The demo's kind of frame: the search runs on the 1/4 level and cornerSubPix at full resolution
  // lands on the corners that a full-resolution search + the same refinement finds, and on the
  // exact projections.
  const std::vector<DemoFrame> frames = {
      renderDemoFrame({1215, 992}, 1.25, fromRollPitchYaw(0.3, -0.2, 0.1)),
      renderDemoFrame({900, 800}, 1.4, fromRollPitchYaw(-0.4, 0.3, 0.5)),
      renderDemoFrame({1500, 1150}, 1.5, fromRollPitchYaw(0.2, 0.5, -0.3)),
  };
  for (std::size_t i = 0; i < frames.size(); ++i) {
    ChessboardDetectorOptions full = frames[i].detector;
    full.max_search_side = 0;
    const ChessboardDetection a = detectChessboard(frames[i].image, frames[i].detector);
    const ChessboardDetection b = detectChessboard(frames[i].image, full);
    ASSERT_TRUE(a.found) << "pose " << i;
    ASSERT_TRUE(b.found) << "pose " << i;
    EXPECT_DOUBLE_EQ(a.search_scale, 0.25);
    EXPECT_DOUBLE_EQ(b.search_scale, 1.0);
    EXPECT_EQ(a.half_window, b.half_window);
    ASSERT_EQ(a.corners.size(), b.corners.size());
    double worst = 0;
    for (std::size_t k = 0; k < a.corners.size(); ++k) worst = std::max(worst, cv::norm(a.corners[k] - b.corners[k]));
    EXPECT_LT(worst, 0.01) << "pose " << i;
    double w = 0;
    EXPECT_LT(meanCornerError(a.corners, frames[i].truth, &w), 0.03) << "pose " << i;
  }
}

TEST(ChessboardDetector, SmallDistantBoardIsFoundOnAFinerLevel) {
  // Squares of ~19 px at 8 m: ~5 px on the 1/4 level, where the search fails; the finer levels
  // are searched in turn and the corners still match the exact projections.
  DemoFrame f = renderDemoFrame({1300, 900}, 8.0, fromRollPitchYaw(0.2, -0.3, 0.2));
  const ChessboardDetection d = detectChessboard(f.image, f.detector);
  ASSERT_TRUE(d.found);
  EXPECT_GT(d.search_scale, 0.25);
  double w = 0;
  EXPECT_LT(meanCornerError(d.corners, f.truth, &w), 0.05);
  f.detector.full_resolution_fallback = false;  // only the 1/4 level: not found there
  EXPECT_FALSE(detectChessboard(f.image, f.detector).found);
}
