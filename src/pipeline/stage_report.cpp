// Stage report: report.html, report.md, tables/*.csv and report.xlsx from the stages' results.
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <ctime>
#include <map>
#include <optional>

#include "armcal/calibration/dataset.hpp"
#include "armcal/calibration/hand_eye_file.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/json_document.hpp"
#include "armcal/core/units.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/pipeline/stage_stamp.hpp"
#include "armcal/report/calibration_report.hpp"
#include "armcal/report/fk_check_report.hpp"
#include "armcal/report/html_report.hpp"
#include "armcal/report/identification_report.hpp"
#include "armcal/report/ik_targets_report.hpp"
#include "armcal/report/kinematics_report.hpp"
#include "armcal/report/plot3d.hpp"
#include "armcal/report/validation_report.hpp"
#include "armcal/report/verdict.hpp"
#include "stages.hpp"

namespace armcal::pipeline_detail {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using armcal::units::kDegPerRad;
using armcal::units::kMmPerM;
constexpr double kCm = 100.0;

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

Eigen::Vector3d vec3(const json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

/// One graded part of the run: the number, its grade and what it says.
struct PartVerdict {
  std::string part;
  Grade grade = Grade::kNotChecked;
  std::string measured;
  std::string threshold;
};

Callout calloutOf(Grade g) {
  switch (g) {
    case Grade::kGood:
      return Callout::kSuccess;
    case Grade::kCheck:
      return Callout::kWarning;
    case Grade::kPoor:
      return Callout::kError;
    case Grade::kNotChecked:
      break;
  }
  return Callout::kInfo;
}

PartVerdict graded(const std::string& part, double value, const GradeThresholds& t, const std::string& measured) {
  return {part, gradeOf(value, t), measured, thresholdText(t)};
}

/// RMS of estimate − reading over every joint of every `ok` estimate [deg]; NaN when none.
double jointsVsReadingRmsDeg(const json& est) {
  double sum2 = 0;
  int n = 0;
  for (const auto& s : est.at("estimates")) {
    if (s.at("status") != "ok") continue;
    const auto q = s.at("q").get<std::vector<double>>(), qr = s.at("reading").get<std::vector<double>>();
    for (std::size_t j = 0; j < q.size() && j < qr.size(); ++j) {
      const double d = std::remainder(q[j] - qr[j], 2 * M_PI) * kDegPerRad;
      sum2 += d * d;
      ++n;
    }
  }
  return n ? std::sqrt(sum2 / n) : std::nan("");
}

// The camera stage's result: its camera and, when it calibrated, its calibration report.
struct StageCameraResult {
  CameraModel camera;
  std::optional<CalibrationReportFile> calibration;
};

StageCameraResult readStageCamera(const Context& c) {
  StageCameraResult r{stageCamera(c), std::nullopt};
  if (c.cfg.camera.calibrate()) r.calibration = readCalibrationReport(c.stageDir("camera") / kCalibrationReportFile);
  return r;
}

std::vector<PartVerdict> verdicts(const Context& c, const StageCameraResult& cam, const json& val, const json& id,
                                  const json& est) {
  std::vector<PartVerdict> v;
  if (!cam.calibration) {
    v.push_back({"camera", Grade::kNotChecked,
                 "taken from " + c.cfg.camera.file.filename().string() + " (not calibrated in this run)",
                 thresholdText(kCameraRmsPx)});
  } else {
    const double rms = cam.calibration->result.rms_px;
    v.push_back(graded("camera", rms, kCameraRmsPx, "calibration RMS " + fmt("%.3f px", rms)));
  }
  const double worst = std::max(val.at("horizontal").at("percent_error").get<double>(),
                                val.at("vertical").at("percent_error").get<double>());
  v.push_back(graded("map", std::abs(worst), kMapDistancePercent, "marker distances off by " + fmt("%.2f %%", worst)));
  const json& vision = id.at("sample_errors").at("vision");
  const double cal_mm = vision.at("calibrated").at("position_mean_m").get<double>() * kMmPerM;
  const double nom_mm = vision.at("nominal").at("position_mean_m").get<double>() * kMmPerM;
  v.push_back(graded("kinematics", id.at("converged").get<bool>() ? cal_mm : std::nan(""), kKinematicsPositionMm,
                     "camera position model vs vision " + fmt("%.2f mm", cal_mm) + " mean (nominal model " +
                         fmt("%.2f mm", nom_mm) + ")"));
  const double jr = jointsVsReadingRmsDeg(est);
  const json& records = est.at("estimates");
  const int ok = static_cast<int>(
      std::count_if(records.begin(), records.end(), [](const json& s) { return s.at("status") == "ok"; }));
  const int all = static_cast<int>(records.size());
  v.push_back(graded("joints", jr, kJointsVsReadingDeg,
                     "estimate − reading " + fmt("%.3f deg", jr) + " RMS, " + std::to_string(ok) + " of " +
                         std::to_string(all) + " images estimated"));
  return v;
}

/// The headline: one coloured box per part and the same as a table (report.md, xlsx).
void verdictSection(Report& rep, const std::vector<PartVerdict>& parts) {
  rep.section("Verdict");
  Grade worst = Grade::kGood;
  for (const PartVerdict& p : parts) {
    if (p.grade == Grade::kPoor || (p.grade == Grade::kCheck && worst != Grade::kPoor)) worst = p.grade;
  }
  rep.paragraph(worst == Grade::kGood    ? "Every graded part is good: the calibration can be used."
                : worst == Grade::kCheck ? "Usable, but check the parts marked 'check' in their sections below."
                                         : "Do not use this calibration before fixing the parts marked 'poor'.");
  Table t("Verdict");
  t.addColumn("part").addColumn("verdict").addColumn("measured").addColumn("thresholds");
  for (const PartVerdict& p : parts) {
    rep.callout(calloutOf(p.grade), p.part + ": " + gradeName(p.grade) + " — " + p.measured + " (" + p.threshold + ")");
    t.addRow({p.part, gradeName(p.grade), p.measured, p.threshold});
  }
  t.addNote("Thresholds and where they come from: docs/report.md (verdict).");
  rep.table(t, "verdict");
}

// σ of fx fy cx cy and the lens coefficients, as the intrinsics table lists them.
std::vector<double> intrinsicsStdDev(const CameraCalibrationResult& r) {
  std::vector<double> sd(r.std_dev.begin(), r.std_dev.end());
  if (r.camera.lens != LensModel::kBrown) {  // fx fy cx cy and every coefficient of the model
    sd.resize(4);
    sd.insert(sd.end(), r.lens_std_dev.begin(), r.lens_std_dev.end());
  }
  return sd;
}

void cameraSection(Report& rep, const Context& c, const StageCameraResult& cam) {
  rep.section("Camera calibration");
  const CameraCalibrationResult* r = cam.calibration ? &cam.calibration->result : nullptr;
  const CameraModel& m = r ? r->camera : cam.camera;
  const CameraModel* truth = cam.calibration && cam.calibration->truth ? &*cam.calibration->truth : nullptr;
  if (!r) {
    rep.paragraph("The camera was taken from " + c.cfg.camera.file.string() + " (not calibrated in this run).");
  } else {
    rep.paragraph(
        "Calibrated from chessboard images with OpenCV (Zhang's method; pinhole + k1 k2 p1 p2 k3, the paper's "
        "eqs. 2, 4–8). " +
        std::to_string(r->views_used) + " of " + std::to_string(r->views.size()) + " views used, " +
        std::to_string(r->corners_used) + " corners; corners cover " + fmt("%.0f %%", 100 * r->coverage.fraction) +
        " of the image.");
    rep.callout(r->rms_px < 0.5 ? Callout::kSuccess : Callout::kWarning,
                "RMS reprojection error " + fmt("%.3f px", r->rms_px) + ", worst residual " +
                    fmt("%.2f px", r->worst_px) + " (" + r->worst_view + "). The paper reports 0.38 px.");
    for (const auto& w : r->warnings) rep.callout(Callout::kWarning, w);
  }
  Table t("Camera intrinsics");
  t.addColumn("parameter").addColumn("estimate", "", 6);
  if (r) t.addColumn("σ", "", 6);
  if (truth) t.addColumn("truth", "", 6).addColumn("error", "", 6);
  std::vector<std::string> names = {"fx [px]", "fy [px]", "cx [px]", "cy [px]"};
  for (const auto& n : lensCoefficientNames(m.lens)) names.push_back(n);
  std::vector<double> est = {m.fx, m.fy, m.cx, m.cy};
  for (double d : m.coefficients()) est.push_back(d);
  std::vector<double> tru;
  if (truth) {
    tru = {truth->fx, truth->fy, truth->cx, truth->cy};
    for (double d : truth->coefficients()) tru.push_back(d);
  }
  const std::vector<double> sd = r ? intrinsicsStdDev(*r) : std::vector<double>{};
  names.resize(std::min(names.size(), est.size()));
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::vector<Cell> row = {names[i], est[i]};
    if (r) row.push_back(i < sd.size() ? Cell(sd[i]) : Cell());
    if (truth && i < tru.size()) row.push_back(tru[i]), row.push_back(est[i] - tru[i]);
    t.addRow(row);
  }
  t.addNote("Image " + std::to_string(m.width) + " x " + std::to_string(m.height) +
            " px. σ from OpenCV's covariance of the solve.");
  rep.table(t, "camera_intrinsics");
  if (!r) return;

  std::vector<double> x, rms, worst;
  for (std::size_t i = 0; i < r->views.size(); ++i) {
    if (!r->views[i].used) continue;
    x.push_back(static_cast<double>(i));
    rms.push_back(r->views[i].rms_px);
    worst.push_back(r->views[i].worst_px);
  }
  plot::Figure f("Reprojection error per view");
  f.xLabel("view (index in input order)").yLabel("reprojection error", "px").yFromZero();
  f.line("RMS", x, rms, plot::Style().withMarker(plot::Marker::kCircle));
  f.line("worst corner", x, worst, plot::Style().withDash(plot::Dash::kDashed).withMarker(plot::Marker::kSquare, 5));
  rep.figure(f, "reprojection_per_view",
             "RMS (solid) and worst (dashed) corner reprojection error of every used view.");

  // Every used corner's residual at its pixel: [u, v, du, dv] px, views in input order.
  std::vector<std::array<double, 4>> res;
  for (const ViewReport& v : r->views) {
    for (std::size_t k = 0; k < v.corners_px.size(); ++k) {
      res.push_back({v.corners_px[k].x(), v.corners_px[k].y(), v.residuals_px[k].x(), v.residuals_px[k].y()});
    }
  }
  std::vector<double> u, v, du, dv;
  const std::size_t step = std::max<std::size_t>(1, res.size() / 2500);
  for (std::size_t i = 0; i < res.size(); i += step) {
    u.push_back(res[i][0]), v.push_back(res[i][1]), du.push_back(res[i][2]), dv.push_back(res[i][3]);
  }
  plot::Figure q("Residuals over the image");
  q.imageAxes(m.width, m.height);
  q.quiver("residual (observed − predicted)", u, v, du, dv);
  rep.figure(q, "residuals_over_image",
             "Each arrow is one chessboard corner's residual at its pixel, magnified (key, lower right). "
             "Random directions mean the distortion model fits; a radial pattern would mean it does not." +
                 std::string(step > 1 ? " Every " + std::to_string(step) + "th corner shown." : ""));
  std::vector<double> comps;
  for (std::size_t i = 0; i < res.size(); ++i) comps.push_back(res[i][2]), comps.push_back(res[i][3]);
  plot::Figure h("Residual distribution");
  h.xLabel("residual component (u and v)", "px").yLabel("corners");
  h.histogram("residuals", comps);
  rep.figure(h, "residual_histogram", "Histogram of the u and v residual components of all corners.");

  Table vt("Chessboard views");
  vt.addColumn("view")
      .addColumn("used")
      .addColumn("corners")
      .addColumn("RMS", "px", 3)
      .addColumn("worst", "px", 3)
      .addColumn("note");
  for (const ViewReport& w : r->views) {
    vt.addRow({fs::path(w.name).filename().string(), std::string(w.used ? "yes" : "no"), static_cast<double>(w.corners),
               w.rms_px, w.worst_px, w.outlier ? std::string("outlier") : w.rejection});
  }
  rep.table(vt, "chessboard_views");
}

void validationSection(Report& rep, const Context& c, const json& val, const fs::path& vdir) {
  rep.section("Map validation (paper Tables 1–3)");
  rep.paragraph(
      "Each marker's pose is estimated on its own (IPPE); the camera's position and orientation in each "
      "marker's frame follow from eq. 14 (P_c = −Rᵀt, R_c = Rᵀ). Distances between neighbouring marker centres "
      "measured that way are compared with the printed map. Images: " +
      std::string(c.cfg.validation.images.empty() ? "dataset" : "validation images") + ".");
  // Table 1 as in the paper: the first image's markers (every image's rows are in
  // stages/validate/validation.json).
  const json& markers = val.at("markers");
  const std::string first_image = markers.empty() ? std::string() : markers.front().at("image").get<std::string>();
  Table t1("Camera w.r.t. each marker in " + fs::path(first_image).filename().string() + " (the paper's Table 1)");
  t1.addColumn("id").addColumn("X_i", "cm", 2).addColumn("Y_i", "cm", 2).addColumn("Z_i", "cm", 2);
  t1.addColumn("X_c", "cm", 2).addColumn("Y_c", "cm", 2).addColumn("Z_c", "cm", 2);
  t1.addColumn("α_c", "deg", 2).addColumn("β_c", "deg", 2).addColumn("γ_c", "deg", 2);
  for (const auto& m : markers) {
    if (m.at("image") != first_image) continue;
    const Eigen::Vector3d a = vec3(m.at("cam_p_marker")) * kCm, b = vec3(m.at("marker_p_cam")) * kCm,
                          r = vec3(m.at("marker_rpy_cam")) * kDegPerRad;
    t1.addRow(
        {static_cast<double>(m.at("id").get<int>()), a.x(), a.y(), a.z(), b.x(), b.y(), b.z(), r.x(), r.y(), r.z()});
  }
  t1.addNote(
      "(X_i, Y_i, Z_i): marker centre in the camera frame; (X_c, Y_c, Z_c) = −Rᵀt: camera in the marker frame; "
      "α, β, γ: roll, pitch, yaw of R_c = Rᵀ (eq. 14). All images: stages/validate/validation.json.");
  std::map<std::string, std::pair<double, int>> per_pair;
  std::map<std::string, double> pair_truth, pair_sq;
  std::map<std::string, bool> pair_horizontal;
  std::vector<std::string> pair_order;
  for (const auto& n : val.at("neighbours")) {
    const std::string pair = std::to_string(n.at("id_a").get<int>()) + "-" + std::to_string(n.at("id_b").get<int>());
    const double meas = n.at("measured_m");
    if (!per_pair.count(pair)) pair_order.push_back(pair);
    per_pair[pair].first += meas;
    per_pair[pair].second += 1;
    pair_sq[pair] += meas * meas;
    pair_truth[pair] = n.at("true_m");
    pair_horizontal[pair] = n.at("horizontal");
  }
  Table t2("Distances between neighbouring marker centres (the paper's Table 2)");
  t2.addColumn("pair").addColumn("direction").addColumn("images").addColumn("measured (mean)", "cm", 3);
  t2.addColumn("std. dev.", "cm", 3).addColumn("true", "cm", 3).addColumn("error", "cm", 3).addColumn("error", "%", 2);
  for (const auto& p : pair_order) {
    const double n = per_pair[p].second, mean = per_pair[p].first / n, tru = pair_truth[p];
    const double sd = n > 1 ? std::sqrt(std::max(0.0, (pair_sq[p] - n * mean * mean) / (n - 1))) : 0.0;
    t2.addRow({p, std::string(pair_horizontal[p] ? "horizontal" : "vertical"), n, mean * kCm, sd * kCm, tru * kCm,
               (mean - tru) * kCm, 100 * (mean - tru) / tru});
  }
  t2.addNote(
      "Each measurement is |t_a − t_b| of two single-marker poses in one image; every measurement: "
      "stages/validate/validation.json.");
  Table t3("Marker distances against the printed map (the paper's Table 3)");
  t3.addColumn("reading")
      .addColumn("horizontal", "cm", 4)
      .addColumn("vertical", "cm", 4)
      .addColumn("map distance", "cm", 3);
  const json &h = val.at("horizontal"), &w = val.at("vertical"), &d = val.at("distance");
  const bool td = !d.at("true_m").is_null();
  t3.addRow({std::string("measured"), h.at("mean_measured_m").get<double>() * kCm,
             w.at("mean_measured_m").get<double>() * kCm, d.at("mean_map_distance_m").get<double>() * kCm});
  t3.addRow({std::string("true value"), h.at("mean_true_m").get<double>() * kCm,
             w.at("mean_true_m").get<double>() * kCm, td ? Cell(d.at("true_m").get<double>() * kCm) : Cell()});
  t3.addRow({std::string("error"), h.at("error_m").get<double>() * kCm, w.at("error_m").get<double>() * kCm,
             td ? Cell(d.at("error_m").get<double>() * kCm) : Cell()});
  t3.addRow({std::string("% error"), h.at("percent_error").get<double>(), w.at("percent_error").get<double>(),
             td ? Cell(d.at("percent_error").get<double>()) : Cell()});
  t3.addNote(std::to_string(h.at("pairs").get<int>()) + " horizontal and " + std::to_string(w.at("pairs").get<int>()) +
             " vertical pair measurements. The paper: 1.64 % and 1.81 % (map a).");
  const double worst_pct = std::max(h.at("percent_error").get<double>(), w.at("percent_error").get<double>());
  rep.callout(worst_pct < 1.0 ? Callout::kSuccess : Callout::kWarning,
              "Marker distances agree with the printed map to " + fmt("%.2f %%", worst_pct) +
                  (worst_pct < 1.0 ? "." : ": check the print scale with the vernier and the calibration."));
  rep.table(t3, "table3_summary");
  std::vector<double> meas, tru;
  for (const auto& p : pair_order) {
    meas.push_back(per_pair[p].first / per_pair[p].second * kCm);
    tru.push_back(pair_truth[p] * kCm);
  }
  plot::Figure f("Marker distances vs truth");
  f.yLabel("centre-to-centre distance", "cm").yFromZero();
  f.bars(pair_order, {{"measured (mean over images)", meas, std::nullopt}, {"printed map", tru, std::nullopt}}, true,
         2);
  rep.figure(f, "map_distances", "Mean measured distance of every neighbour pair against the map's truth (Table 2).");
  rep.table(t2, "table2_neighbour_distances");
  rep.table(t1, "table1_marker_poses");
  bool first = true;
  for (const auto& im : val.at("image_results")) {
    const fs::path image = im.at("image").get<std::string>();
    const fs::path overlay = vdir / validationOverlayName(image.string());
    if (!fs::exists(overlay)) continue;  // the stage draws the first report_thumbnails images with markers
    const cv::Mat img = cv::imread(overlay.string(), cv::IMREAD_COLOR);
    if (img.empty()) continue;
    if (first) rep.subsection("Detections"), first = false;
    rep.image(img, "overlay_" + image.stem().string(),
              image.filename().string() + ": " + std::to_string(im.at("markers").get<int>()) +
                  " markers; map axes x red, y green, z blue");
  }
}

void posesSection(Report& rep, const std::vector<DetectionRecord>& poses, const FkVisionCheck& fk) {
  rep.section("Camera pose per sample and nominal forward kinematics");
  rep.paragraph(
      "Every dataset image gives the camera's pose in the map frame from all detected corners (robust "
      "Levenberg–Marquardt). The hand-eye initialisation (AX = ZB, OpenCV's solvers side by side) then ties the "
      "camera to the flange and the map to the base; with them, the nominal model's forward kinematics at the joint "
      "readings predicts the camera position P, which the paper compares with the measured P_c.");
  Table hm("Hand-eye initialisation methods");
  hm.addColumn("method").addColumn("valid").addColumn("RMS position", "mm", 2).addColumn("RMS rotation", "deg", 3);
  const HandEyeResult& he = fk.hand_eye;
  for (const HandEyeSolution& m : he.solutions) {
    hm.addRow({m.method, std::string(m.valid ? "yes" : "no"), m.rms_position * kMmPerM, m.rms_rotation * kDegPerRad});
  }
  hm.addNote("Chosen: " + he.best().method + ". Spread of ee_T_cam between methods " +
             fmt("%.1f mm", he.ee_T_cam_spread_m * kMmPerM) + ", of base_T_map " +
             fmt("%.1f mm", he.base_T_map_spread_m * kMmPerM) + ".");
  rep.table(hm, "hand_eye_methods");
  Table t("Nominal FK vs vision (P vs P_c, base frame)");
  t.addColumn("sample").addColumn("role").addColumn("P_x", "cm", 2).addColumn("P_y", "cm", 2).addColumn("P_z", "cm", 2);
  t.addColumn("P_c,x", "cm", 2).addColumn("P_c,y", "cm", 2).addColumn("P_c,z", "cm", 2).addColumn("|P − P_c|", "mm", 2);
  for (const FkVisionSample& s : fk.samples) {
    const Eigen::Vector3d P = s.base_p_cam_fk * kCm, Pc = s.base_p_cam_vision * kCm;
    t.addRow({s.name, std::string(s.held_out ? "held out" : "fit"), P.x(), P.y(), P.z(), Pc.x(), Pc.y(), Pc.z(),
              s.position_error_m * kMmPerM});
  }
  t.addNote("Mean " + fmt("%.2f mm", fk.mean_error_m * kMmPerM) + ", max " + fmt("%.2f mm", fk.max_error_m * kMmPerM) +
            ". Samples without a map pose are not listed.");
  rep.table(t, "fk_vs_vision");
  int missing = 0;
  for (const DetectionRecord& d : poses) missing += !d.cam_T_map;
  if (missing) {
    rep.callout(Callout::kWarning, std::to_string(missing) +
                                       " sample(s) without a map pose (map not found or pose failed); "
                                       "they are left out of every later stage.");
  }
}

// Joint origins of `model` at q, for drawing the arm.
std::vector<Eigen::Vector3d> armPolyline(const RobotModel& model, const Eigen::VectorXd& q, const Pose& world_T_base) {
  RobotData data(model);
  forwardKinematics(model, data, q);
  std::vector<Eigen::Vector3d> pts = {world_T_base * Eigen::Vector3d::Zero()};
  for (const auto& T : data.base_T_frame) pts.push_back(world_T_base * T.translation());
  return pts;
}

void identificationSection(Report& rep, const Context& c, const json& id, const FkVisionCheck& fk,
                           const std::vector<DetectionRecord>& poses) {
  rep.section("Kinematic identification");
  rep.paragraph(
      "One least-squares problem over every corner of every fitted sample estimates the DH parameters, the camera "
      "mount ee_T_cam and the map placement base_T_map (Ceres, " +
      c.cfg.identification.loss + " loss; joint reading noise σ " +
      fmt("%.3f deg", id.at("joint_sigma_rad").get<double>() * kDegPerRad) +
      "). Parameters that the camera cannot tell apart are held at their nominal values and named with the ones "
      "that absorb them.");
  const json& nv = id.at("sample_errors").at("vision").at("nominal");
  const json& cv_ = id.at("sample_errors").at("vision").at("calibrated");
  rep.callout(Callout::kSuccess, "Camera position predicted by the model vs measured by vision: mean " +
                                     fmt("%.2f mm", cv_.at("position_mean_m").get<double>() * kMmPerM) +
                                     " calibrated, " +
                                     fmt("%.2f mm", nv.at("position_mean_m").get<double>() * kMmPerM) +
                                     " nominal. Reprojection RMS " + fmt("%.3f px", id.at("rms_px").get<double>()) +
                                     " (start " + fmt("%.2f px", id.at("initial_rms_px").get<double>()) + ").");
  Table s("Identification summary");
  s.addColumn("quantity").addColumn("nominal", "", 3).addColumn("calibrated", "", 3);
  s.addRow(
      {std::string("reprojection RMS [px]"), id.at("initial_rms_px").get<double>(), id.at("rms_px").get<double>()});
  if (id.contains("held_out_reprojection")) {
    const json& h = id.at("held_out_reprojection");
    s.addRow({std::string("held-out reprojection RMS [px]"), h.at("nominal_px").get<double>(),
              h.at("calibrated_px").get<double>()});
  }
  s.addRow({std::string("camera position vs vision, mean [mm]"), nv.at("position_mean_m").get<double>() * kMmPerM,
            cv_.at("position_mean_m").get<double>() * kMmPerM});
  s.addRow({std::string("camera position vs vision, max [mm]"), nv.at("position_max_m").get<double>() * kMmPerM,
            cv_.at("position_max_m").get<double>() * kMmPerM});
  s.addRow({std::string("camera rotation vs vision, mean [deg]"), nv.at("rotation_mean_rad").get<double>() * kDegPerRad,
            cv_.at("rotation_mean_rad").get<double>() * kDegPerRad});
  if (id.at("sample_errors").contains("truth")) {
    const json& tr = id.at("sample_errors").at("truth");
    s.addRow({std::string("camera position vs truth, mean [mm]"),
              tr.at("nominal").at("position_mean_m").get<double>() * kMmPerM,
              tr.at("calibrated").at("position_mean_m").get<double>() * kMmPerM});
    s.addNote("Truth from the simulation; the joint-reading quantisation alone leaves " +
              fmt("%.2f mm", tr.at("floor_mean_m").get<double>() * kMmPerM) + " (the floor no calibration can beat).");
  }
  if (id.contains("held_out_reprojection")) {
    s.addNote(
        "Held-out reprojection RMS evaluates each held-out image at its joint *readings*, so it includes the "
        "reading quantisation (a 0.1° joint error moves a narrow-field image by many pixels); the fitted RMS does "
        "not, since the fit estimates the true angles (errors in variables).");
  }
  s.addNote(std::to_string(id.at("estimated_count").get<int>()) + " parameters estimated from " +
            std::to_string(id.at("samples_fitted").get<int>()) + " samples (" +
            std::to_string(id.at("samples_held_out").get<int>()) + " held out); condition number " +
            fmt("%.3g", id.at("observability").at("condition_number").get<double>()) + ", O1 " +
            fmt("%.3g", id.at("observability").at("o1").get<double>()) + ".");
  rep.table(s, "identification_summary");

  Table p("Identified parameters");
  p.addColumn("parameter")
      .addColumn("unit")
      .addColumn("nominal / start", "", 6)
      .addColumn("estimate", "", 6)
      .addColumn("σ", "", 6);
  p.addColumn("truth", "", 6).addColumn("truth, identifiable", "", 6).addColumn("error / σ", "", 2).addColumn("status");
  std::vector<std::string> labels;
  std::vector<double> est, sig, tru;
  bool any_truth = false, any_identifiable = false;
  for (const auto& q : id.at("parameters")) {
    const bool e = q.at("estimated").get<bool>();
    const std::string unit = q.at("unit").get<std::string>();
    // The truth a perfect identification returns (unidentifiable parameters absorbed as the fit absorbs them).
    const bool has_eq = e && q.contains("truth_identifiable");
    const double eq = has_eq ? q.at("truth_identifiable").get<double>() : NAN;
    any_identifiable = any_identifiable || has_eq;
    const double sigma = e ? q.at("sigma").get<double>() : NAN;
    p.addRow({q.at("name").get<std::string>(), unit, q.at("start").get<double>(), q.at("estimate").get<double>(),
              e ? Cell(sigma) : Cell(), q.contains("truth") ? Cell(q.at("truth").get<double>()) : Cell(),
              has_eq ? Cell(eq) : Cell(),
              has_eq && sigma > 0 ? Cell((q.at("estimate").get<double>() - eq) / sigma) : Cell(),
              e ? std::string("estimated")
                : q.at("reason").get<std::string>() + (q.at("absorbed_into").get<std::string>().empty()
                                                           ? ""
                                                           : " → " + q.at("absorbed_into").get<std::string>())});
    const std::string name = q.at("name").get<std::string>();
    if (!e || name.rfind("ee_T_cam", 0) == 0 || name.rfind("base_T_map", 0) == 0 || unit == "px") continue;
    const double k = unit == "rad" ? kDegPerRad : kMmPerM;
    labels.push_back(name + (unit == "rad" ? " [deg]" : " [mm]"));
    est.push_back((q.at("estimate").get<double>() - q.at("start").get<double>()) * k);
    sig.push_back(q.at("sigma").get<double>() * k);
    const double t = has_eq ? eq : q.contains("truth") ? q.at("truth").get<double>() : NAN;
    tru.push_back((t - q.at("start").get<double>()) * k);
    any_truth = any_truth || std::isfinite(t);
  }
  if (any_identifiable) {
    p.addNote(
        "truth, identifiable: what a perfect identification returns with the unidentifiable parameters held "
        "at their nominal values (the same solver on exact corners at the true joint angles); the raw truth of "
        "an estimated parameter differs from it by what that parameter absorbs. error / σ: (estimate − truth, "
        "identifiable) / σ.");
  }
  if (!labels.empty()) {
    plot::Figure f("DH corrections: estimate − nominal", 760, std::max(300, 60 + 26 * static_cast<int>(labels.size())));
    f.xLabel("correction (mm for lengths, deg for angles)");
    f.estimates(labels, est, sig, any_truth ? tru : std::vector<double>{});
    f.referenceLine("", 0, 0);
    rep.figure(f, "parameter_estimates",
               "Each estimated DH parameter's correction to the nominal model with ±1σ" +
                   std::string(any_truth ? "; hollow diamonds: the simulation's true deviation." : "."));
  }
  rep.table(p, "identified_parameters");

  // Per-sample camera position error, nominal vs calibrated.
  std::vector<double> xs, en, ec;
  const auto& pn = nv.at("position_m");
  const auto& pc = cv_.at("position_m");
  for (std::size_t i = 0; i < pn.size(); ++i) {
    xs.push_back(static_cast<double>(i));
    en.push_back(pn[i].get<double>() * kMmPerM);
    ec.push_back(pc[i].get<double>() * kMmPerM);
  }
  plot::Figure e("Camera position: model vs vision, per sample");
  e.xLabel("sample (index among posed samples)").yLabel("|model − vision|", "mm").yFromZero();
  e.line("nominal model", xs, en, plot::Style().withMarker(plot::Marker::kCross));
  e.line("calibrated model", xs, ec, plot::Style().withMarker(plot::Marker::kCircle));
  rep.figure(e, "position_error_per_sample",
             "Distance between the camera position predicted by forward kinematics and "
             "the one measured from the map, for the nominal and the calibrated model.");

  // 3-D scene in the calibrated base frame.
  const RobotModel cal = loadRobotModel(c.stageDir("identify") / "robot_calibrated.yaml");
  const Pose ee_T_cam_c = poseFromJson(id.at("ee_T_cam"), "ee_T_cam"),
             base_T_map_c = poseFromJson(id.at("base_T_map"), "base_T_map");
  const Pose &ee_T_cam_n = fk.hand_eye.best().ee_T_cam, &base_T_map_n = fk.hand_eye.best().base_T_map;
  const Pose cal_T_nom =
      base_T_map_c * base_T_map_n.inverse();  // nominal base frame → calibrated base frame (via the map)
  std::vector<Eigen::Vector3d> meas, nomp, calp;
  std::vector<Eigen::VectorXd> qs;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (!poses[i].cam_T_map) continue;
    const std::vector<double>& reading = c.dataset.samples[i].q;
    const Eigen::VectorXd q =
        Eigen::Map<const Eigen::VectorXd>(reading.data(), static_cast<Eigen::Index>(reading.size()));
    const Pose& cam_T_map = *poses[i].cam_T_map;
    meas.push_back((base_T_map_c * cam_T_map.inverse()).translation());
    calp.push_back((forwardKinematics(cal, q) * ee_T_cam_c).translation());
    nomp.push_back((cal_T_nom * forwardKinematics(c.nominal, q) * ee_T_cam_n).translation());
    qs.push_back(q);
  }
  plot::Scene3d sc;
  for (std::size_t k = 0; k < qs.size() && k < 3; ++k) {
    const std::size_t i = k * qs.size() / 3;
    sc.polyline(k == 0 ? "arm (calibrated model)" : "", armPolyline(cal, qs[i], Pose::Identity()),
                plot::Style().withColor(plot::Color::hex(0x555555)).withWidth(3).withMarker(plot::Marker::kCircle, 5));
  }
  // The map's outline: the bounding rectangle of each flat sheet (a flat map: one), in its plane.
  for (int k = -1; k < static_cast<int>(c.map.sheets.size()); ++k) {
    const Eigen::AlignedBox2d box = c.map.extent(k);
    if (box.isEmpty()) continue;
    const Pose base_T_sheet = base_T_map_c * c.map.mapTSheet(k);
    std::vector<Eigen::Vector3d> outline;
    for (const auto& xy : {box.corner(Eigen::AlignedBox2d::BottomLeft), box.corner(Eigen::AlignedBox2d::BottomRight),
                           box.corner(Eigen::AlignedBox2d::TopRight), box.corner(Eigen::AlignedBox2d::TopLeft),
                           box.corner(Eigen::AlignedBox2d::BottomLeft)}) {
      outline.push_back(base_T_sheet * Eigen::Vector3d(xy.x(), xy.y(), 0));
    }
    sc.polyline(k == -1 || (k == 0 && c.map.extent(-1).isEmpty()) ? "marker map" : "", outline,
                plot::Style().withColor(plot::Color::hex(0x000000)).withWidth(2));
  }
  sc.points("camera, measured (vision)", meas, plot::Style().withMarker(plot::Marker::kCircle, 6).hollow());
  sc.points("camera, nominal FK", nomp, plot::Style().withMarker(plot::Marker::kCross, 6));
  sc.points("camera, calibrated FK", calp, plot::Style().withMarker(plot::Marker::kPlus, 6));
  sc.segments("", meas, nomp, plot::Style().withColor(plot::paletteColor(1)).withWidth(0.8));
  sc.frame(Pose::Identity(), 0.05);
  sc.frame(base_T_map_c, 0.05);
  rep.figure(
      sc.toFigure("Arm, map and camera positions (calibrated base frame)"), "arm_3d",
      "Orthographic view: the calibrated arm at three of the sampled configurations, the map, and every sample's "
      "camera position measured by vision (circles), predicted by the nominal model (crosses, joined to the "
      "measurement) and by the calibrated model (plus signs).");
}

