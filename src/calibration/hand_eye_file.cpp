#include "armcal/calibration/hand_eye_file.hpp"

#include <yaml-cpp/yaml.h>

#include "armcal/core/error.hpp"
#include "armcal/core/yaml_util.hpp"

namespace armcal {

namespace {

Pose readPose(const YAML::Node& root, const std::string& key, const std::string& where) {
  if (!root[key]) throw InputError(where + ": missing field '" + key + "' (a row-major 4x4 matrix, 16 numbers)");
  YAML::Node node = root[key];
  // Accept both `key: [16 numbers]` and `key: {matrix: [16 numbers], ...}`.
  std::vector<double> m;
  if (node.IsMap()) {
    m = yamlDoubles(node, "matrix", 16, where + ": field '" + key + "'");
  } else {
    m = yamlDoubles(root, key, 16, where);
  }
  return poseFromRowMajor(m, where + ": field '" + key + "'");
}

void emitPose(YAML::Emitter& out, const std::string& key, const Pose& T) {
  out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (double v : poseToRowMajor(T)) out << v;
  out << YAML::EndSeq;
}

}  // namespace

static HandEye loadHandEyeBody(const std::filesystem::path& path) {
  const std::string where = path.string();
  const YAML::Node root = loadYamlFile(path);
  if (!root.IsMap()) throw InputError(where + ": expected a YAML mapping with fields ee_T_cam and base_T_map");
  HandEye he;
  if (root["format"]) he.source_format = yamlString(root, "format", where);
  he.ee_T_cam = readPose(root, "ee_T_cam", where);
  he.base_T_map = readPose(root, "base_T_map", where);
  if (root["model_covariance"]) {
    const YAML::Node c = root["model_covariance"];
    const std::string field = where + ": field 'model_covariance'";
    if (!c.IsMap() || !c["parameters"] || !c["parameters"].IsSequence()) {
      throw InputError(field + ": expected a mapping with 'parameters' (names) and 'matrix' (row-major numbers)");
    }
    for (const auto& n : c["parameters"]) he.model_covariance.parameters.push_back(n.as<std::string>());
    const std::size_t L = he.model_covariance.parameters.size();
    const std::vector<double> m = yamlDoubles(c, "matrix", static_cast<int>(L * L), field);
    Eigen::MatrixXd C(static_cast<Eigen::Index>(L), static_cast<Eigen::Index>(L));
    for (std::size_t i = 0; i < L; ++i)
      for (std::size_t j = 0; j < L; ++j) C(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = m[i * L + j];
    if (!C.allFinite() ||
        (C - C.transpose()).cwiseAbs().maxCoeff() > 1e-9 * std::max(1e-300, C.cwiseAbs().maxCoeff()) ||
        (C.diagonal().array() < 0).any()) {
      throw InputError(field + ": the matrix must be finite and symmetric with a non-negative diagonal");
    }
    he.model_covariance.covariance = C;
  }
  return he;
}

HandEye loadHandEye(const std::filesystem::path& path) {
  return withYamlErrors(path.string(), [&] { return loadHandEyeBody(path); });
}

void saveHandEye(const std::filesystem::path& path, const HandEye& he, Overwrite policy) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << "armcal.hand_eye";
  out << YAML::Key << "format_version" << YAML::Value << 1;
  out << YAML::Comment("row-major 4x4, metres: camera -> end-effector");
  emitPose(out, "ee_T_cam", he.ee_T_cam);
  out << YAML::Comment("row-major 4x4, metres: map -> robot base");
  emitPose(out, "base_T_map", he.base_T_map);
  if (!he.model_covariance.empty()) {
    const ModelCovariance& mc = he.model_covariance;
    out << YAML::Key << "model_covariance" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "parameters" << YAML::Value << YAML::Flow << mc.parameters;
    out << YAML::Key << "matrix" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (Eigen::Index i = 0; i < mc.covariance.rows(); ++i)
      for (Eigen::Index k = 0; k < mc.covariance.cols(); ++k) out << mc.covariance(i, k);
    out << YAML::EndSeq << YAML::EndMap;
  }
  out << YAML::EndMap;
  writeTextAtomically(path, std::string(out.c_str()) + "\n", policy);
}

}  // namespace armcal
