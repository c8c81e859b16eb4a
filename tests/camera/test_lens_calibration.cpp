// Tier 3 for the lens models: 30 views of a chessboard and of a ChArUco board rendered through a
// 120° fisheye and through a wide rational lens (blur 1.2 px, noise 2 grey levels), detected and
// calibrated with the matching model; the intrinsics must come back within 0.1 % of the truth and
// the principal point within 3σ of it.
#include <gtest/gtest.h>

#include <iostream>

#include "armcal/camera/calibration.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/parallel.hpp"
#include "armcal/markers/marker_map.hpp"
#include "armcal/sim/charuco_texture.hpp"
#include "armcal/sim/chessboard_study.hpp"
#include "armcal/sim/chessboard_texture.hpp"
#include "armcal/sim/renderer.hpp"
#include "armcal/sim/view_poses.hpp"
#include "support/lens_cameras.hpp"

using namespace armcal;

namespace {

CameraCalibrationResult calibrateRenders(const CameraModel& truth, const PlanarTexture& texture,
                                         const CalibrationPattern& pattern, const ViewPoseOptions& poses) {
  const std::vector<Pose> views_T = calibrationViewPoses(truth, texture.bounds(), 30, poses);
  CameraCalibrationOptions opt;
  opt.model = truth.lens;
  opt.detector.full_resolution_fallback = false;  // the boards are large: a view not found at 640 px is dropped
  std::vector<ViewObservation> views(views_T.size());
  parallelFor(views_T.size(), [&](std::size_t i) {
    RenderOptions ro = ChessboardStudyOptions::defaultRender();
    ro.noise_seed = 100 + i;
    ro.threads = 1;
    const cv::Mat img = renderPlanarTarget(truth, texture, views_T[i], ro);
    views[i] = detectPattern(img, "view_" + std::to_string(i), pattern, opt);
  });
  return calibrateCameraFromViews(views, pattern, opt);
}

void expectTargets(const CameraCalibrationResult& r, const CameraModel& truth, const std::string& what) {
  const CameraModel& c = r.camera;
  EXPECT_EQ(c.lens, truth.lens);
  // Of the 30 renders the detectors find: brown/rational ~28-30; through the fisheye OpenCV's
  // findChessboardCorners finds ~22 (bent boards), the ChArUco path ~11 (markers near the edge of
  // the field are not decoded). The targets below hold on the views found.
  EXPECT_GE(r.views_used, truth.lens == LensModel::kFisheye ? 10 : 27) << what;
  EXPECT_LT(std::abs(c.fx - truth.fx) / truth.fx, 1e-3) << what;
  EXPECT_LT(std::abs(c.fy - truth.fy) / truth.fy, 1e-3) << what;
  EXPECT_GT(r.std_dev[2], 0) << what;
  EXPECT_GT(r.std_dev[3], 0) << what;
  EXPECT_LT(std::abs(c.cx - truth.cx), 3 * r.std_dev[2]) << what;
  EXPECT_LT(std::abs(c.cy - truth.cy), 3 * r.std_dev[3]) << what;
  EXPECT_EQ(r.lens_std_dev.size(), static_cast<std::size_t>(lensCoefficientCount(truth.lens)));
  std::cout << what << ": views " << r.views_used << ", rms " << r.rms_px << " px; fx " << c.fx << " (truth "
            << truth.fx << ", " << 100 * (c.fx - truth.fx) / truth.fx << " %), fy " << c.fy << " ("
            << 100 * (c.fy - truth.fy) / truth.fy << " %), cx " << c.cx << " +- " << r.std_dev[2] << " (truth "
            << truth.cx << ", " << (c.cx - truth.cx) / r.std_dev[2] << " sigma), cy " << c.cy << " +- " << r.std_dev[3]
            << " (truth " << truth.cy << ", " << (c.cy - truth.cy) / r.std_dev[3] << " sigma)\n";
}

// Boards at 0.45-0.8 m aimed over 75 % of the field (a chessboard through the fisheye: 60 %, tilts
// up to 30°): further out, a chessboard bent by the fisheye is often not found by OpenCV's
// findChessboardCorners, and each failed search there costs up to a minute.
ViewPoseOptions nearPoses(bool bent_chessboard = false) {
  ViewPoseOptions p;
  p.min_distance = 0.45;
  p.max_distance = 0.8;
  p.field_fraction = bent_chessboard ? 0.6 : 0.75;
  if (bent_chessboard) p.max_tilt = 0.52;
  return p;
}

void chessboardCase(const CameraModel& truth, const std::string& what) {
  const ChessboardTexture board(9, 6, 0.04, 0.02);
  const ViewPoseOptions poses = nearPoses(truth.lens == LensModel::kFisheye);
  expectTargets(calibrateRenders(truth, board, CalibrationPattern::chessboard(9, 6, 0.04), poses), truth, what);
}

void charucoCase(const CameraModel& truth, const std::string& what) {
  const auto dict = loadDictionary("DICT_5X5_100");
  const CharucoTexture board(8, 6, 0.04, 0.03, dict, 0.02);
  expectTargets(
      calibrateRenders(truth, board, CalibrationPattern::charuco(8, 6, 0.04, 0.03, dict, "DICT_5X5_100"), nearPoses()),
      truth, what);
}

}  // namespace

TEST(LensCalibration, FisheyeChessboard) { chessboardCase(test::fisheyeCamera(), "fisheye chessboard"); }
TEST(LensCalibration, FisheyeCharuco) { charucoCase(test::fisheyeCamera(), "fisheye charuco"); }
TEST(LensCalibration, RationalChessboard) { chessboardCase(test::rationalCamera(false), "rational chessboard"); }
TEST(LensCalibration, RationalCharuco) { charucoCase(test::rationalCamera(false), "rational charuco"); }

TEST(LensCalibration, ModelFlagsAreRefused) {
  CameraCalibrationOptions opt;
  opt.flags = cv::CALIB_RATIONAL_MODEL;
  std::vector<ViewObservation> none(1);
  EXPECT_THROW(calibrateCameraFromViews(none, CalibrationPattern::chessboard(9, 6, 0.04), opt), InputError);
  opt.flags = cv::CALIB_FIX_K3;
  opt.model = LensModel::kFisheye;
  EXPECT_THROW(calibrateCameraFromViews(none, CalibrationPattern::chessboard(9, 6, 0.04), opt), InputError);
}