// The paper's Table 5 layout (rows θ1…θ5, X, Y, Z, error; one column per solution) for `cols`.
Table table5Layout(const std::string& title, const std::vector<PaperTable5Column>& cols, const char* head) {
  Table tb(title);
  tb.addColumn("solution");
  for (std::size_t k = 0; k < cols.size(); ++k) tb.addColumn(std::string(head) + std::to_string(k + 1));
  auto add = [&](const std::string& label, auto cell) {
    std::vector<Cell> row = {label};
    for (const auto& col : cols) row.push_back(cell(col));
    tb.addRow(row);
  };
  for (int j = 0; j < 5; ++j) {
    add("θ" + std::to_string(j + 1) + " [deg]", [&](const PaperTable5Column& c) {
      const double deg = c.q[j] * kDegPerRad;
      return Cell(fmt("%.2f", std::abs(deg) < 0.005 ? 0.0 : deg));  // no "-0.00"
    });
  }
  const char* axis[3] = {"X [m]", "Y [m]", "Z [m]"};
  for (int i = 0; i < 3; ++i) {
    add(axis[i], [&](const PaperTable5Column& c) { return Cell(fmt("%.4f", c.reached[i])); });
  }
  add("error between actual and calculated [m]",
      [](const PaperTable5Column& c) { return Cell(fmt("%.3g", c.position_error_m)); });
  add("approach error [deg]",
      [](const PaperTable5Column& c) { return Cell(fmt("%.2f", c.approach_error_rad * kDegPerRad)); });
  return tb;
}

