#include "armcal/kinematics/inverse_kinematics.hpp"

#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/kinematics/numeric_ik.hpp"

namespace armcal {

IkResult solveIk(const RobotModel& arm, const IkPoseTarget& target, const Eigen::VectorXd& q_reference,
                 const IkOptions& options) {
  const Eigen::VectorXd q_ref = q_reference.size() ? q_reference : Eigen::VectorXd::Zero(arm.dof());
  checkJointVector(arm, q_ref, "IK reference configuration");
  IkResult out;
  out.closed_form_inapplicable = reactorIkInapplicableReason(arm);
  if (!options.force_numeric && out.closed_form_inapplicable.empty()) {
    const ReactorIkResult r = solveReactorIk(arm, target, q_ref);
    out.method = IkMethod::kClosedForm;
    out.solutions = r.solutions;
    out.other_branch = r.other_branch;
    out.reached = r.reached;
    out.position_residual = r.position_residual;
    out.angle_residual = r.angle_residual;
    return out;
  }
  const NumericIkTarget t = target.base_v_x
                                ? NumericIkTarget::pose(target.pose())
                                : NumericIkTarget::positionDirection(target.base_p_ee, target.base_v_approach);
  NumericIkOptions opt;
  opt.seed = options.seed;
  opt.respect_limits = options.respect_limits;
  const NumericIkResult r = solveNumericIk(arm, t, q_ref, opt);
  IkSolution s;
  s.q = r.q;
  s.position_error = r.position_error;
  s.angle_error = r.angle_error;
  s.within_limits = jointsOutsideLimits(arm, r.q).empty();
  out.method = IkMethod::kNumeric;
  out.solutions.push_back(s);
  out.reached = forwardKinematics(arm, r.q);
  out.position_residual = r.position_error;
  out.angle_residual = r.angle_error;
  out.converged = r.converged;
  out.iterations = r.iterations;
  out.starts = r.starts;
  return out;
}

}  // namespace armcal
