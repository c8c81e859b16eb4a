// A simulation's truth in the identification's parametrisation (identification_truth.hpp).
#include "armcal/calibration/identification_truth.hpp"

#include <functional>

#include "armcal/calibration/board_observation.hpp"
#include "armcal/calibration/map_observation.hpp"
#include "armcal/core/transform.hpp"

namespace armcal {

namespace {

/// The target's exact corners seen from cam_T_target.
using ExactCorners = std::function<MapObservation(const Pose& cam_T_target)>;

IdentificationTruth truthOf(const IdentificationProblem& problem, const IdentificationOptions& options,
                            const IdentificationResult& result, const Dataset& dataset, const SimulationTruth& truth,
                            const RobotModel& true_robot, const ExactCorners& exact_corners,
                            const std::vector<std::size_t>& used) {
  IdentificationTruth t;
  t.raw = true_robot.dhParameters();
  for (const auto& [T, start] : {std::pair<const Pose&, const Pose&>(truth.ee_T_cam, problem.ee_T_cam),
                                 std::pair<const Pose&, const Pose&>(truth.base_T_map, problem.base_T_map)}) {
    const Eigen::Vector3d increment = rollPitchYaw(T.linear() * start.linear().transpose());
    for (int k = 0; k < 3; ++k) t.raw.push_back(T.translation()(k));
    for (int k = 0; k < 3; ++k) t.raw.push_back(increment(k));
  }
  for (std::size_t k = t.raw.size(); k < result.parameters.size(); ++k) t.raw.push_back(result.parameters[k].start);
  t.raw.resize(result.parameters.size());

  // The same solver on exact corners at the true joint angles, with the same parameters held.
  IdentificationProblem exact = problem;
  exact.samples.clear();
  for (std::size_t i : used) {
    if (i >= dataset.samples.size()) continue;
    const DatasetSample& d = dataset.samples[i];
    if (!d.q_true || !d.base_T_cam_true) continue;
    IdentificationSample e;
    e.name = d.name;
    e.q = Eigen::Map<const Eigen::VectorXd>(d.q_true->data(), static_cast<Eigen::Index>(d.q_true->size()));
    e.observation = exact_corners(d.base_T_cam_true->inverse() * truth.base_T_map);
    if (e.observation.markers() > 0) exact.samples.push_back(e);
  }
  if (exact.samples.size() < minimumSamples(result.parameters.size())) return t;
  IdentificationOptions exact_options = options;
  exact_options.joint_sigma = 0;
  exact_options.loss = RobustLoss::kNone;
  const IdentificationResult er = identifyKinematics(exact, exact_options);
  if (!er.converged || er.parameters.size() != result.parameters.size()) return t;
  for (const auto& p : er.parameters) t.identifiable.push_back(p.estimate);
  return t;
}

}  // namespace

IdentificationTruth identificationTruth(const IdentificationProblem& problem, const IdentificationOptions& options,
                                        const IdentificationResult& result, const Dataset& dataset,
                                        const SimulationTruth& truth, const RobotModel& true_robot,
                                        const MarkerMap& map, const std::vector<std::size_t>& used) {
  return truthOf(
      problem, options, result, dataset, truth, true_robot,
      [&](const Pose& cam_T_map) { return projectMap(map, problem.camera, cam_T_map); }, used);
}

IdentificationTruth identificationTruth(const IdentificationProblem& problem, const IdentificationOptions& options,
                                        const IdentificationResult& result, const Dataset& dataset,
                                        const SimulationTruth& truth, const RobotModel& true_robot,
                                        const CalibrationPattern& board, const std::vector<std::size_t>& used) {
  return truthOf(
      problem, options, result, dataset, truth, true_robot,
      [&](const Pose& cam_T_board) { return projectBoard(board, problem.camera, cam_T_board); }, used);
}

}  // namespace armcal