void paperTable5Section(Report& rep, const PaperTable5Check& t5) {
  const Eigen::Vector3d& target = t5.target_m;
  const std::string where =
      "(" + fmt("%.4f", target[0]) + ", " + fmt("%.4f", target[1]) + ", " + fmt("%.4f", target[2]) + ") m";
  Table printed =
      table5Layout("The paper's Table 5 as printed, checked by forward kinematics (nominal model, paper Table 4)",
                   t5.printed, "printed ");
  printed.addNote(
      "The paper's four columns evaluated by forward kinematics (eqs. 15–18) against its target " + where +
      ". The paper prints errors 0.2874, 0.2874, 2.082e-17 and 1.388e-17: only column 3 reaches the target "
      "(to the rounding of its printed angles); columns 1–2 reach the mirrored point (0.0334, 0.0966, 0.1834) "
      "and column 4 reaches neither.");
  rep.table(printed, "table5_printed");
  Table truth =
      table5Layout("The paper's Table 5 corrected: every closed-form solution for the same target (nominal model)",
                   t5.closed_form, "");
  std::string branches;
  for (std::size_t k = 0; k < t5.closed_form.size(); ++k) {
    branches += (k ? "; " : "") + std::to_string(k + 1) + ": " + t5.closed_form[k].branch;
  }
  truth.addNote(
      "Columns in the paper's order — 1–2 of the θ1 = 90° root (they reach the position, but their approach "
      "is turned, because a 5-DOF arm's approach must lie in its own plane), 3–4 of the θ1 = −70.14° root, which "
      "reach the full target pose. Branches: " +
      branches + ". docs/kinematics.md derives them.");
  rep.table(truth, "table5_corrected");
}

