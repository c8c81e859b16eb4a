#include "armcal/devices/joint_map.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>

#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "armcal/core/yaml_util.hpp"

namespace armcal {
namespace {

using armcal::units::kPi;
using armcal::units::kRadPerDeg;
constexpr const char* kFormat = "armcal.joint_map";
constexpr int kVersion = 1;

void checkKeys(const YAML::Node& node, std::initializer_list<const char*> known, const std::string& where) {
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    bool ok = false;
    for (const char* k : known) ok = ok || key == k;
    if (ok) continue;
    std::string list;
    for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
    throw InputError(where + ": unknown field '" + key + "' (expected one of: " + list + ")");
  }
}

DynamixelProtocol protocolFrom(int p, const std::string& where) {
  if (p == 1) return DynamixelProtocol::kV1;
  if (p == 2) return DynamixelProtocol::kV2;
  throw InputError(where + ": field 'protocol': expected 1 or 2, got " + std::to_string(p));
}

bool startsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

// Checks the servo fields that need no file context (shared by parsing and the simulator).
void validateServo(const ServoBinding& s, const std::string& where) {
  if (s.id < 0 || s.id > 252) throw InputError(where + ": field 'id': expected 0..252, got " + std::to_string(s.id));
  if (s.ticks < 2 || s.ticks > (1 << 20))
    throw InputError(where + ": field 'ticks': expected 2..1048576, got " + std::to_string(s.ticks));
  if (!(s.range_deg > 0 && s.range_deg <= 360.0 * 256))
    throw InputError(where + ": field 'range_deg': expected > 0, got " + fmt(s.range_deg));
  if (!(s.zero_tick >= 0 && s.zero_tick <= s.ticks - 1))
    throw InputError(where + ": field 'zero_tick': expected 0.." + std::to_string(s.ticks - 1) +
                     " (a position the servo can report), got " + fmt(s.zero_tick));
  if (s.direction != 1 && s.direction != -1)
    throw InputError(where + ": field 'direction': expected 1 or -1, got " + std::to_string(s.direction));
  if (!(s.gear_ratio > 0 && std::isfinite(s.gear_ratio)))
    throw InputError(where + ": field 'gear_ratio': expected a positive number, got " + fmt(s.gear_ratio));
  if (s.mirror_id >= 0) {
    if (s.mirror_id > 252 || s.mirror_id == s.id)
      throw InputError(where + ": field 'mirror_id': expected 0..252 and not the joint's own id " +
                       std::to_string(s.id) + ", got " + std::to_string(s.mirror_id));
    if (!(s.mirror_zero_tick >= 0 && s.mirror_zero_tick <= s.ticks - 1))
      throw InputError(where + ": field 'mirror_zero_tick': expected 0.." + std::to_string(s.ticks - 1) + ", got " +
                       fmt(s.mirror_zero_tick));
    if (!(s.mirror_tolerance_ticks >= 0))
      throw InputError(where + ": field 'mirror_tolerance_ticks': expected >= 0, got " + fmt(s.mirror_tolerance_ticks));
  }
}

ServoBinding parseServo(const YAML::Node& j, const std::string& default_model, int default_protocol,
                        const std::string& where) {
  const std::string model = j["model"] ? yamlString(j, "model", where) : default_model;
  if (model.empty()) throw InputError(where + ": missing field 'model' (e.g. AX-12A; or give a top-level 'model')");
  const int proto = j["protocol"] ? yamlInt(j, "protocol", where) : default_protocol;
  ServoBinding s = servoModelDefaults(model, protocolFrom(proto, where), where);
  s.id = yamlInt(j, "id", where);
  if (j["ticks"]) s.ticks = yamlInt(j, "ticks", where);
  if (j["range_deg"]) s.range_deg = yamlDouble(j, "range_deg", where);
  s.zero_tick = yamlDouble(j, "zero_tick", where);
  s.direction = yamlInt(j, "direction", where);
  s.gear_ratio = yamlDoubleOr(j, "gear_ratio", 1.0, where);
  if (j["mirror_id"]) {
    s.mirror_id = yamlInt(j, "mirror_id", where);
    s.mirror_zero_tick = yamlDoubleOr(j, "mirror_zero_tick", s.zero_tick, where);
    s.mirror_tolerance_ticks = yamlDoubleOr(j, "mirror_tolerance_ticks", 8.0, where);
  } else if (j["mirror_zero_tick"] || j["mirror_tolerance_ticks"]) {
    throw InputError(where + ": 'mirror_zero_tick'/'mirror_tolerance_ticks' need 'mirror_id'");
  }
  validateServo(s, where);
  return s;
}

JointMapEntry parseJoint(const YAML::Node& j, std::size_t index, const std::string& default_model, int default_protocol,
                         const std::string& file) {
  const std::string where = file + ": joints[" + std::to_string(index) + "]";
  if (!j.IsMap()) throw InputError(where + ": expected a mapping with the joint's fields");
  checkKeys(j,
            {"name", "id", "model", "protocol", "ticks", "range_deg", "zero_tick", "direction", "gear_ratio",
             "limits_deg", "mirror_id", "mirror_zero_tick", "mirror_tolerance_ticks"},
            where);
  JointMapEntry e;
  e.name = j["name"] ? yamlString(j, "name", where) : "q" + std::to_string(index + 1);
  const bool any_servo = j["id"] || j["zero_tick"] || j["direction"] || j["model"] || j["ticks"] || j["range_deg"] ||
                         j["gear_ratio"] || j["protocol"] || j["mirror_id"];
  if (any_servo) e.servo = parseServo(j, default_model, default_protocol, where + " (" + e.name + ")");
  if (j["limits_deg"]) {
    const auto lim = yamlDoubles(j, "limits_deg", 2, where);
    if (!(lim[0] < lim[1]))
      throw InputError(where + ": field 'limits_deg': expected [lower, upper] with lower < upper, got [" + fmt(lim[0]) +
                       ", " + fmt(lim[1]) + "]");
    e.q_min = lim[0] * kRadPerDeg;
    e.q_max = lim[1] * kRadPerDeg;
  }
  return e;
}

void checkUniqueIds(const JointMap& map, const std::string& where) {
  std::set<int> seen;
  for (std::size_t i = 0; i < map.joints.size(); ++i) {
    const auto& s = map.joints[i].servo;
    if (!s) continue;
    for (int id : {s->id, s->mirror_id}) {
      if (id < 0) continue;
      if (!seen.insert(id).second)
        throw InputError(where + ": joints[" + std::to_string(i) + "] (" + map.joints[i].name + "): servo id " +
                         std::to_string(id) + " is used twice");
    }
  }
}

}  // namespace

