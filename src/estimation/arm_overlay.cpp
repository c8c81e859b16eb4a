#include "armcal/estimation/arm_overlay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "armcal/core/units.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"

namespace armcal {

namespace {

cv::Point toPoint(const Eigen::Vector2d& q) {
  return {static_cast<int>(std::lround(q.x())), static_cast<int>(std::lround(q.y()))};
}

bool projectIfVisible(const CameraModel& cam, const Pose& cam_T_x, const Eigen::Vector3d& x_p, Eigen::Vector2d& q) {
  const Eigen::Vector3d c = cam_T_x * x_p;
  if (c.z() <= 1e-3) return false;
  // Keep to the field where the distortion polynomial is meaningful (a little beyond the image).
  const double xn = c.x() / c.z(), yn = c.y() / c.z();
  const double lim_x = 1.2 * std::max(cam.cx, cam.width - cam.cx) / cam.fx;
  const double lim_y = 1.2 * std::max(cam.cy, cam.height - cam.cy) / cam.fy;
  if (std::abs(xn) > lim_x || std::abs(yn) > lim_y) return false;
  q = cam.project(c);
  return true;
}

}  // namespace

cv::Mat drawTrackingOverlay(const cv::Mat& image, const CameraOnArm& setup, const TrackedFrame& frame,
                            const OverlayOptions& o) {
  cv::Mat bgr;
  if (image.channels() == 1) {
    cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  } else {
    bgr = image.clone();
  }
  const CameraModel& cam = setup.camera;
  const double scale = std::max(1.0, bgr.cols / 640.0);
  const int thick = std::max(1, static_cast<int>(std::lround(1.5 * scale)));
  const double font = 0.5 * scale;
  const JointEstimate& e = frame.estimate;

  if (o.markers) {
    const cv::Scalar colour = frame.hinted ? cv::Scalar(0, 220, 255) : cv::Scalar(0, 220, 0);
    for (const MarkerDetection& d : frame.detections.markers) {
      std::vector<cv::Point> poly;
      for (const auto& c : d.corners_px) poly.push_back(toPoint(c));
      cv::polylines(bgr, poly, true, colour, thick, cv::LINE_AA);
      cv::circle(bgr, poly[0], 3 * thick, colour, -1, cv::LINE_AA);
      cv::putText(bgr, std::to_string(d.id), poly[0] + cv::Point(4 * thick, -4 * thick), cv::FONT_HERSHEY_SIMPLEX, font,
                  colour, thick, cv::LINE_AA);
    }
  }
  const bool have_pose = e.status != EstimateStatus::kMapNotFound && !e.map_pose.used_ids.empty();
  if (o.map_axes && have_pose) {
    Eigen::Vector2d o0, ax;
    if (projectIfVisible(cam, e.map_pose.cam_T_map, Eigen::Vector3d::Zero(), o0)) {
      const cv::Scalar colours[3] = {{0, 0, 255}, {0, 255, 0}, {255, 0, 0}};
      for (int k = 0; k < 3; ++k) {
        if (projectIfVisible(cam, e.map_pose.cam_T_map, o.axis_length * Eigen::Vector3d::Unit(k), ax))
          cv::arrowedLine(bgr, toPoint(o0), toPoint(ax), colours[k], 2 * thick, cv::LINE_AA, 0, 0.1);
      }
    }
  }
  if (e.status == EstimateStatus::kOk) {
    const Pose cam_T_map_q = camTMapAt(setup, e.q);
    if (o.predicted) {
      for (const MarkerPlacement& m : setup.map.markers) {
        const auto corners = setup.map.cornersInMap(static_cast<std::size_t>(setup.map.indexOf(m.id)));
        for (const auto& p : corners) {
          Eigen::Vector2d q;
          if (!projectIfVisible(cam, cam_T_map_q, p, q)) continue;
          cv::drawMarker(bgr, toPoint(q), cv::Scalar(255, 0, 255), cv::MARKER_CROSS, 8 * thick, thick, cv::LINE_AA);
        }
      }
    }
    if (o.arm) {
      RobotData data(setup.robot);
      forwardKinematics(setup.robot, data, e.q);
      const Pose cam_T_base = cam_T_map_q * setup.base_T_map.inverse();
      // In the image, where the arm's frames are in front of the camera.
      Eigen::Vector2d prev_q;
      bool prev_ok = false;
      for (const Pose& base_T_i : data.base_T_frame) {
        Eigen::Vector2d q;
        const bool ok = projectIfVisible(cam, cam_T_base, base_T_i.translation(), q);
        if (ok && prev_ok) cv::line(bgr, toPoint(prev_q), toPoint(q), cv::Scalar(255, 255, 0), 2 * thick, cv::LINE_AA);
        if (ok) {
          cv::circle(bgr, toPoint(q), 4 * thick, cv::Scalar(255, 255, 0), -1, cv::LINE_AA);
          const cv::Scalar colours[3] = {{0, 0, 255}, {0, 255, 0}, {255, 0, 0}};
          for (int k = 0; k < 3; ++k) {
            Eigen::Vector2d a;
            if (projectIfVisible(cam, cam_T_base, base_T_i * (o.triad_length * Eigen::Vector3d::Unit(k)), a))
              cv::line(bgr, toPoint(q), toPoint(a), colours[k], thick, cv::LINE_AA);
          }
        }
        prev_q = q;
        prev_ok = ok;
      }
      // Inset: side view in the arm's vertical plane (horizontal distance from the base axis vs z).
      const int box = std::min(bgr.cols, bgr.rows) / 4;
      const cv::Rect inset(thick * 4, thick * 4 + static_cast<int>(30 * scale), box, box);
      cv::Mat roi = bgr(inset);
      roi.convertTo(roi, -1, 0.3);
      cv::rectangle(bgr, inset, cv::Scalar(200, 200, 200), thick);
      double reach = 0;
      for (const Pose& T : data.base_T_frame) reach = std::max(reach, T.translation().norm());
      reach = std::max(reach, 0.05) * 1.1;
      const double azimuth =
          std::atan2(data.base_T_frame.back().translation().y(), data.base_T_frame.back().translation().x());
      const Eigen::Vector2d dir(std::cos(azimuth), std::sin(azimuth));
      auto side = [&](const Eigen::Vector3d& p) {
        const double h = dir.dot(p.head<2>());
        const double px = inset.x + box * (0.5 + 0.5 * h / reach);
        const double py = inset.y + box * (0.5 - 0.5 * p.z() / reach);
        return cv::Point(static_cast<int>(px), static_cast<int>(py));
      };
      cv::line(bgr, side({-reach * dir.x(), -reach * dir.y(), 0}), side({reach * dir.x(), reach * dir.y(), 0}),
               cv::Scalar(120, 120, 120), thick);
      for (std::size_t i = 1; i < data.base_T_frame.size(); ++i)
        cv::line(bgr, side(data.base_T_frame[i - 1].translation()), side(data.base_T_frame[i].translation()),
                 cv::Scalar(255, 255, 0), 2 * thick, cv::LINE_AA);
      for (const Pose& T : data.base_T_frame)
        cv::circle(bgr, side(T.translation()), 3 * thick, cv::Scalar(0, 200, 255), -1);
    }
  }
  if (o.text) {
    char buf[512];
    int len = std::snprintf(buf, sizeof buf, "frame %zu  t %.3f s  %s", frame.index, frame.timestamp_s,
                            toString(e.status).c_str());
    if (e.status == EstimateStatus::kOk) {
      for (int i = 0; i < e.q.size() && len < 400; ++i)
        len += std::snprintf(buf + len, sizeof buf - len, "  q%d %.2f", i + 1, units::degreesFromRadians(e.q[i]));
      len += std::snprintf(buf + len, sizeof buf - len, " deg");
    }
    cv::putText(bgr, buf, cv::Point(thick * 4, static_cast<int>(24 * scale)), cv::FONT_HERSHEY_SIMPLEX, font,
                cv::Scalar(0, 0, 0), 3 * thick, cv::LINE_AA);
    cv::putText(bgr, buf, cv::Point(thick * 4, static_cast<int>(24 * scale)), cv::FONT_HERSHEY_SIMPLEX, font,
                cv::Scalar(255, 255, 255), thick, cv::LINE_AA);
  }
  return bgr;
}

}  // namespace armcal
