#include "armcal/calibration/dataset.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "armcal/calibration/board_observation.hpp"
#include "armcal/calibration/pattern_spec.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "armcal/core/yaml_keys.hpp"
#include "armcal/core/yaml_util.hpp"

namespace armcal {

namespace fs = std::filesystem;

namespace {
constexpr int kDatasetVersion = 2;  // 2: `target` (a board instead of a map); a dataset without one is written as 1
constexpr int kTruthVersion = 1;

void checkFormat(const YAML::Node& root, const std::string& format, int max_version, const std::string& where) {
  const std::string f = yamlString(root, "format", where);
  if (f != format) throw InputError(where + ": field 'format': expected '" + format + "', got '" + f + "'");
  const int v = yamlInt(root, "format_version", where);
  if (v < 1 || v > max_version) {
    throw InputError(where + ": field 'format_version': expected 1.." + std::to_string(max_version) + ", got " +
                     std::to_string(v));
  }
}

void emitPose(YAML::Emitter& out, const std::string& key, const Pose& T) {
  out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (double v : poseToRowMajor(T)) out << v;
  out << YAML::EndSeq;
}

void emitJoints(YAML::Emitter& out, const std::string& key, const std::vector<double>& q, double to_rad) {
  out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (double v : q) out << v / to_rad;
  out << YAML::EndSeq;
}

std::int64_t yamlInt64(const YAML::Node& node, const std::string& key, const std::string& where) {
  const YAML::Node v = yamlRequire(node, key, where);
  try {
    return v.as<std::int64_t>();
  } catch (const YAML::Exception&) {
    throw InputError(where + ": field '" + key + "': expected an integer, got '" +
                     (v.IsScalar() ? v.Scalar() : std::string("a non-scalar")) + "'");
  }
}

Pose yamlPose(const YAML::Node& node, const std::string& key, const std::string& where) {
  return poseFromRowMajor(yamlDoubles(node, key, 16, where), where + ": field '" + key + "'");
}

double lengthUnitToMetres(const std::string& units, const std::string& where) {
  if (units == "m") return 1.0;
  if (units == "mm") return 1e-3;
  throw InputError(where + ": expected 'm' or 'mm', got '" + units + "'");
}

/// The rotation of a sample's tool pose from whichever of tool_quaternion / tool_rpy /
/// tool_rotation_vector it gives (exactly one).
Eigen::Matrix3d toolRotation(const YAML::Node& s, double to_rad, const std::string& w) {
  const int given = (s["tool_quaternion"] ? 1 : 0) + (s["tool_rpy"] ? 1 : 0) + (s["tool_rotation_vector"] ? 1 : 0);
  if (given != 1) {
    throw InputError(w +
                     ": field 'tool_position' needs exactly one of 'tool_quaternion' [x, y, z, w], 'tool_rpy' "
                     "[roll, pitch, yaw] or 'tool_rotation_vector' [rx, ry, rz], got " +
                     std::to_string(given));
  }
  if (s["tool_quaternion"]) {
    const std::vector<double> v = yamlDoubles(s, "tool_quaternion", 4, w);
    const Eigen::Quaterniond q(v[3], v[0], v[1], v[2]);
    if (std::abs(q.norm() - 1.0) > 1e-4) {
      throw InputError(w +
                       ": field 'tool_quaternion': expected a unit quaternion [x, y, z, w] (norm 1 within 1e-4), "
                       "got norm " +
                       std::to_string(q.norm()));
    }
    return q.normalized().toRotationMatrix();
  }
  if (s["tool_rpy"]) {
    const std::vector<double> v = yamlDoubles(s, "tool_rpy", 3, w);
    return fromRollPitchYaw(v[0] * to_rad, v[1] * to_rad, v[2] * to_rad);
  }
  const std::vector<double> v = yamlDoubles(s, "tool_rotation_vector", 3, w);
  const Eigen::Vector3d r = Eigen::Vector3d(v[0], v[1], v[2]) * to_rad;
  if (r.norm() == 0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(r.norm(), r / r.norm()).toRotationMatrix();
}

/// Refuses a tool position farther than 1 km from the base: finite, but no robot's (most likely a
/// value in other units than pose_units says, or a corrupt number).
void checkToolReach(const Pose& base_T_tool, const std::string& field, const std::string& w) {
  constexpr double kMaxReach = 1000.0;  // metres
  const double d = base_T_tool.translation().norm();
  if (d <= kMaxReach) return;
  std::ostringstream m;
  m.precision(6);
  m << w << ": field '" << field << "': expected a tool position within 1 km of the robot base, got " << d
    << " m from it (check the numbers and pose_units)";
  throw InputError(m.str());
}

/// A sample's robot-reported tool pose, when it gives one.
std::optional<Pose> toolPose(const YAML::Node& s, double to_m, double to_rad, const std::string& w) {
  const bool matrix = static_cast<bool>(s["base_T_tool"]);
  const bool split = s["tool_position"] || s["tool_quaternion"] || s["tool_rpy"] || s["tool_rotation_vector"];
  if (!matrix && !split) return std::nullopt;
  if (matrix && split) {
    throw InputError(w + ": give the tool pose either as 'base_T_tool' or as 'tool_position' + a rotation, not both");
  }
  Pose T = Pose::Identity();
  if (matrix) {
    T = yamlPose(s, "base_T_tool", w);
    T.translation() *= to_m;
    checkToolReach(T, "base_T_tool", w);
    return T;
  }
  if (!s["tool_position"]) throw InputError(w + ": a tool rotation is given but no 'tool_position' [x, y, z]");
  const std::vector<double> p = yamlDoubles(s, "tool_position", 3, w);
  T.linear() = toolRotation(s, to_rad, w);
  T.translation() = Eigen::Vector3d(p[0], p[1], p[2]) * to_m;
  checkToolReach(T, "tool_position", w);
  return T;
}

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  out.push_back(cur);
  for (auto& s : out) {
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t");
    s = b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  }
  return out;
}
}  // namespace

double jointUnitToRadians(const std::string& units, const std::string& where) {
  if (units == "rad") return 1.0;
  if (units == "deg") return units::kRadPerDeg;
  throw InputError(where + ": joint units: expected 'rad' or 'deg', got '" + units + "'");
}

const char* handEyeSetupName(HandEyeSetup setup) {
  return setup == HandEyeSetup::kEyeToHand ? "eye_to_hand" : "eye_in_hand";
}

fs::path Dataset::robotPath() const {
  if (robot_file.empty()) {
    throw InputError((folder / "dataset.yaml").string() +
                     ": no field 'robot': this dataset has robot-reported tool poses only; this command needs a robot "
                     "model and joint readings (`armcal handeye` works from the tool poses)");
  }
  return resolve(robot_file);
}

fs::path Dataset::mapPath() const {
  if (map_file.empty()) {
    throw InputError(
        (folder / "dataset.yaml").string() + ": no field 'map': this dataset's target is a board (field " +
        "'target'); this command needs a marker map (`armcal handeye` and `armcal identify` work with a board)");
  }
  return resolve(map_file);
}

bool Dataset::hasToolPoses() const {
  if (samples.empty()) return false;
  for (const auto& s : samples)
    if (!s.base_T_tool) return false;
  return true;
}

fs::path Dataset::resolve(const fs::path& relative) const {
  if (relative.is_absolute()) return relative;
  return folder / relative;
}

std::vector<std::size_t> Dataset::calibrationIndices() const {
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (!samples[i].held_out) idx.push_back(i);
  return idx;
}

std::vector<std::size_t> Dataset::heldOutIndices() const {
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (samples[i].held_out) idx.push_back(i);
  return idx;
}

std::vector<DatasetSample> loadJointCsv(const fs::path& csv, const std::string& units) {
  const double to_rad = jointUnitToRadians(units, csv.string());
  std::istringstream in(readTextFile(csv));
  std::string line;
  int line_no = 0;
  bool have_header = false;
  std::vector<DatasetSample> samples;
  std::size_t n_joints = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto cells = splitCsvLine(line);
    const std::string where = csv.string() + ": line " + std::to_string(line_no);
    if (!have_header) {
      if (cells.size() < 3 || cells[0] != "sample" || cells[1] != "image") {
        throw InputError(where + ": expected the header 'sample,image,q1,...,qn'");
      }
      n_joints = cells.size() - 2;
      have_header = true;
      continue;
    }
    DatasetSample s;
    s.name = cells[0];
    if (cells.size() < 2) throw InputError(where + ": expected 'sample,image,q1..qn'");
    s.image = cells[1];
    if (cells.size() - 2 != n_joints) {
      throw InputError(where + " (sample '" + s.name + "'): expected " + std::to_string(n_joints) +
                       " joint values as the header declares, got " + std::to_string(cells.size() - 2));
    }
    for (std::size_t j = 2; j < cells.size(); ++j) {
      char* end = nullptr;
      const double v = std::strtod(cells[j].c_str(), &end);
      if (cells[j].empty() || *end != '\0' || !std::isfinite(v)) {
        throw InputError(where + " (sample '" + s.name + "'): column " + std::to_string(j + 1) +
                         ": expected a number, got '" + cells[j] + "'");
      }
      s.q.push_back(v * to_rad);
    }
    samples.push_back(std::move(s));
  }
  if (!have_header) throw InputError(csv.string() + ": empty CSV (expected 'sample,image,q1,...,qn')");
  return samples;
}

