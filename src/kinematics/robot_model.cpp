#include "armcal/kinematics/robot_model.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "armcal/core/yaml_util.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/kinematics/urdf_robot.hpp"

namespace armcal {

namespace {
using armcal::units::kPi;
using armcal::units::kRadPerDeg;

std::string fmt(double v, int prec = 2) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(prec) << v;
  return s.str();
}

bool isRigid(const Pose& T) {
  const Eigen::Matrix3d R = T.linear();
  return T.matrix().allFinite() && (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
         std::abs(R.determinant() - 1.0) < 1e-6;
}

// A transform field: either {matrix: [16 numbers, row-major]} or {translation: [x,y,z], rpy: [r,p,y]},
// lengths/angles in the file's units.
Pose readTransform(const YAML::Node& parent, const std::string& key, const RobotFileUnits& u,
                   const std::string& where) {
  if (!parent[key]) return Pose::Identity();
  const YAML::Node node = parent[key];
  const std::string w = where + ": field '" + key + "'";
  if (!node.IsMap()) throw InputError(w + ": expected a mapping with 'matrix' or 'translation'/'rpy'");
  const double ls = u.lengthScale(), as = u.angleScale();
  if (node["matrix"]) {
    if (node["translation"] || node["rpy"]) {
      throw InputError(w + ": give either 'matrix' or 'translation'/'rpy', not both");
    }
    Eigen::Matrix4d M = matrixFromRowMajor(yamlDoubles(node, "matrix", 16, w), w + ": matrix");
    M.block<3, 1>(0, 3) *= ls;
    Pose T = poseFromMatrix(M, w + ": matrix");
    // Keep the file's rotation bit for bit when it is orthonormal to round-off, so that a model
    // saved and loaded again is identical; otherwise use poseFromMatrix's re-orthonormalised one.
    const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-12) T.linear() = R;
    return T;
  }
  Pose T = Pose::Identity();
  if (node["translation"]) {
    const std::vector<double> t = yamlDoubles(node, "translation", 3, w);
    T.translation() = Eigen::Vector3d(t[0], t[1], t[2]) * ls;
  }
  if (node["rpy"]) {
    const std::vector<double> r = yamlDoubles(node, "rpy", 3, w);
    T.linear() = fromRollPitchYaw(r[0] * as, r[1] * as, r[2] * as);
  }
  for (const auto& kv : node) {
    const std::string k = kv.first.as<std::string>();
    if (k != "translation" && k != "rpy") throw InputError(w + ": unknown field '" + k + "'");
  }
  return T;
}

std::string numText(double v) {
  for (int p = 6; p <= 17; ++p) {
    std::ostringstream s;
    s << std::setprecision(p) << v;
    if (std::stod(s.str()) == v) return s.str();
  }
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

// Shortest decimal text d of a value given in SI such that reading it back (d · scale, the very
// operation the loader performs) gives the same double: 0.0382 m is written "3.82" in cm.
std::string inUnits(double si, double scale) {
  if (scale == 1.0) return numText(si);
  for (int p = 1; p <= 17; ++p) {
    std::ostringstream s;
    s << std::setprecision(p) << si / scale;
    const bool exponent =
        s.str().find('e') != std::string::npos && std::abs(si / scale) >= 1e-4 && std::abs(si / scale) < 1e15;
    if (!exponent && std::stod(s.str()) * scale == si) return s.str();
  }
  return numText(si / scale);
}

void checkJointKeys(const YAML::Node& jn, const std::vector<std::string>& known, const std::string& w) {
  std::string list;
  for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
  if (!jn.IsMap()) throw InputError(w + ": expected a mapping with " + list);
  for (const auto& kv : jn) {
    const std::string k = kv.first.as<std::string>();
    if (std::find(known.begin(), known.end(), k) == known.end()) {
      throw InputError(w + ": unknown field '" + k + "' (expected " + list + ")");
    }
  }
}

// name, type, min, max of a joint (both conventions); `j` receives them.
void readJointCommon(const YAML::Node& jn, std::size_t i, const RobotFileUnits& u, const std::string& w, DhJoint& j) {
  j.name = jn["name"] ? yamlString(jn, "name", w) : "q" + std::to_string(i + 1);
  const std::string type = jn["type"] ? yamlString(jn, "type", w) : std::string("revolute");
  if (type == "revolute")
    j.type = JointType::kRevolute;
  else if (type == "prismatic")
    j.type = JointType::kPrismatic;
  else
    throw InputError(w + ": field 'type': expected 'revolute' or 'prismatic', got '" + type + "'");
  const double qs = j.type == JointType::kRevolute ? u.angleScale() : u.lengthScale();
  if (jn["min"]) j.q_min = yamlDouble(jn, "min", w) * qs;
  if (jn["max"]) j.q_max = yamlDouble(jn, "max", w) * qs;
  if (j.q_min > j.q_max) throw InputError(w + ": field 'min' is greater than field 'max'");
}

DhJoint readDhJoint(const YAML::Node& jn, std::size_t i, const RobotFileUnits& u, const std::string& w) {
  checkJointKeys(jn, {"name", "type", "theta_offset", "b", "a", "alpha", "min", "max"}, w);
  DhJoint j;
  readJointCommon(jn, i, u, w, j);
  const double ls = u.lengthScale(), as = u.angleScale();
  j.theta_offset = yamlDoubleOr(jn, "theta_offset", 0.0, w) * as;
  j.b = yamlDouble(jn, "b", w) * ls;
  j.a = yamlDouble(jn, "a", w) * ls;
  j.alpha = yamlDouble(jn, "alpha", w) * as;
  return j;
}

DhJoint readOriginJoint(const YAML::Node& jn, std::size_t i, const RobotFileUnits& u, const std::string& w) {
  checkJointKeys(jn, {"name", "type", "origin", "axis", "min", "max"}, w);
  DhJoint j;
  readJointCommon(jn, i, u, w, j);
  j.origin = readTransform(jn, "origin", u, w);
  const std::vector<double> a = yamlDoubles(jn, "axis", 3, w);
  const Eigen::Vector3d axis(a[0], a[1], a[2]);
  if (!(axis.norm() > 1e-12)) throw InputError(w + ": field 'axis': expected a non-zero vector");
  // Keep a unit axis bit for bit (a saved model reads back identical); normalise any other.
  j.axis = std::abs(axis.norm() - 1.0) < 1e-15 ? axis : axis.normalized();
  return j;
}

}  // namespace

double RobotFileUnits::lengthScale() const {
  if (length == "m") return 1.0;
  if (length == "cm") return 0.01;
  if (length == "mm") return 0.001;
  throw InputError("units.length: expected m, cm or mm, got '" + length + "'");
}

double RobotFileUnits::angleScale() const {
  if (angle == "rad") return 1.0;
  if (angle == "deg") return kRadPerDeg;
  throw InputError("units.angle: expected rad or deg, got '" + angle + "'");
}

std::vector<double> RobotModel::dhParameters() const {
  std::vector<double> p;
  p.reserve(4 * joints.size());
  for (const DhJoint& j : joints) {
    p.push_back(j.theta_offset);
    p.push_back(j.b);
    p.push_back(j.a);
    p.push_back(j.alpha);
  }
  return p;
}

void RobotModel::setDhParameters(const std::vector<double>& packed) {
  if (packed.size() != 4 * joints.size()) {
    throw InputError("setDhParameters: expected " + std::to_string(4 * joints.size()) + " values (4 per joint), got " +
                     std::to_string(packed.size()));
  }
  for (std::size_t i = 0; i < joints.size(); ++i) {
    joints[i].theta_offset = packed[4 * i];
    joints[i].b = packed[4 * i + 1];
    joints[i].a = packed[4 * i + 2];
    joints[i].alpha = packed[4 * i + 3];
  }
}

void RobotModel::validate(const std::string& where) const {
  if (joints.empty()) throw InputError(where + ": field 'joints': expected at least one joint");
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const DhJoint& j = joints[i];
    const std::string w = where + ": joints[" + std::to_string(i) + "]";
    for (double v : {j.theta_offset, j.b, j.a, j.alpha}) {
      if (!std::isfinite(v)) throw InputError(w + ": DH parameters must be finite");
    }
    if (!isDh()) {
      if (!isRigid(j.origin)) throw InputError(w + ": field 'origin': not a rigid transform");
      if (!j.axis.allFinite() || std::abs(j.axis.norm() - 1.0) > 1e-9) {
        throw InputError(w + ": field 'axis': expected a unit vector");
      }
    }
    if (std::isnan(j.q_min) || std::isnan(j.q_max) || j.q_min > j.q_max) {
      throw InputError(w + ": limits: expected min <= max");
    }
  }
  if (!isRigid(base_T_0)) throw InputError(where + ": field 'base_T_0': not a rigid transform");
  if (!isRigid(ee_T_tool)) throw InputError(where + ": field 'ee_T_tool': not a rigid transform");
  if (!isRigid(n_T_ee)) throw InputError(where + ": field 'n_T_ee': not a rigid transform");
  file_units.lengthScale();
  file_units.angleScale();
}

