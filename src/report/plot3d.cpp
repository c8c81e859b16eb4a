#include "armcal/report/plot3d.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "armcal/core/units.hpp"
#include "armcal/report/nice_ticks.hpp"

namespace armcal::plot {

View3d View3d::fromDegrees(double azimuth_deg, double elevation_deg) {
  return {units::radiansFromDegrees(azimuth_deg), units::radiansFromDegrees(elevation_deg)};
}

View3d View3d::perspective(const Eigen::Vector3d& c, double d) const {
  View3d v = *this;
  v.center = c;
  v.distance = d;
  return v;
}

Eigen::Vector2d View3d::project(const Eigen::Vector3d& p) const {
  const double ca = std::cos(azimuth), sa = std::sin(azimuth);
  const double ce = std::cos(elevation), se = std::sin(elevation);
  const Eigen::Vector3d right(-sa, ca, 0.0);
  const Eigen::Vector3d up(-se * ca, -se * sa, ce);
  if (distance <= 0) return {right.dot(p), up.dot(p)};
  const Eigen::Vector3d d = p - center;
  const double k = distance / std::max(1e-6, distance - depth(p));
  return {right.dot(d) * k, up.dot(d) * k};
}

double View3d::depth(const Eigen::Vector3d& p) const { return towardViewer().dot(p - center); }

Eigen::Vector3d View3d::towardViewer() const {
  return {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation)};
}

Scene3d::Scene3d(View3d view) : view_(view) {}

Scene3d& Scene3d::polyline(const std::string& name, const std::vector<Eigen::Vector3d>& p, Style style) {
  items_.push_back({Item::kLine, name, p, {}, style});
  return *this;
}

Scene3d& Scene3d::points(const std::string& name, const std::vector<Eigen::Vector3d>& p, Style style) {
  if (style.marker == Marker::kNone) style.marker = Marker::kCircle;
  items_.push_back({Item::kPoints, name, p, {}, style});
  return *this;
}

Scene3d& Scene3d::segments(const std::string& name, const std::vector<Eigen::Vector3d>& a,
                           const std::vector<Eigen::Vector3d>& b, Style style) {
  if (a.size() != b.size()) {
    throw std::invalid_argument("Scene3d::segments '" + name + "': " + std::to_string(a.size()) + " start points but " +
                                std::to_string(b.size()) + " end points");
  }
  items_.push_back({Item::kSegments, name, a, b, style});
  return *this;
}

Scene3d& Scene3d::frame(const Pose& world_T_frame, double axis_length) {
  const Eigen::Vector3d o = world_T_frame.translation();
  const Color colors[3] = {Color::hex(0xCC3311), Color::hex(0x228833), Color::hex(0x0055CC)};
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d tip = o + axis_length * world_T_frame.linear().col(k);
    items_.push_back({Item::kLine, "", {o, tip}, {}, Style().withColor(colors[k]).withWidth(1.6)});
  }
  return *this;
}

Scene3d& Scene3d::stroke(const Eigen::Vector3d& a, const Eigen::Vector3d& b, Style style) {
  items_.push_back({Item::kStroke, "", {a, b}, {}, style});
  return *this;
}

Scene3d& Scene3d::polygon(const std::string& name, const std::vector<Eigen::Vector3d>& p, Style style) {
  items_.push_back({Item::kPolygon, name, p, {}, style});
  return *this;
}

Scene3d& Scene3d::groundGrid(double z) {
  grid_ = true;
  grid_z_ = z;
  return *this;
}

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// Page coordinates of world points appended to x, y (NaN for a non-finite point: a break).
void projectAll(const View3d& view, const std::vector<Eigen::Vector3d>& pts, std::vector<double>& x,
                std::vector<double>& y) {
  for (const Eigen::Vector3d& p : pts) {
    if (!p.allFinite()) {
      x.push_back(kNan);
      y.push_back(kNan);
      continue;
    }
    const Eigen::Vector2d q = view.project(p);
    x.push_back(q.x());
    y.push_back(q.y());
  }
}

}  // namespace

void Scene3d::addGroundGrid(Figure& f) const {
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  for (const Item& it : items_) {
    for (const auto* v : {&it.p, &it.q}) {
      for (const Eigen::Vector3d& p : *v) {
        if (!p.allFinite()) continue;
        xmin = std::min(xmin, p.x());
        xmax = std::max(xmax, p.x());
        ymin = std::min(ymin, p.y());
        ymax = std::max(ymax, p.y());
      }
    }
  }
  if (!(xmin <= xmax)) return;
  const NiceTicks tx = niceTicks(xmin, xmax, 6), ty = niceTicks(ymin, ymax, 6);
  const double step = std::max(tx.step, ty.step);
  const double x0 = std::floor(tx.lo / step) * step, x1 = std::ceil(tx.hi / step) * step;
  const double y0 = std::floor(ty.lo / step) * step, y1 = std::ceil(ty.hi / step) * step;
  std::vector<double> gx, gy;
  auto seg = [&](Eigen::Vector3d a, Eigen::Vector3d b) {
    projectAll(view_, {a, b}, gx, gy);
    gx.push_back(kNan);
    gy.push_back(kNan);
  };
  for (double x = x0; x <= x1 + 1e-9 * step; x += step) seg({x, y0, grid_z_}, {x, y1, grid_z_});
  for (double y = y0; y <= y1 + 1e-9 * step; y += step) seg({x0, y, grid_z_}, {x1, y, grid_z_});
  f.line("", gx, gy, Style().withColor(Color::hex(0xD8D8D8)).withWidth(0.8));
}

void Scene3d::addPolygonsAndStrokes(Figure& f) const {
  for (const Item& it : items_) {
    if (it.kind != Item::kPolygon) continue;
    std::vector<double> x, y;
    projectAll(view_, it.p, x, y);
    f.polygon(it.name, x, y, it.style);
  }
  std::vector<const Item*> strokes;
  for (const Item& it : items_)
    if (it.kind == Item::kStroke) strokes.push_back(&it);
  std::stable_sort(strokes.begin(), strokes.end(), [&](const Item* a, const Item* b) {
    return view_.depth(0.5 * (a->p[0] + a->p[1])) < view_.depth(0.5 * (b->p[0] + b->p[1]));
  });
  for (const Item* it : strokes) {
    std::vector<double> x, y;
    projectAll(view_, it->p, x, y);
    f.line("", x, y, it->style);
  }
}

Figure Scene3d::toFigure(const std::string& title, const std::string& unit, int width_px, int height_px) const {
  Figure f(title, width_px, height_px);
  f.equalAspect().hideAxes().grid(false).scaleBar(unit);
  if (grid_) addGroundGrid(f);
  addPolygonsAndStrokes(f);
  for (const Item& it : items_) {
    if (it.kind == Item::kPolygon || it.kind == Item::kStroke) continue;
    std::vector<double> x, y;
    if (it.kind == Item::kSegments) {
      for (std::size_t i = 0; i < it.p.size(); ++i) {
        projectAll(view_, {it.p[i], it.q[i]}, x, y);
        x.push_back(kNan);
        y.push_back(kNan);
      }
      f.line(it.name, x, y, it.style);
    } else {
      projectAll(view_, it.p, x, y);
      if (it.kind == Item::kLine)
        f.line(it.name, x, y, it.style);
      else
        f.scatter(it.name, x, y, it.style);
    }
  }
  std::array<std::array<double, 2>, 3> dirs;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d d = view_.project(Eigen::Vector3d::Unit(k));
    dirs[k] = {d.x(), d.y()};
  }
  f.axesTriad(dirs);
  return f;
}

}  // namespace armcal::plot
