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
#pragma once

#include <Eigen/Core>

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

}  // namespace armcal
