// armcal/report/plot3d.hpp — 3-D polylines, points and frames projected onto a 2-D Figure.
//
// Report plots of the arm (joint positions per pose, camera positions measured by the marker map vs
// predicted by nominal and calibrated forward kinematics) need a 3-D view but not a 3-D engine: an
// orthographic projection from a chosen azimuth/elevation, drawn with the same Figure (legend,
// palette, SVG/PNG output) as every other plot, plus an axes triad that shows how world x, y, z
// point on the page, a scale bar in place of ticks, and an optional ground grid.
//
//   armcal::plot::Scene3d scene(armcal::plot::View3d::fromDegrees(-60, 25));
//   scene.polyline("arm, pose 1", joint_positions_m);                 // base → ee, metres
//   scene.points("camera (map)", measured_cam_positions_m, Style().withMarker(Marker::kCircle));
//   scene.points("camera (FK)", fk_cam_positions_m, Style().withMarker(Marker::kCross));
//   scene.frame(base_T_cam, 0.05);                                     // RGB axes, 5 cm
//   scene.groundGrid();
//   scene.stroke(a, b, Style().withWidth(6).withRoundCaps());          // depth-sorted segments
//   armcal::plot::Figure f = scene.toFigure("Arm and camera poses", "m");
//
// View3d::perspective(center, distance) gives the same direction in perspective. World z is drawn
// up. View: azimuth about world z from +x (the viewer sits at that azimuth),
// elevation above the x-y plane; the page's right and up vectors are
//   right = (−sin az, cos az, 0),   up = (−sin el cos az, −sin el sin az, cos el).
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "armcal/core/transform.hpp"
#include "armcal/report/plot.hpp"

namespace armcal::plot {

/// An orthographic viewing direction.
struct View3d {
  double azimuth = -1.0471975511965976;   ///< Radians about world z, from +x (default −60°).
  double elevation = 0.4363323129985824;  ///< Radians above the x-y plane (default 25°).
  /// Perspective: the viewer's distance from `center` (world units); 0 = orthographic.
  double distance = 0.0;
  /// The point perspective scales about (world frame); unused when orthographic.
  Eigen::Vector3d center = Eigen::Vector3d::Zero();

  /// A view from azimuth/elevation given in degrees.
  static View3d fromDegrees(double azimuth_deg, double elevation_deg);
  /// This direction in perspective: the viewer `distance` from `center` toward it.
  View3d perspective(const Eigen::Vector3d& center, double distance) const;
  /// Page coordinates (right, up) of a world point, in the point's units. Perspective: of
  /// (world_p − center), scaled by distance / (distance − depth).
  Eigen::Vector2d project(const Eigen::Vector3d& world_p) const;
  /// Distance of a world point toward the viewer, from `center` (larger is nearer).
  double depth(const Eigen::Vector3d& world_p) const;
  /// Unit vector from the scene toward the viewer (world frame).
  Eigen::Vector3d towardViewer() const;
};

/// A list of 3-D primitives rendered through a View3d onto a Figure.
class Scene3d {
 public:
  explicit Scene3d(View3d view = {});

  /// A polyline through world points (metres or any unit, consistently); a non-finite point
  /// breaks the line.
  Scene3d& polyline(const std::string& name, const std::vector<Eigen::Vector3d>& world_p, Style style = {});
  /// Markers at world points (default marker: circle).
  Scene3d& points(const std::string& name, const std::vector<Eigen::Vector3d>& world_p, Style style = {});
  /// Segments a[i] → b[i] in one colour (e.g. measured → predicted camera positions).
  Scene3d& segments(const std::string& name, const std::vector<Eigen::Vector3d>& a,
                    const std::vector<Eigen::Vector3d>& b, Style style = {});
  /// A coordinate frame: x, y, z axes of `world_T_frame` as red, green, blue lines of
  /// `axis_length` (world units), unnamed in the legend.
  Scene3d& frame(const Pose& world_T_frame, double axis_length);
  /// A segment a → b, unnamed in the legend. The scene's strokes are drawn far to near (by
  /// their midpoints' depth), so nearer ones cover farther ones: the links of an arm.
  Scene3d& stroke(const Eigen::Vector3d& a, const Eigen::Vector3d& b, Style style);
  /// A filled polygon through world points (e.g. a base plate), drawn under the lines and markers.
  Scene3d& polygon(const std::string& name, const std::vector<Eigen::Vector3d>& world_p, Style style = {});
  /// A light grid in the plane z = `z` under the scene's x-y extent (auto-sized, nice step).
  Scene3d& groundGrid(double z = 0.0);

  /// A Figure with equal aspect, hidden ticks, an axes triad and a scale bar labelled `unit`.
  Figure toFigure(const std::string& title, const std::string& unit = "m", int width_px = 760,
                  int height_px = 560) const;

 private:
  struct Item {
    enum Kind { kLine, kPoints, kSegments, kStroke, kPolygon } kind;
    std::string name;
    std::vector<Eigen::Vector3d> p, q;
    Style style;
  };
  void addGroundGrid(Figure& f) const;          // the grid's lines, under everything
  void addPolygonsAndStrokes(Figure& f) const;  // polygons, then strokes far to near
  View3d view_;
  std::vector<Item> items_;
  bool grid_ = false;
  double grid_z_ = 0.0;
};

}  // namespace armcal::plot
