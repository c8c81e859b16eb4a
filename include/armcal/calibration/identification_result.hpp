// armcal/calibration/identification_result.hpp — what a kinematic identification returns.
//
// The calibrated model, ee_T_cam and base_T_map, every unknown with its start, estimate, σ and
// status (estimated / unidentifiable and absorbed into … / fixed; within its accuracy target or
// weak along a named combination), the covariance in the local parametrisation, the observability
// at the solution and the fit statistics. report/identification_report.hpp writes it.
//
//   const armcal::IdentificationResult r = armcal::identifyKinematics(problem, options);
//   for (const armcal::IdentifiedParameter& p : r.parameters)
//     if (p.estimated) std::printf("%s = %g ± %g %s\n", p.name.c_str(), p.estimate, p.sigma, p.unit.c_str());
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "armcal/calibration/identifiability.hpp"
#include "armcal/camera/camera_model.hpp"
#include "armcal/core/transform.hpp"
#include "armcal/kinematics/robot_model.hpp"

namespace armcal {

/// One unknown of the model.
struct IdentifiedParameter {
  std::string name;           ///< E.g. "q2.a", "ee_T_cam.rz", "base_T_map.z", "fx".
  std::string unit;           ///< "m", "rad" or "px".
  double start = 0;           ///< Value at the start (nominal DH, hand-eye pose; increments: 0).
  double estimate = 0;        ///< Value at the solution (= start when not estimated).
  double sigma = 0;           ///< Standard deviation, same unit (0 when not estimated).
  bool estimated = true;      ///< False when held fixed (unidentifiable or user-fixed).
  std::string reason;         ///< Why it was fixed: "unidentifiable", "fixed by user", "intrinsics not refined".
  std::string absorbed_into;  ///< For unidentifiable ones: "base_T_map.rz (-1), ..." (SI coefficients).
  double target = 0;          ///< Accuracy target, same unit (IdentificationOptions::target_*).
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
  double sigma_target = 0;    ///< σ along the unit direction, in target units (> 1/3).
  Eigen::VectorXd direction;  ///< Unit vector over covariance_names (target units).
  std::string description;    ///< Largest components, e.g. "+0.69·ee_T_cam.rz −0.66·base_T_map.rz".
};

/// Result of identifyKinematics.
struct IdentificationResult {
  bool converged = false;                       ///< Ceres reported CONVERGENCE with a usable solution.
  std::string message;                          ///< Ceres' termination message (why it stopped).
  int iterations = 0;                           ///< LM iterations used.
  RobotModel model;                             ///< Calibrated model (nominal with the estimated DH).
  Pose ee_T_cam = Pose::Identity();             ///< Estimated camera mount.
  Pose base_T_map = Pose::Identity();           ///< Estimated map placement.
  CameraModel camera;                           ///< Camera (refined intrinsics when asked).
  std::vector<IdentifiedParameter> parameters;  ///< Every unknown, in the order documented above.
  Observability observability;                  ///< At the solution, over the estimated parameters.
  std::size_t estimated_count = 0;              ///< L: number of estimated parameters.
  std::size_t residual_count = 0;               ///< m: number of scalar residuals (2 per corner).
  double rms_px = 0;                            ///< RMS corner reprojection error at the solution, px.
  double max_px = 0;                            ///< Largest corner reprojection error, px.
  std::size_t outlier_markers = 0;              ///< Markers whose RMS error exceeds 3 × loss scale.
  double initial_rms_px = 0;                    ///< RMS at the start, px.
  double pixel_sigma_used = 0;  ///< Pixel σ the final solve weighted with, px (see estimate_pixel_sigma).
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
  double seconds = 0;  ///< Wall time of the solve.
};

}  // namespace armcal