void saveJointCsv(const fs::path& csv, const std::vector<std::vector<double>>& q, const std::vector<std::string>& names,
                  const std::vector<std::string>& images, const std::string& units, Overwrite policy) {
  const double to_rad = jointUnitToRadians(units, csv.string());
  std::ostringstream out;
  out.precision(12);
  const std::size_t n = q.empty() ? 0 : q[0].size();
  out << "sample,image";
  for (std::size_t j = 0; j < n; ++j) out << ",q" << j + 1;
  out << "\n";
  for (std::size_t i = 0; i < q.size(); ++i) {
    out << (i < names.size() ? names[i] : "s" + std::to_string(i)) << ","
        << (i < images.size() ? images[i] : std::string());
    for (double v : q[i]) out << "," << v / to_rad;
    out << "\n";
  }
  writeTextAtomically(csv, out.str(), policy);
}

/// `setup`, `pose_units` and `pose_sigma` (the latter in the pose units, stored in SI).
static void readPoseFields(const YAML::Node& root, const std::string& file, Dataset& ds) {
  if (root["setup"]) {
    const std::string v = yamlString(root, "setup", file);
    if (v != "eye_in_hand" && v != "eye_to_hand") {
      throw InputError(file + ": field 'setup': expected 'eye_in_hand' or 'eye_to_hand', got '" + v + "'");
    }
    ds.setup = v == "eye_to_hand" ? HandEyeSetup::kEyeToHand : HandEyeSetup::kEyeInHand;
  }
  if (const YAML::Node u = root["pose_units"]) {
    const std::string w = file + ": pose_units";
    if (!u.IsMap()) throw InputError(w + ": expected a map {length: m|mm, angle: rad|deg}");
    requireKnownKeys(u, {"length", "angle"}, w);
    if (u["length"]) ds.pose_length_units = yamlString(u, "length", w);
    if (u["angle"]) ds.pose_angle_units = yamlString(u, "angle", w);
  }
  const double to_m = lengthUnitToMetres(ds.pose_length_units, file + ": field 'pose_units.length'");
  const double to_rad = jointUnitToRadians(ds.pose_angle_units, file + ": field 'pose_units.angle'");
  if (const YAML::Node sg = root["pose_sigma"]) {
    const std::string w = file + ": pose_sigma";
    if (!sg.IsMap()) throw InputError(w + ": expected a map {position: σ, rotation: σ} in the pose units");
    requireKnownKeys(sg, {"position", "rotation"}, w);
    ds.pose_sigma_position = yamlDouble(sg, "position", w) * to_m;
    ds.pose_sigma_rotation = yamlDouble(sg, "rotation", w) * to_rad;
    if (!(ds.pose_sigma_position > 0) || !(ds.pose_sigma_rotation > 0) || !std::isfinite(ds.pose_sigma_position) ||
        !std::isfinite(ds.pose_sigma_rotation)) {
      throw InputError(w + ": expected position and rotation σ > 0 and finite");
    }
  }
}

