// A chessboard or ChArUco board as a fit's target (calibration/board_observation.hpp): rendered
// boards detected by the calibrate detector give the target-frame corners and the true pose in
// every view — a chessboard turned by 90°, 180° or 270° in the image included, whose corners
// OpenCV orders by the image; views with too few corners are rejected with a reason, boards that
// look the same turned by 180° are refused, and the view prediction of the simulator.
#include <gtest/gtest.h>

#include "armcal/calibration/board_observation.hpp"
#include "armcal/calibration/pattern_spec.hpp"
#include "armcal/core/error.hpp"
#include "armcal/sim/charuco_texture.hpp"
#include "armcal/sim/chessboard_texture.hpp"
#include "armcal/sim/renderer.hpp"
#include "support/pinhole_camera.hpp"

namespace armcal {
namespace {

constexpr double kDeg = M_PI / 180;

const CameraModel& camera() {
  static const CameraModel c = test::pinholeCamera(1280, 800, 1000);
  return c;
}

/// The board's centre 0.5 m in front of the camera, turned by `turn` about the line of sight and
/// tilted by `tilt` about the camera's x axis, printed face toward the camera.
Pose viewOf(const CalibrationPattern& b, double turn, double tilt, double distance = 0.5) {
  const std::vector<Eigen::Vector3d> corners = boardCorners(b);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& p : corners) centre += p;
  centre /= static_cast<double>(corners.size());
  Pose T = Pose::Identity();
  T.linear() = (Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.01, -0.02, distance) - T.linear() * centre;
  return T;
}

cv::Mat render(const CalibrationPattern& b, const Pose& cam_T_target) {
  RenderOptions o;
  o.blur_sigma_px = 0.8;
  o.noise_sigma = 2.0;
  if (b.kind == PatternKind::kChessboard) {
    return renderPlanarTarget(camera(), ChessboardTexture(b.cols, b.rows, b.square, b.square), cam_T_target, o);
  }
  return renderPlanarTarget(
      camera(), CharucoTexture(b.squares_x, b.squares_y, b.square, b.marker, b.dictionary, b.square), cam_T_target, o);
}

/// The detection of a rendered view (blur 0.8 px, noise 2 grey levels): usable, its corners where
/// the true pose projects them (RMS 0.1 px, worst 0.3 px — OpenCV 4.6's interpolated ChArUco
/// corners alone are ~0.5 px off, detectPattern refines them again), the pose within 1 mm / 0.1°.
void expectTrueView(const CalibrationPattern& b, const Pose& truth, std::size_t corners) {
  const BoardDetection d = detectBoard(render(b, truth), b, camera());
  ASSERT_TRUE(d.usable()) << d.rejection;
  ASSERT_TRUE(d.cam_T_target.has_value());
  EXPECT_EQ(d.observation.corners_per_id, 1u);
  EXPECT_EQ(d.observation.markers(), corners);
  ASSERT_EQ(d.observation.q_px.size(), corners);
  double worst = 0, sum = 0;
  for (std::size_t i = 0; i < corners; ++i) {
    const Eigen::Vector3d expected = boardCorners(b)[static_cast<std::size_t>(d.observation.marker_ids[i])];
    EXPECT_EQ(d.observation.map_p[i], expected);
    const double e = (camera().project(truth * d.observation.map_p[i]) - d.observation.q_px[i]).norm();
    worst = std::max(worst, e);
    sum += e * e;
  }
  EXPECT_LT(std::sqrt(sum / static_cast<double>(corners)), 0.1) << "px RMS";
  EXPECT_LT(worst, 0.3) << "px";
  EXPECT_LT((d.cam_T_target->translation() - truth.translation()).norm(), 1e-3);
  EXPECT_LT(rotationAngleBetween(d.cam_T_target->linear(), truth.linear()), 0.1 * kDeg);
}

TEST(BoardObservation, AChessboardKeepsItsFrameHoweverTheImageShowsIt) {
  const CalibrationPattern b = parsePatternSpec("chessboard:cols=9,rows=6,square=0.025", "test");
  for (double turn : {0.0, 35.0, 90.0, 150.0, 180.0, 230.0, 270.0, 320.0}) {
    for (double tilt : {-25.0, 20.0}) {
      SCOPED_TRACE("turn " + std::to_string(turn) + " deg, tilt " + std::to_string(tilt) + " deg");
      expectTrueView(b, viewOf(b, turn * kDeg, tilt * kDeg), 54);
    }
  }
}

TEST(BoardObservation, ACharucoBoardGivesItsCornerIdsInOpenCvsFrame) {
  const CalibrationPattern b =
      parsePatternSpec("charuco:squares_x=7,squares_y=5,square=0.03,marker=0.0225,dictionary=DICT_5X5_100", "test");
  // OpenCV 4.6's board frame: corner id k = r·(squares_x − 1) + c at ((c + 1)·S, (r + 1)·S, 0).
  const std::vector<Eigen::Vector3d> c = boardCorners(b);
  ASSERT_EQ(c.size(), 24u);
  EXPECT_LT((c[0] - Eigen::Vector3d(0.03, 0.03, 0)).norm(), 1e-7);
  EXPECT_LT((c[7] - Eigen::Vector3d(0.06, 0.06, 0)).norm(), 1e-7);
  for (double turn : {0.0, 100.0, 200.0}) {
    SCOPED_TRACE("turn " + std::to_string(turn) + " deg");
    expectTrueView(b, viewOf(b, turn * kDeg, 25 * kDeg), 24);
  }
}

TEST(BoardObservation, ViewsWithTooLittleOfTheBoardAreRejectedWithAReason) {
  const CalibrationPattern chess = parsePatternSpec("chessboard:cols=9,rows=6,square=0.025", "test");
  const cv::Mat blank(camera().height, camera().width, CV_8UC1, cv::Scalar(128));
  BoardDetection d = detectBoard(blank, chess, camera());
  EXPECT_FALSE(d.usable());
  EXPECT_EQ(d.rejection, "chessboard 9x6 not found");
  EXPECT_FALSE(d.cam_T_target.has_value());
  const CalibrationPattern charuco =
      parsePatternSpec("charuco:squares_x=7,squares_y=5,square=0.03,marker=0.0225,dictionary=DICT_5X5_100", "test");
  d = detectBoard(blank, charuco, camera());
  EXPECT_EQ(d.rejection, "no ArUco marker of DICT_5X5_100 found");
  // The board mostly out of the image (its first column of squares in, 60 px each): a few corners
  // are not a view.
  Pose far_off = viewOf(charuco, 0, 0);
  far_off.translation().x() += 0.3675;
  d = detectBoard(render(charuco, far_off), charuco, camera());
  EXPECT_FALSE(d.usable());
  EXPECT_NE(d.rejection.find("need 6"), std::string::npos) << d.rejection;
  // An image of another size is an error, not a skipped view.
  EXPECT_THROW(detectBoard(cv::Mat(100, 100, CV_8UC1, cv::Scalar(0)), chess, camera()), InputError);
}

TEST(BoardObservation, BoardsThatLookTheSameTurnedBy180DegreesAreRefused) {
  EXPECT_NO_THROW(requireOrientableBoard(parsePatternSpec("chessboard:cols=9,rows=6,square=0.02", "t"), "t"));
  try {
    requireOrientableBoard(parsePatternSpec("chessboard:cols=8,rows=6,square=0.02", "t"), "ds/dataset.yaml: target");
    FAIL() << "8x6 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ds/dataset.yaml: target: a chessboard of 8x6 inner corners looks the same"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(requireOrientableBoard(
      parsePatternSpec("charuco:squares_x=6,squares_y=6,square=0.03,marker=0.02,dictionary=DICT_5X5_100", "t"), "t"));
}

TEST(BoardObservation, TheViewPredictionWantsEveryCornerTheFaceAndTheCriteria) {
  const CalibrationPattern b = parsePatternSpec("chessboard:cols=9,rows=6,square=0.025", "test");
  ViewCriteria vc;
  const MapView front = predictBoardView(b, camera(), viewOf(b, 0.3, 0.2), vc);
  EXPECT_TRUE(front.usable);
  EXPECT_EQ(front.markers_inside, 54);
  EXPECT_NEAR(front.distance, std::hypot(0.5, std::hypot(0.01, 0.02)), 1e-9);
  EXPECT_NEAR(front.view_angle, 0.2, 0.05);
  // Seen from behind (turned 180° about the camera's x axis): nothing of the print is seen.
  const MapView back = predictBoardView(b, camera(), viewOf(b, 0, M_PI), vc);
  EXPECT_EQ(back.markers_inside, 0);
  EXPECT_FALSE(back.usable);
  EXPECT_TRUE(projectBoard(b, camera(), viewOf(b, 0, M_PI)).q_px.empty());
  EXPECT_EQ(projectBoard(b, camera(), viewOf(b, 0, 0)).q_px.size(), 54u);
  // Too close for the criteria, or partly out of the image.
  vc.min_distance = 0.6;
  EXPECT_FALSE(predictBoardView(b, camera(), viewOf(b, 0, 0), vc).usable);
  vc = ViewCriteria{};
  Pose off = viewOf(b, 0, 0);
  off.translation().x() += 0.25;
  const MapView part = predictBoardView(b, camera(), off, vc);
  EXPECT_GT(part.markers_inside, 0);
  EXPECT_LT(part.markers_inside, 54);
  EXPECT_FALSE(part.usable);
}

}  // namespace
}  // namespace armcal
