// armcal/kinematics/inverse_kinematics.hpp — inverse kinematics of any arm: the one choice of
// "closed form or numeric".
//
// A Reactor-class arm (reactor_ik.hpp states the class) is solved in closed form: every
// configuration, both θ1 roots, and the closest reachable pose when the target is not exactly
// reachable. Any other arm — or any arm when the caller asks for it — goes to numeric IK
// (numeric_ik.hpp: Levenberg–Marquardt with seeded restarts), which returns one configuration.
// `armcal ik` and the Python binding `RobotModel.ik` both call solveIk, so they choose alike.
// (The joint estimator and the pipeline's IK stage work on calibrated models, which are only near
// the class: they seed refinements from the closed form of an idealisation, ik_seeds.hpp.)
//
//   const armcal::IkResult r = armcal::solveIk(arm, armcal::IkPoseTarget::fromPose(base_T_ee), q_now);
//   if (r.method == armcal::IkMethod::kNumeric && !r.converged) { /* not found */ }
//   for (const armcal::IkSolution& s : r.solutions) { s.q; s.position_error; s.within_limits; }
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "armcal/core/transform.hpp"
#include "armcal/kinematics/reactor_ik.hpp"
#include "armcal/kinematics/robot_model.hpp"

namespace armcal {

/// How solveIk found its configurations.
enum class IkMethod {
  kClosedForm,  ///< solveReactorIk (the arm is in the Reactor class).
  kNumeric,     ///< solveNumericIk (another arm, or IkOptions::force_numeric).
};

/// Options of solveIk (defaults in brackets).
struct IkOptions {
  bool force_numeric = false;  ///< Numeric IK even for a Reactor-class arm [false].
  std::uint64_t seed = 1;      ///< Seed of the numeric solver's random restarts [1].
  bool respect_limits = true;  ///< Numeric: restarts and the result inside the joint limits [true].
};

/// Every configuration solveIk found for one target.
struct IkResult {
  IkMethod method = IkMethod::kClosedForm;
  /// Why the closed form does not apply to the arm (reactorIkInapplicableReason); empty when it
  /// does — then a numeric result means IkOptions::force_numeric.
  std::string closed_form_inapplicable;
  /// Configurations reaching the closest reachable target: up to 4 in closed form, 1 numeric.
  std::vector<IkSolution> solutions;
  /// Closed form: the other θ1 root's configurations, which reach a different pose (empty numeric).
  std::vector<IkSolution> other_branch;
  Pose reached = Pose::Identity();  ///< The pose the solutions reach (ee frame in the base frame).
  double position_residual = 0.0;   ///< |reached − requested| position [m].
  double angle_residual = 0.0;      ///< Rotation (or approach) angle reached vs requested [rad].
  bool converged = true;            ///< Numeric IK converged (always true for the closed form).
  int iterations = 0;               ///< Numeric: Levenberg–Marquardt iterations (0 closed form).
  int starts = 0;                   ///< Numeric: starting points tried (0 closed form).
};

/// Inverse kinematics of `arm` for `target` (base frame, metres): the closed form when the arm is
/// Reactor-class and options.force_numeric is false, else numeric IK from `q_reference`.
/// `q_reference` (rad; empty = zeros) also picks the free roll of a 5-D target in closed form.
/// Throws InputError when q_reference has the wrong size.
IkResult solveIk(const RobotModel& arm, const IkPoseTarget& target, const Eigen::VectorXd& q_reference,
                 const IkOptions& options = {});

}  // namespace armcal
