// armcal/camera/calibration.hpp — camera calibration from views of a chessboard or ChArUco board.
//
// Two stages, so that callers can feed images from files, from memory (renders) or from a camera:
//
//   1. detection: detectPattern() finds the target in one grey image (chessboard: detectChessboard,
//      i.e. search on a shrunk copy + cornerSubPix at full resolution; ChArUco: detectMarkers +
//      interpolateCornersCharuco). detectPatternInFiles() does it for many files in parallel and
//      checks every file first (missing, unreadable, truncated, different image size → InputError
//      naming the file). A view without the pattern is kept, marked unusable, with the reason.
//   2. solve: calibrateCameraFromViews() runs OpenCV's calibrateCamera with standard deviations and
//      per-view errors (calibrateCameraExtended; chessboard) or aruco::calibrateCameraCharuco
//      (ChArUco), its Levenberg–Marquardt steps solved by LU (`lu_solver`, see there), on the
//      usable views — for the lens `model` brown (default), rational (CALIB_RATIONAL_MODEL),
//      rational+prism (+ CALIB_THIN_PRISM_MODEL) or fisheye (cv::fisheye::calibrate, both patterns
//      through their corners' board coordinates) — and returns the camera and an
//      honest report: RMS and the worst single residual, per-view RMS with outlier views flagged,
//      the standard deviation of every intrinsic, how much of the image the corners cover, warnings
//      (e.g. corners never near an image edge, so the distortion there is extrapolated).
//
//   auto pattern = armcal::CalibrationPattern::chessboard(9, 6, 0.025);
//   auto views = armcal::detectPatternInFiles(files, pattern, {}, progress);
//   armcal::CameraCalibrationResult r = armcal::calibrateCameraFromViews(views, pattern, {});
//   armcal::saveCamera("camera.yaml", r.camera, r.fileInfo(), armcal::Overwrite::kRefuse);
//
// Fewer than `min_views` usable views → NotFoundError (nothing is solved, nothing written).
#pragma once

#include <array>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "armcal/camera/calibration_pattern.hpp"
#include "armcal/camera/camera_io.hpp"
#include "armcal/camera/camera_model.hpp"
#include "armcal/camera/chessboard_detector.hpp"
#include "armcal/core/progress.hpp"
#include "armcal/core/transform.hpp"

