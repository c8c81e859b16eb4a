// armcal/report/arm_plot.hpp — 3-D drawings of an arm in one or more configurations.
//
// Draws each configuration in its own panel, side by side with a common scale (like the paper's
// Figs. 7–8): the base plate, the links (for standard DH the polyline o_{i−1} → o_{i−1} + b_i·z_{i−1}
// → o_i, i.e. along the joint offset then the common normal), the joints (dots with a short stroke
// along each joint axis), small RGB triads for the frames (x red, y green, z blue) and optional
// target points (crosses), projected orthographically or in perspective from a chosen view
// (azimuth about base z, elevation above the xy plane). Each panel is a report/plot3d Scene3d
// (one Figure each, with a scale bar and the world axes), the panels written side by side by
// plot::writeFigureRow as SVG or PNG through writeAtomically.
//
//   armcal::ArmPlotOptions opt;
//   opt.view_azimuth = 30 * armcal::units::kRadPerDeg;
//   armcal::ArmPlotConfiguration a{q_up, "elbow up"}, b{q_down, "elbow down"};
//   armcal::writeArmPlot("arm.svg", arm, {a, b}, {target_p}, opt, armcal::Overwrite::kRefuse);
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "armcal/core/atomic_file.hpp"
#include "armcal/kinematics/robot_model.hpp"

namespace armcal {

/// One panel: a joint configuration and its caption.
struct ArmPlotConfiguration {
  Eigen::VectorXd q;    ///< Joint values [rad or m].
  std::string caption;  ///< Text under the panel (e.g. the joint values in degrees).
};

/// Drawing options (defaults in brackets).
struct ArmPlotOptions {
  double view_azimuth = 0.6;     ///< Viewing direction: azimuth about base z [rad] [0.6].
  double view_elevation = 0.45;  ///< Elevation above the base xy plane [rad] [0.45].
  bool perspective = false;      ///< Perspective instead of orthographic projection [false].
  int panel_width = 480;         ///< Panel size [px] [480 × 480].
  int panel_height = 480;
  double triad_length = 0.025;  ///< Length of the frame triads [m] [0.025]; 0 hides them.
  std::string title;            ///< Title over the panels (optional).
};

/// Writes the drawing to `path`; the format follows the extension (.svg or .png). Throws
/// InputError for another extension, a configuration of the wrong size, or a refused overwrite.
void writeArmPlot(const std::filesystem::path& path, const RobotModel& model,
                  const std::vector<ArmPlotConfiguration>& configurations,
                  const std::vector<Eigen::Vector3d>& base_p_targets, const ArmPlotOptions& options, Overwrite policy);

}  // namespace armcal
