// armcal/kinematics/numeric_ik.hpp — numeric inverse kinematics for any DH chain.
//
// Levenberg–Marquardt on the task-space error with the geometric Jacobian, joint limits enforced
// by clamping every step, and seeded random restarts (uniform inside the limits) when a start does
// not converge. Three kinds of target, all for the ee frame in the base frame:
//   * kPose              — position and full orientation (6 equations);
//   * kPosition          — position only (3 equations);
//   * kPositionDirection — position and the approach axis (ee z), roll free (5 equations): the
//                          natural task of a 5-DOF arm such as the PhantomX Reactor.
// Success is declared only when the final errors are below the tolerances — an unreachable target
// comes back with converged = false and the smallest residual found, never as a success.
//
//   armcal::NumericIkOptions opt;                       // defaults: 1e-10 m, 1e-10 rad, 50 restarts
//   auto target = armcal::NumericIkTarget::positionDirection(p, approach);
//   armcal::NumericIkResult r = armcal::solveNumericIk(arm, target, q_start, opt);
//   if (r.converged) use(r.q); else report(r.position_error, r.angle_error);
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "armcal/kinematics/robot_model.hpp"

namespace armcal {

/// What part of the ee pose the numeric solver must reach.
enum class IkTargetKind { kPose, kPosition, kPositionDirection };

/// A numeric-IK target for the ee frame, in the base frame.
struct NumericIkTarget {
  IkTargetKind kind = IkTargetKind::kPose;                     ///< Which equations are imposed.
  Eigen::Vector3d base_p_ee = Eigen::Vector3d::Zero();         ///< Target position [m].
  Eigen::Matrix3d base_R_ee = Eigen::Matrix3d::Identity();     ///< Target rotation (kPose).
  Eigen::Vector3d base_v_approach = Eigen::Vector3d::UnitZ();  ///< Target ee z (kPositionDirection).
  /// A full-pose target.
  static NumericIkTarget pose(const Pose& base_T_ee);
  /// A position-only target.
  static NumericIkTarget position(const Eigen::Vector3d& base_p);
  /// Position + approach direction (normalised; InputError when ~zero).
  static NumericIkTarget positionDirection(const Eigen::Vector3d& base_p, const Eigen::Vector3d& approach);
};

/// Options of solveNumericIk (defaults in brackets).
struct NumericIkOptions {
  int max_iterations = 100;           ///< LM iterations per start [100].
  int max_restarts = 50;              ///< Random restarts after the first start [50].
  std::uint64_t seed = 1;             ///< Seed of the restart generator [1]: results are reproducible.
  double position_tolerance = 1e-10;  ///< Success: position error below this [m] [1e-10].
  double angle_tolerance = 1e-10;     ///< Success: angle error below this [rad] [1e-10].
  double angle_weight = 0.1;          ///< Metres per radian weighting angular errors in LM [0.1].
  bool respect_limits = true;         ///< Clamp to [q_min, q_max] [true].
  /// False (with the reason in *error) when an option is out of range.
  bool IsValid(std::string* error) const;
};

/// Result of solveNumericIk.
struct NumericIkResult {
  bool converged = false;       ///< Both errors below their tolerances.
  Eigen::VectorXd q;            ///< Best joint values found [rad or m].
  double position_error = 0.0;  ///< |p(q) − target| [m].
  double angle_error = 0.0;     ///< Rotation angle (kPose) or approach angle (kPositionDirection) [rad].
  int iterations = 0;           ///< LM iterations over all starts.
  int starts = 0;               ///< Starts used (1 + restarts).
  std::string message;          ///< "converged" or why not.
};

/// Solves the IK of `model`'s ee for `target` from `q_start` (n values; empty = the middle of the
/// limits). Throws InputError on wrong sizes, non-finite values or invalid options.
NumericIkResult solveNumericIk(const RobotModel& model, const NumericIkTarget& target, const Eigen::VectorXd& q_start,
                               const NumericIkOptions& options = {});

}  // namespace armcal