/// `map` or (version 2) `target`: exactly one names what the images show.
static void readTarget(const YAML::Node& root, const std::string& file, Dataset& ds) {
  if (root["map"] && root["target"]) {
    throw InputError(file + ": give the target either as 'map' (a marker map file) or as 'target' (a board), not both");
  }
  if (root["map"]) {
    ds.map_file = yamlString(root, "map", file);
    return;
  }
  if (!root["target"]) {
    throw InputError(file + ": missing field 'map' (a marker map file) or 'target' (a chessboard or ChArUco board)");
  }
  const std::string w = file + ": target";
  if (yamlInt(root, "format_version", file) < 2) throw InputError(w + ": needs format_version: 2");
  const YAML::Node t = root["target"];
  if (!t.IsMap()) {
    throw InputError(w + ": expected a map {type: chessboard|charuco, ...} (docs/formats/dataset.md)");
  }
  PatternFields fields;
  for (const auto& kv : t) {
    const std::string key = kv.first.as<std::string>();
    if (!kv.second.IsScalar()) throw InputError(w + ": field '" + key + "': expected a single value");
    fields.emplace_back(key, kv.second.Scalar());
  }
  ds.target = patternFromFields(fields, w);
  requireOrientableBoard(*ds.target, w);
}

static Dataset loadDatasetBody(const fs::path& dir_or_yaml) {
  fs::path yaml = dir_or_yaml;
  std::error_code ec;
  if (fs::is_directory(dir_or_yaml, ec)) yaml = dir_or_yaml / "dataset.yaml";
  const std::string file = yaml.string();
  const YAML::Node root = loadYamlFile(yaml);
  checkFormat(root, "armcal.dataset", kDatasetVersion, file);
  requireKnownKeys(
      root,
      {"format", "format_version", "description", "robot", "camera", "map", "truth", "camera_source", "joint_source",
       "joint_units", "joint_resolution", "joints_csv", "samples", "setup", "pose_units", "pose_sigma", "target"},
      file);

  Dataset ds;
  ds.folder = yaml.parent_path().empty() ? fs::path(".") : yaml.parent_path();
  if (root["robot"]) ds.robot_file = yamlString(root, "robot", file);
  ds.camera_file = yamlString(root, "camera", file);
  readTarget(root, file, ds);
  if (root["truth"]) ds.truth_file = yamlString(root, "truth", file);
  if (root["description"]) ds.description = yamlString(root, "description", file);
  if (root["camera_source"]) ds.camera_source = yamlString(root, "camera_source", file);
  if (root["joint_source"]) ds.joint_source = yamlString(root, "joint_source", file);
  ds.joint_units = root["joint_units"] ? yamlString(root, "joint_units", file) : "rad";
  const double to_rad = jointUnitToRadians(ds.joint_units, file + ": field 'joint_units'");
  ds.joint_resolution = yamlDoubleOr(root, "joint_resolution", 0.0, file) * to_rad;
  if (ds.joint_resolution < 0) throw InputError(file + ": field 'joint_resolution': expected a value >= 0");
  readPoseFields(root, file, ds);
  const double to_m = lengthUnitToMetres(ds.pose_length_units, file + ": field 'pose_units.length'");
  const double pose_to_rad = jointUnitToRadians(ds.pose_angle_units, file + ": field 'pose_units.angle'");

  if (root["joints_csv"]) {
    ds.joints_csv = yamlString(root, "joints_csv", file);
    ds.samples = loadJointCsv(ds.resolve(ds.joints_csv), ds.joint_units);
  }
  const YAML::Node samples = root["samples"];
  if (samples && !samples.IsSequence()) throw InputError(file + ": field 'samples': expected a list");
  if (samples && !ds.joints_csv.empty() && samples.size() > 0) {
    throw InputError(file + ": give the joint readings either in 'samples' or in 'joints_csv', not both");
  }
  if (samples) {
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const YAML::Node s = samples[i];
      DatasetSample d;
      const std::string where = file + ": samples[" + std::to_string(i) + "]";
      requireKnownKeys(
          s,
          {"name", "image", "role", "q", "q_true", "base_T_cam_true", "device_timestamp_ns", "joints_time_s",
           "base_T_tool", "tool_position", "tool_quaternion", "tool_rpy", "tool_rotation_vector"},
          where);
      d.name = s["name"] ? yamlString(s, "name", where) : "s" + std::to_string(i);
      const std::string w = file + ": sample '" + d.name + "'";
      d.image = yamlString(s, "image", w);
      d.base_T_tool = toolPose(s, to_m, pose_to_rad, w);
      if (s["q"] || !d.base_T_tool) {
        for (double v : yamlDoubles(s, "q", -1, w)) d.q.push_back(v * to_rad);
      }
      if (s["role"]) {
        const std::string role = yamlString(s, "role", w);
        if (role != "calibration" && role != "held_out") {
          throw InputError(w + ": field 'role': expected 'calibration' or 'held_out', got '" + role + "'");
        }
        d.held_out = role == "held_out";
      }
      if (s["q_true"]) {
        std::vector<double> qt;
        for (double v : yamlDoubles(s, "q_true", -1, w)) qt.push_back(v * to_rad);
        d.q_true = qt;
      }
      if (s["base_T_cam_true"]) d.base_T_cam_true = yamlPose(s, "base_T_cam_true", w);
      if (s["device_timestamp_ns"]) d.device_timestamp_ns = yamlInt64(s, "device_timestamp_ns", w);
      if (s["joints_time_s"]) {
        const std::vector<double> t = yamlDoubles(s, "joints_time_s", 2, w);
        d.joints_time_s = std::array<double, 2>{t[0], t[1]};
      }
      ds.samples.push_back(std::move(d));
    }
  }
  if (ds.samples.empty()) throw InputError(file + ": no samples (field 'samples' or 'joints_csv')");
  if (ds.robot_file.empty() && !ds.hasToolPoses()) {
    throw InputError(file +
                     ": field 'robot' is required (only a dataset whose every sample has a tool pose may omit it)");
  }
  std::set<std::string> names;
  for (const auto& s : ds.samples) {
    if (!names.insert(s.name).second) throw InputError(file + ": duplicate sample name '" + s.name + "'");
  }
  return ds;
}