// One target's solutions (its armcal.ik document; x, y, z by forward kinematics of the model solved).
Table ikTargetTable(const RobotModel& model, const IkTargetEntry& t, const IkDocument& doc) {
  const bool paper = t.kind == "paper";
  Table tb(paper ? "All solutions for the paper's target (0.0334, −0.1908, 0.1834) m (the paper's Table 5)"
                 : "All solutions for sample " + t.name);
  tb.addColumn("solution").addColumn("branch");
  for (int j = 1; j <= 5; ++j) tb.addColumn("θ" + std::to_string(j), "deg", 2);
  tb.addColumn("x", "m", 4).addColumn("y", "m", 4).addColumn("z", "m", 4).addColumn("error", "mm", 3);
  tb.addColumn(paper ? "approach error" : "angle error", "deg", 3).addColumn("in limits");
  if (!paper) tb.addColumn("to reading", "deg", 2);
  for (std::size_t k = 0; k < doc.solutions.size(); ++k) {
    const IkSolution& s = doc.solutions[k].solution;
    std::string branch = doc.solutions[k].branch;
    for (const char* w : {"shoulder ", "elbow "}) {
      for (std::size_t at; (at = branch.find(w)) != std::string::npos;) branch.erase(at, std::string(w).size());
    }
    std::vector<Cell> row = {static_cast<double>(k + 1), branch};
    for (Eigen::Index j = 0; j < 5; ++j) row.push_back(j < s.q.size() ? Cell(s.q[j] * kDegPerRad) : Cell());
    const Eigen::Vector3d p = forwardKinematics(model, s.q).translation();
    row.push_back(p.x()), row.push_back(p.y()), row.push_back(p.z());
    row.push_back(s.position_error * kMmPerM);
    row.push_back(s.angle_error * kDegPerRad);
    row.push_back(std::string(s.within_limits ? "yes" : "no"));
    if (!paper) {
      if (t.distance_to_reading_rad.size() != doc.solutions.size()) {
        throw InputError("target '" + t.name + "': " + std::to_string(t.distance_to_reading_rad.size()) +
                         " distances to the reading for " + std::to_string(doc.solutions.size()) + " solutions in " +
                         t.document);
      }
      row.push_back(t.distance_to_reading_rad[k] * kDegPerRad);
    }
    tb.addRow(row);
  }
  if (!paper) {
    std::string r;
    for (Eigen::Index j = 0; j < t.q_reading.size(); ++j)
      r += (r.empty() ? "" : ", ") + fmt("%.2f", t.q_reading[j] * kDegPerRad);
    tb.addNote(
        "Joint reading: (" + r +
        ") deg. Target: the end-effector pose measured by vision, base_T_map · "
        "cam_T_map⁻¹ · ee_T_cam⁻¹ (6-D; the angle error is what a 5-DOF arm cannot follow). 'to reading': wrapped "
        "joint distance to the reading.");
  } else {
    tb.addNote(
        "Target: the printed position with the approach axis of the paper's solution 3 (a 5-D target: a 5-DOF "
        "arm cannot take an arbitrary orientation). The paper's own rows 1, 2 and 4 do not reach its target under "
        "its Table 4 model (docs/kinematics.md); every solution above does, to the stated error.");
  }
  return tb;
}

