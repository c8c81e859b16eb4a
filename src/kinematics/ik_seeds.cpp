#include "armcal/kinematics/ik_seeds.hpp"

#include <cmath>
#include <utility>

#include "armcal/core/units.hpp"

namespace armcal {

using armcal::units::kPi;

double wrapToPi(double a) {
  a = std::remainder(a, 2 * kPi);
  return a <= -kPi ? a + 2 * kPi : a;
}

RobotModel reactorIdealisation(const RobotModel& model) {
  if (model.dof() != 5 || model.convention != DhConvention::kStandard) return RobotModel{};
  RobotModel ideal = model;
  for (int i = 0; i < 4; ++i) {
    double& alpha = ideal.joints[i].alpha;
    alpha = std::round(alpha / (kPi / 2)) * (kPi / 2);
  }
  ideal.joints[3].a = 0.0;
  if (!reactorIkInapplicableReason(ideal).empty()) return RobotModel{};
  return ideal;
}

double wrappedJointDistance(const RobotModel& model, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double s = 0;
  for (int i = 0; i < model.dof(); ++i) {
    double d = a[i] - b[i];
    if (model.joints[i].type == JointType::kRevolute) d = wrapToPi(d);
    s += d * d;
  }
  return std::sqrt(s);
}

std::vector<IkSeed> closedFormSeeds(const RobotModel& model, const IkPoseTarget& target,
                                    const Eigen::VectorXd& q_reference) {
  std::vector<IkSeed> seeds;
  const RobotModel ideal = reactorIdealisation(model);
  if (ideal.dof() == 0) return seeds;
  const ReactorIkResult r = solveReactorIk(ideal, target, q_reference);
  for (const auto* list : {&r.solutions, &r.other_branch}) {
    for (const IkSolution& s : *list) seeds.push_back({s.q, branchName(s), s.shoulder_front, s.elbow_up});
  }
  return seeds;
}

}  // namespace armcal
