// Test scenes of 3-D marker maps: a box in front of a wall, with markers on the wall, on the box's
// faces and on two tilted stands, and camera poses looking at it. Truth for the 3-D map tests.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "armcal/markers/dictionary.hpp"
#include "armcal/markers/marker_map.hpp"

namespace armcal::test {

/// A sheet pose from its x and y axes (map frame) and its origin (metres).
inline Pose sheetPose(const Eigen::Vector3d& x_axis, const Eigen::Vector3d& y_axis, const Eigen::Vector3d& origin) {
  Pose T = Pose::Identity();
  T.linear().col(0) = x_axis.normalized();
  T.linear().col(1) = y_axis.normalized();
  T.linear().col(2) = x_axis.normalized().cross(y_axis.normalized());
  T.translation() = origin;
  return T;
}

/// The box-and-wall map (DICT_6X6_250, 20 markers of 6-7 cm): a 4x3 grid of 7 cm markers (ids
/// 0-11, pitch 10 cm) on the wall (sheet "wall", the map's z = 0 plane, facing +z); below it a box
/// of 20 x 15 x 15 cm standing out of the wall (x in [-0.1, 0.1], y in [-0.3, -0.15], z in [0, 0.15])
/// with two 7 cm markers on its front face (ids 12, 13; facing +z), two 6 cm markers on its top
/// (14, 15; facing +y), one 7 cm marker on each side (16 facing +x, 17 facing -x); and two 6 cm
/// markers placed alone on stands tilted 35 degrees toward the centre (18 right, 19 left).
inline MarkerMap boxAndWallMap() {
  MarkerMap map;
  map.name = "box_and_wall";
  map.dictionary_name = "DICT_6X6_250";
  map.dictionary = loadDictionary(map.dictionary_name);
  auto sheet = [&](const std::string& name, const Pose& T) {
    map.sheets.push_back({name, T});
    return static_cast<int>(map.sheets.size()) - 1;
  };
  auto add = [&](int id, double x, double y, double size, int s) {
    MarkerPlacement m;
    m.id = id;
    m.x = x;
    m.y = y;
    m.size = size;
    m.sheet = s;
    map.markers.push_back(m);
  };
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
  const int wall = sheet("wall", Pose::Identity());
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) add(r * 4 + c, -0.15 + 0.1 * c, 0.1 - 0.1 * r, 0.07, wall);
  const int front = sheet("box_front", sheetPose(X, Y, {0, -0.225, 0.15}));
  add(12, -0.05, 0, 0.07, front);
  add(13, 0.05, 0, 0.07, front);
  const int top = sheet("box_top", sheetPose(X, -Z, {0, -0.15, 0.075}));
  add(14, -0.05, 0, 0.06, top);
  add(15, 0.05, 0, 0.06, top);
  const int right = sheet("box_right", sheetPose(-Z, Y, {0.1, -0.225, 0.075}));
  add(16, 0, 0, 0.07, right);
  const int left = sheet("box_left", sheetPose(Z, Y, {-0.1, -0.225, 0.075}));
  add(17, 0, 0, 0.07, left);
  const double a = 35 * M_PI / 180;
  const int stand_r = sheet("", sheetPose({std::cos(a), 0, std::sin(a)}, Y, {0.27, -0.05, 0.04}));
  add(18, 0, 0, 0.06, stand_r);
  const int stand_l = sheet("", sheetPose({std::cos(a), 0, -std::sin(a)}, Y, {-0.27, -0.05, 0.04}));
  add(19, 0, 0, 0.06, stand_l);
  return map;
}

/// A box on the floor for a camera on an arm looking down (DICT_6X6_250, 10 markers of 5 cm): four
/// markers on the floor, the map's z = 0 plane facing up (ids 0-3 at (±12, ±9) cm); a 2x2 grid on
/// the box's top 8 cm above the floor (sheet "top", ids 4-7, pitch 6 cm); one marker on each of
/// the box's east and west faces (sheets "east" facing +x, "west" facing -x, ids 8, 9, centres
/// 4 cm up). Seen from above, an image holds corners of two or three planes (non-coplanar).
inline MarkerMap boxOnFloorMap() {
  MarkerMap map;
  map.name = "box_on_floor";
  map.dictionary_name = "DICT_6X6_250";
  map.dictionary = loadDictionary(map.dictionary_name);
  auto add = [&](int id, double x, double y, int s) {
    MarkerPlacement m;
    m.id = id;
    m.x = x;
    m.y = y;
    m.size = 0.05;
    m.sheet = s;
    map.markers.push_back(m);
  };
  for (int k = 0; k < 4; ++k) add(k, k % 2 ? 0.12 : -0.12, k < 2 ? 0.09 : -0.09, -1);
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
  map.sheets.push_back({"top", sheetPose(X, Y, {0, 0, 0.08})});
  for (int k = 0; k < 4; ++k) add(4 + k, k % 2 ? 0.03 : -0.03, k < 2 ? 0.03 : -0.03, 0);
  map.sheets.push_back({"east", sheetPose(-Z, Y, {0.075, 0, 0.04})});
  add(8, 0, 0, 1);
  map.sheets.push_back({"west", sheetPose(Z, Y, {-0.075, 0, 0.04})});
  add(9, 0, 0, 2);
  return map;
}

