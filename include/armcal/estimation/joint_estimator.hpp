// armcal/estimation/joint_estimator.hpp — the arm's joint angles from one image of the marker map.
//
// A camera carried by the arm sees a marker map fixed in the world. With the robot model, the
// camera model, the map and the two fixed transforms ee_T_cam and base_T_map (hand_eye_file.hpp),
// one image fixes the arm's configuration (docs/estimation.md derives every step):
//
//  1. **Map pose.** The detected corners give cam_T_map with its 6×6 covariance
//     (armcal/markers/map_pose.hpp, robust over markers).
//  2. **End-effector pose.** base_T_ee = base_T_map · cam_T_map⁻¹ · ee_T_cam⁻¹.
//  3. **Every IK solution.** For a Reactor-class arm (armcal/kinematics/reactor_ik.hpp) the closed
//     form gives all branches (shoulder front/back × elbow up/down). A calibrated model is, strictly,
//     no longer in the class (its twists are not exactly 0°/90°), so the closed form runs on the
//     model's *idealisation* (twists snapped to the nearest multiple of 90°, a4 = 0) and only seeds
//     the next step — with the branches of *both* θ1 roots, since the measured pose is then slightly
//     unreachable and the root the closed form finds closest need not be the arm's. Other arms are seeded by numeric IK (armcal/kinematics/numeric_ik.hpp) from the
//     reference configuration.
//  4. **Refinement on the pixels.** Each seed is refined by Levenberg–Marquardt (Ceres) with the
//     joint angles q as the only unknowns, minimising the reprojection error of every used corner
//
//        r = projectToPixel(K, dist, cam_T_map(q) · map_p) − q_px,
//        cam_T_map(q) = (base_T_ee(q) · ee_T_cam)⁻¹ · base_T_map,
//
//     with the *actual* model (autodiff through the templated forward kinematics). This uses all
//     corners directly — no intermediate 6-D pose, no projection of an unreachable pose onto the
//     5-D manifold of a 5-DOF arm — and its covariance is the honest one:
//     Σ_q = s²·(JᵀJ)⁻¹, s² = Σr² / (2·corners − n), J = ∂r/∂q at the solution.
//     A calibrated model is itself uncertain: when the setup carries the identification's
//     parameter covariance Σ_θ (DH, ee_T_cam, base_T_map; CameraOnArm::model_covariance), its
//     first-order share is added, Σ_q += G·Σ_θ·Gᵀ with G = (JᵀJ)⁻¹Jᵀ·∂r/∂θ — without it the σ
//     of a calibrated model are too small (its parameter errors are systematic for every image).
//  5. **Choice.** Branches that explain the image equally well (RMS within `equal_fit_px` of the
//     best) are equivalent for the camera; among them the one nearest (wrapped joint distance) to
//     the reference configuration — the joint reading when there is one, the previous frame when
//     tracking — is chosen; without a reference, the first within the joint limits by the kinematics'
//     preference (`preference`, default the paper's "links closer to the base": lowest elbow).
//  6. **Unreachable.** When even the best solution leaves an RMS above both `unreachable_rms_px`
//     and `unreachable_ratio` × the free map pose's RMS, the camera is where the arm cannot put it
//     (a wrong hand-eye, a moved map, a wrong model): the estimate is reported as kUnreachable with
//     its residuals and no solution is chosen.
//
//   armcal::CameraOnArm setup{robot, camera, map, he.ee_T_cam, he.base_T_map};
//   armcal::MarkerDetections d = armcal::detectMapMarkers(gray, map, camera);
//   armcal::JointEstimate e = armcal::estimateJoints(d.markers, setup, q_reading);
//   if (e.status == armcal::EstimateStatus::kOk) use(e.q, e.sigma);
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "armcal/calibration/camera_on_arm.hpp"
#include "armcal/core/transform.hpp"
#include "armcal/kinematics/ik_seeds.hpp"
#include "armcal/kinematics/reactor_ik.hpp"
#include "armcal/kinematics/robot_model.hpp"
#include "armcal/markers/map_pose.hpp"
#include "armcal/markers/marker_detector.hpp"
#include "armcal/markers/marker_map.hpp"

