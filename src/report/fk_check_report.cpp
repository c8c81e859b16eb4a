#include "armcal/report/fk_check_report.hpp"

#include <algorithm>

#include "armcal/core/error.hpp"
#include "armcal/core/json_document.hpp"
#include "armcal/report/identification_report.hpp"
#include "json_read.hpp"

namespace armcal {

namespace {

using report_detail::field;
using report_detail::fieldAs;

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

HandEyeSolution handEyeSolutionFromJson(const nlohmann::json& j, const std::string& where) {
  HandEyeSolution s;
  s.method = fieldAs<std::string>(j, "method", where);
  s.valid = fieldAs<bool>(j, "valid", where);
  s.rms_position = fieldAs<double>(j, "rms_position_m", where);
  s.rms_rotation = fieldAs<double>(j, "rms_rotation_rad", where);
  s.consistent = fieldAs<bool>(j, "consistent", where);
  s.ee_T_cam = report_detail::poseBitForBit(field(j, "ee_T_cam", where), where + ": ee_T_cam");
  s.base_T_map = report_detail::poseBitForBit(field(j, "base_T_map", where), where + ": base_T_map");
  return s;
}

HandEyeResult handEyeFromJson(const nlohmann::json& doc, const std::string& where) {
  HandEyeResult he;
  const nlohmann::json& methods = field(doc, "hand_eye", where);
  if (!methods.is_array() || methods.empty())
    throw InputError(where + ": field 'hand_eye': expected a non-empty array");
  for (std::size_t i = 0; i < methods.size(); ++i) {
    he.solutions.push_back(handEyeSolutionFromJson(methods[i], where + ": hand_eye[" + std::to_string(i) + "]"));
  }
  const std::string best = fieldAs<std::string>(doc, "best", where);
  const auto it = std::find_if(he.solutions.begin(), he.solutions.end(),
                               [&](const HandEyeSolution& s) { return s.method == best; });
  if (it == he.solutions.end())
    throw InputError(where + ": field 'best': '" + best + "' is none of hand_eye's methods");
  he.best_index = static_cast<std::size_t>(it - he.solutions.begin());
  const nlohmann::json& spread = field(doc, "hand_eye_spread", where);
  he.ee_T_cam_spread_m = fieldAs<double>(spread, "ee_T_cam_m", where + ": hand_eye_spread");
  he.ee_T_cam_spread_rad = fieldAs<double>(spread, "ee_T_cam_rad", where + ": hand_eye_spread");
  he.base_T_map_spread_m = fieldAs<double>(spread, "base_T_map_m", where + ": hand_eye_spread");
  he.base_T_map_spread_rad = fieldAs<double>(spread, "base_T_map_rad", where + ": hand_eye_spread");
  return he;
}

FkVisionCheck fkCheckFromJson(const nlohmann::json& doc, const std::string& where) {
  FkVisionCheck c;
  c.hand_eye = handEyeFromJson(doc, where);
  const nlohmann::json& samples = field(doc, "samples", where);
  if (!samples.is_array()) throw InputError(where + ": field 'samples': expected an array");
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const std::string sw = where + ": samples[" + std::to_string(i) + "]";
    const nlohmann::json& j = samples[i];
    FkVisionSample s;
    s.name = fieldAs<std::string>(j, "name", sw);
    s.held_out = fieldAs<bool>(j, "held_out", sw);
    s.base_p_cam_fk = report_detail::vector3FromJson(field(j, "P", sw), sw + ": P");
    s.base_p_cam_vision = report_detail::vector3FromJson(field(j, "P_c", sw), sw + ": P_c");
    s.position_error_m = fieldAs<double>(j, "error_m", sw);
    s.rotation_error_rad = fieldAs<double>(j, "angle_rad", sw);
    c.samples.push_back(std::move(s));
  }
  c.mean_error_m = fieldAs<double>(doc, "mean_error_m", where);
  c.max_error_m = fieldAs<double>(doc, "max_error_m", where);
  return c;
}

}  // namespace

nlohmann::json fkCheckJson(const FkVisionCheck& check) {
  const HandEyeResult& he = check.hand_eye;
  const HandEyeSolution& best = he.best();
  nlohmann::json doc = jsonDocument("armcal.fk_check", kFkCheckFormatVersion);
  doc["hand_eye"] = handEyeMethodsJson(he);
  doc["best"] = best.method;
  doc["ee_T_cam"] = poseToRowMajor(best.ee_T_cam);
  doc["base_T_map"] = poseToRowMajor(best.base_T_map);
  doc["hand_eye_spread"] = {{"ee_T_cam_m", he.ee_T_cam_spread_m},
                            {"ee_T_cam_rad", he.ee_T_cam_spread_rad},
                            {"base_T_map_m", he.base_T_map_spread_m},
                            {"base_T_map_rad", he.base_T_map_spread_rad}};
  nlohmann::json rows = nlohmann::json::array();
  for (const FkVisionSample& s : check.samples) {
    rows.push_back({{"name", s.name},
                    {"held_out", s.held_out},
                    {"P", vec(s.base_p_cam_fk)},
                    {"P_c", vec(s.base_p_cam_vision)},
                    {"error_m", s.position_error_m},
                    {"angle_rad", s.rotation_error_rad}});
  }
  doc["samples"] = rows;
  doc["mean_error_m"] = check.mean_error_m;
  doc["max_error_m"] = check.max_error_m;
  return doc;
}

FkVisionCheck readFkCheck(const std::filesystem::path& file) {
  return report_detail::readDocument(file, "armcal.fk_check", kFkCheckFormatVersion, "fk check",
                                     "docs/formats/fk_check.md", fkCheckFromJson);
}

}  // namespace armcal
