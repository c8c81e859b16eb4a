// armcal/calibration/hand_eye.hpp — robot-world / hand-eye initialisation (AX = ZB).
//
// With the camera on the end-effector and the map fixed in the world, every sample i satisfies
//
//   base_T_ee_i · ee_T_cam · cam_T_map_i = base_T_map        (docs/conventions.md, "Kinematics")
//
// with two unknown constant transforms, ee_T_cam (hand-eye) and base_T_map (robot-world). The
// kinematic identification needs a starting point for both; this header gets it from OpenCV's
// closed-form solvers, run side by side so that their agreement tells whether the data are good:
//
//  * cv::calibrateRobotWorldHandEye — SHAH (Kronecker product), LI (dual quaternions): both unknowns.
//  * cv::calibrateHandEye — TSAI, PARK, HORAUD, ANDREFF, DANIILIDIS: ee_T_cam from relative motions;
//    base_T_map is then the chordal mean of base_T_ee_i · ee_T_cam · cam_T_map_i.
//
// Each solution is scored by its consistency: the spread of base_T_ee_i · ee_T_cam · cam_T_map_i
// about base_T_map (RMS position in metres, RMS angle in radians). The best-scoring one is the
// initial guess; the methods' spread (largest pairwise distance of their ee_T_cam and base_T_map)
// is reported. With an imperfect (nominal) arm model the methods disagree by roughly the model
// error — that is expected, and is what the identification then removes. A method whose solution
// explains the samples markedly worse than the best one (consistency RMS, position or rotation,
// above kHandEyeConsistencyFactor × the best) has not solved the same problem — on the Reactor's
// samples the linear LI and ANDREFF solutions are 1.3–1.6× worse and put ee_T_cam ~0.1 m off,
// where the others agree within a few mm — so it is marked inconsistent (degenerate for these
// motions) and left out of the spread, which would otherwise measure that failure, not the data.
//
//   armcal::HandEyeResult he = armcal::solveHandEye(base_T_ee, cam_T_map);
//   armcal::Pose ee_T_cam = he.best().ee_T_cam, base_T_map = he.best().base_T_map;
#pragma once

#include <string>
#include <vector>

#include "armcal/core/transform.hpp"

namespace armcal {

/// How the camera and the target sit on the robot (`setup:` in dataset.yaml).
enum class HandEyeSetup {
  kEyeInHand,  ///< Camera on the tool, target fixed in the world: solve tool_T_cam and base_T_target.
  kEyeToHand,  ///< Camera fixed in the world, target on the tool: solve base_T_cam and tool_T_target.
};

/// "eye_in_hand" / "eye_to_hand".
const char* handEyeSetupName(HandEyeSetup setup);

/// One method's solution of AX = ZB.
struct HandEyeSolution {
  std::string method;                  ///< "SHAH", "LI", "TSAI", "PARK", "HORAUD", "ANDREFF", "DANIILIDIS".
  Pose ee_T_cam = Pose::Identity();    ///< Camera in the end-effector frame.
  Pose base_T_map = Pose::Identity();  ///< Map in the base frame.
  double rms_position = 0;             ///< RMS |base_T_ee·ee_T_cam·cam_T_map − base_T_map| position, metres.
  double rms_rotation = 0;             ///< RMS rotation angle of the same residual, radians.
  bool valid = false;                  ///< False when OpenCV failed or returned non-finite values.
  /// Valid, and neither consistency RMS above kHandEyeConsistencyFactor × the best valid method's
  /// (nor above the floors kHandEyeConsistencyFloorM / …Rad):
  /// the methods whose agreement the spread measures.
  bool consistent = false;
};

/// A solution whose consistency RMS (position or rotation) exceeds this multiple of the best one's
/// is inconsistent (see the header comment).
inline constexpr double kHandEyeConsistencyFactor = 1.25;
/// Below these consistency RMS values (0.1 mm, 0.1 mrad) every solution explains the samples
/// exactly enough (exact data, where ratios of tiny numbers mean nothing): consistent.
inline constexpr double kHandEyeConsistencyFloorM = 1e-4;
inline constexpr double kHandEyeConsistencyFloorRad = 1e-4;

/// All methods' solutions and their agreement.
struct HandEyeResult {
  std::vector<HandEyeSolution> solutions;  ///< One per method, in the order listed above.
  std::size_t best_index = 0;              ///< The valid solution with the smallest rms_position.
  /// Spreads over the consistent methods only:
  double ee_T_cam_spread_m = 0;      ///< Largest distance between two methods' ee_T_cam translations, m.
  double ee_T_cam_spread_rad = 0;    ///< Largest angle between two methods' ee_T_cam rotations, rad.
  double base_T_map_spread_m = 0;    ///< The same for base_T_map, m.
  double base_T_map_spread_rad = 0;  ///< ... rad.
  const HandEyeSolution& best() const { return solutions.at(best_index); }
  /// Names of the valid but inconsistent methods, in order ("LI, ANDREFF"; empty when none).
  std::string inconsistentMethods() const;
};

/// Solves AX = ZB from ≥ 3 samples of base_T_ee (forward kinematics at the readings) and cam_T_map
/// (vision). Throws InputError when the lists differ in length or have fewer than 3 samples, and
/// NotConvergedError when no method gives a finite solution.
HandEyeResult solveHandEye(const std::vector<Pose>& base_T_ee, const std::vector<Pose>& cam_T_map);

/// Chordal L2 mean of poses: mean translation, rotation = SO(3) projection of the mean matrix.
Pose meanPose(const std::vector<Pose>& poses);

}  // namespace armcal