namespace armcal {

/// Parameters of estimateJoints (defaults in brackets).
struct JointEstimatorOptions {
  MapPoseOptions map_pose;  ///< Map pose estimation (robust marker selection).
  int max_iterations = 50;  ///< Levenberg–Marquardt iterations per seed [50].
  /// Solutions whose RMS is within this of the best explain the image equally well [0.05 px].
  double equal_fit_px = 0.05;
  /// Unreachable when the best RMS exceeds this [1.0 px] ...
  double unreachable_rms_px = 1.0;
  /// ... and this many times the free map pose's RMS [3].
  double unreachable_ratio = 3.0;
  /// Lower bound of the corner noise s used in the covariance (guards against a lucky tiny
  /// residual from few corners) [0.01 px].
  double min_sigma_px = 0.01;
  /// Choice without a reference configuration [kLowElbow, the paper's].
  IkPreference preference = IkPreference::kLowElbow;
  /// False with the reason in *error when a value is out of range.
  bool IsValid(std::string* error) const;
};

/// Outcome of one estimate.
enum class EstimateStatus {
  kOk,            ///< A solution was chosen.
  kMapNotFound,   ///< No marker of the map in the image.
  kUnreachable,   ///< The camera pose is not one the arm can take (residuals reported).
  kNotConverged,  ///< The map pose or every refinement failed.
  /// The arm is at (or too near) a singular configuration: the camera pose does not fix every
  /// joint (to first order), so some σ is infinite or above kUndeterminedSigma. `q` and the
  /// solutions are kept (one configuration of those that fit); the message names the joints.
  kSingular,
};

/// A joint whose σ exceeds this is not determined by the image: 1 rad (57°) for a revolute joint,
/// 1 m for a prismatic one (estimateJoints reports kSingular).
inline constexpr double kUndeterminedSigma = 1.0;

/// "ok", "map_not_found", "unreachable", "not_converged", "singular".
std::string toString(EstimateStatus status);

/// One IK configuration refined on the pixels.
struct JointSolution {
  Eigen::VectorXd q;               ///< Joint angles [rad] (metres for prismatic joints).
  std::string branch;              ///< "shoulder front, elbow up", ... or "numeric".
  bool within_limits = true;       ///< All joints inside [q_min, q_max].
  bool converged = false;          ///< The refinement converged.
  double rms_px = 0;               ///< RMS corner reprojection error at q [px].
  double max_px = 0;               ///< Largest corner reprojection error at q [px].
  double position_residual_m = 0;  ///< |camera position(q) − from the map pose| [m].
  double angle_residual_rad = 0;   ///< Rotation angle between both camera orientations [rad].
};

/// The estimate from one image.
struct JointEstimate {
  EstimateStatus status = EstimateStatus::kMapNotFound;  ///< Outcome.
  std::string message;                                   ///< Human-readable detail (why not ok).
  MapPose map_pose;                                      ///< The free map pose (valid unless kMapNotFound).
  Pose base_T_ee_measured = Pose::Identity();            ///< base_T_map · cam_T_map⁻¹ · ee_T_cam⁻¹.
  std::vector<JointSolution> solutions;                  ///< Every refined IK solution, distinct.
  int chosen = -1;                                       ///< Index into `solutions`; -1 unless kOk or kSingular.
  Eigen::VectorXd q;  ///< The chosen solution's joints (empty unless kOk or kSingular).
  /// n×n covariance of q [rad²] (empty unless kOk or kSingular; not finite or with σ above
  /// kUndeterminedSigma for kSingular): the pixel noise's s²·(JᵀJ)⁻¹ plus, when the
  /// setup has a model covariance, the calibrated model's share `model_covariance`.
  Eigen::MatrixXd covariance;
  /// The model's share G·Σ_θ·Gᵀ, G = (JᵀJ)⁻¹Jᵀ·∂r/∂θ [rad²] (zero without a model covariance).
  Eigen::MatrixXd model_covariance;
  Eigen::VectorXd sigma;    ///< √diag(covariance) [rad].
  double sigma_px = 0;      ///< Corner noise s used for the covariance [px].
  int corners = 0;          ///< Corners used.
  double pose_seconds = 0;  ///< Wall time of the map pose (step 1) [s].
  double ik_seconds = 0;    ///< Wall time of IK, refinement and covariance (steps 2–5) [s].
};

/// Estimates the joint angles from the detected map markers. `q_reference` (n values or empty)
/// is the configuration the choice prefers: a joint reading or the previous frame's estimate.
/// Never throws for an image that cannot be explained (see `status`); throws InputError when
/// `q_reference` has the wrong size or the options are invalid.
JointEstimate estimateJoints(const std::vector<MarkerDetection>& markers, const CameraOnArm& setup,
                             const Eigen::VectorXd& q_reference = Eigen::VectorXd(),
                             const JointEstimatorOptions& options = {});

}  // namespace armcal
