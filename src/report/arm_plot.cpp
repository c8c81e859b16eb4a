#include "armcal/report/arm_plot.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>

#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"

namespace armcal {

namespace {

struct Segment {
  Eigen::Vector3d a, b;
  double width;
  double r, g, bl;
};

struct Scene {
  std::vector<Segment> lines;
  std::vector<Eigen::Vector3d> joints;
  std::vector<Eigen::Vector3d> targets;
  Eigen::Vector3d ee = Eigen::Vector3d::Zero();
};

Scene buildScene(const RobotModel& m, const Eigen::VectorXd& q, const std::vector<Eigen::Vector3d>& targets,
                 double triad) {
  RobotData data(m);
  forwardKinematics(m, data, q);
  Scene s;
  s.targets = targets;
  const auto& F = data.base_T_frame;
  for (int i = 0; i < m.dof() && !m.isDh(); ++i) {
    // Joint origins: straight links between the joint frames, the joint on its own axis.
    const Pose ax = i + 1 < m.dof() ? F[i + 1] : Pose(F.back() * m.n_T_ee.inverse());
    s.lines.push_back({F[i].translation(), ax.translation(), 6.0, 0.35, 0.38, 0.45});
    s.joints.push_back(ax.translation());
    const Eigen::Vector3d z = ax.linear() * m.joints[i].axis * 0.012;
    s.lines.push_back({ax.translation() - z, ax.translation() + z, 3.0, 0.9, 0.55, 0.1});
    if (i + 1 == m.dof()) s.lines.push_back({ax.translation(), F.back().translation(), 6.0, 0.35, 0.38, 0.45});
  }
  for (int i = 0; i < m.dof() && m.isDh(); ++i) {
    const Pose& prev = F[i];
    const Pose& next = F[i + 1];
    const DhJoint& j = m.joints[i];
    const double b = j.type == JointType::kRevolute ? j.b : j.b + q[i];
    Eigen::Vector3d mid;
    if (m.convention == DhConvention::kStandard) {
      mid = prev.translation() + b * prev.linear().col(2);  // along z_{i-1}, then along x_i
    } else {
      mid = prev.translation() + j.a * prev.linear().col(0);  // along x_{i-1}, then along z_i
    }
    s.lines.push_back({prev.translation(), mid, 6.0, 0.35, 0.38, 0.45});
    s.lines.push_back({mid, next.translation(), 6.0, 0.35, 0.38, 0.45});
    // Joint i+1 sits on the axis z of frame i (standard) or frame i+1 (modified).
    const Pose& ax = m.convention == DhConvention::kStandard ? prev : next;
    s.joints.push_back(ax.translation());
    const Eigen::Vector3d z = ax.linear().col(2) * 0.012;
    s.lines.push_back({ax.translation() - z, ax.translation() + z, 3.0, 0.9, 0.55, 0.1});
  }
  const Pose tool = F.back() * m.ee_T_tool;
  if (!m.ee_T_tool.isApprox(Pose::Identity())) {
    s.lines.push_back({F.back().translation(), tool.translation(), 3.0, 0.5, 0.5, 0.5});
  }
  s.ee = F.back().translation();
  if (triad > 0) {
    std::vector<Pose> frames(F.begin(), F.end());
    if (!m.ee_T_tool.isApprox(Pose::Identity())) frames.push_back(tool);
    for (const Pose& T : frames) {
      for (int k = 0; k < 3; ++k) {
        s.lines.push_back({T.translation(), T.translation() + triad * T.linear().col(k), 1.6, k == 0 ? 0.85 : 0.1,
                           k == 1 ? 0.65 : 0.1, k == 2 ? 0.9 : 0.1});
      }
    }
  }
  return s;
}

struct Camera {
  Eigen::Vector3d right, up, back, center;
  double dist = 1.0;
  bool perspective = false;
  Eigen::Vector3d project(const Eigen::Vector3d& p) const {  // (x, y, depth toward viewer)
    const Eigen::Vector3d d = p - center;
    double x = d.dot(right), y = d.dot(up);
    const double z = d.dot(back);
    if (perspective) {
      const double k = dist / std::max(1e-6, dist - z);
      x *= k;
      y *= k;
    }
    return {x, y, z};
  }
};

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
  std::vector<Scene> scenes;
  for (std::size_t i = 0; i < configurations.size(); ++i) {
    checkJointVector(model, configurations[i].q, "configuration " + std::to_string(i + 1));
    scenes.push_back(buildScene(model, configurations[i].q, targets, o.triad_length));
  }
  for (const Eigen::Vector3d& t : targets) {
    if (!t.allFinite()) throw InputError("plot-arm: target point is not finite");
  }
  checkWritable(path, policy);