RobotData::RobotData(const RobotModel& model)
    : base_T_frame(model.joints.size() + 1, Pose::Identity()),
      jacobian(Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, model.dof())) {}

namespace {
// A revolute DH row of a preset (SI), limits ±lim.
DhJoint presetRow(const char* name, double b, double a, double alpha, double lim) {
  DhJoint j;
  j.name = name;
  j.b = b;
  j.a = a;
  j.alpha = alpha;
  j.q_min = -lim;
  j.q_max = lim;
  return j;
}
}  // namespace

RobotModel phantomxReactor() {
  RobotModel m;
  m.name = "phantomx_reactor";
  m.convention = DhConvention::kStandard;
  m.file_units = {"cm", "deg"};
  m.note =
      "PhantomX Reactor, DH table of the paper's Table 4 (cm, deg). Joint limits +-150 deg are the "
      "span of the arm's Dynamixel AX-12 servos, not from the paper.";
  const double lim = 150.0 * kRadPerDeg;
  auto joint = [&](const char* name, double b_cm, double a_cm, double alpha_deg) {
    return presetRow(name, b_cm * 0.01, a_cm * 0.01, alpha_deg * kRadPerDeg, lim);
  };
  m.joints = {joint("q1", 3.82, 0.0, 90.0), joint("q2", 3.34, 14.52, 0.0), joint("q3", 0.0, 14.37, 0.0),
              joint("q4", 0.0, 0.0, 90.0), joint("q5", 4.71, 0.0, 0.0)};
  return m;
}

