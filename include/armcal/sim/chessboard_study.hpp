// armcal/sim/chessboard_study.hpp — a synthetic camera calibration with known truth.
//
// runChessboardStudy renders `views` chessboard images through a known camera (by default the
// paper's Basler camera, eqs. 9–10) at poses a careful user would take (calibrationViewPoses:
// tilted boards spread over the whole field at 1.0–1.5 m), with optical blur and sensor noise,
// detects the corners, calibrates, and returns the recovered camera beside the truth — with the
// detector's corner error against the exact projections as a bonus check. It is the body of
// `armcal demo` (the lead extends the demo into the full pipeline from here).
//
//   armcal::ChessboardStudyOptions opt;            // paper camera, 24 views of 6x8 corners, 20 mm
//   opt.output_dir = "demo-out/views";             // optional: write PNG + truth JSON per view
//   armcal::ChessboardStudyResult r = armcal::runChessboardStudy(opt, progress);
//   r.calibration.camera.fx;  r.calibration.std_dev[0];  r.truth.fx;
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "armcal/camera/calibration.hpp"
#include "armcal/camera/camera_model.hpp"
#include "armcal/core/atomic_file.hpp"
#include "armcal/core/progress.hpp"
#include "armcal/sim/renderer.hpp"
#include "armcal/sim/view_poses.hpp"

namespace armcal {

/// Settings of a synthetic chessboard calibration.
struct ChessboardStudyOptions {
  CameraModel camera = paperBaslerCamera();  ///< The true camera. Default: the paper's.
  int cols = 6;                              ///< Inner corners along x. Default 6 (7 squares).
  int rows = 8;                              ///< Inner corners along y. Default 8 (9 squares).
  double square = 0.020;                     ///< Square side, metres. Default 0.020.
  double margin = 0.010;                     ///< White margin, metres. Default 0.010.
  int views = 24;                            ///< Number of views. Default 24.
  ViewPoseOptions poses;                     ///< Pose distribution. Default 1.0–1.5 m, tilts 14–40°.
  RenderOptions render = defaultRender();    ///< Photometry, blur (1.2 px), noise (2 grey levels).
  CameraCalibrationOptions calibration;      ///< Detector and solver settings.
  std::filesystem::path output_dir;          ///< When set, view_NNN.png + view_NNN.json are written here.
  Overwrite overwrite = Overwrite::kRefuse;  ///< Policy for those files.

  /// The default render of a study: blur σ 1.2 px, noise σ 2 grey levels.
  static RenderOptions defaultRender();
};

/// Outcome of a study.
struct ChessboardStudyResult {
  CameraModel truth;  ///< The camera the views follow (renderedCamera: with a shift, its principal point moved).
  CameraCalibrationResult calibration;   ///< What calibration recovered, with its report.
  std::vector<Pose> cam_T_target;        ///< True pose of every view.
  std::vector<std::string> image_files;  ///< Written images (empty without output_dir).
  std::vector<ViewObservation> views;    ///< Detected corners of every view.
  double mean_corner_error_px = 0;       ///< Mean |detected − true| corner distance over used views, px.
  double max_corner_error_px = 0;        ///< Largest such distance, px.
};

/// Renders, detects and calibrates (rendering and detection run in parallel over views).
ChessboardStudyResult runChessboardStudy(const ChessboardStudyOptions& options, const ProgressCallback& progress = {});

}  // namespace armcal
