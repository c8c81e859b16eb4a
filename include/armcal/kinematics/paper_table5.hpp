// armcal/kinematics/paper_table5.hpp — the paper's Table 5 as printed, kept as data.
//
// Katta et al. list four inverse-kinematics solutions of the PhantomX Reactor for one end-effector
// position. Only column 3 satisfies the paper's own forward kinematics (eqs. 15–18); columns 1–2
// reach the mirrored point (0.0334, 0.0966, 0.1834) m and column 4 neither (docs/kinematics.md).
// The printed values are kept here, once, so that the errata check (tests, the run report) and
// the corrected table are computed from the same numbers:
//
//   for (int k = 0; k < 4; ++k) {
//     const Eigen::VectorXd q = paperTable5PrintedColumn(k);      // radians
//     double err = (forwardKinematics(phantomxReactor(), q).translation() - paperTable5Target()).norm();
//   }
//   const armcal::PaperTable5Check t5 =
//       armcal::checkPaperTable5(nominal, armcal::paperTable5TargetPose(nominal));   // the run's ik stage
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "armcal/core/transform.hpp"
#include "armcal/kinematics/robot_model.hpp"

namespace armcal {

/// The position Table 5 solves for, base frame [m]: (0.0334, −0.1908, 0.1834).
inline Eigen::Vector3d paperTable5Target() { return {0.0334, -0.1908, 0.1834}; }

/// Column `k` (0-based, 0…3) of Table 5 as printed: θ1…θ5 [rad] (printed in degrees to 0.01°).
inline Eigen::VectorXd paperTable5PrintedColumn(int k) {
  static const double kPrintedDeg[4][5] = {{90.00, 0.59, 90.00, -180.59, 0.00},
                                           {90.00, 90.00, -90.00, -90.00, 0.00},
                                           {-70.14, 0.59, 90.00, -0.59, -180.00},
                                           {-70.14, -180.59, -90.00, 90.00, -180.00}};
  Eigen::VectorXd q(5);
  for (int j = 0; j < 5; ++j) q[j] = kPrintedDeg[k][j] * 3.14159265358979323846 / 180.0;
  return q;
}

/// The full target pose of the paper's Table 5 on `model` (5 joints): the orientation of its printed
/// solution 3 (θ = −70.14°, 0.59°, 90°, −0.59°, −180°) under forwardKinematics(model, ·), at the
/// printed position paperTable5Target(). Throws InputError when the model does not have 5 joints.
Pose paperTable5TargetPose(const RobotModel& model);

/// One column of Table 5 evaluated by forward kinematics against the target.
struct PaperTable5Column {
  Eigen::VectorXd q;                                  ///< θ1…θ5 [rad].
  Eigen::Vector3d reached = Eigen::Vector3d::Zero();  ///< FK position, base frame [m].
  double position_error_m = 0.0;                      ///< |reached − target position| [m].
  double approach_error_rad = 0.0;                    ///< Angle of the reached approach (ee z) to the target's [rad].
  std::string branch;                                 ///< Closed-form columns: branchName(); printed: "".
};

/// The paper's Table 5 checked on a model (the run's ik stage uses the nominal model, Table 4).
struct PaperTable5Check {
  Eigen::Vector3d target_m = Eigen::Vector3d::Zero();  ///< The target position [m].
  std::vector<PaperTable5Column> printed;              ///< The four printed columns, in order.
  /// Every closed-form solution for the full target pose, in the paper's order: the other θ1 root's
  /// configurations (which reach the position with the approach they can take), then the root's that
  /// reach the pose.
  std::vector<PaperTable5Column> closed_form;
};

/// Table 5 on a Reactor-class `model` for `target` (base_T_ee): each printed column by forward
/// kinematics, and solveReactorIk's solutions. Throws InputError when the model is not in the class.
PaperTable5Check checkPaperTable5(const RobotModel& model, const Pose& target);

}  // namespace armcal