Dataset loadDataset(const fs::path& dir_or_yaml) {
  std::error_code ec;
  const fs::path yaml = fs::is_directory(dir_or_yaml, ec) ? dir_or_yaml / "dataset.yaml" : dir_or_yaml;
  return withYamlErrors(yaml.string(), [&] { return loadDatasetBody(dir_or_yaml); });
}

void validateJointCount(const Dataset& ds, std::size_t n_joints) {
  const std::string file =
      ds.joints_csv.empty() ? (ds.folder / "dataset.yaml").string() : ds.resolve(ds.joints_csv).string();
  for (const auto& s : ds.samples) {
    if (s.q.empty() && s.base_T_tool) {
      throw InputError(file + ": sample '" + s.name +
                       "': no joint readings (field 'q'); this command needs them (`armcal handeye` works from the "
                       "tool poses alone)");
    }
    if (s.q.size() != n_joints) {
      throw InputError(file + ": sample '" + s.name + "': expected " + std::to_string(n_joints) +
                       " joint values (the robot model " + ds.robot_file.string() + " has " + std::to_string(n_joints) +
                       " joints), got " + std::to_string(s.q.size()));
    }
    if (s.q_true && s.q_true->size() != n_joints) {
      throw InputError((ds.folder / "dataset.yaml").string() + ": sample '" + s.name + "': field 'q_true': expected " +
                       std::to_string(n_joints) + " joint values, got " + std::to_string(s.q_true->size()));
    }
  }
}