/// cam_T_map of a camera at `eye` (map frame) looking at `target`, image up roughly along map +y.
inline Pose lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, double roll = 0) {
  const Eigen::Vector3d z = (target - eye).normalized();               // optical axis
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitY()).normalized();  // image right (y down = -map up)
  if (!x.allFinite() || x.norm() < 0.5) x = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d y = z.cross(x);
  Pose map_T_cam = Pose::Identity();
  map_T_cam.linear().col(0) = x;
  map_T_cam.linear().col(1) = y;
  map_T_cam.linear().col(2) = z;
  map_T_cam.linear() = map_T_cam.linear() * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  map_T_cam.translation() = eye;
  return map_T_cam.inverse();
}

/// How viewsAround spreads its cameras: each looks at an aim point drawn uniformly in a rectangle
/// (map x, y) around `aim_centre`, from `min_d`-`max_d` metres along a direction within `max_az_deg`
/// (towards ±x) and `max_el_deg` (towards ±y, shifted by `el_offset_rad`) of the map's +z, rolled
/// by up to ±`max_roll_rad` about the line of sight.
struct ViewSpread {
  double min_d = 0.6, max_d = 1.5;          ///< Distance to the aim point, metres.
  Eigen::Vector3d aim_centre{0, 0, 0};      ///< Centre of the aim points, map frame, metres.
  double aim_half_x = 0, aim_half_y = 0;    ///< Half sides of the aim rectangle, metres.
  double max_az_deg = 50, max_el_deg = 40;  ///< Largest azimuth and elevation, degrees.
  double el_offset_rad = 0;                 ///< Added to every elevation, radians.
  double max_roll_rad = 0.3;                ///< Largest roll about the line of sight, radians.
};

/// `count` camera poses (cam_T_map) spread as `s` says, seeded. Every random number is drawn in a
/// statement of its own, so GCC and clang build the same views.
inline std::vector<Pose> viewsAround(int count, unsigned seed, const ViewSpread& s) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Pose> out;
  for (int i = 0; i < count; ++i) {
    const double d = s.min_d + (s.max_d - s.min_d) * u(rng);
    const double az = (u(rng) * 2 - 1) * s.max_az_deg * M_PI / 180;
    const double el = (u(rng) * 2 - 1) * s.max_el_deg * M_PI / 180 + s.el_offset_rad;
    const double aim_y = s.aim_centre.y() + s.aim_half_y * (u(rng) * 2 - 1);
    const double aim_x = s.aim_centre.x() + s.aim_half_x * (u(rng) * 2 - 1);
    const double roll = s.max_roll_rad * (u(rng) * 2 - 1);
    const Eigen::Vector3d aim(aim_x, aim_y, s.aim_centre.z());
    const Eigen::Vector3d dir(std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el));
    out.push_back(lookAt(aim + d * dir, aim, roll));
  }
  return out;
}

/// `count` camera poses around the box-and-wall scene: 0.6-1.5 m from an aim point that wanders
/// over the scene, within 50 degrees of the wall's normal, seeded. (The aim's y is drawn before
/// its x: the order GCC evaluated the two draws in when they were arguments of one call, so the
/// views are those the tests were measured with.)
inline std::vector<Pose> boxAndWallViews(int count, unsigned seed, double min_d = 0.6, double max_d = 1.5) {
  ViewSpread s;
  s.min_d = min_d;
  s.max_d = max_d;
  s.aim_centre = {0, -0.1, 0.05};
  s.aim_half_x = 0.2;
  s.aim_half_y = 0.15;
  s.el_offset_rad = 0.1;
  return viewsAround(count, seed, s);
}

/// `count` mapping photographs of the box on the floor (boxOnFloorMap), as the user guide asks for
/// them: 0.7-1.3 m from an aim point within ±12 cm (x) and ±9 cm (y) of the box's centre, 4 cm
/// above the floor (so the floor's markers are in many images too), within 50 degrees (towards the
/// box's east and west faces) and 40 degrees of the vertical, seeded.
inline std::vector<Pose> boxOnFloorViews(int count, unsigned seed) {
  ViewSpread s;
  s.min_d = 0.7;
  s.max_d = 1.3;
  s.aim_centre = {0, 0, 0.04};
  s.aim_half_x = 0.12;
  s.aim_half_y = 0.09;
  return viewsAround(count, seed, s);
}

}  // namespace armcal::test