ServoBinding servoModelDefaults(const std::string& model, DynamixelProtocol protocol, const std::string& what) {
  ServoBinding s;
  s.model = model;
  s.protocol = protocol;
  const bool v1 = protocol == DynamixelProtocol::kV1;
  auto classic = [&](int ticks, double range, int number, double unit, double max_rpm) {
    s.table = DynamixelTable::kClassic;
    s.ticks = ticks;
    s.range_deg = range;
    s.model_number = number;
    s.speed_unit_rpm = unit;
    s.max_speed_value = 1023;
    s.max_speed_rpm = max_rpm;
    s.zero_tick = ticks / 2;
  };
  auto xtable = [&](int number, double max_rpm) {
    s.table = DynamixelTable::kX;
    s.ticks = 4096;
    s.range_deg = 360.0;
    s.model_number = number;
    s.speed_unit_rpm = 0.229;
    s.max_speed_value = 32767;
    s.max_speed_rpm = max_rpm;
    s.zero_tick = 2048;
  };
  if (model == "AX-12A" || model == "AX-12" || model == "AX-12+" || model == "AX-12W" || model == "AX-18A") {
    if (!v1) throw InputError(what + ": servo model " + model + " speaks protocol 1.0 only, not 2.0");
    // Model numbers checked against the e-manual: AX-12A 12. AX-12W, AX-18A are not checked (0).
    const bool ax12 = model == "AX-12A" || model == "AX-12" || model == "AX-12+";
    classic(1024, 300.0, ax12 ? 12 : 0, 0.111, model == "AX-18A" ? 97.0 : (ax12 ? 59.0 : 54.0));
    return s;
  }
  if (model == "MX-28" || model == "MX-64" || model == "MX-106") {
    // MX with protocol-1.0 firmware keeps the classic table at 4096 ticks per turn; with the
    // protocol-2.0 firmware ("MX(2.0)") it has the X-series table.
    const double rpm = model == "MX-28" ? 55.0 : (model == "MX-64" ? 63.0 : 45.0);
    if (v1)
      classic(4096, 360.0, model == "MX-28" ? 29 : 0, 0.114, rpm);
    else
      xtable(0, rpm);
    return s;
  }
  if (startsWith(model, "XL") || startsWith(model, "XM") || startsWith(model, "XH") || startsWith(model, "XC") ||
      startsWith(model, "XD") || startsWith(model, "XW") || startsWith(model, "2XL") || startsWith(model, "2XC")) {
    // X series answer protocol 1.0 or 2.0 (their Protocol Type item) with the same table.
    const int number = model == "XL430-W250" ? 1060 : (model == "XM430-W210" ? 1030 : 0);
    xtable(number, 60.0);
    return s;
  }
  throw InputError(what + ": unknown servo model '" + model +
                   "' (expected AX-12A, AX-12W, AX-18A, MX-28, MX-64, MX-106 or an X-series name "
                   "such as XL430-W250, XM430-W350)");
}

bool JointMap::allServos() const {
  for (const auto& j : joints)
    if (!j.servo) return false;
  return !joints.empty();
}

double JointMap::toRadians(std::size_t j, double tick) const {
  const ServoBinding& s = *joints.at(j).servo;
  return s.direction * (tick - s.zero_tick) * (s.range_deg / s.ticks) * kRadPerDeg / s.gear_ratio;
}

