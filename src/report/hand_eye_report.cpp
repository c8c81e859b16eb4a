#include "armcal/report/hand_eye_report.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>

#include "armcal/core/json_document.hpp"
#include "armcal/core/units.hpp"
#include "armcal/report/identification_report.hpp"

namespace armcal {

namespace {

using units::kDegPerRad;
using units::kMmPerM;

constexpr int kHandEyeFileVersion = 1;
constexpr int kHandEyeReportVersion = 2;  // 2: target, per-sample corners
constexpr const char* kParametrisation =
    "[X.t, X.w, Z.t, Z.w]: m, rad; translations in the parent frame; rotations as left rotation vectors, "
    "R = Exp(w) * R_estimate, about the parent frame's axes";

/// "x, y, z" of a position in `u`'s length unit (0.001 mm resolution).
std::string xyzLength(const Eigen::Vector3d& v, const DisplayUnits& u) {
  char b[128];
  const int d = u.lengthDecimals(3);
  std::snprintf(b, sizeof b, "%.*f, %.*f, %.*f", d, u.length(v.x()), d, u.length(v.y()), d, u.length(v.z()));
  return b;
}

/// "x, y, z" of angles in `u`'s angle unit (0.0001 deg resolution).
std::string xyzAngle(const Eigen::Vector3d& v, const DisplayUnits& u) {
  char b[128];
  const int d = u.angleDecimals(4);
  std::snprintf(b, sizeof b, "%.*f, %.*f, %.*f", d, u.angle(v.x()), d, u.angle(v.y()), d, u.angle(v.z()));
  return b;
}

/// "0.123 mm / 0.0100 deg" of a position and an angle in `u`'s units.
std::string lengthAndAngle(double m, double rad, const DisplayUnits& u) {
  char b[128];
  std::snprintf(b, sizeof b, "%.*f %s / %.*f %s", u.lengthDecimals(3), u.length(m), u.lengthName().c_str(),
                u.angleDecimals(4), u.angle(rad), u.angleName().c_str());
  return b;
}

std::vector<double> rowMajor(const Eigen::MatrixXd& M) {
  std::vector<double> v;
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = 0; j < M.cols(); ++j) v.push_back(M(i, j));
  return v;
}

/// Position and angle error of an estimate against the truth.
std::pair<double, double> errorOf(const Pose& estimate, const Pose& truth) {
  return {(estimate.translation() - truth.translation()).norm(),
          rotationAngleBetween(estimate.linear(), truth.linear())};
}

std::vector<double> vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

std::pair<std::string, std::string> handEyeTransformNames(HandEyeSetup setup) {
  if (setup == HandEyeSetup::kEyeToHand) return {"base_T_cam", "ee_T_map"};
  return {"ee_T_cam", "base_T_map"};
}

Table handEyeStartTable(const HandEyeReport& rep, const DisplayUnits& u) {
  const auto [xn, zn] = handEyeTransformNames(rep.result.setup);
  return handEyeMethodsTable(rep.result.start, "Start: OpenCV's hand-eye methods on the per-image target poses", xn, zn,
                             u);
}

Table handEyeResultTable(const HandEyeReport& rep, const DisplayUnits& u) {
  const PoseHandEyeResult& r = rep.result;
  const auto [xn, zn] = handEyeTransformNames(r.setup);
  Table t(std::string("Hand-eye (") + handEyeSetupName(r.setup) + "), refined on every corner and robot pose");
  t.addColumn("transform").addColumn("x,y,z", u.lengthName()).addColumn("sigma x,y,z", u.lengthName());
  t.addColumn("rpy", u.angleName()).addColumn("sigma rotation", u.angleName());
  t.addRow({xn, xyzLength(r.X.translation(), u), xyzLength(r.X_position_sigma, u),
            xyzAngle(rollPitchYaw(r.X.linear()), u), xyzAngle(r.X_rotation_sigma, u)});
  t.addRow({zn, xyzLength(r.Z.translation(), u), xyzLength(r.Z_position_sigma, u),
            xyzAngle(rollPitchYaw(r.Z.linear()), u), xyzAngle(r.Z_rotation_sigma, u)});
  t.addNote("rpy: R = Rz(yaw) Ry(pitch) Rx(roll); sigma rotation: about the parent frame's x, y, z");
  return t;
}

Table handEyeSamplesTable(const HandEyeReport& rep) {
  Table t("Samples");
  t.addColumn("sample").addColumn("role").addColumn("markers").addColumn("corners").addColumn("rms", "px", 3);
  t.addColumn("pose correction", "mm", 3).addColumn("pose correction", "deg", 4);
  t.addColumn("vs vision", "mm", 3).addColumn("vs vision", "deg", 4);
  for (const auto& s : rep.result.samples) {
    const Cell none = std::monostate{};
    t.addRow({s.name, std::string(s.held_out ? "held_out" : "fitted"), static_cast<double>(s.markers),
              static_cast<double>(s.corners), s.rms_px, s.held_out ? none : Cell(s.correction_m * kMmPerM),
              s.held_out ? none : Cell(s.correction_rad * kDegPerRad),
              s.held_out ? Cell(s.vision_gap_m * kMmPerM) : none,
              s.held_out ? Cell(s.vision_gap_rad * kDegPerRad) : none});
  }
  t.addNote(
      "fitted: the fit's correction of the robot-reported pose; held_out: predicted from the robot pose alone, "
      "compared with the image's own target pose");
  return t;
}

std::string handEyeSummaryText(const HandEyeReport& rep, const DisplayUnits& u) {
  const PoseHandEyeResult& r = rep.result;
  char b[512];
  std::string out;
  std::snprintf(b, sizeof b,
                "fit: corner RMS %.3f px over %zu samples, reduced chi2 %.2f (1 when the noise model "
                "is right), %d iterations%s\n",
                r.rms_px,
                r.samples.size() - static_cast<std::size_t>(std::count_if(r.samples.begin(), r.samples.end(),
                                                                          [](const auto& s) { return s.held_out; })),
                r.reduced_chi2, r.iterations, r.converged ? "" : " (NOT converged)");
  out += b;
  if (r.held_out_rms_px > 0) {
    std::snprintf(b, sizeof b,
                  "held out: corner RMS %.3f px predicted from the robot poses; camera pose vs vision %s RMS\n",
                  r.held_out_rms_px, lengthAndAngle(r.held_out_gap_m, r.held_out_gap_rad, u).c_str());
    out += b;
  }
  if (rep.truth) {
    const auto [xn, zn] = handEyeTransformNames(r.setup);
    const auto [xm, xr] = errorOf(r.X, rep.truth->X);
    const auto [zm, zr] = errorOf(r.Z, rep.truth->Z);
    std::snprintf(b, sizeof b, "against the truth: %s off by %s, %s by %s\n", xn.c_str(),
                  lengthAndAngle(xm, xr, u).c_str(), zn.c_str(), lengthAndAngle(zm, zr, u).c_str());
    out += b;
  }
  if (!r.suspect_samples.empty()) {
    std::string names;
    for (const auto& n : r.suspect_samples) names += (names.empty() ? "" : ", ") + n;
    out +=
        "warning: the fit moved these robot poses by more than 4 sigma (a wrong pose reading, a sample that moved, "
        "or a noise model too tight): " +
        names + "\n";
  }
  return out;
}

std::string handEyeYaml(const HandEyeReport& rep) {
  const PoseHandEyeResult& r = rep.result;
  const auto [xn, zn] = handEyeTransformNames(r.setup);
  YAML::Emitter y;
  y.SetDoublePrecision(17);
  y << YAML::BeginMap << YAML::Key << "format" << YAML::Value << "armcal.pose_hand_eye" << YAML::Key << "format_version"
    << YAML::Value << kHandEyeFileVersion;
  y << YAML::Key << "setup" << YAML::Value << handEyeSetupName(r.setup);
  for (const auto& [key, T] : {std::pair<std::string, const Pose*>{xn, &r.X}, {zn, &r.Z}}) {
    y << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (double v : poseToRowMajor(*T)) y << v;
    y << YAML::EndSeq;
  }
  y << YAML::Key << "sigma" << YAML::Value << YAML::BeginMap;
  for (const auto& [key, v] : {std::pair<std::string, const Eigen::Vector3d*>{xn + "_position_m", &r.X_position_sigma},
                               {xn + "_rotation_rad", &r.X_rotation_sigma},
                               {zn + "_position_m", &r.Z_position_sigma},
                               {zn + "_rotation_rad", &r.Z_rotation_sigma}}) {
    y << YAML::Key << key << YAML::Value << YAML::Flow << vec(*v);
  }
  y << YAML::EndMap;
  y << YAML::Key << "covariance" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "parametrisation" << YAML::Value << kParametrisation;
  y << YAML::Key << "matrix" << YAML::Value << YAML::Flow << rowMajor(r.covariance);
  y << YAML::EndMap << YAML::EndMap;
  return std::string(y.c_str()) + "\n";
}

nlohmann::json handEyeJson(const HandEyeReport& rep) {
  const PoseHandEyeResult& r = rep.result;
  const auto [xn, zn] = handEyeTransformNames(r.setup);
  nlohmann::json doc = jsonDocument("armcal.pose_hand_eye_report", kHandEyeReportVersion);
  doc["dataset"] = rep.dataset;
  doc["target"] = rep.target;
  doc["setup"] = handEyeSetupName(r.setup);
  doc[xn] = poseToRowMajor(r.X);
  doc[zn] = poseToRowMajor(r.Z);
  doc["sigma"] = {{xn + "_position_m", vec(r.X_position_sigma)},
                  {xn + "_rotation_rad", vec(r.X_rotation_sigma)},
                  {zn + "_position_m", vec(r.Z_position_sigma)},
                  {zn + "_rotation_rad", vec(r.Z_rotation_sigma)}};
  doc["noise_model"] = {{"pixel_sigma_px", rep.options.pixel_sigma},
                        {"position_sigma_m", rep.options.position_sigma},
                        {"rotation_sigma_rad", rep.options.rotation_sigma},
                        {"huber_scale_sigma", rep.options.huber_scale}};
  doc["converged"] = r.converged;
  doc["iterations"] = r.iterations;
  doc["rms_px"] = r.rms_px;
  doc["reduced_chi2"] = r.reduced_chi2;
  doc["held_out"] = {{"rms_px", r.held_out_rms_px}, {"gap_m", r.held_out_gap_m}, {"gap_rad", r.held_out_gap_rad}};
  doc["start_methods"] = handEyeMethodsJson(r.start);  // ee_T_cam / base_T_map there mean X / Z
  nlohmann::json samples = nlohmann::json::array();
  for (const auto& s : r.samples) {
    samples.push_back({{"name", s.name},
                       {"held_out", s.held_out},
                       {"markers", s.markers},
                       {"corners", s.corners},
                       {"rms_px", s.rms_px},
                       {"correction_m", s.correction_m},
                       {"correction_rad", s.correction_rad},
                       {"vision_gap_m", s.vision_gap_m},
                       {"vision_gap_rad", s.vision_gap_rad}});
  }
  doc["samples"] = samples;
  doc["suspect_samples"] = r.suspect_samples;
  nlohmann::json skipped = nlohmann::json::array();
  for (const auto& [n, why] : rep.skipped) skipped.push_back({{"name", n}, {"reason", why}});
  doc["skipped"] = skipped;
  if (rep.truth) {
    const auto [xm, xr] = errorOf(r.X, rep.truth->X);
    const auto [zm, zr] = errorOf(r.Z, rep.truth->Z);
    doc["truth"] = {{xn, poseToRowMajor(rep.truth->X)},
                    {zn, poseToRowMajor(rep.truth->Z)},
                    {"error", {{xn + "_m", xm}, {xn + "_rad", xr}, {zn + "_m", zm}, {zn + "_rad", zr}}}};
  }
  return doc;
}

std::vector<std::string> handEyeFileNames() { return {"hand_eye.yaml", "hand_eye.json", "samples.csv"}; }

void writeHandEyeFiles(const std::filesystem::path& dir, const HandEyeReport& rep, Overwrite policy) {
  writeTextAtomically(dir / "hand_eye.yaml", handEyeYaml(rep), policy);
  writeJsonAtomically(dir / "hand_eye.json", handEyeJson(rep), policy);
  writeTextAtomically(dir / "samples.csv", handEyeSamplesTable(rep).toCsv(), policy);
}

}  // namespace armcal
