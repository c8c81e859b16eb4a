// armcal/calibration/pose_hand_eye.hpp — hand-eye calibration from robot-reported tool poses.
//
// Most arms' controllers report the tool pose base_T_tool (flange or TCP) rather than a DH table.
// With such poses and images of a rigid target (a marker map, or a chessboard or ChArUco board:
// calibration/board_observation.hpp), two setups are solved:
//
//   eye-in-hand  camera on the tool, target fixed:   base_T_tool_i · X · cam_T_target_i = Z
//                X = tool_T_cam, Z = base_T_target;  cam_T_target_i = X⁻¹ · base_T_tool_i⁻¹ · Z
//   eye-to-hand  camera fixed, target on the tool:   base_T_cam · cam_T_target_i = base_T_tool_i · tool_T_target
//                X = base_T_cam, Z = tool_T_target;  cam_T_target_i = X⁻¹ · base_T_tool_i · Z
//
// Both are AX = ZB (A_i = base_T_tool_i, or its inverse for eye-to-hand; B_i = cam_T_target_i), so
// every OpenCV solver of solveHandEye (hand_eye.hpp: calibrateRobotWorldHandEye's SHAH and LI,
// calibrateHandEye's TSAI, PARK, HORAUD, ANDREFF, DANIILIDIS) gives a start from the per-image
// target poses. The refinement then fits what was measured: every target corner's pixel (σ_px) and
// every robot pose (σ per axis of position and of rotation) — a bundle adjustment in which the
// robot poses are noisy measurements with corrections δ_i (true base_T_tool_i = measured with
// translation + δt_i and rotation Exp(δω_i)·R_i, base-frame axes). The covariance of X and Z comes
// from that fit (local parametrisation: translation in the parent frame, rotation R = Exp(δω)·R, the
// convention of docs/conventions.md, "Uncertainty").
//
// Held-out samples (role held_out) are not fitted; each is predicted from its robot pose alone
// (no correction) and compared with its image: corner reprojection RMS and the gap between the
// predicted and the vision camera pose (cam_T_target).
//
//   armcal::PoseHandEyeResult r = armcal::solvePoseHandEye(samples, camera, options);
//   armcal::Pose tool_T_cam = r.X;   // eye-in-hand
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "armcal/calibration/hand_eye.hpp"
#include "armcal/calibration/map_observation.hpp"
#include "armcal/camera/camera_model.hpp"
#include "armcal/core/transform.hpp"

namespace armcal {

/// One sample: the robot-reported tool pose and the target corners seen in its image.
struct PoseHandEyeSample {
  std::string name;                     ///< Sample name (for reports).
  Pose base_T_tool = Pose::Identity();  ///< Robot-reported tool pose in the base frame, metres.
  MapObservation observation;  ///< Target corners: target frame (m) and image (px); ≥ 1 marker or board corner.
  bool held_out = false;       ///< Validation only, never fitted.
};

/// The noise model and the solver's settings.
struct PoseHandEyeOptions {
  HandEyeSetup setup = HandEyeSetup::kEyeInHand;  ///< Which transforms are unknown.
  double pixel_sigma = 0.2;                       ///< Corner noise σ per axis, px (> 0).
  double position_sigma = 2e-4;                   ///< Robot pose position noise σ per axis, metres (> 0).
  double rotation_sigma = 0.02 * 3.14159265358979323846 / 180;  ///< Robot pose rotation σ per axis, rad (> 0).
  double huber_scale = 3.0;  ///< Huber loss on the corners at this many σ_px (0: plain least squares).
  int max_iterations = 200;  ///< Ceres iteration cap.
};

/// Per-sample figures of the fit.
struct PoseHandEyeSampleFit {
  std::string name;           ///< Sample name.
  bool held_out = false;      ///< Validation sample (predicted from its robot pose, not fitted).
  std::size_t markers = 0;    ///< Ids observed: map markers, or board corners.
  std::size_t corners = 0;    ///< Target corners observed (4 per map marker).
  double rms_px = 0;          ///< Corner reprojection RMS, px (fitted: with the pose correction).
  double correction_m = 0;    ///< |δt|: the fit's correction of the robot position, metres (0 held out).
  double correction_rad = 0;  ///< |δω|: ... of the robot rotation, radians (0 held out).
  double vision_gap_m = 0;    ///< Held out: |t| of predicted vs vision cam_T_target difference, m.
  double vision_gap_rad = 0;  ///< Held out: its rotation angle, rad.
};

/// The solution.
struct PoseHandEyeResult {
  HandEyeSetup setup = HandEyeSetup::kEyeInHand;  ///< As solved.
  HandEyeResult start;                            ///< OpenCV's methods on the per-image target poses.
  Pose X = Pose::Identity();                      ///< tool_T_cam (eye-in-hand) or base_T_cam (eye-to-hand), metres.
  Pose Z = Pose::Identity();  ///< base_T_target (eye-in-hand) or tool_T_target (eye-to-hand), metres.
  /// 12×12 covariance of [X.t, X.ω, Z.t, Z.ω] (m, rad; local parametrisation above).
  Eigen::MatrixXd covariance;
  Eigen::Vector3d X_position_sigma = Eigen::Vector3d::Zero();  ///< σ of X's translation per axis, m.
  Eigen::Vector3d X_rotation_sigma = Eigen::Vector3d::Zero();  ///< σ of X's rotation per axis, rad.
  Eigen::Vector3d Z_position_sigma = Eigen::Vector3d::Zero();  ///< σ of Z's translation per axis, m.
  Eigen::Vector3d Z_rotation_sigma = Eigen::Vector3d::Zero();  ///< σ of Z's rotation per axis, rad.
  std::vector<PoseHandEyeSampleFit> samples;                   ///< Fitted samples first (input order), then held-out.
  double rms_px = 0;                                           ///< Corner RMS over the fitted samples, px.
  double held_out_rms_px = 0;   ///< Corner RMS over the held-out samples, px (0 when none).
  double held_out_gap_m = 0;    ///< RMS of the held-out vision gaps, m (0 when none).
  double held_out_gap_rad = 0;  ///< RMS of their angles, rad.
  /// Normalised cost: 2·cost / (residuals − parameters); ≈ 1 when the noise model is right.
  double reduced_chi2 = 0;
  int iterations = 0;      ///< Ceres iterations.
  bool converged = false;  ///< Ceres reported convergence with a usable solution.
  /// Fitted samples whose robot-pose correction exceeds 4σ (position or rotation): a wrong
  /// pose reading or a sample that moved (names, in input order).
  std::vector<std::string> suspect_samples;
};

/// Solves the hand-eye problem of `options.setup` from ≥ 3 fitted samples. Throws InputError on
/// invalid options (non-positive or non-finite σ), fewer than 3 fitted samples, a sample without
/// markers or whose observation is not in groups of 4 (map) or 1 (board), and NotConvergedError
/// when no OpenCV method gives a start. A map's corners enter the robust loss by marker (4 at a
/// time), a board's one by one.
PoseHandEyeResult solvePoseHandEye(const std::vector<PoseHandEyeSample>& samples, const CameraModel& camera,
                                   const PoseHandEyeOptions& options);

}  // namespace armcal
