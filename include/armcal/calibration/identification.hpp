// armcal/calibration/identification.hpp — kinematic identification from a camera carried by the arm.
//
// The arm moves a camera through N joint configurations q_i; in each image the corners of a fixed
// marker map are detected (q_px). One nonlinear least-squares problem (Ceres, Levenberg–Marquardt)
// fits, over every corner of every sample, the pixel reprojection residual
//
//   r = projectToPixel(K, dist, cam_T_map(q_i) · map_p) − q_px,
//   cam_T_map(q) = (base_T_0 · 0_T_n(q; DH) · ee_T_cam)⁻¹ · base_T_map
//
// with the forward kinematics templated on the scalar (armcal/kinematics/forward_kinematics.hpp),
// so Ceres differentiates through the DH chain exactly.
//
// **Joint readings are noisy too.** Servo encoders are coarse (the Reactor's AX-12: 0.29° steps,
// σ = 0.29°/√12 = 0.085°), and a narrow-field camera (the paper's 12 mm lens, 18° field) turns a
// 0.085° joint error into ~11 px while confusing camera rotation with lateral translation. Fitting
// pixels alone then mistakes reading noise for geometry. With `joint_sigma` > 0 the solver treats
// the true joint angles as unknowns too (errors in variables): per sample, q = q_read + δq with a
// prior residual δq/σ_q, and pixel residuals weighted by 1/σ_px. The δq are eliminated by the Schur
// complement (Ceres DENSE_SCHUR), so the cost stays linear in the number of samples; the
// covariance, O1 and the condition number are those of the model parameters' marginal information
// Σ_i (A_i − B_i C_i⁻¹ B_iᵀ). With `joint_sigma` = 0 the readings are taken as exact.
//
// Unknowns (named as in every report):
//
//   <joint>.theta_offset, <joint>.b, <joint>.a, <joint>.alpha   DH of every joint (corrections to nominal)
//   ee_T_cam.x/y/z        camera position in the ee frame (m)
//   ee_T_cam.rx/ry/rz     rotation increment R = Rz(rz)·Ry(ry)·Rx(rx)·R₀ about the ee axes (rad)
//   base_T_map.x/y/z, base_T_map.rx/ry/rz   the same for the map in the base frame
//   fx, fy, cx, cy        intrinsics (only with `refine_intrinsics`)
//
// **Identifiability policy.** A camera that sees a map whose pose is unknown cannot tell every DH
// parameter apart: the base frame only exists through base_T_map (joint 1's θ offset and b are a
// rotation about and a shift along base z of the map), the last joint's four parameters are a fixed
// transform before ee_T_cam, and parallel axes (the Reactor's joints 2–4) make their b's add up.
// `identifyKinematics` finds these combinations itself, before solving: at the starting point
// (nominal DH, where parallel axes are exactly parallel) it scales the Jacobian columns
// (1 mm, 1 mrad, 1 px), takes them in priority order — base_T_map, ee_T_cam, intrinsics, then
// the DH rows joint by joint (θ offset, b, a, α) — and keeps a column only if its component
// orthogonal to the columns already kept is larger than `rank_tolerance` of its norm
// (prioritised Gram–Schmidt, i.e. a pivoted QR with a fixed order). A dropped parameter is held at
// its nominal value, and the kept parameters it is absorbed into are named with their coefficients
// (least-squares fit of its column by the kept ones). At the solution the scaled Jacobian of the
// kept parameters is decomposed (SVD): condition number, observability index
// O1 = (σ1 σ2 ⋯ σL)^(1/L) / √N (Borm & Menq; L kept parameters, N samples) and the weakest
// direction are reported, and the standard deviation of every estimate comes from
// Σ = s²·(JᵀJ)⁻¹, s² = Σr²/(m − L).
//
// **Statistical identifiability.** A structurally identifiable parameter can still be pinned down
// too loosely by the data at hand (few samples, coarse joint readings, a narrow field of view).
// With accuracy targets (default 0.2 mm, 0.05°, 1 px) every estimate is marked *within target*
// when 3σ ≤ target, and the covariance normalised by the targets, D⁻¹ΣD⁻¹, is decomposed: its
// eigenvectors with 3σ > 1 are the weakly identifiable combinations, reported with their
// components (for the simulated Reactor: the map's and the camera's rotation about the vertical,
// ee_T_cam.z against base_T_map.z, differences of the θ offsets of the parallel joints). Any
// combination orthogonal to them is fixed to its target.
//
//   armcal::IdentificationProblem p{nominal_model, camera, samples, ee_T_cam0, base_T_map0};
//   armcal::IdentificationResult r = armcal::identifyKinematics(p, {});
//   if (!r.converged) ...;                      // r.message says why
//   armcal::saveRobotModel("calibrated.yaml", r.model, armcal::Overwrite::kRefuse);
//
// The types a user meets are in three headers included here: identification_problem.hpp (the
// problem and the options), identification_result.hpp (what comes back) and identifiability.hpp
// (the scaled Jacobian, the identifiability test and the observability summary).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "armcal/calibration/identifiability.hpp"
#include "armcal/calibration/identification_problem.hpp"
#include "armcal/calibration/identification_result.hpp"
#include "armcal/calibration/map_observation.hpp"
#include "armcal/camera/camera_model.hpp"
#include "armcal/core/transform.hpp"
#include "armcal/kinematics/robot_model.hpp"