  // Common camera and scale for all panels: fit every point (and the base plate) of every scene.
  Camera cam;
  const double ca = std::cos(o.view_azimuth), sa = std::sin(o.view_azimuth);
  const double ce = std::cos(o.view_elevation), se = std::sin(o.view_elevation);
  cam.back = Eigen::Vector3d(ce * ca, ce * sa, se);
  cam.right = Eigen::Vector3d(-sa, ca, 0);
  cam.up = cam.back.cross(cam.right);
  std::vector<Eigen::Vector3d> pts;
  double reach = 0.05;
  for (const Scene& s : scenes) {
    for (const Segment& l : s.lines) pts.push_back(l.a), pts.push_back(l.b);
    for (const auto& t : s.targets) pts.push_back(t);
  }
  for (const auto& p : pts) reach = std::max(reach, std::hypot(p.x(), p.y()));
  const double plate = 0.25 * reach;
  for (double x : {-plate, plate})
    for (double y : {-plate, plate}) pts.emplace_back(x, y, 0);
  Eigen::Vector3d lo = pts[0], hi = pts[0];
  for (const auto& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  cam.center = 0.5 * (lo + hi);
  cam.dist = 3.0 * (hi - lo).norm() + 1e-3;
  cam.perspective = o.perspective;
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (const auto& p : pts) {
    const Eigen::Vector3d s = cam.project(p);
    xmin = std::min(xmin, s.x()), xmax = std::max(xmax, s.x());
    ymin = std::min(ymin, s.y()), ymax = std::max(ymax, s.y());
  }
  const int W = o.panel_width, H = o.panel_height;
  const double title_h = o.title.empty() ? 0 : 28, caption_h = 40, margin = 24;
  const double scale = std::min((W - 2 * margin) / std::max(1e-9, xmax - xmin),
                                (H - caption_h - 2 * margin) / std::max(1e-9, ymax - ymin));
  const int total_w = W * static_cast<int>(scenes.size());
  const int total_h = H + static_cast<int>(title_h);

  auto draw = [&](cairo_t* cr) {
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    if (!o.title.empty()) {
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_set_font_size(cr, 16);
      cairo_move_to(cr, 10, 20);
      cairo_show_text(cr, o.title.c_str());
    }
    for (std::size_t k = 0; k < scenes.size(); ++k) {
      const double ox = W * static_cast<double>(k), oy = title_h;
      auto toPx = [&](const Eigen::Vector3d& p) {
        const Eigen::Vector3d s = cam.project(p);
        return Eigen::Vector2d(ox + margin + (s.x() - xmin) * scale, oy + margin + (ymax - s.y()) * scale);
      };
      // Panel frame.
      cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
      cairo_set_line_width(cr, 1);
      cairo_rectangle(cr, ox + 0.5, oy + 0.5, W - 1, H - 1);
      cairo_stroke(cr);
      // Base plate and base axes.
      cairo_set_source_rgba(cr, 0.6, 0.6, 0.6, 0.35);
      const Eigen::Vector2d c0 = toPx({-plate, -plate, 0}), c1 = toPx({plate, -plate, 0}), c2 = toPx({plate, plate, 0}),
                            c3 = toPx({-plate, plate, 0});
      cairo_move_to(cr, c0.x(), c0.y());
      cairo_line_to(cr, c1.x(), c1.y());
      cairo_line_to(cr, c2.x(), c2.y());
      cairo_line_to(cr, c3.x(), c3.y());
      cairo_close_path(cr);
      cairo_fill(cr);
      // Lines, far ones first.
      std::vector<const Segment*> order;
      for (const Segment& l : scenes[k].lines) order.push_back(&l);
      std::stable_sort(order.begin(), order.end(), [&](const Segment* a, const Segment* b) {
        return cam.project(0.5 * (a->a + a->b)).z() < cam.project(0.5 * (b->a + b->b)).z();
      });
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      for (const Segment* l : order) {
        const Eigen::Vector2d a = toPx(l->a), b = toPx(l->b);
        cairo_set_source_rgb(cr, l->r, l->g, l->bl);
        cairo_set_line_width(cr, l->width);
        cairo_move_to(cr, a.x(), a.y());
        cairo_line_to(cr, b.x(), b.y());
        cairo_stroke(cr);
      }
      for (const auto& jp : scenes[k].joints) {
        const Eigen::Vector2d p = toPx(jp);
        cairo_set_source_rgb(cr, 0.95, 0.6, 0.1);
        cairo_arc(cr, p.x(), p.y(), 5.5, 0, 2 * M_PI);
        cairo_fill_preserve(cr);
        cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
        cairo_set_line_width(cr, 1);
        cairo_stroke(cr);
      }
      const Eigen::Vector2d e = toPx(scenes[k].ee);
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      cairo_arc(cr, e.x(), e.y(), 3.5, 0, 2 * M_PI);
      cairo_fill(cr);
      for (const auto& t : scenes[k].targets) {
        const Eigen::Vector2d p = toPx(t);
        cairo_set_source_rgb(cr, 0.85, 0.0, 0.6);
        cairo_set_line_width(cr, 2);
        cairo_move_to(cr, p.x() - 7, p.y() - 7);
        cairo_line_to(cr, p.x() + 7, p.y() + 7);
        cairo_move_to(cr, p.x() - 7, p.y() + 7);
        cairo_line_to(cr, p.x() + 7, p.y() - 7);
        cairo_stroke(cr);
      }
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_set_font_size(cr, 13);
      cairo_move_to(cr, ox + 10, oy + H - caption_h + 18);
      cairo_show_text(cr, configurations[k].caption.c_str());
    }
    // Legend.
    cairo_set_font_size(cr, 11);
    cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    const std::string legend =
        std::string(o.perspective ? "perspective" : "orthographic") + " view, azimuth " +
        std::to_string(static_cast<int>(std::lround(units::degreesFromRadians(o.view_azimuth)))) + " deg, elevation " +
        std::to_string(static_cast<int>(std::lround(units::degreesFromRadians(o.view_elevation)))) +
        " deg; frames x red, y green, z blue; targets x magenta";
    cairo_move_to(cr, 10, total_h - 6);
    cairo_show_text(cr, legend.c_str());
  };

  writeAtomically(
      path,
      [&](const std::filesystem::path& tmp) {
        cairo_surface_t* surface = ext == ".svg" ? cairo_svg_surface_create(tmp.string().c_str(), total_w, total_h)
                                                 : cairo_image_surface_create(CAIRO_FORMAT_ARGB32, total_w, total_h);
        cairo_t* cr = cairo_create(surface);
        draw(cr);
        cairo_destroy(cr);
        cairo_status_t st = CAIRO_STATUS_SUCCESS;
        if (ext == ".png") st = cairo_surface_write_to_png(surface, tmp.string().c_str());
        cairo_surface_finish(surface);
        if (st == CAIRO_STATUS_SUCCESS) st = cairo_surface_status(surface);
        cairo_surface_destroy(surface);
        if (st != CAIRO_STATUS_SUCCESS) {
          throw InputError(path.string() + ": cairo could not write the drawing: " + cairo_status_to_string(st));
        }
      },
      policy);
}

}  // namespace armcal
