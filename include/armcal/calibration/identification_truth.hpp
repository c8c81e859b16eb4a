// armcal/calibration/identification_truth.hpp — a simulation's truth, in the identification's terms.
//
// A simulated dataset knows the true arm, `ee_T_cam` and `base_T_map`, but comparing them with an
// identification's estimates needs care: parameters the identifiability analysis held at their
// nominal values are absorbed into others (q1.b into base_T_map.z, q5.b into ee_T_cam.z, …), so
// the raw truth of an *estimated* parameter is not what a perfect identification returns. This
// header gives both:
//   - `raw`: each parameter's true value (DH from the true robot; pose translations in metres;
//     pose rotations as increments Rz(rz)·Ry(ry)·Rx(rx) from the start rotation, as identified;
//     intrinsics at their start);
//   - `identifiable`: the values a perfect identification returns with the same unknowns held
//     fixed — the same solver run on exact corners projected at the true joint angles.
//
//   IdentificationTruth t = identificationTruth(problem, options, result, dataset, truth, true_robot, map, used);
//   (or `board` instead of `map` for a study of a chessboard / ChArUco board, calibration/pattern_spec.hpp)
//   double err = result.parameters[k].estimate - t.identifiable[k];
#pragma once

#include <cstddef>
#include <vector>

#include "armcal/calibration/dataset.hpp"
#include "armcal/calibration/identification.hpp"
#include "armcal/camera/calibration_pattern.hpp"
#include "armcal/markers/marker_map.hpp"

namespace armcal {

/// A simulation's truth for every parameter of an IdentificationResult (same order).
struct IdentificationTruth {
  std::vector<double> raw;           ///< True value of each parameter (units of the parameter).
  std::vector<double> identifiable;  ///< What a perfect identification returns; empty if not computable.
};

/// The truth of `result`'s parameters. `problem` and `options` are those `result` came from;
/// `used` indexes the dataset samples that were fitted (only those with `q_true` and
/// `base_T_cam_true` count). `identifiable` is empty when too few such samples see the map or the
/// exact solve does not converge.
IdentificationTruth identificationTruth(const IdentificationProblem& problem, const IdentificationOptions& options,
                                        const IdentificationResult& result, const Dataset& dataset,
                                        const SimulationTruth& truth, const RobotModel& true_robot,
                                        const MarkerMap& map, const std::vector<std::size_t>& used);

/// The same for a study whose target is a board (the exact corners: projectBoard).
IdentificationTruth identificationTruth(const IdentificationProblem& problem, const IdentificationOptions& options,
                                        const IdentificationResult& result, const Dataset& dataset,
                                        const SimulationTruth& truth, const RobotModel& true_robot,
                                        const CalibrationPattern& board, const std::vector<std::size_t>& used);

}  // namespace armcal
