// Shared argument handling of the kinematics subcommands (fk, ik, plot-arm): the robot, joint
// vectors given in radians or --deg, the joint-limit policy, number formatting.
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "armcal/kinematics/robot_model.hpp"
#include "armcal/report/kinematics_report.hpp"

namespace armcal::cli {

using armcal::units::kRadPerDeg;

/// The --robot option text shared by the kinematics commands.
inline const char* robotOptionHelp() {
  return "Robot: a preset (phantomx_reactor, the paper's Table 4; ur5e, its published DH), a robot YAML "
         "file (docs/formats/robot_model.md) or a URDF (docs/formats/urdf.md; see --base, --tip)";
}

/// Adds --base and --tip: the links a URDF robot's serial chain runs between.
inline void addChainOptions(CLI::App& app, std::string& base, std::string& tip) {
  app.add_option("--base", base, "URDF robot only: the chain's base link (default: the URDF's root link)");
  app.add_option("--tip", tip,
                 "URDF robot only: the chain's tip link, the ee (default: the only leaf link; required when "
                 "the URDF has several)");
}

/// Parses "1 2 3" or "1,2,3" into numbers; throws InputError naming `what`.
inline std::vector<double> parseNumberList(const std::string& text, const std::string& what) {
  std::string s = text;
  for (char& c : s) {
    if (c == ',' || c == ';') c = ' ';
  }
  std::istringstream in(s);
  std::vector<double> v;
  std::string tok;
  while (in >> tok) {
    std::size_t used = 0;
    double d = 0;
    try {
      d = std::stod(tok, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != tok.size()) throw InputError(what + ": '" + tok + "' is not a number");
    v.push_back(d);
  }
  return v;
}

/// Joint vector from numbers given at the command line (degrees for revolute joints with --deg),
/// checked for size and finiteness (InputError naming `what`).
inline Eigen::VectorXd jointVectorFromCli(const RobotModel& m, const std::vector<double>& values, bool deg,
                                          const std::string& what) {
  if (static_cast<int>(values.size()) != m.dof()) {
    throw InputError(what + ": expected " + std::to_string(m.dof()) + " joint values for '" + m.name + "', got " +
                     std::to_string(values.size()));
  }
  Eigen::VectorXd q(m.dof());
  for (int i = 0; i < m.dof(); ++i) {
    if (!std::isfinite(values[i])) {
      throw InputError(what + ": joint " + std::to_string(i + 1) + " (" + m.joints[i].name +
                       ") is not a finite number");
    }
    q[i] = values[i] * (deg && m.joints[i].type == JointType::kRevolute ? kRadPerDeg : 1.0);
  }
  return q;
}

/// Joint-limit policy of the CLI: outside the limits is an error (exit 2) unless
/// --allow-outside-limits, in which case a warning goes to stderr and the command continues.
inline void enforceLimits(const RobotModel& m, const Eigen::VectorXd& q, bool allow, const std::string& cmd,
                          const std::string& what) {
  const std::string v = describeLimitViolations(m, q);
  if (v.empty()) return;
  if (!allow) throw InputError(what + ": " + v + " (pass --allow-outside-limits to compute anyway)");
  std::cerr << "armcal " << cmd << ": warning: " << what << ": " << v << "\n";
}

/// Joint values and units for display: the library's (report/kinematics_report.hpp).
using armcal::jointForDisplay;
using armcal::jointUnit;

}  // namespace armcal::cli
