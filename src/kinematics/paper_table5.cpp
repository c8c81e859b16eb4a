#include "armcal/kinematics/paper_table5.hpp"

#include <algorithm>
#include <cmath>

#include "armcal/core/error.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/kinematics/reactor_ik.hpp"

namespace armcal {

Pose paperTable5TargetPose(const RobotModel& model) {
  if (model.dof() != 5) {
    throw InputError("the paper's Table 5 target needs a 5-joint arm, got " + std::to_string(model.dof()) + " joints");
  }
  Pose target = forwardKinematics(model, paperTable5PrintedColumn(2));
  target.translation() = paperTable5Target();
  return target;
}

namespace {

PaperTable5Column column(const RobotModel& model, const Pose& target, const Eigen::VectorXd& q) {
  const Pose reached = forwardKinematics(model, q);
  const double cos_approach = std::clamp(reached.linear().col(2).dot(target.linear().col(2)), -1.0, 1.0);
  PaperTable5Column c;
  c.q = q;
  c.reached = reached.translation();
  c.position_error_m = (reached.translation() - target.translation()).norm();
  c.approach_error_rad = std::acos(cos_approach);
  return c;
}

}  // namespace

PaperTable5Check checkPaperTable5(const RobotModel& model, const Pose& target) {
  PaperTable5Check t;
  t.target_m = target.translation();
  for (int k = 0; k < 4; ++k) t.printed.push_back(column(model, target, paperTable5PrintedColumn(k)));
  const ReactorIkResult r = solveReactorIk(model, IkPoseTarget::fromPose(target));
  for (const auto* list : {&r.other_branch, &r.solutions}) {
    for (const IkSolution& s : *list) {
      PaperTable5Column c = column(model, target, s.q);
      c.branch = branchName(s);
      t.closed_form.push_back(std::move(c));
    }
  }
  return t;
}

}  // namespace armcal
