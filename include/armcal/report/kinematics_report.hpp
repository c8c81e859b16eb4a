// armcal/report/kinematics_report.hpp — the tables and JSON of forward and inverse kinematics.
//
// What `armcal fk` and `armcal ik` print, written here beside the other result writers:
//   * FK: the base_T_ee matrix table, the frames table (position and roll/pitch/yaw of the ee,
//     the tool and optionally every joint frame) and the armcal.fk JSON (version 1);
//   * IK: the solutions table (every configuration of solveIk with its FK error, limits and the
//     preferred one, notes on the target and the closest reachable pose), the armcal.ik JSON
//     (version 1) and its reader (the run's report reads the ik stage's documents back).
//     docs/kinematics.md documents both formats.
//
//   RobotData data(arm);
//   const Pose base_T_ee = forwardKinematics(arm, data, q);
//   std::cout << armcal::fkFramesTable(arm, data, base_T_ee, /*deg=*/true, /*all_frames=*/false).toText();
//   std::cout << armcal::fkJson(arm, q, data, base_T_ee).dump(2);
#pragma once

#include <Eigen/Core>
#include <filesystem>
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

/// The IkReport of `result` as `armcal ik` makes it: `preferred` by preferredSolution among the
/// solutions (q_current [rad]: the reference of kNearest), `reachable` when the residuals are
/// within tolerance_m [m] and angle_tolerance_deg [deg] and the solver converged.
IkReport makeIkReport(const RobotModel& arm, const IkPoseTarget& target, const IkResult& result,
                      const Eigen::VectorXd& q_current, IkPreference preference, double tolerance_m,
                      double angle_tolerance_deg);

/// `armcal ik`'s default --tolerance [m], which the run's ik stage uses too.
inline constexpr double kIkDefaultToleranceM = 1e-4;
/// `armcal ik`'s default --angle-tolerance-deg [deg], which the run's ik stage uses too.
inline constexpr double kIkDefaultAngleToleranceDeg = 0.1;

/// "closed form (Reactor class)", "refined closed form (Reactor-class idealisation, N seeds)" or "numeric (Levenberg-Marquardt, N starts)[; closed form not
/// applicable: WHY]".
std::string ikMethodText(const IkResult& result);
/// "Inverse kinematics of NAME — METHOD": one row per solution (and per other-branch one).
Table ikSolutionsTable(const IkReport& report);
/// Version of the armcal.ik format written by ikJson.
inline constexpr int kIkFormatVersion = 1;

/// The armcal.ik document.
nlohmann::json ikJson(const IkReport& report);

/// One configuration of an armcal.ik document read back.
struct IkDocumentSolution {
  /// q [rad], position_error [m], angle_error [rad], within_limits, elbow_height [m] as written
  /// (shoulder_front and elbow_up are not in the document: see `branch`).
  IkSolution solution;
  std::string branch;  ///< "shoulder front, elbow up", … or "numeric".
};

/// An armcal.ik document (ikJson) read back.
struct IkDocument {
  std::string robot;                             ///< The arm's name.
  std::string method;                            ///< ikMethodText of the result.
  IkPoseTarget target;                           ///< The requested target (base frame, m).
  bool reachable = false;                        ///< IkReport::reachable.
  double position_residual_m = 0;                ///< IkResult::position_residual [m].
  double angle_residual_rad = 0;                 ///< IkResult::angle_residual [rad].
  std::vector<IkDocumentSolution> solutions;     ///< IkResult::solutions, in order.
  std::vector<IkDocumentSolution> other_branch;  ///< Listed other-root configurations (empty when not written).
  int preferred = -1;                            ///< Index into solutions, −1 for none.
};

/// Reads an armcal.ik document (version ≤ kIkFormatVersion; numbers bit for bit). Throws InputError
/// naming the file and field when it is not such a document.
IkDocument readIkDocument(const std::filesystem::path& file);

}  // namespace armcal
