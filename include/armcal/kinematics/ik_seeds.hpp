// armcal/kinematics/ik_seeds.hpp — the one choice of "closed form or numeric" for arms near the
// Reactor class.
//
// A calibrated arm is not exactly in the Reactor class (its identified twists are a little off
// 0/±90°, a4 a little off 0), so the closed form (reactor_ik.hpp) does not apply to it directly.
// Every consumer that needs all the IK configurations of such a model — the joint estimator, and
// solveIk with IkOptions::refine_idealised (the pipeline's ik stage, `armcal ik --refine-idealised`)
// — seeds a local refinement on the model itself with the closed-form solutions of its
// *Reactor-class idealisation* (twists snapped to multiples of 90°, a4 = 0), of both θ1 roots; when
// the model has no idealisation (another class), the caller falls back to numeric IK
// (numeric_ik.hpp). `armcal ik` on a model in the class uses the closed form directly.
//
//   const std::vector<armcal::IkSeed> seeds =
//       armcal::closedFormSeeds(calibrated, armcal::IkPoseTarget::fromPose(base_T_ee), q_reading);
//   if (seeds.empty()) { /* numeric IK */ }
//   for (const armcal::IkSeed& s : seeds) refine(s.q);   // s.branch: "shoulder front, elbow up" …
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "armcal/kinematics/reactor_ik.hpp"
#include "armcal/kinematics/robot_model.hpp"

namespace armcal {

/// The Reactor-class idealisation used for seeding (twists α1…α4 snapped to multiples of 90°,
/// a4 = 0), or an empty model with dof() == 0 when even that is not in the class.
RobotModel reactorIdealisation(const RobotModel& model);

/// `a` wrapped into (−π, π] [rad] (std::remainder: exact for any finite a).
double wrapToPi(double a);

/// Joint-space distance with revolute differences wrapped into (−π, π] [rad; m for prismatic].
double wrappedJointDistance(const RobotModel& model, const Eigen::VectorXd& a, const Eigen::VectorXd& b);

/// A starting configuration for a local IK refinement and the closed-form branch it came from.
struct IkSeed {
  Eigen::VectorXd q;           ///< Joint values [rad].
  std::string branch;          ///< branchName() of the closed-form solution ("shoulder front, elbow up", …).
  bool shoulder_front = true;  ///< The closed-form solution's IkSolution::shoulder_front.
  bool elbow_up = true;        ///< The closed-form solution's IkSolution::elbow_up.
};

/// The closed-form configurations of reactorIdealisation(model) for `target`: the closest root's
/// solutions first, then the other θ1 root's (on the idealised model a measured pose is slightly
/// unreachable, and the root the closed form calls closest need not be the one the arm is on).
/// `q_reference` as for solveReactorIk. Empty when the model has no idealisation.
std::vector<IkSeed> closedFormSeeds(const RobotModel& model, const IkPoseTarget& target,
                                    const Eigen::VectorXd& q_reference = Eigen::VectorXd());

}  // namespace armcal
