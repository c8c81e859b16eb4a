// A representative report for the HTML and browser tests: every plot type, tables, thumbnails.
#pragma once

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "armcal/report/html_report.hpp"
#include "armcal/report/plot3d.hpp"

namespace armcal::test {

/// A synthetic "detection overlay": grey checker texture with green marker outlines and red corners.
inline cv::Mat sampleOverlay(int width, int height, int seed) {
  cv::Mat img(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const bool dark = ((x / 64) + (y / 64)) % 2 == 0;
      img.at<cv::Vec3b>(y, x) = dark ? cv::Vec3b(70, 70, 70) : cv::Vec3b(200, 200, 200);
    }
  }
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> ux(80, width - 80), uy(80, height - 80);
  for (int k = 0; k < 4; ++k) {
    const cv::Point c(ux(rng), uy(rng));
    cv::rectangle(img, c - cv::Point(50, 50), c + cv::Point(50, 50), cv::Scalar(0, 200, 0), 6);
    cv::circle(img, c - cv::Point(50, 50), 9, cv::Scalar(0, 0, 230), cv::FILLED);
  }
  return img;
}

/// The sample report (7 figures, 3 tables, 3 thumbnails).
inline Report sampleReport() {
  using namespace armcal::plot;
  Report r("armcal run — sample arm calibration report");
  r.meta("date", "2026-12-13 00:00 UTC").meta("input", "synthetic data (tests/report)").meta("armcal", "0.1.0");
  r.section("Camera calibration");
  r.paragraph("Twelve synthetic views of a 6 × 8 chessboard; reprojection errors are in pixels.");
  Table intr("Camera intrinsics");
  intr.addColumn("parameter").addColumn("estimate", "px", 2).addColumn("σ", "px", 3).addColumn("truth", "px", 2);
  intr.addRow({std::string("fx"), 7566.21, 0.84, 7567.0});
  intr.addRow({std::string("fy"), 7565.87, 0.83, 7567.0});
  intr.addRow({std::string("cx"), 1227.4, 1.12, 1224.0});
  intr.addRow({std::string("cy"), 1021.9, 1.05, 1024.0});
  intr.addNote("σ: one standard deviation from the final Jacobian.");
  r.table(intr, "intrinsics");
  std::vector<double> view, rms, worst;
  for (int i = 1; i <= 12; ++i) {
    view.push_back(i);
    rms.push_back(0.18 + 0.05 * std::sin(i));
    worst.push_back(0.55 + 0.15 * std::cos(0.7 * i));
  }
  Figure f1("Reprojection error per view");
  f1.xLabel("view").yLabel("reprojection error", "px").yFromZero();
  f1.line("RMS", view, rms, Style().withMarker(Marker::kCircle));
  f1.line("worst", view, worst, Style().withMarker(Marker::kSquare).withDash(Dash::kDashed));
  r.figure(f1, "reprojection", "RMS and worst corner reprojection error per view.");
  std::vector<double> u, v, du, dv, all;
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.15);
  for (int i = 0; i < 12; ++i) {
    for (int j = 0; j < 10; ++j) {
      u.push_back(120 + 200 * i);
      v.push_back(110 + 200 * j);
      const double ru = (u.back() - 1224) / 1224.0, rv = (v.back() - 1024) / 1024.0;
      du.push_back(0.25 * ru * (ru * ru + rv * rv) + n(rng));
      dv.push_back(0.25 * rv * (ru * ru + rv * rv) + n(rng));
      all.push_back(du.back());
      all.push_back(dv.back());
    }
  }
  r.subsection("Residuals");
  Figure f2("Residuals over the image", 760, 660);
  f2.imageAxes(2448, 2048).quiver("residual", u, v, du, dv);
  r.figure(f2, "residuals-image", "Reprojection residuals at each corner, magnified.");
  Figure f3("Residual distribution");
  f3.xLabel("residual component", "px").histogram("u and v residuals", all);
  r.figure(f3, "residuals-hist");
  r.callout(Callout::kSuccess, "Calibration RMS 0.19 px is below the 0.5 px acceptance limit.");

  r.section("Marker maps");
  Figure f4("Marker distances vs truth");
  f4.yLabel("distance", "cm");
  f4.bars({"14–15", "14–16", "14–17", "15–18", "16–19"},
          {{"truth", {9.45, 18.90, 11.35, 11.35, 11.35}, {}}, {"measured", {9.43, 18.94, 11.31, 11.38, 11.36}, {}}},
          true, 2);
  r.figure(f4, "map-distances");
  for (int k = 0; k < 3; ++k) {
    r.image(sampleOverlay(1224, 1024, k), "overlay-" + std::to_string(k + 1),
            "view " + std::to_string(k + 1) + ": detected markers");
  }

  r.section("Arm kinematics");
  Scene3d scene(View3d::fromDegrees(-55, 22));
  std::vector<Eigen::Vector3d> cam_map, cam_fk, cam_nom;
  for (int p = 0; p < 6; ++p) {
    const double a = 0.3 * p;
    std::vector<Eigen::Vector3d> arm = {{0, 0, 0},
                                        {0, 0, 0.33},
                                        {0.26 * std::cos(a), 0.26 * std::sin(a), 0.52},
                                        {0.42 * std::cos(a), 0.42 * std::sin(a), 0.46}};
    scene.polyline(p == 0 ? "arm (calibrated FK)" : "", arm,
                   Style().withColor(Color::hex(0x888888)).withWidth(2.2).withMarker(Marker::kCircle, 5));
    cam_fk.push_back(arm.back());
    cam_map.push_back(arm.back() + Eigen::Vector3d(0.002, -0.001, 0.0015));
    cam_nom.push_back(arm.back() + Eigen::Vector3d(0.012, 0.008, -0.01));
  }
  scene.points("camera (marker map)", cam_map, Style().withColor(paletteColor(0)).withMarker(Marker::kCircle, 8));
  scene.points("camera (nominal FK)", cam_nom, Style().withColor(paletteColor(1)).withMarker(Marker::kCross, 8));
  scene.points("camera (calibrated FK)", cam_fk, Style().withColor(paletteColor(2)).withMarker(Marker::kPlus, 9));
  scene.groundGrid();
  r.figure(scene.toFigure("Arm poses and camera positions"), "arm-3d");
  Table dh("Identified DH parameters");
  dh.addColumn("joint")
      .addColumn("a", "mm", 2)
      .addColumn("σ(a)", "mm", 2)
      .addColumn("b", "mm", 2)
      .addColumn("α", "deg", 3);
  dh.addRow({std::string("1"), 0.12, 0.05, 330.4, 90.012});
  dh.addRow({std::string("2"), 259.7, 0.09, 0.31, 0.004});
  dh.addRow({std::string("3"), 160.2, 0.11, -0.2, 89.97});
  r.table(dh, "dh");
  Figure f6("Parameter estimates vs truth");
  f6.xLabel("deviation from nominal", "mm");
  f6.estimates({"a1", "b1", "a2", "b2", "a3", "b3"}, {0.12, 0.4, -0.3, 0.31, 0.2, -0.2},
               {0.05, 0.1, 0.09, 0.08, 0.11, 0.1}, {0.1, 0.45, -0.25, 0.3, 0.15, -0.1});
  r.figure(f6, "estimates");
  Figure f7("Estimated vs read joint angles", 620, 520);
  std::vector<double> read, est, sd;
  for (int i = 0; i < 9; ++i) {
    read.push_back(-80 + 20 * i);
    est.push_back(read.back() + 0.4 * std::sin(i));
    sd.push_back(0.3 + 0.05 * i);
  }
  f7.xLabel("read from the controller", "deg").yLabel("estimated from images", "deg").equalAspect();
  f7.referenceLine("y = x", 0.0, 1.0);
  f7.errorBars("joint 2 ± σ", read, est, sd);
  r.figure(f7, "joint-angles");
  Table summary("Summary");
  summary.addColumn("quantity").addColumn("value").addColumn("unit");
  summary.addRow({std::string("camera position RMS, nominal FK"), 14.2, std::string("mm")});
  summary.addRow({std::string("camera position RMS, calibrated FK"), 2.1, std::string("mm")});
  r.table(summary);
  return r;
}

}  // namespace armcal::test