RobotModel ur5e() {
  RobotModel m;
  m.name = "ur5e";
  m.convention = DhConvention::kStandard;
  m.file_units = {"m", "rad"};
  m.note =
      "Universal Robots UR5e, standard DH published by Universal Robots (Parameters for calculations "
      "of kinematics and dynamics). Joint limits +-360 deg.";
  const double h = kPi / 2, lim = 2 * kPi;
  m.joints = {
      presetRow("shoulder_pan_joint", 0.1625, 0.0, h, lim), presetRow("shoulder_lift_joint", 0.0, -0.425, 0.0, lim),
      presetRow("elbow_joint", 0.0, -0.3922, 0.0, lim),     presetRow("wrist_1_joint", 0.1333, 0.0, h, lim),
      presetRow("wrist_2_joint", 0.0997, 0.0, -h, lim),     presetRow("wrist_3_joint", 0.0996, 0.0, 0.0, lim)};
  return m;
}

std::vector<std::string> robotPresetNames() { return {"phantomx_reactor", "ur5e"}; }

RobotModel robotModelByName(const std::string& name_or_path, const std::string& base, const std::string& tip) {
  const bool preset = name_or_path == "phantomx_reactor" || name_or_path == "ur5e";
  const std::filesystem::path p(name_or_path);
  std::error_code ec;
  if (!preset && !std::filesystem::exists(p, ec)) {
    throw InputError("--robot: '" + name_or_path +
                     "' is neither a preset (phantomx_reactor, ur5e) nor an existing robot YAML or URDF file");
  }
  const bool urdf = !preset && looksLikeUrdf(p);
  if (!urdf && (!base.empty() || !tip.empty())) {
    throw InputError("--base/--tip: apply to a URDF robot only, and '" + name_or_path + "' is not a URDF");
  }
  if (name_or_path == "phantomx_reactor") return phantomxReactor();
  if (name_or_path == "ur5e") return ur5e();
  return urdf ? loadUrdfRobot(p, base, tip) : loadRobotModel(p);
}

