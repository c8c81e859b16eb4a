// armcal/kinematics/reactor_ik.hpp — closed-form inverse kinematics of 5-DOF "Reactor-class" arms.
//
// The class: five revolute joints, standard DH, α1 = ±90°, α2 = α3 = 0, a4 = 0, α4 = ±90°, with
// any b1, a1, b2, a2, a3, b3, b4, b5, θ offsets (and a constant a5/α5 for full-pose targets) —
// the PhantomX Reactor of the paper's Table 4 and most 5-DOF desktop arms. Its geometry
// (docs/kinematics.md derives it):
//   * joints 2, 3, 4 are parallel to z1 = (s·sinθ1, −s·cosθ1, 0) (s = sign α1), so every frame
//     after joint 1 — and the ee — lies in the vertical plane  x·z1 = d,  d = b2 + b3 + b4;
//   * the approach axis (ee z) lies in that plane: it is z4 = sign(α4)·(sinψ, −cosψ) in frame-1
//     coordinates, ψ = θ2 + θ3 + θ4;  θ5 rolls the ee about it.
// Hence θ1 has two roots from the position alone (r·sin(θ1 − φ) = s·d: "shoulder front/back"),
// the wrist point w = p − b5·approach gives a planar 2R problem for θ2, θ3 ("elbow up/down"),
// θ4 = ψ − θ2 − θ3 and θ5 follows from the x axis: up to 4 configurations.
//
// A 6-D pose (or a 5-D position + approach) is reachable only if the approach lies in one of
// those planes. Otherwise the solver returns the solutions of the *closest reachable pose*,
// defined as: keep the position (when it is inside the workspace), project the approach onto the
// plane of each θ1 root, then choose the roll that best matches the requested x axis (Frobenius-
// optimal θ5); the θ1 root with the smaller residual wins. The residual is reported, never hidden.
//
//   const armcal::RobotModel arm = armcal::phantomxReactor();
//   armcal::ReactorIkResult r = armcal::solveReactorIk(arm, armcal::IkPoseTarget::fromPose(base_T_ee));
//   for (const armcal::IkSolution& s : r.solutions) { s.q; s.position_error; s.within_limits; }
//   int best = armcal::preferredSolution(arm, r, q_now);   // nearest to the current configuration
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "armcal/kinematics/robot_model.hpp"

namespace armcal {

/// An end-effector target in the base frame: position, approach axis (ee z) and, optionally, the
/// ee x axis (a full 6-D pose); without x the roll about the approach is free (a 5-D target).
struct IkPoseTarget {
  Eigen::Vector3d base_p_ee = Eigen::Vector3d::Zero();         ///< ee origin [m], base frame.
  Eigen::Vector3d base_v_approach = Eigen::Vector3d::UnitZ();  ///< ee z axis (unit), base frame.
  std::optional<Eigen::Vector3d> base_v_x;                     ///< ee x axis (unit); empty = free roll.
  /// The 6-D target of a full pose base_T_ee.
  static IkPoseTarget fromPose(const Pose& base_T_ee);
  /// A 5-D target (roll free); `approach` is normalised. Throws InputError if it is ~zero.
  static IkPoseTarget fromPositionApproach(const Eigen::Vector3d& base_p, const Eigen::Vector3d& approach);
  /// A 6-D target from position, approach and a roll angle [rad] about the approach, measured from
  /// the reference x axis x0 = normalise(base z × approach) (base x when the approach is vertical).
  static IkPoseTarget fromPositionApproachRoll(const Eigen::Vector3d& base_p, const Eigen::Vector3d& approach,
                                               double roll);
  /// The full pose (requires base_v_x).
  Pose pose() const;
};

/// One inverse-kinematics configuration and how well it reaches the *requested* target.
struct IkSolution {
  Eigen::VectorXd q;            ///< Joint values [rad], wrapped into the limits when possible.
  double position_error = 0.0;  ///< |FK(q) position − requested position| [m].
  double angle_error = 0.0;     ///< Rotation angle FK(q) vs requested [rad] (approach angle for 5-D).
  bool within_limits = true;    ///< All joints inside [q_min, q_max].
  bool shoulder_front = true;   ///< θ1 from the first root (φ + asin) — "front"; else "back".
  bool elbow_up = true;         ///< Elbow above the shoulder–wrist line (in the arm's plane).
  double elbow_height = 0.0;    ///< z of the elbow (origin of frame 2) in the base frame [m].
};

/// "shoulder front, elbow up" etc.
std::string branchName(const IkSolution& s);

/// Result of solveReactorIk.
struct ReactorIkResult {
  /// Every configuration reaching the closest reachable pose (up to 4), sorted front/back, up/down.
  std::vector<IkSolution> solutions;
  /// Configurations of the other θ1 root, which reach a *different* (worse) pose — like the
  /// paper's Table 5 rows 1–2; for information only.
  std::vector<IkSolution> other_branch;
  /// The closest reachable pose (equal to the target when reachable; ee frame, base frame).
  Pose reached = Pose::Identity();
  double position_residual = 0.0;  ///< |reached − requested| position [m].
  double angle_residual = 0.0;     ///< Rotation (or approach) angle reached vs requested [rad].
  /// True when position_residual ≤ position_tol and angle_residual ≤ angle_tol.
  bool reachable(double position_tol, double angle_tol) const {
    return position_residual <= position_tol && angle_residual <= angle_tol;
  }
};

/// Why `model` is not in the Reactor class (empty string when it is).
std::string reactorIkInapplicableReason(const RobotModel& model);

/// All closed-form solutions for `target` (ee frame). For a 5-D target θ5 is taken from
/// `q_reference` (its 5th entry; 0 when empty). Throws InputError when the model is not in the
/// class (see reactorIkInapplicableReason) or the target is not finite. Never throws for an
/// unreachable target: check `reachable()` and the residuals.
ReactorIkResult solveReactorIk(const RobotModel& model, const IkPoseTarget& target,
                               const Eigen::VectorXd& q_reference = Eigen::VectorXd());

/// How preferredSolution picks among the solutions.
enum class IkPreference {
  kNearest,   ///< Smallest joint-space distance to the current configuration (default).
  kLowElbow,  ///< The paper's choice: "links closer to the base platform" = lowest elbow.
};

/// Index into r.solutions of the preferred solution: among those within limits (all, if none
/// is), the one best by `preference`; -1 when there is no solution.
int preferredSolution(const ReactorIkResult& r, const Eigen::VectorXd& q_current,
                      IkPreference preference = IkPreference::kNearest);

}  // namespace armcal
