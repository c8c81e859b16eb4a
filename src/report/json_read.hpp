// Internal to the report module: what the readers of its documents share (calibration_report,
// detection_report, fk_check_report) — reading a document, a field that must be there, and a pose
// read back bit for bit.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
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

/// What a field of type T must hold, for messages ("a number", "an array of strings", …).
template <class T>
const char* expectedKind();
template <>
inline const char* expectedKind<double>() {
  return "a number";
}
template <>
inline const char* expectedKind<bool>() {
  return "true or false";
}
template <>
inline const char* expectedKind<std::string>() {
  return "a string";
}
template <>
inline const char* expectedKind<std::vector<double>>() {
  return "an array of numbers";
}
template <>
inline const char* expectedKind<std::vector<int>>() {
  return "an array of integers";
}
template <>
inline const char* expectedKind<std::vector<std::string>>() {
  return "an array of strings";
}

/// True when `v` holds a T exactly: a number for double (not a boolean), and so on element by element
/// for arrays (integers are checked by jsonInt, core/json_document.hpp).
template <class T>
bool holds(const nlohmann::json& v) {
  if constexpr (std::is_same_v<T, double>) {
    return v.is_number();
  } else if constexpr (std::is_same_v<T, bool>) {
    return v.is_boolean();
  } else if constexpr (std::is_same_v<T, std::string>) {
    return v.is_string();
  } else {
    if (!v.is_array()) return false;
    for (const auto& e : v)
      if (!holds<typename T::value_type>(e)) return false;
    return true;
  }
}

/// `v` as a T; throws InputError "<where>: expected <kind>". Integers go through jsonInt, so a
/// fraction or a number beyond int's range is refused with it.
template <class T>
T valueAs(const nlohmann::json& v, const std::string& where) {
  if constexpr (std::is_same_v<T, int>) {
    return jsonInt(v, where);
  } else if constexpr (std::is_same_v<T, std::vector<int>>) {
    if (!v.is_array()) throw InputError(where + ": expected " + expectedKind<T>());
    std::vector<int> out;
    for (std::size_t i = 0; i < v.size(); ++i) out.push_back(jsonInt(v[i], where + "[" + std::to_string(i) + "]"));
    return out;
  } else {
    if (!holds<T>(v)) throw InputError(where + ": expected " + expectedKind<T>());
    return v.get<T>();
  }
}

/// j[key] as a T; throws InputError "<where>: field '<key>' missing" or "<where>: field '<key>':
/// expected <kind>" (so a reader's messages name the field and what it must hold).
template <class T>
T fieldAs(const nlohmann::json& j, const char* key, const std::string& where) {
  return valueAs<T>(field(j, key, where), where + ": field '" + key + "'");
}

/// A pose written as poseToRowMajor: checked as a rigid transform (InputError naming `where`), then
/// taken bit for bit, so a reader computes with exactly the pose the writer had.
inline Pose poseBitForBit(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array()) throw InputError(where + ": expected 16 numbers (row-major 4x4)");
  const Eigen::Matrix4d M = matrixFromRowMajor(valueAs<std::vector<double>>(j, where), where);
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
    points.emplace_back(valueAs<double>(p[0], where), valueAs<double>(p[1], where));
  }
  return points;
}

/// 3 numbers.
inline Eigen::Vector3d vector3FromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) throw InputError(where + ": expected 3 numbers");
  return {valueAs<double>(j[0], where), valueAs<double>(j[1], where), valueAs<double>(j[2], where)};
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
