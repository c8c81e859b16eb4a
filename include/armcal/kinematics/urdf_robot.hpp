// armcal/kinematics/urdf_robot.hpp — a serial chain of a URDF as a RobotModel, and a RobotModel
// written as a URDF.
//
// Reading: the file is parsed with urdfdom (Debian liburdfdom); the chain runs from the link
// `base` to the link `tip` (defaults: the root link, and the only leaf link — when the tree has
// several leaves the tip must be named). Each revolute, continuous or prismatic joint on the path
// becomes one joint of a joint-origin model (DhConvention::kJointOrigins): its <origin> (with the
// fixed joints before it folded in), its unit <axis> and its <limit> lower/upper (continuous:
// unlimited). Fixed joints after the last moving joint become `n_T_ee`, so the ee is the tip link.
// URDF is SI (metres, radians), so is the model (file_units m/rad). Refused, with the file, the
// element and its line in the message: malformed XML, a joint type outside revolute, continuous,
// prismatic, fixed, a floating or planar joint or a mimic joint on the chain, a revolute or
// prismatic joint without <limit lower upper>, a chain that does not connect base and tip,
// unknown link names. urdfdom's own console output is captured, never printed.
//
// Writing: any model (a DH model is converted with jointOriginModel()) as a URDF with links
// `base_link`, `link_1`…`link_n` and the tip `ee_link` (base_T_0 folded into the first joint's
// origin, n_T_ee as the fixed joint `ee_fixed_joint`); ee_T_tool is not part of the URDF.
// Numbers are written with 17 significant digits, so reading the file back gives the same FK to
// round-off (tests: within 1e-12 m on 1000 configurations).
//
//   armcal::RobotModel ur = armcal::loadUrdfRobot("ur5e.urdf", "base_link", "tool0");
//   armcal::saveUrdf("reactor.urdf", armcal::phantomxReactor(), armcal::Overwrite::kRefuse);
#pragma once

#include <filesystem>
#include <string>

#include "armcal/core/atomic_file.hpp"
#include "armcal/kinematics/robot_model.hpp"

namespace armcal {

/// True when the file's text starts (after white space) with '<' — a URDF rather than robot YAML.
/// False for an unreadable file (the YAML loader then reports it).
bool looksLikeUrdf(const std::filesystem::path& path);

/// The serial chain from link `base` to link `tip` of URDF text (empty names: the root link and
/// the single leaf). `where` names the source in error messages. Throws InputError.
RobotModel robotModelFromUrdf(const std::string& xml, const std::string& where, const std::string& base = "",
                              const std::string& tip = "");

/// robotModelFromUrdf of a file (errors name the file).
RobotModel loadUrdfRobot(const std::filesystem::path& path, const std::string& base = "", const std::string& tip = "");

/// `model` as URDF text (see the header essay); throws InputError when the model is invalid.
std::string robotModelToUrdf(const RobotModel& model);

/// Writes robotModelToUrdf(model) atomically.
void saveUrdf(const std::filesystem::path& path, const RobotModel& model, Overwrite policy);

}  // namespace armcal