void saveDataset(const Dataset& ds, Overwrite policy) {
  const double to_rad = jointUnitToRadians(ds.joint_units, "dataset");
  YAML::Emitter out;
  out.SetDoublePrecision(12);
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << "armcal.dataset";
  out << YAML::Key << "format_version" << YAML::Value << (ds.target ? kDatasetVersion : 1);
  if (!ds.description.empty()) out << YAML::Key << "description" << YAML::Value << ds.description;
  if (!ds.robot_file.empty()) out << YAML::Key << "robot" << YAML::Value << ds.robot_file.generic_string();
  out << YAML::Key << "camera" << YAML::Value << ds.camera_file.generic_string();
  if (ds.target) {
    out << YAML::Key << "target" << YAML::Value << YAML::Flow << YAML::BeginMap;
    for (const auto& [k, v] : patternFields(*ds.target)) out << YAML::Key << k << YAML::Value << v;
    out << YAML::EndMap;
  } else {
    out << YAML::Key << "map" << YAML::Value << ds.map_file.generic_string();
  }
  if (!ds.truth_file.empty()) out << YAML::Key << "truth" << YAML::Value << ds.truth_file.generic_string();
  if (!ds.camera_source.empty()) out << YAML::Key << "camera_source" << YAML::Value << ds.camera_source;
  if (!ds.joint_source.empty()) out << YAML::Key << "joint_source" << YAML::Value << ds.joint_source;
  out << YAML::Key << "joint_units" << YAML::Value << ds.joint_units;
  if (ds.joint_resolution > 0) out << YAML::Key << "joint_resolution" << YAML::Value << ds.joint_resolution / to_rad;
  const double to_m = lengthUnitToMetres(ds.pose_length_units, "dataset pose units");
  const double pose_to_rad = jointUnitToRadians(ds.pose_angle_units, "dataset pose units");
  if (ds.setup != HandEyeSetup::kEyeInHand) out << YAML::Key << "setup" << YAML::Value << handEyeSetupName(ds.setup);
  if (ds.pose_length_units != "m" || ds.pose_angle_units != "rad") {
    out << YAML::Key << "pose_units" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "length"
        << YAML::Value << ds.pose_length_units << YAML::Key << "angle" << YAML::Value << ds.pose_angle_units
        << YAML::EndMap;
  }
  if (ds.pose_sigma_position > 0 && ds.pose_sigma_rotation > 0) {
    out << YAML::Key << "pose_sigma" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "position"
        << YAML::Value << ds.pose_sigma_position / to_m << YAML::Key << "rotation" << YAML::Value
        << ds.pose_sigma_rotation / pose_to_rad << YAML::EndMap;
  }
  out << YAML::Key << "samples" << YAML::Value << YAML::BeginSeq;
  for (const auto& s : ds.samples) {
    out << YAML::BeginMap;
    out << YAML::Key << "name" << YAML::Value << s.name;
    out << YAML::Key << "image" << YAML::Value << s.image.generic_string();
    out << YAML::Key << "role" << YAML::Value << (s.held_out ? "held_out" : "calibration");
    if (!s.q.empty() || !s.base_T_tool) emitJoints(out, "q", s.q, to_rad);
    if (s.base_T_tool) {
      Pose T = *s.base_T_tool;
      T.translation() /= to_m;
      emitPose(out, "base_T_tool", T);
    }
    if (s.q_true) emitJoints(out, "q_true", *s.q_true, to_rad);
    if (s.base_T_cam_true) emitPose(out, "base_T_cam_true", *s.base_T_cam_true);
    if (s.device_timestamp_ns) out << YAML::Key << "device_timestamp_ns" << YAML::Value << *s.device_timestamp_ns;
    if (s.joints_time_s) {
      out << YAML::Key << "joints_time_s" << YAML::Value << YAML::Flow << YAML::BeginSeq << (*s.joints_time_s)[0]
          << (*s.joints_time_s)[1] << YAML::EndSeq;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  writeTextAtomically(ds.folder / "dataset.yaml", std::string(out.c_str()) + "\n", policy);
}

static SimulationTruth loadSimulationTruthBody(const fs::path& path) {
  const std::string file = path.string();
  const YAML::Node root = loadYamlFile(path);
  checkFormat(root, "armcal.simulation_truth", kTruthVersion, file);
  SimulationTruth t;
  t.robot_file = yamlString(root, "robot", file);
  t.ee_T_cam = yamlPose(root, "ee_T_cam", file);
  t.base_T_map = yamlPose(root, "base_T_map", file);
  t.joint_quantum = yamlDoubleOr(root, "joint_quantum_rad", 0.0, file);
  if (root["quantisation_floor"]) {
    const YAML::Node f = root["quantisation_floor"];
    const std::string w = file + ": quantisation_floor";
    t.floor_mean_m = yamlDouble(f, "held_out_mean_m", w);
    t.floor_max_m = yamlDouble(f, "held_out_max_m", w);
    t.floor_all_mean_m = yamlDouble(f, "all_mean_m", w);
  }
  return t;
}

SimulationTruth loadSimulationTruth(const fs::path& path) {
  return withYamlErrors(path.string(), [&] { return loadSimulationTruthBody(path); });
}

void saveSimulationTruth(const fs::path& path, const SimulationTruth& t, Overwrite policy) {
  YAML::Emitter out;
  out.SetDoublePrecision(15);
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << "armcal.simulation_truth";
  out << YAML::Key << "format_version" << YAML::Value << kTruthVersion;
  out << YAML::Key << "robot" << YAML::Value << t.robot_file.generic_string();
  emitPose(out, "ee_T_cam", t.ee_T_cam);
  emitPose(out, "base_T_map", t.base_T_map);
  out << YAML::Key << "joint_quantum_rad" << YAML::Value << t.joint_quantum;
  out << YAML::Key << "quantisation_floor" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "held_out_mean_m" << YAML::Value << t.floor_mean_m;
  out << YAML::Key << "held_out_max_m" << YAML::Value << t.floor_max_m;
  out << YAML::Key << "all_mean_m" << YAML::Value << t.floor_all_mean_m;
  out << YAML::EndMap << YAML::EndMap;
  writeTextAtomically(path, std::string(out.c_str()) + "\n", policy);
}

}  // namespace armcal
