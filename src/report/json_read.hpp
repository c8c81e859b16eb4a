// Internal to the report module: what the readers of its documents share (calibration_report,
// detection_report, fk_check_report) — reading a document, a field that must be there, and a pose
// read back bit for bit.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "armcal/core/error.hpp"
#include "armcal/core/json_document.hpp"
#include "armcal/core/transform.hpp"

namespace armcal::report_detail {

/// j[key]; throws InputError "<where>: field '<key>' missing" when `j` is no object holding it.
inline const nlohmann::json& field(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw InputError(where + ": field '" + key + "' missing");
  return j[key];
}

/// A pose written as poseToRowMajor: checked as a rigid transform (InputError naming `where`), then
/// taken bit for bit, so a reader computes with exactly the pose the writer had.
inline Pose poseBitForBit(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array()) throw InputError(where + ": expected 16 numbers (row-major 4x4)");
  const Eigen::Matrix4d M = matrixFromRowMajor(j.get<std::vector<double>>(), where);
  (void)poseFromMatrix(M, where);
  Pose T = Pose::Identity();
  T.matrix() = M;
  return T;
}

/// An array of [x, y] pairs.
inline std::vector<Eigen::Vector2d> pointsFromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array()) throw InputError(where + ": expected an array of [x, y] pairs");
  std::vector<Eigen::Vector2d> points;
  for (const auto& p : j) {
    if (!p.is_array() || p.size() != 2) throw InputError(where + ": expected an array of [x, y] pairs");
    points.emplace_back(p[0].get<double>(), p[1].get<double>());
  }
  return points;
}

/// 3 numbers.
inline Eigen::Vector3d vector3FromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) throw InputError(where + ": expected 3 numbers");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

/// Reads the armcal document `file` of `format` (version ≤ max_version, readJsonDocument) and
/// returns parse(doc, file as text); a field of the wrong type (nlohmann's exception, whose text is
/// not for users) becomes InputError "<file>: malformed <what>: … as <doc_page> describes".
template <class Parse>
auto readDocument(const std::filesystem::path& file, const std::string& format, int max_version, const char* what,
                  const char* doc_page, Parse parse) {
  const std::string where = file.string();
  const nlohmann::json doc = readJsonDocument(file, format, max_version);
  try {
    return parse(doc, where);
  } catch (const nlohmann::json::exception&) {
    throw InputError(where + ": malformed " + what +
                     ": a field has the wrong type (numbers, booleans, strings and arrays as " + doc_page +
                     " describes)");
  }
}

}  // namespace armcal::report_detail