double JointMap::toTicks(std::size_t j, double q) const {
  const ServoBinding& s = *joints.at(j).servo;
  return s.zero_tick + s.direction * q * s.gear_ratio * (s.ticks / s.range_deg) / kRadPerDeg;
}

double JointMap::servoSpeed(std::size_t j, double joint_speed_rad_s) const {
  const auto& s = joints.at(j).servo;
  return joint_speed_rad_s * (s ? s->gear_ratio : 1.0);
}

void JointMap::setLimits(const std::vector<double>& q_min, const std::vector<double>& q_max, const std::string& what) {
  if (q_min.size() != joints.size() || q_max.size() != joints.size())
    throw InputError(what + ": " + std::to_string(q_min.size()) + " joint limits for a joint map of " +
                     std::to_string(joints.size()) + " joints" +
                     (source.empty() ? std::string() : " (" + source + ")"));
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (!(q_min[i] <= q_max[i]))
      throw InputError(what + ": joint " + std::to_string(i + 1) + " lower limit exceeds its upper limit");
  for (std::size_t i = 0; i < joints.size(); ++i) {
    joints[i].q_min = q_min[i];
    joints[i].q_max = q_max[i];
  }
}

JointMap parseJointMap(const std::string& yaml_text, const std::string& what) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw InputError(what + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw InputError(what + ": expected a YAML mapping (see docs/formats/joint_map.md)");
  checkKeys(root, {"format", "format_version", "description", "model", "protocol", "joints"}, what);
  const std::string f = yamlString(root, "format", what);
  if (f != kFormat)
    throw InputError(what + ": field 'format': expected '" + std::string(kFormat) + "', got '" + f + "'");
  const int v = yamlInt(root, "format_version", what);
  if (v != kVersion) throw InputError(what + ": field 'format_version': expected 1, got " + std::to_string(v));
  JointMap map;
  map.source = what;
  if (root["description"]) map.description = yamlString(root, "description", what);
  const std::string default_model = root["model"] ? yamlString(root, "model", what) : "";
  const int default_protocol = root["protocol"] ? yamlInt(root, "protocol", what) : 1;
  protocolFrom(default_protocol, what);
  const YAML::Node joints = yamlRequire(root, "joints", what);
  if (!joints.IsSequence() || joints.size() == 0)
    throw InputError(what + ": field 'joints': expected a non-empty list of joints");
  for (std::size_t i = 0; i < joints.size(); ++i)
    map.joints.push_back(parseJoint(joints[i], i, default_model, default_protocol, what));
  checkUniqueIds(map, what);
  return map;
}

JointMap loadJointMap(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open the joint map file");
  std::ostringstream text;
  text << in.rdbuf();
  return parseJointMap(text.str(), path.string());
}

std::string formatJointMap(const JointMap& map) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << kFormat;
  out << YAML::Key << "format_version" << YAML::Value << kVersion;
  if (!map.description.empty()) out << YAML::Key << "description" << YAML::Value << map.description;
  out << YAML::Key << "joints" << YAML::Value << YAML::BeginSeq;
  for (const auto& j : map.joints) {
    out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << j.name;
    if (j.servo) {
      const ServoBinding& s = *j.servo;
      out << YAML::Key << "id" << YAML::Value << s.id;
      out << YAML::Key << "model" << YAML::Value << s.model;
      out << YAML::Key << "protocol" << YAML::Value << static_cast<int>(s.protocol);
      out << YAML::Key << "ticks" << YAML::Value << s.ticks;
      out << YAML::Key << "range_deg" << YAML::Value << s.range_deg;
      out << YAML::Key << "zero_tick" << YAML::Value << s.zero_tick;
      out << YAML::Key << "direction" << YAML::Value << s.direction;
      out << YAML::Key << "gear_ratio" << YAML::Value << s.gear_ratio;
      if (s.mirror_id >= 0) {
        out << YAML::Key << "mirror_id" << YAML::Value << s.mirror_id;
        out << YAML::Key << "mirror_zero_tick" << YAML::Value << s.mirror_zero_tick;
        out << YAML::Key << "mirror_tolerance_ticks" << YAML::Value << s.mirror_tolerance_ticks;
      }
    }
    if (j.q_min > -1e299 || j.q_max < 1e299)
      out << YAML::Key << "limits_deg" << YAML::Value << YAML::Flow << YAML::BeginSeq << j.q_min / kRadPerDeg
          << j.q_max / kRadPerDeg << YAML::EndSeq;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

JointMap plainJointMap(std::size_t n) {
  JointMap map;
  map.description = "line feed of " + std::to_string(n) + " joints";
  for (std::size_t i = 0; i < n; ++i) {
    JointMapEntry e;
    e.name = "q" + std::to_string(i + 1);
    map.joints.push_back(e);
  }
  return map;
}

}  // namespace armcal