namespace armcal {

/// Solves the identification. Throws InputError on inconsistent input (joint vector sizes, empty
/// observations, too few samples — saying how many are needed) or invalid options. Does not throw
/// when the solver fails to converge: check `converged`.
IdentificationResult identifyKinematics(const IdentificationProblem& problem, const IdentificationOptions& options);

/// base_T_cam(q) = base_T_0 · 0_T_n(q) · ee_T_cam for a model.
Pose baseTCam(const RobotModel& model, const Eigen::VectorXd& q, const Pose& ee_T_cam);

/// Per-sample prediction error of a model against reference camera poses.
struct PoseErrors {
  std::vector<double> position_m;    ///< |Δ position| per sample, metres.
  std::vector<double> rotation_rad;  ///< Rotation angle per sample, radians.
  double mean_position_m() const;
  double max_position_m() const;
  double mean_rotation_rad() const;
  double max_rotation_rad() const;
};

/// Compares the camera pose predicted in the map frame, map_T_cam = base_T_map⁻¹·base_T_cam(q_i),
/// with reference map_T_cam_i (truth, or vision). The map frame is physical, so the comparison does
/// not depend on how the base frame is defined.
PoseErrors predictionErrors(const RobotModel& model, const Pose& ee_T_cam, const Pose& base_T_map,
                            const std::vector<Eigen::VectorXd>& q, const std::vector<Pose>& map_T_cam_ref);

/// RMS reprojection error (px) of samples under a model (e.g. held-out samples).
double reprojectionRms(const RobotModel& model, const CameraModel& camera, const Pose& ee_T_cam, const Pose& base_T_map,
                       const std::vector<IdentificationSample>& samples);

/// k-fold cross-validation over the problem's samples (folds = contiguous blocks of a seeded
/// shuffle): fit on k−1 folds, predict the left-out one.
struct CrossValidation {
  int folds = 0;                        ///< k.
  std::vector<double> fold_rms_px;      ///< Held-out RMS reprojection error of each fold, px.
  std::vector<double> fold_position_m;  ///< Mean camera position discrepancy vs vision per fold, m.
  double rms_px = 0;                    ///< Over all left-out corners, px.
  double mean_position_m = 0;           ///< Mean over all left-out samples, m.
  int failed_folds = 0;                 ///< Folds whose solve did not converge.
  /// The left-out RMS that the joint reading noise alone gives, px: left-out samples are predicted
  /// at their readings (the fit re-estimates the fitted samples' joints, the left-out ones cannot),
  /// so σ_q moves every projected corner by √(Σ_j σ_q² |∂q_px/∂q_j|²) (first order, each fold's
  /// model). 0 when the readings are taken as exact (joint_sigma = 0).
  double expected_rms_px = 0;
};
CrossValidation crossValidate(const IdentificationProblem& problem, const IdentificationOptions& options, int folds,
                              unsigned seed = 1);

}  // namespace armcal
