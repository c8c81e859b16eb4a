// armcal/kinematics/inverse_kinematics.hpp — inverse kinematics of any arm: the one choice of
// "closed form or numeric".
//
// A Reactor-class arm (reactor_ik.hpp states the class) is solved in closed form: every
// configuration, both θ1 roots, and the closest reachable pose when the target is not exactly
// reachable. Any other arm — or any arm when the caller asks for it — goes to numeric IK
// (numeric_ik.hpp: Levenberg–Marquardt with seeded restarts), which returns one configuration.
// `armcal ik` and the Python binding `RobotModel.ik` both call solveIk, so they choose alike.
// A calibrated model is only *near* the class (its twists a little off 0/±90°, a4 a little off 0):
// with IkOptions::refine_idealised, solveIk seeds from every closed-form configuration of its
// Reactor-class idealisation (ik_seeds.hpp, both θ1 roots) and refines each on the model itself,
// returning every branch that reaches the target — what the pipeline's ik stage and
// `armcal ik --refine-idealised` do. (The joint estimator seeds its pixel refinement likewise.)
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
  /// Closed form of reactorIdealisation(arm), every configuration refined by solveNumericIk on the
  /// arm itself (IkOptions::refine_idealised, the arm outside the class but near it).
  kRefinedIdealisation,
};

/// Options of solveIk (defaults in brackets).
struct IkOptions {
  bool force_numeric = false;  ///< Numeric IK even for a Reactor-class arm [false].
  std::uint64_t seed = 1;      ///< Seed of the numeric solver's random restarts [1].
  bool respect_limits = true;  ///< Numeric: restarts and the result inside the joint limits [true].
  /// For an arm outside the Reactor class that has a Reactor-class idealisation
  /// (reactorIdealisation: twists snapped to multiples of 90°, a4 = 0): every closed-form
  /// configuration of the idealisation (both θ1 roots) refined on the arm, instead of one numeric
  /// solution [false]. No effect on an arm in the class (closed form) or one without an idealisation
  /// (numeric). The refinements ignore respect_limits: every branch is listed with within_limits, as
  /// in closed form.
  bool refine_idealised = false;
};

/// refine_idealised: a branch whose refinement ends farther than this from the requested position
/// cannot reach the target and is left out [m].
inline constexpr double kIkRefinedBranchMaxPositionError = 0.005;

/// Every configuration solveIk found for one target.
struct IkResult {
  IkMethod method = IkMethod::kClosedForm;
  /// Why the closed form does not apply to the arm (reactorIkInapplicableReason); empty when it
  /// does — then a numeric result means IkOptions::force_numeric.
  std::string closed_form_inapplicable;
  /// Configurations reaching the closest reachable target: up to 4 in closed form, 1 numeric;
  /// refined idealisation: every distinct refined branch within kIkRefinedBranchMaxPositionError of
  /// the target, in the order of the seeds (the closed form's closest θ1 root first), up to 8.
  std::vector<IkSolution> solutions;
  /// Closed form: the other θ1 root's configurations, which reach a different pose (empty numeric
  /// and refined, where both roots' branches that reach the target are in `solutions`).
  std::vector<IkSolution> other_branch;
  /// The pose the solutions reach (ee frame in the base frame); refined: that of the solution with
  /// the smallest |Δp|² + (0.1 m/rad · Δangle)², whose errors are also the residuals below.
  Pose reached = Pose::Identity();
  double position_residual = 0.0;  ///< |reached − requested| position [m].
  double angle_residual = 0.0;     ///< Rotation (or approach) angle reached vs requested [rad].
  /// Numeric IK converged; refined: at least one branch reached the target (always true closed form).
  bool converged = true;
  int iterations = 0;  ///< Numeric and refined: Levenberg–Marquardt iterations (0 closed form).
  int starts = 0;      ///< Numeric: starting points tried; refined: seeds refined (0 closed form).
};

/// Inverse kinematics of `arm` for `target` (base frame, metres): the closed form when the arm is
/// Reactor-class and options.force_numeric is false; else, with options.refine_idealised and an arm
/// that has a Reactor-class idealisation, its closed form refined on the arm; else numeric IK from
/// `q_reference`. `q_reference` (rad; empty = zeros) also picks the free roll of a 5-D target in
/// closed form (and in the idealisation's).
/// Throws InputError when q_reference has the wrong size.
IkResult solveIk(const RobotModel& arm, const IkPoseTarget& target, const Eigen::VectorXd& q_reference,
                 const IkOptions& options = {});

}  // namespace armcal