// GCC 12 at -O2 reports -Wmaybe-uninitialized inside std::string for the Cell (std::variant)
// temporaries of the Table 5 rows: a known false positive of its variant analysis. Silenced for
// this function only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// The ik stage's targets.json (armcal.ik_targets) and each target's armcal.ik document, read back.
void ikSection(Report& rep, const Context& c) {
  const fs::path dir = c.stageDir("ik");
  const IkTargets ik = readIkTargets(dir / kIkTargetsFile);
  const RobotModel model = loadRobotModel(c.stageDir("identify") / "robot_calibrated.yaml");
  rep.section("Inverse kinematics of the calibrated model (paper Table 5)");
  if (ik.paper_table5) paperTable5Section(rep, *ik.paper_table5);
  rep.paragraph(
      "All closed-form solutions (shoulder front/back × elbow up/down) are computed on the Reactor-class "
      "idealisation of the calibrated model and refined numerically on the calibrated model itself. Targets: the "
      "paper's Table 5 end-effector position, and the end-effector poses measured by vision for the held-out samples.");
  for (const IkTargetEntry& t : ik.targets) {
    const IkDocument doc = readIkDocument(dir / t.document);
    rep.table(ikTargetTable(model, t, doc), t.kind == "paper" ? "table5_paper_target" : "ik_" + t.name);
  }
}
#pragma GCC diagnostic pop