namespace armcal {

/// Options of detection and solve.
struct CameraCalibrationOptions {
  int flags = 0;  ///< OpenCV calibration flags (CALIB_FIX_ASPECT_RATIO, CALIB_FIX_K3, ...). The model
                  ///< flags (RATIONAL, THIN_PRISM, TILTED) are refused: choose `model`. The fisheye
                  ///< model takes none of these flags (InputError). Default 0.
  LensModel model = LensModel::kBrown;  ///< Lens model to calibrate. Default brown (5 coefficients).
  cv::TermCriteria criteria{cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-10};
  ///< Levenberg–Marquardt stopping rule: at most 100 iterations, or a step that changes the
  ///< parameter vector by less than 1e-10 of its norm (OpenCV's relative-L2 test). Default.
  bool lu_solver = true;  ///< Solve each Levenberg–Marquardt step with LU (CALIB_USE_LU, as OpenCV's own
                          ///< calibration samples do) instead of OpenCV's default SVD. The SVD drops the
                          ///< weakly determined k2–k3 direction of a long lens (its step leaves ~99 % of the
                          ///< gradient unsolved there), so the solve stalls away from the minimum and runs all
                          ///< iterations at ~10 ms each for 24 views; LU takes the full Gauss–Newton step
                          ///< (~0.5 ms) and converges. false = OpenCV's default. Default true.
  ChessboardDetectorOptions detector;  ///< Chessboard detector settings (cols/rows come from the pattern).
  bool refine_markers = false;         ///< ChArUco: recover missed markers with refineDetectedMarkers. Default false.
  int min_charuco_corners = 6;         ///< A ChArUco view needs at least this many corners. Default 6.
  /// ChArUco: refine the interpolated corners again with cv::cornerSubPix (half window 40 % of the
  /// white gap between a corner and its markers). On the hand-eye renders of `armcal simulate
  /// --target` (squares of ~50 px) OpenCV 4.6's corners are (+0.49, +0.49) px off and this removes
  /// the offset; on the lens-model calibration renders (smaller, distorted squares) it raises the
  /// calibration RMS (fisheye 0.07 → 0.18 px), so calibration leaves it off. Default false; the
  /// board detection of the arm's fits (calibration/board_observation.hpp) turns it on.
  bool refine_charuco_corners = false;
  int min_views = 3;            ///< Fewest usable views to solve. Default 3.
  double outlier_factor = 2.5;  ///< A view is an outlier when its RMS > factor × median view RMS
                                ///< and > median + 5·σ_MAD. Default 2.5.
  double edge_band = 0.10;      ///< Width of the image border bands checked for corners, fraction. Default 0.1.
  int threads = 0;              ///< Detection threads; 0 = armcal::defaultThreadCount(). Default 0.
};

/// The pattern found (or not) in one image.
struct ViewObservation {
  std::string name;                        ///< File name or label.
  cv::Size image_size;                     ///< Image size, px.
  bool usable = false;                     ///< Enough corners found.
  std::string rejection;                   ///< Why not usable (empty when usable).
  std::vector<cv::Point2f> image_points;   ///< Corners, px (pixel-centre convention).
  std::vector<cv::Point3f> object_points;  ///< The same corners in the target frame, metres.
  std::vector<int> ids;                    ///< ChArUco corner ids (empty for a chessboard).
};

/// Finds the pattern in one 8-bit grey image.
ViewObservation detectPattern(const cv::Mat& gray, const std::string& name, const CalibrationPattern& pattern,
                              const CameraCalibrationOptions& options);

/// Reads and detects every file (in parallel). Throws InputError naming the file when one is
/// missing, unreadable, truncated or of a different size than the first; views without the pattern
/// come back unusable with a reason.
std::vector<ViewObservation> detectPatternInFiles(const std::vector<std::filesystem::path>& files,
                                                  const CalibrationPattern& pattern,
                                                  const CameraCalibrationOptions& options,
                                                  const ProgressCallback& progress = {});

/// One view in the calibration report.
struct ViewReport {
  std::string name;                      ///< File name or label.
  bool used = false;                     ///< Part of the solve.
  std::string rejection;                 ///< Why it was not used.
  int corners = 0;                       ///< Corners found.
  double rms_px = 0;                     ///< RMS reprojection error of this view, px.
  double worst_px = 0;                   ///< Largest residual in this view, px.
  bool outlier = false;                  ///< RMS far above the other views' (see outlier_factor).
  Pose cam_T_target = Pose::Identity();  ///< Estimated target pose.
  /// The used view's corners as detected, px (pixel-centre convention), in detection order; empty
  /// for a view not used.
  std::vector<Eigen::Vector2d> corners_px;
  /// Each corner's residual, detected − projected (CameraModel::project of cam_T_target · the
  /// corner), px; same order as corners_px.
  std::vector<Eigen::Vector2d> residuals_px;
};

/// How much of the image the corners of the used views reach.
struct CoverageReport {
  double fraction = 0;  ///< Share of the image inside the union of the views' corner hulls, 0–1.
  bool left = false, right = false, top = false, bottom = false;  ///< A corner lies in that border band.
};

/// A calibration and its quality.
struct CameraCalibrationResult {
  CameraModel camera;      ///< The calibrated camera.
  double rms_px = 0;       ///< RMS reprojection error over every corner, px.
  double worst_px = 0;     ///< Largest single residual, px.
  std::string worst_view;  ///< View holding the largest residual.
  /// Standard deviations of fx, fy, cx, cy (px) and dist[0..4] (brown: k1, k2, p1, p2, k3) from the Gauss–Newton
  /// covariance σ²(JᵀJ)⁻¹ at the solution, σ² = SSE / (2·corners − unknowns), computed by armcal
  /// (OpenCV 4.6's own are ≈ √2 too large and truncate the weak k2–k3 direction); 0 for a parameter
  /// fixed by the flags (with CALIB_FIX_ASPECT_RATIO, σ(fx) = (fx/fy)·σ(fy)).
  std::array<double, 9> std_dev{};
  /// Standard deviations of the lens model's coefficients (CameraModel::coefficients() order: 5
  /// brown — std_dev[4..8] again —, 8 rational, 12 rational+prism, 4 fisheye), same covariance.
  std::vector<double> lens_std_dev;
  std::vector<ViewReport> views;      ///< Every view, in input order.
  int views_used = 0;                 ///< Views in the solve.
  int corners_used = 0;               ///< Corners in the solve.
  CoverageReport coverage;            ///< Image coverage.
  std::vector<std::string> warnings;  ///< Human-readable warnings (edges not covered, outliers, few views).
  std::string pattern;                ///< CalibrationPattern::describe().

  /// Metadata for saveCamera (avg_reprojection_error, views_used).
  CameraFileInfo fileInfo() const;
};

/// Solves the calibration from detected views. Throws NotFoundError when fewer than
/// options.min_views views are usable (the message lists the rejected views), InputError for
/// inconsistent image sizes or unsupported flags, NotConvergedError when OpenCV returns a
/// non-finite result.
CameraCalibrationResult calibrateCameraFromViews(const std::vector<ViewObservation>& views,
                                                 const CalibrationPattern& pattern,
                                                 const CameraCalibrationOptions& options);

}  // namespace armcal
