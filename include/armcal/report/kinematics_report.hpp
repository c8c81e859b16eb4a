// armcal/report/kinematics_report.hpp — the tables and JSON of forward and inverse kinematics.
//
// What `armcal fk` and `armcal ik` print, written here beside the other result writers:
//   * FK: the base_T_ee matrix table, the frames table (position and roll/pitch/yaw of the ee,
//     the tool and optionally every joint frame) and the armcal.fk JSON (version 1);
//   * IK: the solutions table (every configuration of solveIk with its FK error, limits and the
//     preferred one, notes on the target and the closest reachable pose) and the armcal.ik JSON
//     (version 1). docs/kinematics.md documents both formats.
//
//   RobotData data(arm);
//   const Pose base_T_ee = forwardKinematics(arm, data, q);
//   std::cout << armcal::fkFramesTable(arm, data, base_T_ee, /*deg=*/true, /*all_frames=*/false).toText();
//   std::cout << armcal::fkJson(arm, q, data, base_T_ee).dump(2);
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/kinematics/inverse_kinematics.hpp"
#include "armcal/kinematics/robot_model.hpp"
#include "armcal/report/table.hpp"

namespace armcal {

/// A joint value for display: degrees for a revolute joint when `deg`, else as is (rad or m).
double jointForDisplay(const RobotModel& m, int i, double q, bool deg);
/// Unit label of joint i for table headers: "m" (prismatic), "deg" or "rad".
std::string jointUnit(const RobotModel& m, int i, bool deg);
/// "NAME (n joints, standard DH)" (or modified DH, joint origins (URDF)).
std::string robotDescription(const RobotModel& arm);

/// "base_T_ee (homogeneous transform, translation in m)": the 4×4 matrix.
Table fkTransformTable(const Pose& base_T_ee);
/// "Frames in the base frame": x, y, z [m] and roll, pitch, yaw (deg or rad) of every joint frame
/// (when all_frames), the ee and the tool (when the model has one); `data` and `base_T_ee` are
/// forwardKinematics(arm, data, q)'s frames and result.
Table fkFramesTable(const RobotModel& arm, const RobotData& data, const Pose& base_T_ee, bool deg, bool all_frames);
/// The armcal.fk document: q, base_T_ee, position, rpy, base_T_tool, every frame, limit violations.
nlohmann::json fkJson(const RobotModel& arm, const Eigen::VectorXd& q, const RobotData& data, const Pose& base_T_ee);

/// One IK query and its result, as `armcal ik` reports it.
struct IkReport {
  const RobotModel* arm = nullptr;                   ///< The arm; required.
  IkPoseTarget target;                               ///< The requested target.
  IkResult result;                                   ///< What solveIk found.
  bool show_other_branch = false;                    ///< List the other θ1 root's configurations too.
  bool deg = false;                                  ///< Joint columns in degrees.
  IkPreference preference = IkPreference::kNearest;  ///< How `preferred` was chosen.
  int preferred = -1;                                ///< Index into result.solutions, −1 for none.
  double tolerance_m = 0;                            ///< Largest position residual accepted as reachable [m].
  double angle_tolerance_deg = 0;                    ///< Largest angle residual accepted as reachable [deg].
  bool reachable = false;  ///< The residuals are within the tolerances (and numeric IK converged).
};

/// "closed form (Reactor class)" or "numeric (Levenberg-Marquardt, N starts)[; closed form not
/// applicable: WHY]".
std::string ikMethodText(const IkResult& result);
/// "Inverse kinematics of NAME — METHOD": one row per solution (and per other-branch one).
Table ikSolutionsTable(const IkReport& report);
/// The armcal.ik document.
nlohmann::json ikJson(const IkReport& report);

}  // namespace armcal