RobotModel jointOriginModel(const RobotModel& dh) {
  if (!dh.isDh()) return dh;
  dh.validate("jointOriginModel");
  RobotModel m = dh;
  m.convention = DhConvention::kJointOrigins;
  // Constant part of a DH row: the row at q = 0 (revolute q adds to θ — Rz(q) commutes with the
  // leading Rz(θ)Tz(b) of a standard row —, prismatic q adds to b, likewise along z).
  auto rowAtZero = [&](const DhJoint& j) {
    return Pose(dhJointTransform<double>(dh.convention, j.theta_offset, j.b, j.a, j.alpha));
  };
  Pose carry = Pose::Identity();  // constant transform waiting for the next joint's origin
  for (std::size_t i = 0; i < m.joints.size(); ++i) {
    DhJoint& j = m.joints[i];
    const DhJoint& d = dh.joints[i];
    if (dh.convention == DhConvention::kStandard) {
      // (i−1)_T_i = M(q)·C_i: the motion comes first, so the origin is the previous row's C.
      j.origin = carry;
      carry = rowAtZero(d);
    } else {
      // Modified: Rx(α)Tx(a)Rz(θ)Tz(b) · M(q): the motion comes last (Rz, Tz commute with Tz, Rz).
      j.origin = carry * rowAtZero(d);
      carry = Pose::Identity();
    }
    j.axis = Eigen::Vector3d::UnitZ();
    j.theta_offset = j.b = j.a = j.alpha = 0.0;
  }
  m.n_T_ee = carry;
  return m;
}

static RobotModel robotModelFromYamlBody(const std::string& text, const std::string& where) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(where + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw InputError(where + ": expected a YAML mapping (see docs/formats/robot_model.md)");
  if (root["format"]) {
    const std::string f = yamlString(root, "format", where);
    if (f != "armcal.robot_model") {
      throw InputError(where + ": field 'format': expected 'armcal.robot_model', got '" + f + "'");
    }
    const int v = yamlInt(root, "format_version", where);
    if (v > 2)
      throw InputError(where + ": field 'format_version': version " + std::to_string(v) +
                       " is newer than this armcal reads (2)");
  }
  RobotModel m;
  m.name = root["name"] ? yamlString(root, "name", where) : std::string("robot");
  if (root["note"]) m.note = yamlString(root, "note", where);
  if (root["convention"]) {
    const std::string c = yamlString(root, "convention", where);
    if (c == "standard")
      m.convention = DhConvention::kStandard;
    else if (c == "modified")
      m.convention = DhConvention::kModified;
    else if (c == "joint_origins")
      m.convention = DhConvention::kJointOrigins;
    else
      throw InputError(where + ": field 'convention': expected 'standard', 'modified' or 'joint_origins', got '" + c +
                       "'");
  }
  const YAML::Node units = yamlRequire(root, "units", where);
  m.file_units.length = yamlString(units, "length", where + ": units");
  m.file_units.angle = yamlString(units, "angle", where + ": units");
  try {  // the units are checked here, used by the joint and transform readers
    m.file_units.lengthScale();
    m.file_units.angleScale();
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
  const YAML::Node joints = yamlRequire(root, "joints", where);
  if (!joints.IsSequence() || joints.size() == 0) {
    throw InputError(where + ": field 'joints': expected a non-empty list of joints");
  }
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const std::string w = where + ": joints[" + std::to_string(i) + "]";
    m.joints.push_back(m.isDh() ? readDhJoint(joints[i], i, m.file_units, w)
                                : readOriginJoint(joints[i], i, m.file_units, w));
  }
  m.base_T_0 = readTransform(root, "base_T_0", m.file_units, where);
  m.ee_T_tool = readTransform(root, "ee_T_tool", m.file_units, where);
  if (root["n_T_ee"] && m.isDh()) throw InputError(where + ": field 'n_T_ee': only for convention joint_origins");
  m.n_T_ee = readTransform(root, "n_T_ee", m.file_units, where);
  m.validate(where);
  return m;
}

RobotModel robotModelFromYaml(const std::string& text, const std::string& where) {
  return withYamlErrors(where, [&] { return robotModelFromYamlBody(text, where); });
}

RobotModel loadRobotModel(const std::filesystem::path& path) {
  if (looksLikeUrdf(path)) return loadUrdfRobot(path);
  return robotModelFromYaml(readTextFile(path), path.string());
}

