// armcal/calibration/pose_selection.hpp — choose the joint configurations to capture.
//
// Which configurations a calibration uses matters as much as how many. Borm & Menq's observability
// index O1 = (σ1 σ2 ⋯ σL)^(1/L) / √N of the scaled identification Jacobian (L identifiable
// parameters, N samples) grows when the samples excite every parameter combination; its product
// form is det(JᵀJ)^(1/(2L)) / √N, and JᵀJ is the sum of the samples' information matrices, which
// makes a greedy choice cheap. `selectPoses` takes candidate configurations (e.g. random ones within
// the joint limits that see the map, simulation.hpp), predicts each one's map corners with the
// nominal model, and picks N of them: greedy (add the candidate that raises det(JᵀJ) most), then
// exchange passes (swap a chosen and an unchosen one while det grows). The identifiable parameter set
// is the one identifyKinematics would estimate (same prioritised Gram–Schmidt on the candidates).
//
//   armcal::PoseSelection sel = armcal::selectPoses(model, camera, map, ee_T_cam, base_T_map, candidates, {40});
//   for (std::size_t i : sel.chosen) capture(candidates[i]);
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "armcal/camera/camera_model.hpp"
#include "armcal/core/progress.hpp"
#include "armcal/core/transform.hpp"
#include "armcal/kinematics/robot_model.hpp"
#include "armcal/markers/marker_map.hpp"

namespace armcal {

/// Settings of selectPoses.
struct PoseSelectionOptions {
  std::size_t count = 40;        ///< N configurations to choose. Default 40.
  int exchange_passes = 4;       ///< Maximum exchange passes after the greedy phase. Default 4.
  double rank_tolerance = 1e-6;  ///< As IdentificationOptions::rank_tolerance.
  unsigned random_trials = 20;   ///< Random N-subsets drawn to compare against. Default 20.
  unsigned seed = 1;             ///< Seed of the random comparison. Default 1.
  double pixel_sigma = 0.2;      ///< Corner noise σ, px (as IdentificationOptions). Default 0.2 px.
  double joint_sigma = 0;        ///< Joint reading noise σ, rad (as IdentificationOptions). Default 0.
  /// Called after every step (may be empty): each candidate's Jacobian, each greedy choice and
  /// each exchange of a pass, out of candidates + count·(1 + exchange_passes) steps; the last call
  /// is (total, total) also when the exchange passes stop early. `what` names the step.
  ProgressCallback progress;
};

/// Chosen configurations and their quality.
struct PoseSelection {
  std::vector<std::size_t> chosen;      ///< Indices into the candidates, in the order chosen.
  double o1 = 0;                        ///< O1 of the chosen set.
  double condition_number = 0;          ///< Of the chosen set's scaled Jacobian.
  double random_o1_mean = 0;            ///< Mean O1 of random N-subsets of the candidates.
  std::vector<std::string> parameters;  ///< The identifiable parameters O1 is computed over.
  int exchanges = 0;                    ///< Swaps made by the exchange passes.
};

/// Picks options.count of `candidates` (joint vectors, radians) maximising O1. Throws InputError
/// when there are fewer candidates than requested or a candidate does not see the map.
PoseSelection selectPoses(const RobotModel& model, const CameraModel& camera, const MarkerMap& map,
                          const Pose& ee_T_cam, const Pose& base_T_map, const std::vector<Eigen::VectorXd>& candidates,
                          const PoseSelectionOptions& options);

}  // namespace armcal