void estimationSection(Report& rep, const Context& c, const json& est) {
  rep.section("Joint angles from images (calibrated model)");
  rep.paragraph(
      "For every image, the joint angles are estimated from the map corners alone with the calibrated model "
      "(all IK branches refined on the pixels, the one nearest the reading chosen) and compared with the joint "
      "readings" +
      std::string(c.dataset.samples.front().q_true ? " and the simulation's true angles." : "."));
  const int n = c.nominal.dof();
  Table t("Joint estimates: estimate − reading per image");
  t.addColumn("sample").addColumn("role").addColumn("status");
  for (int j = 1; j <= n; ++j) t.addColumn("Δq" + std::to_string(j), "deg", 3);
  t.addColumn("RMS", "px", 3).addColumn("branch");
  std::vector<std::vector<double>> diffs(n), sigmas(n), truth_diffs(n);
  std::vector<double> rx, ry, dx;
  std::vector<std::vector<double>> jx(n), jy(n), js(n);
  int idx = 0;
  // estimates.json has one record per dataset sample, in the dataset's order.
  for (const auto& s : est.at("estimates")) {
    const bool held_out = static_cast<std::size_t>(idx) < c.dataset.samples.size() && c.dataset.samples[idx].held_out;
    std::vector<Cell> row = {s.at("name").get<std::string>(), std::string(held_out ? "held out" : "fit"),
                             s.at("status").get<std::string>()};
    const bool ok = s.at("status") == "ok";
    const auto qr = s.at("reading").get<std::vector<double>>();
    for (int j = 0; j < n; ++j) {
      if (!ok) {
        row.push_back(Cell());
        continue;
      }
      const double q = s.at("q")[j].get<double>(), sg = s.at("sigma")[j].get<double>();
      const double d = std::remainder(q - qr[j], 2 * M_PI);
      row.push_back(d * kDegPerRad);
      diffs[j].push_back(d * kDegPerRad);
      sigmas[j].push_back(sg * kDegPerRad);
      if (s.contains("truth"))
        truth_diffs[j].push_back(std::remainder(q - s.at("truth")[j].get<double>(), 2 * M_PI) * kDegPerRad);
      rx.push_back(qr[j] * kDegPerRad), ry.push_back(q * kDegPerRad);
      jx[j].push_back(idx + 0.12 * (j - (n - 1) / 2.0));
      jy[j].push_back(d * kDegPerRad);
      js[j].push_back(sg * kDegPerRad);
    }
    const json* chosen = ok ? &s.at("solutions").at(s.at("chosen").get<std::size_t>()) : nullptr;
    row.push_back(ok ? Cell(chosen->at("rms_px").get<double>()) : Cell());
    row.push_back(ok ? Cell(chosen->at("branch").get<std::string>()) : Cell(s.at("message").get<std::string>()));
    t.addRow(row);
    ++idx;
  }
  Table sm("Joint estimation summary");
  sm.addColumn("joint")
      .addColumn("estimates")
      .addColumn("RMS (estimate − reading)", "deg", 3)
      .addColumn("mean σ", "deg", 3);
  const bool has_truth = !truth_diffs[0].empty();
  if (has_truth) sm.addColumn("RMS (estimate − truth)", "deg", 3);
  for (int j = 0; j < n; ++j) {
    double s2 = 0, ms = 0, t2 = 0;
    for (double d : diffs[j]) s2 += d * d;
    for (double v : sigmas[j]) ms += v;
    for (double d : truth_diffs[j]) t2 += d * d;
    const double m = std::max<std::size_t>(1, diffs[j].size());
    std::vector<Cell> row = {c.nominal.joints[j].name, static_cast<double>(diffs[j].size()), std::sqrt(s2 / m), ms / m};
    if (has_truth) row.push_back(std::sqrt(t2 / std::max<std::size_t>(1, truth_diffs[j].size())));
    sm.addRow(row);
  }
  if (has_truth) {
    sm.addNote(
        "The readings are quantised (joint_resolution of the dataset); against the truth the estimate is judged "
        "independently of that quantisation.");
  }
  rep.table(sm, "joint_estimation_summary");
  plot::Figure f("Estimated vs read joint angles");
  f.xLabel("joint reading", "deg").yLabel("estimated from the image", "deg").equalAspect();
  // Per joint scatter (reading, estimate).
  std::size_t pos = 0;
  std::vector<std::vector<double>> sx(n), sy(n);
  for (const auto& s : est.at("estimates")) {
    if (s.at("status") != "ok") continue;
    for (int j = 0; j < n; ++j, ++pos) sx[j].push_back(rx[pos]), sy[j].push_back(ry[pos]);
  }
  for (int j = 0; j < n; ++j) f.scatter(c.nominal.joints[j].name, sx[j], sy[j]);
  f.referenceLine("y = x", 0, 1);
  rep.figure(f, "joints_estimated_vs_read",
             "Every joint of every image: estimate against reading; points on the line agree.");
  plot::Figure g("Estimate − reading per image, ±1σ");
  g.xLabel("image (index in the dataset)").yLabel("estimate − reading", "deg");
  for (int j = 0; j < n; ++j) g.errorBars(c.nominal.joints[j].name, jx[j], jy[j], js[j]);
  g.referenceLine("", 0, 0);
  rep.figure(g, "joint_differences",
             "Difference between the estimated and the read joint angle with the estimate's 1σ.");
  t.addNote("Every estimated angle and its σ: stages/estimate/estimates.json.");
  rep.table(t, "joint_estimates");
}

}  // namespace

