#include "armcal/report/calibration_report.hpp"

#include <cmath>

#include "armcal/core/error.hpp"
#include "armcal/core/json_document.hpp"
#include "json_read.hpp"

namespace armcal {

namespace {

using report_detail::field;
using report_detail::fieldAs;
using report_detail::pointsFromJson;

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

nlohmann::json pointsJson(const std::vector<Eigen::Vector2d>& points) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : points) a.push_back({p.x(), p.y()});
  return a;
}

cv::Vec3d vec3FromJson(const nlohmann::json& j, const std::string& where) {
  const Eigen::Vector3d v = report_detail::vector3FromJson(j, where);
  return {v.x(), v.y(), v.z()};
}

// fx fy cx cy, the lens model (distortion_model, brown when absent) and its coefficients (dist).
void intrinsicsFromJson(const nlohmann::json& c, const std::string& where, CameraModel& cam) {
  cam.fx = fieldAs<double>(c, "fx", where);
  cam.fy = fieldAs<double>(c, "fy", where);
  cam.cx = fieldAs<double>(c, "cx", where);
  cam.cy = fieldAs<double>(c, "cy", where);
  const std::string model = c.value("distortion_model", std::string("brown"));
  const auto lens = lensModelFromName(model);
  if (!lens) {
    throw InputError(where + ": field 'distortion_model': expected brown, rational, rational+prism or fisheye, got '" +
                     model + "'");
  }
  cam.lens = *lens;
  const nlohmann::json& d = field(c, "dist", where);
  const std::size_t n = static_cast<std::size_t>(lensCoefficientCount(cam.lens));
  if (!d.is_array() || d.size() != n) {
    throw InputError(where + ": field 'dist': expected " + std::to_string(n) + " numbers (" + lensModelName(cam.lens) +
                     " model)");
  }
  for (std::size_t i = 0; i < n; ++i) cam.dist[i] = report_detail::valueAs<double>(d[i], where + ": field 'dist'");
}

ViewReport viewFromJson(const nlohmann::json& j, const std::string& where) {
  ViewReport v;
  v.name = fieldAs<std::string>(j, "name", where);
  v.used = fieldAs<bool>(j, "used", where);
  v.corners = jsonInt(field(j, "corners", where), where + ": field 'corners'", 0);
  v.outlier = fieldAs<bool>(j, "outlier", where);
  if (!v.used) {
    v.rejection = fieldAs<std::string>(j, "rejection", where);
    return v;
  }
  v.rms_px = fieldAs<double>(j, "rms_px", where);
  v.worst_px = fieldAs<double>(j, "worst_px", where);
  const nlohmann::json& T = field(j, "cam_T_target", where);
  v.cam_T_target =
      fromRvecTvec(vec3FromJson(field(T, "rvec", where + ": cam_T_target"), where + ": cam_T_target.rvec"),
                   vec3FromJson(field(T, "tvec", where + ": cam_T_target"), where + ": cam_T_target.tvec"));
  if (j.contains("corners_px")) v.corners_px = pointsFromJson(j["corners_px"], where + ": corners_px");
  if (j.contains("residuals_px")) v.residuals_px = pointsFromJson(j["residuals_px"], where + ": residuals_px");
  if (v.residuals_px.size() != v.corners_px.size()) {
    throw InputError(where + ": corners_px and residuals_px: expected as many residuals as corners");
  }
  return v;
}

CalibrationReportFile calibrationReportFromJson(const nlohmann::json& doc, const std::string& where) {
  CalibrationReportFile f;
  CameraCalibrationResult& r = f.result;
  r.pattern = fieldAs<std::string>(doc, "pattern", where);
  const nlohmann::json& c = field(doc, "camera", where);
  r.camera.width = jsonInt(field(c, "image_width", where + ": camera"), where + ": camera: field 'image_width'", 1);
  r.camera.height = jsonInt(field(c, "image_height", where + ": camera"), where + ": camera: field 'image_height'", 1);
  intrinsicsFromJson(c, where + ": camera", r.camera);
  const nlohmann::json& sd = field(doc, "std_dev", where);
  const auto names = paramNames(r.camera.lens);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const double v = report_detail::fieldAs<double>(sd, names[i].c_str(), where + ": std_dev");
    if (i < r.std_dev.size()) r.std_dev[i] = v;
    if (i >= 4) r.lens_std_dev.push_back(v);
  }
  r.rms_px = fieldAs<double>(doc, "rms_px", where);
  r.worst_px = fieldAs<double>(doc, "worst_px", where);
  r.worst_view = fieldAs<std::string>(doc, "worst_view", where);
  r.views_used = jsonInt(field(doc, "views_used", where), where + ": field 'views_used'", 0);
  r.corners_used = jsonInt(field(doc, "corners_used", where), where + ": field 'corners_used'", 0);
  const nlohmann::json& cov = field(doc, "coverage", where);
  r.coverage.fraction = fieldAs<double>(cov, "fraction", where + ": coverage");
  r.coverage.left = fieldAs<bool>(cov, "left", where + ": coverage");
  r.coverage.right = fieldAs<bool>(cov, "right", where + ": coverage");
  r.coverage.top = fieldAs<bool>(cov, "top", where + ": coverage");
  r.coverage.bottom = fieldAs<bool>(cov, "bottom", where + ": coverage");
  const nlohmann::json& views = field(doc, "views", where);
  if (!views.is_array()) throw InputError(where + ": field 'views': expected an array");
  for (std::size_t i = 0; i < views.size(); ++i) {
    r.views.push_back(viewFromJson(views[i], where + ": views[" + std::to_string(i) + "]"));
  }
  r.warnings = fieldAs<std::vector<std::string>>(doc, "warnings", where);
  if (doc.contains("truth")) {
    CameraModel t;
    intrinsicsFromJson(doc["truth"], where + ": truth", t);
    f.truth = t;
  }
  return f;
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
  nlohmann::json doc = jsonDocument("armcal.calibration_report", kCalibrationReportFormatVersion);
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
      j["corners_px"] = pointsJson(v.corners_px);
      j["residuals_px"] = pointsJson(v.residuals_px);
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

CalibrationReportFile readCalibrationReport(const std::filesystem::path& file) {
  return report_detail::readDocument(file, "armcal.calibration_report", kCalibrationReportFormatVersion,
                                     "calibration report", "docs/calibration.md", calibrationReportFromJson);
}

}  // namespace armcal
