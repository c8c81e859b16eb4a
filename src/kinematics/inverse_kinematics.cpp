#include "armcal/kinematics/inverse_kinematics.hpp"

#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/kinematics/ik_seeds.hpp"
#include "armcal/kinematics/numeric_ik.hpp"

namespace armcal {

namespace {

NumericIkTarget numericTarget(const IkPoseTarget& target) {
  return target.base_v_x ? NumericIkTarget::pose(target.pose())
                         : NumericIkTarget::positionDirection(target.base_p_ee, target.base_v_approach);
}

IkResult closedFormIk(const RobotModel& arm, const IkPoseTarget& target, const Eigen::VectorXd& q_ref) {
  const ReactorIkResult r = solveReactorIk(arm, target, q_ref);
  IkResult out;
  out.method = IkMethod::kClosedForm;
  out.solutions = r.solutions;
  out.other_branch = r.other_branch;
  out.reached = r.reached;
  out.position_residual = r.position_residual;
  out.angle_residual = r.angle_residual;
  return out;
}

IkResult numericIk(const RobotModel& arm, const IkPoseTarget& target, const Eigen::VectorXd& q_ref,
                   const IkOptions& options) {
  NumericIkOptions opt;
  opt.seed = options.seed;
  opt.respect_limits = options.respect_limits;
  const NumericIkResult r = solveNumericIk(arm, numericTarget(target), q_ref, opt);
  IkSolution s;
  s.q = r.q;
  s.position_error = r.position_error;
  s.angle_error = r.angle_error;
  s.within_limits = jointsOutsideLimits(arm, r.q).empty();
  IkResult out;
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

// One seed refined on the arm: the balanced fit of position and angle; for a 5-D target (which a
// model outside the class need not reach exactly: its approach must lie in the arm's plane) then
// the position kept and the approach given way from there, as the closed form's closest reachable
// pose does.
NumericIkResult refineSeed(const RobotModel& arm, const IkPoseTarget& target, const Eigen::VectorXd& seed) {
  NumericIkOptions o;
  o.max_restarts = 0;
  o.respect_limits = false;
  const NumericIkTarget t = numericTarget(target);
  NumericIkResult n = solveNumericIk(arm, t, seed, o);
  if (!target.base_v_x) {
    NumericIkOptions keep_position = o;
    keep_position.angle_weight = 1e-4;
    const int first = n.iterations;
    n = solveNumericIk(arm, t, n.q, keep_position);
    n.iterations += first;
  }
  return n;
}

// The balanced fit's cost of a refinement's errors: |Δp|² + (w·Δangle)², w in metres per radian.
double balancedCost(double position_error, double angle_error) {
  const double w = NumericIkOptions().angle_weight;
  return position_error * position_error + (w * angle_error) * (w * angle_error);
}

// IkOptions::refine_idealised on an arm with an idealisation (`seeds` non-empty).
IkResult refinedIdealisationIk(const RobotModel& arm, const IkPoseTarget& target, const std::vector<IkSeed>& seeds) {
  IkResult out;
  out.method = IkMethod::kRefinedIdealisation;
  NumericIkResult best;  // of every refinement: the residuals when no branch reaches the target
  double best_cost = 0;
  for (const IkSeed& seed : seeds) {
    const NumericIkResult n = refineSeed(arm, target, seed.q);
    out.iterations += n.iterations;
    const double cost = balancedCost(n.position_error, n.angle_error);
    if (out.starts++ == 0 || cost < best_cost) best = n, best_cost = cost;
    if (!(n.position_error < kIkRefinedBranchMaxPositionError)) continue;  // the branch cannot reach the target
    bool dup = false;
    for (const IkSolution& f : out.solutions) dup = dup || wrappedJointDistance(arm, f.q, n.q) < 1e-6;
    if (dup) continue;
    IkSolution s;
    s.q = n.q;
    s.position_error = n.position_error;
    s.angle_error = n.angle_error;
    s.within_limits = jointsOutsideLimits(arm, n.q).empty();
    s.shoulder_front = seed.shoulder_front;
    s.elbow_up = seed.elbow_up;
    RobotData data(arm);
    forwardKinematics(arm, data, n.q);
    s.elbow_height = data.base_T_frame[2].translation().z();  // origin of frame 2, as in closed form
    out.solutions.push_back(std::move(s));
  }
  out.converged = !out.solutions.empty();
  const IkSolution* pick = nullptr;
  for (const IkSolution& s : out.solutions) {
    if (!pick || balancedCost(s.position_error, s.angle_error) < balancedCost(pick->position_error, pick->angle_error))
      pick = &s;
  }
  out.reached = forwardKinematics(arm, pick ? pick->q : best.q);
  out.position_residual = pick ? pick->position_error : best.position_error;
  out.angle_residual = pick ? pick->angle_error : best.angle_error;
  return out;
}

}  // namespace

IkResult solveIk(const RobotModel& arm, const IkPoseTarget& target, const Eigen::VectorXd& q_reference,
                 const IkOptions& options) {
  const Eigen::VectorXd q_ref = q_reference.size() ? q_reference : Eigen::VectorXd::Zero(arm.dof());
  checkJointVector(arm, q_ref, "IK reference configuration");
  const std::string inapplicable = reactorIkInapplicableReason(arm);
  IkResult out;
  if (!options.force_numeric && inapplicable.empty()) {
    out = closedFormIk(arm, target, q_ref);
  } else if (!options.force_numeric && options.refine_idealised) {
    const std::vector<IkSeed> seeds = closedFormSeeds(arm, target, q_ref);
    out = seeds.empty() ? numericIk(arm, target, q_ref, options) : refinedIdealisationIk(arm, target, seeds);
  } else {
    out = numericIk(arm, target, q_ref, options);
  }
  out.closed_form_inapplicable = inapplicable;
  return out;
}

}  // namespace armcal
