#include "armcal/report/arm_plot.hpp"

#include <algorithm>
#include <cmath>

#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/report/figure_row.hpp"
#include "armcal/report/plot3d.hpp"

namespace armcal {

namespace {

using plot::Color;
using plot::Style;

const Color kLinkColor = Color::hex(0x59616F);
const Color kAxisColor = Color::hex(0xE68C1A);
const Color kToolColor = Color::hex(0x808080);
const Color kJointColor = Color::hex(0xF2991A);
const Color kTargetColor = Color::hex(0xD90099);
const Color kTriadColors[3] = {Color::hex(0xD91A1A), Color::hex(0x1AA61A), Color::hex(0x1A1AE6)};

Style link() { return Style().withColor(kLinkColor).withWidth(6.0).withRoundCaps(); }
Style jointAxis() { return Style().withColor(kAxisColor).withWidth(3.0).withRoundCaps(); }

struct Segment {
  Eigen::Vector3d a, b;
  Style style;
};

// One configuration's drawing in world (base) coordinates.
struct ArmScene {
  std::vector<Segment> lines;
  std::vector<Eigen::Vector3d> joints;
  Eigen::Vector3d ee = Eigen::Vector3d::Zero();
};

// Joint origins: straight links between the joint frames, the joint on its own axis.
void addJointOriginLinks(const RobotModel& m, const std::vector<Pose>& F, ArmScene& s) {
  for (int i = 0; i < m.dof(); ++i) {
    const Pose ax = i + 1 < m.dof() ? F[i + 1] : Pose(F.back() * m.n_T_ee.inverse());
    s.lines.push_back({F[i].translation(), ax.translation(), link()});
    s.joints.push_back(ax.translation());
    const Eigen::Vector3d z = ax.linear() * m.joints[i].axis * 0.012;
    s.lines.push_back({ax.translation() - z, ax.translation() + z, jointAxis()});
    if (i + 1 == m.dof()) s.lines.push_back({ax.translation(), F.back().translation(), link()});
  }
}

// DH links: for standard DH along z_{i-1} by b, then along x_i; for modified along x_{i-1} by a,
// then along z_i. Joint i+1 sits on the axis z of frame i (standard) or frame i+1 (modified).
void addDhLinks(const RobotModel& m, const std::vector<Pose>& F, const Eigen::VectorXd& q, ArmScene& s) {
  for (int i = 0; i < m.dof(); ++i) {
    const Pose& prev = F[i];
    const Pose& next = F[i + 1];
    const DhJoint& j = m.joints[i];
    const double b = j.type == JointType::kRevolute ? j.b : j.b + q[i];
    const Eigen::Vector3d mid = m.convention == DhConvention::kStandard
                                    ? Eigen::Vector3d(prev.translation() + b * prev.linear().col(2))
                                    : Eigen::Vector3d(prev.translation() + j.a * prev.linear().col(0));
    s.lines.push_back({prev.translation(), mid, link()});
    s.lines.push_back({mid, next.translation(), link()});
    const Pose& ax = m.convention == DhConvention::kStandard ? prev : next;
    s.joints.push_back(ax.translation());
    const Eigen::Vector3d z = ax.linear().col(2) * 0.012;
    s.lines.push_back({ax.translation() - z, ax.translation() + z, jointAxis()});
  }
}

ArmScene buildScene(const RobotModel& m, const Eigen::VectorXd& q, double triad) {
  RobotData data(m);
  forwardKinematics(m, data, q);
  const std::vector<Pose> F(data.base_T_frame.begin(), data.base_T_frame.end());
  ArmScene s;
  if (m.isDh())
    addDhLinks(m, F, q, s);
  else
    addJointOriginLinks(m, F, s);
  const bool has_tool = !m.ee_T_tool.isApprox(Pose::Identity());
  const Pose tool = F.back() * m.ee_T_tool;
  if (has_tool)
    s.lines.push_back({F.back().translation(), tool.translation(), Style(link()).withColor(kToolColor).withWidth(3.0)});
  s.ee = F.back().translation();
  if (triad > 0) {
    std::vector<Pose> frames = F;
    if (has_tool) frames.push_back(tool);
    for (const Pose& T : frames) {
      for (int k = 0; k < 3; ++k) {
        s.lines.push_back({T.translation(), T.translation() + triad * T.linear().col(k),
                           Style().withColor(kTriadColors[k]).withWidth(1.6).withRoundCaps()});
      }
    }
  }
  return s;
}

// The base plate's corners: a square of a quarter of the reach on z = 0.
std::vector<Eigen::Vector3d> basePlate(const std::vector<ArmScene>& scenes,
                                       const std::vector<Eigen::Vector3d>& targets) {
  double reach = 0.05;
  auto extend = [&](const Eigen::Vector3d& p) { reach = std::max(reach, std::hypot(p.x(), p.y())); };
  for (const ArmScene& s : scenes)
    for (const Segment& l : s.lines) extend(l.a), extend(l.b);
  for (const auto& t : targets) extend(t);
  const double plate = 0.25 * reach;
  return {{-plate, -plate, 0}, {plate, -plate, 0}, {plate, plate, 0}, {-plate, plate, 0}};
}

// Every point the panels show (for their common view and scale).
std::vector<Eigen::Vector3d> allPoints(const std::vector<ArmScene>& scenes, const std::vector<Eigen::Vector3d>& targets,
                                       const std::vector<Eigen::Vector3d>& plate) {
  std::vector<Eigen::Vector3d> pts = plate;
  for (const ArmScene& s : scenes)
    for (const Segment& l : s.lines) pts.push_back(l.a), pts.push_back(l.b);
  pts.insert(pts.end(), targets.begin(), targets.end());
  return pts;
}

// The view of the options: orthographic, or in perspective from 3 scene diagonals away.
plot::View3d armView(const ArmPlotOptions& o, const std::vector<Eigen::Vector3d>& pts) {
  plot::View3d view{o.view_azimuth, o.view_elevation};
  if (!o.perspective) return view;
  Eigen::Vector3d lo = pts[0], hi = pts[0];
  for (const auto& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return view.perspective(0.5 * (lo + hi), 3.0 * (hi - lo).norm() + 1e-3);
}

plot::Figure panel(const ArmScene& s, const std::vector<Eigen::Vector3d>& targets,
                   const std::vector<Eigen::Vector3d>& plate, const plot::View3d& view, const ArmPlotOptions& o,
                   const std::string& caption) {
  plot::Scene3d scene(view);
  scene.polygon("", plate, Style().withColor(Color::hex(0x999999, 0.35)));
  for (const Segment& l : s.lines) scene.stroke(l.a, l.b, l.style);
  scene.points("", s.joints, Style().withColor(kJointColor).withMarker(plot::Marker::kCircle, 11));
  scene.points("", {s.ee}, Style().withColor(Color::hex(0x1A1A1A)).withMarker(plot::Marker::kCircle, 7));
  if (!targets.empty()) scene.points("", targets, Style().withColor(kTargetColor).withMarker(plot::Marker::kCross, 14));
  plot::Figure f = scene.toFigure("", "m", o.panel_width, o.panel_height);
  f.legend(plot::LegendPosition::kNone).note(caption);
  return f;
}

std::string viewLegend(const ArmPlotOptions& o) {
  return std::string(o.perspective ? "perspective" : "orthographic") + " view, azimuth " +
         std::to_string(static_cast<int>(std::lround(units::degreesFromRadians(o.view_azimuth)))) + " deg, elevation " +
         std::to_string(static_cast<int>(std::lround(units::degreesFromRadians(o.view_elevation)))) +
         " deg; frames x red, y green, z blue; targets x magenta";
}

}  // namespace

void writeArmPlot(const std::filesystem::path& path, const RobotModel& model,
                  const std::vector<ArmPlotConfiguration>& configurations, const std::vector<Eigen::Vector3d>& targets,
                  const ArmPlotOptions& o, Overwrite policy) {
  const std::string ext = path.extension().string();
  if (ext != ".svg" && ext != ".png") {
    throw InputError(path.string() + ": expected an output file ending in .svg or .png");
  }
  if (configurations.empty()) throw InputError("plot-arm: no configuration to draw");
  if (o.panel_width < 64 || o.panel_height < 64) throw InputError("plot-arm: panels must be at least 64 px");
  std::vector<ArmScene> scenes;
  for (std::size_t i = 0; i < configurations.size(); ++i) {
    checkJointVector(model, configurations[i].q, "configuration " + std::to_string(i + 1));
    scenes.push_back(buildScene(model, configurations[i].q, o.triad_length));
  }
  for (const Eigen::Vector3d& t : targets) {
    if (!t.allFinite()) throw InputError("plot-arm: target point is not finite");
  }
  checkWritable(path, policy);

  // One view and one scale for all panels: every panel's ranges fit every point of every scene.
  const std::vector<Eigen::Vector3d> plate = basePlate(scenes, targets);
  const std::vector<Eigen::Vector3d> pts = allPoints(scenes, targets, plate);
  const plot::View3d view = armView(o, pts);
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (const auto& p : pts) {
    const Eigen::Vector2d q = view.project(p);
    xmin = std::min(xmin, q.x()), xmax = std::max(xmax, q.x());
    ymin = std::min(ymin, q.y()), ymax = std::max(ymax, q.y());
  }
  const double pad = 0.04 * std::max(xmax - xmin, ymax - ymin) + 1e-9;
  std::vector<plot::Figure> panels;
  for (std::size_t k = 0; k < scenes.size(); ++k) {
    panels.push_back(panel(scenes[k], targets, plate, view, o, configurations[k].caption));
    panels.back().xRange(xmin - pad, xmax + pad).yRange(ymin - pad, ymax + pad);
  }
  plot::writeFigureRow(path, panels, o.title, viewLegend(o), policy);
}

}  // namespace armcal