StageRun runReportStage(const Context& c, const fs::path& dir) {
  const StageCameraResult cam = readStageCamera(c);
  const std::vector<DetectionRecord> poses = stageDetections(c);
  const FkVisionCheck fk = readFkCheck(c.stageDir("fk") / kFkCheckFile);
  // The validate, identify and estimate stages write the documents of `armcal validate`,
  // `armcal identify` and `armcal estimate`.
  const json est = readJsonDocument(c.stageDir("estimate") / "estimates.json", "armcal.estimates", 1);
  const json val =
      readJsonDocument(c.stageDir("validate") / "validation.json", "armcal.validation", kValidationFormatVersion);
  const json id = readJsonDocument(c.stageDir("identify") / "identification.json", "armcal.identification",
                                   kIdentificationFormatVersion);
  Report rep("armcal run — " + c.cfg.name);
  // No date: the same inputs give the same report, byte for byte (run.json records when it ran).
  rep.meta("config", c.cfg.file.string()).meta("dataset", c.dataset.folder.string());
  rep.meta("samples", std::to_string(c.dataset.samples.size()) + " (" +
                          std::to_string(c.dataset.heldOutIndices().size()) + " held out)");
  rep.meta("robot", c.robot_source)
      .meta("map",
            c.map.name + " (" + c.map.dictionary_name + ", " + std::to_string(c.map.markers.size()) + " markers)");
  if (!c.opt.command_line.empty()) rep.meta("command", c.opt.command_line);
  if (!c.dataset.description.empty()) rep.paragraph(c.dataset.description);

  verdictSection(rep, verdicts(c, cam, val, id, est));
  rep.section("Summary");
  Table st("Stages");
  st.addColumn("stage").addColumn("result");
  for (const std::string& name : pipelineStageNames()) {
    if (name == "report") continue;
    const auto stamp = readStageStamp(c.stageDir(name));
    st.addRow({name, stamp ? stamp->summary : std::string("")});
  }
  st.addNote(
      "Outputs of every stage are in stages/<stage>/ (camera.yaml, calibration_report.json, validation.json, "
      "detections.json, fk_check.json, identification.json, estimates.json, robot_calibrated.yaml, "
      "identification.yaml, ik/targets.json and one armcal.ik document per IK target).");
  rep.table(st, "stages");

  cameraSection(rep, c, cam);
  validationSection(rep, c, val, c.stageDir("validate"));
  posesSection(rep, poses, fk);
  identificationSection(rep, c, id, fk, poses);
  ikSection(rep, c);
  estimationSection(rep, c, est);

  const auto written = rep.write(c.out, Overwrite::kAllow);
  StageRun r;
  for (const auto& p : written) r.outputs.push_back(fs::relative(p, dir).string());
  r.summary =
      "report.html, report.md, report.xlsx and " + std::to_string(written.size()) + " files in " + c.out.string();
  return r;
}

}  // namespace armcal::pipeline_detail
