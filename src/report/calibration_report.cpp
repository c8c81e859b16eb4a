#include "armcal/report/calibration_report.hpp"

#include <cmath>

#include "armcal/core/json_document.hpp"

namespace armcal {

namespace {

// fx fy cx cy and the lens model's coefficients, their names and standard deviations.
std::vector<double> params(const CameraModel& c) {
  std::vector<double> p = {c.fx, c.fy, c.cx, c.cy};
  for (double d : c.coefficients()) p.push_back(d);
  return p;
}
std::vector<std::string> paramNames(LensModel model) {
  std::vector<std::string> n = {"fx", "fy", "cx", "cy"};
  for (const auto& c : lensCoefficientNames(model)) n.push_back(c);
  return n;
}
std::vector<double> paramStdDev(const CameraCalibrationResult& r) {
  std::vector<double> sd(r.std_dev.begin(), r.std_dev.begin() + 4);
  if (r.lens_std_dev.empty()) {
    sd.insert(sd.end(), r.std_dev.begin() + 4, r.std_dev.end());
  } else {
    sd.insert(sd.end(), r.lens_std_dev.begin(), r.lens_std_dev.end());
  }
  sd.resize(params(r.camera).size(), 0.0);
  return sd;
}

}  // namespace

Table calibrationSummaryTable(const CameraCalibrationResult& r) {
  Table t("Calibration summary (" + r.pattern + ")");
  t.addColumn("quantity").addColumn("value");
  auto num = [](double v, int p) {
    char b[64];
    std::snprintf(b, sizeof b, "%.*f", p, v);
    return std::string(b);
  };
  int rejected = 0, outliers = 0;
  for (const auto& v : r.views) {
    rejected += !v.used;
    outliers += v.outlier;
  }
  t.addRow({"RMS reprojection error [px]", num(r.rms_px, 4)});
  t.addRow({"worst residual [px]", num(r.worst_px, 4) + " (" + r.worst_view + ")"});
  t.addRow({"views used / given", std::to_string(r.views_used) + " / " + std::to_string(r.views.size())});
  t.addRow({"views rejected", std::to_string(rejected)});
  t.addRow({"outlier views", std::to_string(outliers)});
  t.addRow({"corners used", std::to_string(r.corners_used)});
  t.addRow({"image covered by corners [%]", num(100 * r.coverage.fraction, 1)});
  std::string edges;
  for (auto [ok, side] : {std::pair{r.coverage.left, "left"},
                          {r.coverage.right, "right"},
                          {r.coverage.top, "top"},
                          {r.coverage.bottom, "bottom"}}) {
    edges += std::string(side) + (ok ? " yes  " : " NO  ");
  }
  t.addRow({"corners near edges", edges});
  for (const auto& w : r.warnings) t.addNote("warning: " + w);
  return t;
}

// GCC 12 at -O2 reports -Wmaybe-uninitialized inside std::string for the Cell (std::variant)
// temporaries pushed below: a known false positive of its variant analysis (the string alternative
// is never the one constructed here). Silenced for this function only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
Table intrinsicsTable(const CameraCalibrationResult& r, const CameraModel* truth) {
  Table t("Camera intrinsics");
  t.addColumn("parameter").addColumn("unit").addColumn("estimate", "", -1).addColumn("std_dev", "", -1);
  if (truth) t.addColumn("truth", "", -1).addColumn("error", "", -1).addColumn("error_in_sigma", "", 2);
  const auto est = params(r.camera);
  const auto names = paramNames(r.camera.lens);
  const auto sd = paramStdDev(r);
  // A truth of another lens model is compared on fx fy cx cy only.
  const bool same_model = truth && truth->lens == r.camera.lens;
  const auto tru = truth ? params(*truth) : std::vector<double>{};
  for (std::size_t i = 0; i < est.size(); ++i) {
    std::vector<Cell> row = {names[i], std::string(i < 4 ? "px" : ""), est[i], sd[i]};
    if (truth && (i < 4 || same_model)) {
      const double err = est[i] - tru[i];
      row.push_back(tru[i]);
      row.push_back(err);
      row.push_back(sd[i] > 0 ? Cell(err / sd[i]) : Cell());
    }
    t.addRow(row);
  }
  if (truth) {
    t.addNote("relative focal error: fx " + std::to_string(100 * (est[0] - tru[0]) / tru[0]) + " %, fy " +
              std::to_string(100 * (est[1] - tru[1]) / tru[1]) + " %");
  }
  return t;
}
#pragma GCC diagnostic pop

Table calibrationViewsTable(const CameraCalibrationResult& r) {
  Table t("Views");
  t.addColumn("view")
      .addColumn("used")
      .addColumn("corners")
      .addColumn("rms", "px", 4)
      .addColumn("worst", "px", 4)
      .addColumn("outlier")
      .addColumn("note");
  for (const auto& v : r.views) {
    t.addRow({v.name, std::string(v.used ? "yes" : "no"), static_cast<double>(v.corners),
              v.used ? Cell(v.rms_px) : Cell(), v.used ? Cell(v.worst_px) : Cell(),
              std::string(v.outlier ? "OUTLIER" : ""), v.rejection});
  }
  return t;
}

nlohmann::json calibrationReportJson(const CameraCalibrationResult& r, const CameraModel* truth) {
  nlohmann::json doc = jsonDocument("armcal.calibration_report", 1);
  doc["pattern"] = r.pattern;
  const CameraModel& c = r.camera;
  doc["camera"] = {
      {"image_width", c.width},  {"image_height", c.height}, {"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy},
      {"dist", c.coefficients()}};
  if (c.lens != LensModel::kBrown) doc["camera"]["distortion_model"] = lensModelName(c.lens);
  nlohmann::json sd = nlohmann::json::object();
  const auto names = paramNames(c.lens);
  const auto sds = paramStdDev(r);
  for (std::size_t i = 0; i < names.size(); ++i) sd[names[i]] = sds[i];
  doc["std_dev"] = sd;
  doc["rms_px"] = r.rms_px;
  doc["worst_px"] = r.worst_px;
  doc["worst_view"] = r.worst_view;
  doc["views_used"] = r.views_used;
  doc["corners_used"] = r.corners_used;
  doc["coverage"] = {{"fraction", r.coverage.fraction},
                     {"left", r.coverage.left},
                     {"right", r.coverage.right},
                     {"top", r.coverage.top},
                     {"bottom", r.coverage.bottom}};
  nlohmann::json views = nlohmann::json::array();
  for (const auto& v : r.views) {
    nlohmann::json j = {{"name", v.name}, {"used", v.used}, {"corners", v.corners}, {"outlier", v.outlier}};
    if (v.used) {
      j["rms_px"] = v.rms_px;
      j["worst_px"] = v.worst_px;
      cv::Vec3d rvec, tvec;
      toRvecTvec(v.cam_T_target, rvec, tvec);
      j["cam_T_target"] = {{"rvec", {rvec[0], rvec[1], rvec[2]}}, {"tvec", {tvec[0], tvec[1], tvec[2]}}};
    } else {
      j["rejection"] = v.rejection;
    }
    views.push_back(j);
  }
  doc["views"] = views;
  doc["warnings"] = r.warnings;
  if (truth) {
    doc["truth"] = {
        {"fx", truth->fx}, {"fy", truth->fy}, {"cx", truth->cx}, {"cy", truth->cy}, {"dist", truth->coefficients()}};
    if (truth->lens != LensModel::kBrown) doc["truth"]["distortion_model"] = lensModelName(truth->lens);
  }
  doc["tables"] = {calibrationSummaryTable(r).toJson(), intrinsicsTable(r, truth).toJson(),
                   calibrationViewsTable(r).toJson()};
  return doc;
}

}  // namespace armcal
