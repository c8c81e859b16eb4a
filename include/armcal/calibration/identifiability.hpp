// armcal/calibration/identifiability.hpp — which parameters the data can tell apart, and how well.
//
// The tools behind the identification's identifiability policy and the pose planner
// (docs/identification.md): the scaled Jacobian of the corner residuals (1 mm, 1 mrad, 1 px), the
// per-sample information with the joint errors eliminated, the prioritised Gram–Schmidt test that
// finds the unidentifiable parameters and what absorbs them, and the observability summary
// (condition number, O1 = (σ1⋯σL)^(1/L)/√N, weakest direction).
//
//   std::vector<std::string> names;
//   const Eigen::MatrixXd J = armcal::scaledJacobian(model, camera, ee_T_cam, base_T_map, samples, false, &names);
//   const armcal::IdentifiabilityAnalysis a = armcal::analyseIdentifiability(J, names, 1e-6, {},
//                                                                            armcal::identificationPriority(5));
//   const armcal::Observability o = armcal::observability(J, names, samples.size());
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "armcal/calibration/identification_problem.hpp"

namespace armcal {

/// Summary of the scaled Jacobian at the solution.
struct Observability {
  /// √eigenvalues of the scaled marginal information (1 mm, 1 mrad, 1 px; residuals in σ units),
  /// i.e. the singular values of the scaled Jacobian when readings are exact; descending.
  Eigen::VectorXd singular_values;
  double condition_number = 0;    ///< σ_max / σ_min.
  double o1 = 0;                  ///< (σ1⋯σL)^(1/L) / √N.
  std::string weakest_direction;  ///< Largest components of the last right singular vector.
};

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
Observability observabilityFromInformation(const Eigen::MatrixXd& information, const std::vector<std::string>& names,
                                           std::size_t samples);

/// Result of the prioritised Gram–Schmidt identifiability test on a scaled Jacobian.
struct IdentifiabilityAnalysis {
  std::vector<bool> identifiable;          ///< Per column.
  std::vector<std::string> absorbed_into;  ///< For dependent columns: the kept ones that absorb them.
};
/// Columns are visited in `order` (default: natural order); `excluded` columns are skipped (not
/// estimated, not reported as unidentifiable).
IdentifiabilityAnalysis analyseIdentifiability(const Eigen::MatrixXd& J_scaled, const std::vector<std::string>& names,
                                               double rank_tolerance, const std::vector<bool>& excluded = {},
                                               const std::vector<std::size_t>& order = {});

/// The documented priority order of the unknowns for a model with n joints (base_T_map, ee_T_cam,
/// intrinsics, then the DH rows joint by joint), as column indices of scaledJacobian().
std::vector<std::size_t> identificationPriority(std::size_t n_joints);

/// O1, condition number and weakest direction of a scaled Jacobian (all its columns), N samples.
Observability observability(const Eigen::MatrixXd& J_scaled, const std::vector<std::string>& names,
                            std::size_t samples);

}  // namespace armcal
