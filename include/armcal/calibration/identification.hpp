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
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "armcal/calibration/map_observation.hpp"
#include "armcal/camera/camera_model.hpp"
#include "armcal/core/transform.hpp"
#include "armcal/kinematics/robot_model.hpp"

namespace armcal {

/// One sample for the solver: joint readings and the corners seen at them.
struct IdentificationSample {
  std::string name;            ///< Sample name (for messages and tables).
  Eigen::VectorXd q;           ///< Joint readings, radians.
  MapObservation observation;  ///< Detected map corners.
};

/// The data and the starting point.
struct IdentificationProblem {
  RobotModel nominal;                      ///< Nominal model (its DH is the starting point).
  CameraModel camera;                      ///< Calibrated camera.
  std::vector<IdentificationSample> samples;  ///< Samples to fit.
  Pose ee_T_cam = Pose::Identity();        ///< Starting ee_T_cam (e.g. from solveHandEye).
  Pose base_T_map = Pose::Identity();      ///< Starting base_T_map.
};

/// Robust loss on each marker's 8 corner residuals.
enum class RobustLoss { kNone, kHuber, kCauchy };
/// Parses "none", "huber", "cauchy"; InputError naming `what` otherwise.
RobustLoss parseRobustLoss(const std::string& name, const std::string& what);

/// Solver settings.
struct IdentificationOptions {
  RobustLoss loss = RobustLoss::kHuber;  ///< Robust loss. Default Huber.
  double loss_scale_px = 1.0;            ///< Scale of the robust loss, px. Default 1 px.
  bool refine_intrinsics = false;        ///< Also estimate fx, fy, cx, cy. Default false.
  double pixel_sigma = 0.2;              ///< Corner detection noise σ, px (weights pixels). Default 0.2 px.
  double joint_sigma = 0;                ///< Joint reading noise σ, rad; > 0 estimates the true joint
                                         ///< angles too (errors in variables). Default 0 (exact readings).
  /// With joint_sigma > 0: estimate the pixel σ from the residuals (σ̂² = Σr²/(m − L − N·n)) and
  /// solve once more with it when it differs from `pixel_sigma` by more than 25 % — the readings'
  /// σ is known, the corners' is not, and a wrong guess mis-weights one against the other.
  /// Default true.
  bool estimate_pixel_sigma = true;
  double rank_tolerance = 1e-6;          ///< Relative residual below which a column is dependent. Default 1e-6.
  std::vector<std::string> fixed;        ///< More parameter names to hold at their start values.
  /// Accuracy targets of the statistical identifiability test: an estimated parameter is
  /// *identified to the target* when 3σ ≤ its target; directions of the target-normalised
  /// covariance with 3σ > 1 are reported as weakly identifiable combinations.
  double target_length_m = 0.2e-3;               ///< Lengths. Default 0.2 mm.
  double target_angle_rad = 0.05 * M_PI / 180;   ///< Angles. Default 0.05°.
  double target_px = 1.0;                        ///< Intrinsics. Default 1 px.
  int max_iterations = 100;              ///< Levenberg–Marquardt iterations. Default 100.
  int threads = 1;                       ///< Ceres threads. Default 1.
  /// False with the reason in *error for out-of-range values.
  bool IsValid(std::string* error) const;
};

/// One unknown of the model.
struct IdentifiedParameter {
  std::string name;            ///< E.g. "q2.a", "ee_T_cam.rz", "base_T_map.z", "fx".
  std::string unit;            ///< "m", "rad" or "px".
  double start = 0;            ///< Value at the start (nominal DH, hand-eye pose; increments: 0).
  double estimate = 0;         ///< Value at the solution (= start when not estimated).
  double sigma = 0;            ///< Standard deviation, same unit (0 when not estimated).
  bool estimated = true;       ///< False when held fixed (unidentifiable or user-fixed).
  std::string reason;          ///< Why it was fixed: "unidentifiable", "fixed by user", "intrinsics not refined".
  std::string absorbed_into;   ///< For unidentifiable ones: "base_T_map.rz (-1), ..." (SI coefficients).
  double target = 0;           ///< Accuracy target, same unit (IdentificationOptions::target_*).
  /// Estimated and 3σ ≤ target: identified to the target. False for weakly identifiable ones.
  bool within_target = false;
  /// For weakly identifiable ones: index into IdentificationResult::weak_directions of the weak
  /// combination carrying most of its variance (-1 otherwise).
  int weak_direction = -1;
};

/// A weakly identifiable combination: an eigenvector of the target-normalised covariance
/// D⁻¹ Σ D⁻¹ (D = diag(targets)) whose 3σ exceeds 1, i.e. a direction the data do not fix to the
/// accuracy target although it is structurally identifiable.
struct WeakDirection {
  double sigma_target = 0;     ///< σ along the unit direction, in target units (> 1/3).
  Eigen::VectorXd direction;   ///< Unit vector over covariance_names (target units).
  std::string description;     ///< Largest components, e.g. "+0.69·ee_T_cam.rz −0.66·base_T_map.rz".
};

/// Summary of the scaled Jacobian at the solution.
struct Observability {
  /// √eigenvalues of the scaled marginal information (1 mm, 1 mrad, 1 px; residuals in σ units),
  /// i.e. the singular values of the scaled Jacobian when readings are exact; descending.
  Eigen::VectorXd singular_values;
  double condition_number = 0;      ///< σ_max / σ_min.
  double o1 = 0;                    ///< (σ1⋯σL)^(1/L) / √N.
  std::string weakest_direction;    ///< Largest components of the last right singular vector.
};

/// Result of identifyKinematics.
struct IdentificationResult {
  bool converged = false;          ///< Ceres reported CONVERGENCE with a usable solution.
  std::string message;             ///< Ceres' termination message (why it stopped).
  int iterations = 0;              ///< LM iterations used.
  RobotModel model;                ///< Calibrated model (nominal with the estimated DH).
  Pose ee_T_cam = Pose::Identity();    ///< Estimated camera mount.
  Pose base_T_map = Pose::Identity();  ///< Estimated map placement.
  CameraModel camera;              ///< Camera (refined intrinsics when asked).
  std::vector<IdentifiedParameter> parameters;  ///< Every unknown, in the order documented above.
  Observability observability;     ///< At the solution, over the estimated parameters.
  std::size_t estimated_count = 0; ///< L: number of estimated parameters.
  std::size_t residual_count = 0;  ///< m: number of scalar residuals (2 per corner).
  double rms_px = 0;               ///< RMS corner reprojection error at the solution, px.
  double max_px = 0;               ///< Largest corner reprojection error, px.
  std::size_t outlier_markers = 0; ///< Markers whose RMS error exceeds 3 × loss scale.
  double initial_rms_px = 0;       ///< RMS at the start, px.
  double pixel_sigma_used = 0;     ///< Pixel σ the final solve weighted with, px (see estimate_pixel_sigma).
  /// Names of the estimated parameters, in the order of `covariance` (a subset of `parameters`).
  std::vector<std::string> covariance_names;
  /// L×L covariance of the estimated parameters, SI units (m, rad, px), in the *local*
  /// parametrisation about the estimate: DH values; pose translations (m, in the parent frame:
  /// ee for ee_T_cam, base for base_T_map); pose rotations as a rotation vector δω applied on the
  /// left, R = Exp(δω)·R_estimate (rad, about the parent frame's axes); intrinsics (px).
  /// The diagonal's rotation entries equal the σ² of the increments rx, ry, rz to first order.
  Eigen::MatrixXd covariance;
  /// Weakly identifiable combinations, weakest first (empty when every estimated parameter and
  /// combination is fixed to its target at 3σ).
  std::vector<WeakDirection> weak_directions;
  double seconds = 0;              ///< Wall time of the solve.
};

/// Smallest number of samples for `unknowns` parameters: each image fixes at most the 6 degrees of
/// freedom of a camera pose, and armcal asks for twice the unknowns: ⌈2·unknowns / 6⌉.
std::size_t minimumSamples(std::size_t unknowns);

/// Solves the identification. Throws InputError on inconsistent input (joint vector sizes, empty
/// observations, too few samples — saying how many are needed) or invalid options. Does not throw
/// when the solver fails to converge: check `converged`.
IdentificationResult identifyKinematics(const IdentificationProblem& problem,
                                        const IdentificationOptions& options);

/// base_T_cam(q) = base_T_0 · 0_T_n(q) · ee_T_cam for a model.
Pose baseTCam(const RobotModel& model, const Eigen::VectorXd& q, const Pose& ee_T_cam);

/// Per-sample prediction error of a model against reference camera poses.
struct PoseErrors {
  std::vector<double> position_m;   ///< |Δ position| per sample, metres.
  std::vector<double> rotation_rad; ///< Rotation angle per sample, radians.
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
double reprojectionRms(const RobotModel& model, const CameraModel& camera, const Pose& ee_T_cam,
                       const Pose& base_T_map, const std::vector<IdentificationSample>& samples);

/// k-fold cross-validation over the problem's samples (folds = contiguous blocks of a seeded
/// shuffle): fit on k−1 folds, predict the left-out one.
struct CrossValidation {
  int folds = 0;                        ///< k.
  std::vector<double> fold_rms_px;      ///< Held-out RMS reprojection error of each fold, px.
  std::vector<double> fold_position_m;  ///< Mean camera position discrepancy vs vision per fold, m.
  double rms_px = 0;                    ///< Over all left-out corners, px.
  double mean_position_m = 0;           ///< Mean over all left-out samples, m.
  int failed_folds = 0;                 ///< Folds whose solve did not converge.
};
CrossValidation crossValidate(const IdentificationProblem& problem, const IdentificationOptions& options,
                              int folds, unsigned seed = 1);

/// Scaled Jacobian (rows: 2 per corner; columns: all unknowns in the documented order; scale
/// 1 mm, 1 mrad, 1 px) of the residuals at the given model — used by pose planning.
/// `parameter_names` (optional) receives the column names.
/// `J_joints` (optional) receives the residuals' Jacobian with respect to the joint angles (rows
/// as the result, n columns, per radian).
Eigen::MatrixXd scaledJacobian(const RobotModel& model, const CameraModel& camera, const Pose& ee_T_cam,
                               const Pose& base_T_map, const std::vector<IdentificationSample>& samples,
                               bool with_intrinsics, std::vector<std::string>* parameter_names = nullptr,
                               Eigen::MatrixXd* J_joints = nullptr);

/// The information one sample carries about the model parameters once its joint errors are
/// eliminated: Jmᵀ Jm − Jmᵀ Jq (Jqᵀ Jq + I/σ_q²)⁻¹ Jqᵀ Jm, residuals in units of σ_px
/// (joint_sigma 0: Jmᵀ Jm). Jm, Jq in pixels as returned by scaledJacobian.
Eigen::MatrixXd sampleInformation(const Eigen::MatrixXd& Jm, const Eigen::MatrixXd& Jq, double pixel_sigma,
                                  double joint_sigma);

/// O1 (√N-normalised geometric mean of √eigenvalues), condition number and weakest direction of an
/// information matrix over `names`, N samples.
Observability observabilityFromInformation(const Eigen::MatrixXd& information,
                                           const std::vector<std::string>& names, std::size_t samples);

/// Result of the prioritised Gram–Schmidt identifiability test on a scaled Jacobian.
struct IdentifiabilityAnalysis {
  std::vector<bool> identifiable;          ///< Per column.
  std::vector<std::string> absorbed_into;  ///< For dependent columns: the kept ones that absorb them.
};
/// Columns are visited in `order` (default: natural order); `excluded` columns are skipped (not
/// estimated, not reported as unidentifiable).
IdentifiabilityAnalysis analyseIdentifiability(const Eigen::MatrixXd& J_scaled,
                                               const std::vector<std::string>& names, double rank_tolerance,
                                               const std::vector<bool>& excluded = {},
                                               const std::vector<std::size_t>& order = {});

/// The documented priority order of the unknowns for a model with n joints (base_T_map, ee_T_cam,
/// intrinsics, then the DH rows joint by joint), as column indices of scaledJacobian().
std::vector<std::size_t> identificationPriority(std::size_t n_joints);

/// O1, condition number and weakest direction of a scaled Jacobian (all its columns), N samples.
Observability observability(const Eigen::MatrixXd& J_scaled, const std::vector<std::string>& names,
                            std::size_t samples);

}  // namespace armcal