std::string robotModelToYaml(const RobotModel& m) {
  m.validate("robotModelToYaml");
  const double ls = m.file_units.lengthScale(), as = m.file_units.angleScale();
  auto len = [&](double v) { return inUnits(v, ls); };
  auto ang = [&](double v) { return inUnits(v, as); };
  std::ostringstream y;
  y << "# armcal robot model (docs/formats/robot_model.md). Lengths in " << m.file_units.length << ", angles in "
    << m.file_units.angle << ".\n";
  // DH models stay version 1 (unchanged files); joint-origin models need version 2.
  y << "format: armcal.robot_model\nformat_version: " << (m.isDh() ? 1 : 2) << "\n";
  YAML::Emitter name_e;
  name_e << m.name;
  y << "name: " << name_e.c_str() << "\n";
  if (!m.note.empty()) {
    YAML::Emitter note_e;
    note_e << YAML::DoubleQuoted << m.note;
    y << "note: " << note_e.c_str() << "\n";
  }
  y << "convention: "
    << (m.convention == DhConvention::kStandard ? "standard"
        : m.isDh()                              ? "modified"
                                                : "joint_origins")
    << "\n";
  y << "units: {length: " << m.file_units.length << ", angle: " << m.file_units.angle << "}\n";
  auto transform = [&](const std::string& key, const Pose& T, const std::string& indent) {
    const Eigen::Matrix4d M = T.matrix();
    y << indent << key << ":\n" << indent << "  matrix: [";
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) {
        y << (c == 3 && r < 3 ? inUnits(M(r, c), ls) : numText(M(r, c))) << (r == 3 && c == 3 ? "" : ", ");
      }
      if (r < 3) y << "\n" << indent << "           ";
    }
    y << "]\n";
  };
  y << "joints:\n";
  for (const DhJoint& j : m.joints) {
    if (m.isDh()) continue;
    const bool rev = j.type == JointType::kRevolute;
    YAML::Emitter jn;
    jn << j.name;
    y << "  - name: " << jn.c_str() << "\n    type: " << (rev ? "revolute" : "prismatic") << "\n";
    y << "    axis: [" << numText(j.axis.x()) << ", " << numText(j.axis.y()) << ", " << numText(j.axis.z()) << "]\n";
    if (j.q_min > -1e299) y << "    min: " << (rev ? ang(j.q_min) : len(j.q_min)) << "\n";
    if (j.q_max < 1e299) y << "    max: " << (rev ? ang(j.q_max) : len(j.q_max)) << "\n";
    transform("origin", j.origin, "    ");
  }
  for (const DhJoint& j : m.joints) {
    if (!m.isDh()) continue;
    const bool rev = j.type == JointType::kRevolute;
    YAML::Emitter jn;
    jn << j.name;
    y << "  - {name: " << jn.c_str() << ", type: " << (rev ? "revolute" : "prismatic")
      << ", theta_offset: " << ang(j.theta_offset) << ", b: " << len(j.b) << ", a: " << len(j.a)
      << ", alpha: " << ang(j.alpha);
    if (j.q_min > -1e299) y << ", min: " << (rev ? ang(j.q_min) : len(j.q_min));
    if (j.q_max < 1e299) y << ", max: " << (rev ? ang(j.q_max) : len(j.q_max));
    y << "}\n";
  }
  transform("base_T_0", m.base_T_0, "");
  if (!m.isDh()) transform("n_T_ee", m.n_T_ee, "");
  transform("ee_T_tool", m.ee_T_tool, "");
  return y.str();
}

void saveRobotModel(const std::filesystem::path& path, const RobotModel& model, Overwrite policy) {
  writeTextAtomically(path, robotModelToYaml(model), policy);
}

void checkJointVector(const RobotModel& model, const Eigen::VectorXd& q, const std::string& where) {
  if (q.size() != model.dof()) {
    throw InputError(where + ": expected " + std::to_string(model.dof()) + " joint values for '" + model.name +
                     "', got " + std::to_string(q.size()));
  }
  for (int i = 0; i < q.size(); ++i) {
    if (!std::isfinite(q[i])) {
      throw InputError(where + ": joint " + std::to_string(i + 1) + " (" + model.joints[i].name +
                       ") is not a finite number");
    }
  }
}

std::vector<int> jointsOutsideLimits(const RobotModel& model, const Eigen::VectorXd& q) {
  std::vector<int> out;
  for (int i = 0; i < model.dof() && i < q.size(); ++i) {
    if (!(q[i] >= model.joints[i].q_min && q[i] <= model.joints[i].q_max)) out.push_back(i);
  }
  return out;
}

std::string describeLimitViolations(const RobotModel& model, const Eigen::VectorXd& q) {
  std::string s;
  for (int i : jointsOutsideLimits(model, q)) {
    const DhJoint& j = model.joints[i];
    const bool rev = j.type == JointType::kRevolute;
    const double k = rev ? 1.0 / kRadPerDeg : 1.0;
    const std::string unit = rev ? " deg" : " m";
    if (!s.empty()) s += "; ";
    s += j.name + " = " + fmt(q[i] * k) + unit + " outside [" + fmt(j.q_min * k) + ", " + fmt(j.q_max * k) + "]" + unit;
  }
  return s;
}

}  // namespace armcal
