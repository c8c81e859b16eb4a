#include "armcal/kinematics/urdf_robot.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "armcal/core/error.hpp"
#include "armcal/core/markup_escape.hpp"

namespace armcal {

namespace {

// ---- pre-validation with TinyXML: every check that names an element and its line ----------------

struct JointLine {
  int line = 0;
  std::string type;
  bool mimic = false;
};

struct UrdfIndex {
  std::map<std::string, JointLine> joints;  // by joint name
  std::set<std::string> links;
};

std::string at(const std::string& where, const TiXmlElement* e) { return where + ": line " + std::to_string(e->Row()); }

// "x y z" as exactly three finite numbers; false otherwise.
bool threeNumbers(const char* text, Eigen::Vector3d* out) {
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) {
    std::string tok;
    if (!(in >> tok)) return false;
    char* end = nullptr;
    v[k] = std::strtod(tok.c_str(), &end);
    if (end != tok.c_str() + tok.size() || !std::isfinite(v[k])) return false;
  }
  std::string rest;
  if (in >> rest) return false;
  if (out) *out = v;
  return true;
}

bool finiteNumber(const char* text) {
  if (!text) return false;
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  while (end && (*end == ' ' || *end == '\t')) ++end;
  return end != text && *end == '\0' && std::isfinite(v);
}

void checkVectorAttribute(const TiXmlElement* joint, const char* child, const char* attr, const std::string& where,
                          const std::string& name) {
  const TiXmlElement* e = joint->FirstChildElement(child);
  if (!e || !e->Attribute(attr)) return;
  if (!threeNumbers(e->Attribute(attr), nullptr)) {
    throw InputError(at(where, e) + ": joint '" + name + "': <" + child + "> attribute '" + attr +
                     "': expected three numbers, got '" + e->Attribute(attr) + "'");
  }
}

void checkJointElement(const TiXmlElement* j, const std::string& where, const std::string& name,
                       const std::string& type) {
  const std::string w = at(where, j) + ": joint '" + name + "'";
  static const std::set<std::string> kTypes = {"revolute", "continuous", "prismatic", "fixed", "floating", "planar"};
  if (!kTypes.count(type)) {
    throw InputError(w +
                     ": attribute 'type': expected revolute, continuous, prismatic, fixed, floating or planar, "
                     "got '" +
                     type + "'");
  }
  for (const char* role : {"parent", "child"}) {
    const TiXmlElement* e = j->FirstChildElement(role);
    if (!e || !e->Attribute("link")) throw InputError(w + ": needs <" + std::string(role) + " link=\"...\"/>");
  }
  checkVectorAttribute(j, "origin", "xyz", where, name);
  checkVectorAttribute(j, "origin", "rpy", where, name);
  checkVectorAttribute(j, "axis", "xyz", where, name);
  if (const TiXmlElement* a = j->FirstChildElement("axis"); a && a->Attribute("xyz") && type != "fixed") {
    Eigen::Vector3d v;
    threeNumbers(a->Attribute("xyz"), &v);
    if (!(v.norm() > 1e-12)) throw InputError(at(where, a) + ": joint '" + name + "': <axis xyz>: zero vector");
  }
  if (type == "revolute" || type == "prismatic") {
    const TiXmlElement* l = j->FirstChildElement("limit");
    if (!l) throw InputError(w + ": a " + type + " joint needs <limit lower=... upper=... effort=... velocity=.../>");
    // URDF requires effort and velocity; armcal requires lower and upper (URDF's default 0, 0
    // would be a joint that cannot move).
    for (const char* attr : {"lower", "upper", "effort", "velocity"}) {
      if (!finiteNumber(l->Attribute(attr))) {
        throw InputError(at(where, l) + ": joint '" + name + "': <limit>: attribute '" + attr + "': expected a number" +
                         (l->Attribute(attr) ? std::string(", got '") + l->Attribute(attr) + "'" : ""));
      }
    }
  }
}

UrdfIndex indexUrdf(const std::string& xml, const std::string& where) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) {
    throw InputError(where + ": malformed XML at line " + std::to_string(doc.ErrorRow()) + ", column " +
                     std::to_string(doc.ErrorCol()) +
                     " (expected a URDF: <robot name=\"...\"> with <link> and <joint> elements)");
  }
  const TiXmlElement* robot = doc.RootElement();
  if (!robot || std::string(robot->Value()) != "robot") {
    throw InputError(where + ": expected a URDF whose root element is <robot>, got <" +
                     std::string(robot ? robot->Value() : "") + ">");
  }
  if (!robot->Attribute("name") || std::string(robot->Attribute("name")).empty()) {
    throw InputError(at(where, robot) + ": <robot> needs a name attribute");
  }
  UrdfIndex idx;
  for (const TiXmlElement* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    if (!l->Attribute("name")) throw InputError(at(where, l) + ": <link> without a name attribute");
    if (!idx.links.insert(l->Attribute("name")).second) {
      throw InputError(at(where, l) + ": link '" + std::string(l->Attribute("name")) + "' is defined twice");
    }
  }
  std::map<std::string, std::string> parent_of;  // child link -> joint
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    if (!j->Attribute("name")) throw InputError(at(where, j) + ": <joint> without a name attribute");
    const std::string name = j->Attribute("name");
    const std::string type = j->Attribute("type") ? j->Attribute("type") : "";
    checkJointElement(j, where, name, type);
    const std::string w = at(where, j) + ": joint '" + name + "'";
    if (idx.joints.count(name)) throw InputError(w + ": a joint of this name is defined twice");
    for (const char* role : {"parent", "child"}) {
      const std::string link = j->FirstChildElement(role)->Attribute("link");
      if (!idx.links.count(link)) throw InputError(w + ": " + role + " link '" + link + "' is not defined");
    }
    const std::string child = j->FirstChildElement("child")->Attribute("link");
    if (parent_of.count(child)) {
      throw InputError(w + ": link '" + child + "' is already the child of joint '" + parent_of[child] +
                       "' (a URDF is a tree)");
    }
    parent_of[child] = name;
    idx.joints[name] = {j->Row(), type, j->FirstChildElement("mimic") != nullptr};
  }
  std::string roots;
  int n_roots = 0;
  for (const std::string& l : idx.links) {
    if (!parent_of.count(l)) roots += (n_roots++ ? ", " : "") + l;
  }
  if (idx.links.empty()) throw InputError(where + ": the URDF has no <link>");
  if (n_roots != 1) {
    throw InputError(where + ": a URDF is one tree with one root link; " +
                     (n_roots == 0 ? std::string("the joints form a loop")
                                   : "found " + std::to_string(n_roots) + " roots: " + roots));
  }
  return idx;
}

// ---- urdfdom, with its console output captured ----------------------------------------------------

class CapturedConsole : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel, const char*, int) override {
    if (messages.size() < 16) messages.push_back(text);
  }
  std::vector<std::string> messages;
};

urdf::ModelInterfaceSharedPtr parseQuietly(const std::string& xml) {
  static std::mutex mutex;  // console_bridge's handler is process-global
  const std::lock_guard<std::mutex> lock(mutex);
  CapturedConsole capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception&) {
    model.reset();
  }
  console_bridge::restorePreviousOutputHandler();
  return model;
}

// ---- the chain -----------------------------------------------------------------------------------

Pose toPose(const urdf::Pose& p) {
  Pose T = Pose::Identity();
  T.linear() =
      Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
}

std::string linkList(const urdf::ModelInterface& model) {
  std::string s;
  int k = 0;
  for (const auto& kv : model.links_) {
    if (k++ == 12) return s + ", ...";
    s += (s.empty() ? "" : ", ") + kv.first;
  }
  return s;
}

std::string defaultTip(const urdf::ModelInterface& model, const std::string& where) {
  std::vector<std::string> leaves;
  for (const auto& kv : model.links_) {
    if (kv.second->child_joints.empty()) leaves.push_back(kv.first);
  }
  if (leaves.size() == 1) return leaves[0];
  std::string s;
  for (std::size_t i = 0; i < leaves.size() && i < 12; ++i) s += (i ? ", " : "") + leaves[i];
  throw InputError(where + ": the URDF has " + std::to_string(leaves.size()) + " leaf links (" + s +
                   (leaves.size() > 12 ? ", ..." : "") + "): name the chain's tip link (--tip)");
}

// Joints from base to tip, in chain order.
std::vector<urdf::JointConstSharedPtr> chainJoints(const urdf::ModelInterface& model, const std::string& base,
                                                   const std::string& tip, const std::string& where) {
  for (const std::string* l : {&base, &tip}) {
    if (!model.getLink(*l)) {
      throw InputError(where + ": no link named '" + *l + "' (" + (l == &base ? "--base" : "--tip") +
                       "; links: " + linkList(model) + ")");
    }
  }
  if (base == tip) throw InputError(where + ": base and tip are the same link '" + base + "'");
  std::vector<urdf::JointConstSharedPtr> path;
  std::string link = tip;
  while (link != base) {
    const urdf::LinkConstSharedPtr l = model.getLink(link);
    if (!l->parent_joint) {
      throw InputError(where + ": the chain does not connect base '" + base + "' and tip '" + tip + "': '" + tip +
                       "' is not below '" + base + "' (going up from the tip ends at the root '" + link + "')");
    }
    path.push_back(l->parent_joint);
    link = l->parent_joint->parent_link_name;
  }
  return {path.rbegin(), path.rend()};
}

DhJoint movingJoint(const urdf::Joint& uj, const Pose& origin) {
  DhJoint j;
  j.name = uj.name;
  j.type = uj.type == urdf::Joint::PRISMATIC ? JointType::kPrismatic : JointType::kRevolute;
  j.origin = origin;
  const Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
  j.axis = std::abs(axis.norm() - 1.0) < 1e-15 ? axis : axis.normalized();
  if (uj.type != urdf::Joint::CONTINUOUS && uj.limits) {
    j.q_min = uj.limits->lower;
    j.q_max = uj.limits->upper;
  }
  return j;
}

RobotModel chainModel(const urdf::ModelInterface& model, const UrdfIndex& idx, const std::string& base,
                      const std::string& tip, const std::string& where) {
  RobotModel m;
  m.name = model.getName().empty() ? "robot" : model.getName();
  m.convention = DhConvention::kJointOrigins;
  m.file_units = {"m", "rad"};
  m.note = "URDF " + where + ", chain " + base + " -> " + tip;
  Pose carry = Pose::Identity();  // fixed joints waiting to be folded into the next origin
  for (const urdf::JointConstSharedPtr& uj : chainJoints(model, base, tip, where)) {
    const auto it = idx.joints.find(uj->name);
    const std::string w =
        where + ": line " + std::to_string(it == idx.joints.end() ? 0 : it->second.line) + ": joint '" + uj->name + "'";
    if (uj->type == urdf::Joint::FLOATING || uj->type == urdf::Joint::PLANAR) {
      throw InputError(w + ": a " + (uj->type == urdf::Joint::FLOATING ? "floating" : "planar") +
                       " joint is on the chain " + base + " -> " + tip +
                       " (armcal takes revolute, continuous, prismatic and fixed joints)");
    }
    if (uj->mimic || (it != idx.joints.end() && it->second.mimic)) {
      throw InputError(w + ": a mimic joint is on the chain " + base + " -> " + tip +
                       " (armcal identifies independent joints only)");
    }
    const Pose origin = carry * toPose(uj->parent_to_joint_origin_transform);
    if (uj->type == urdf::Joint::FIXED) {
      carry = origin;
      continue;
    }
    m.joints.push_back(movingJoint(*uj, origin));
    carry = Pose::Identity();
  }
  if (m.joints.empty()) {
    throw InputError(where + ": the chain " + base + " -> " + tip + " has no revolute, continuous or prismatic joint");
  }
  m.n_T_ee = carry;
  m.validate(where);
  return m;
}

// ---- writing ---------------------------------------------------------------------------------------

std::string num(double v) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << std::setprecision(17) << (v == 0.0 ? 0.0 : v);  // no "-0"
  return s.str();
}

std::string originElement(const Pose& T) {
  const Eigen::Vector3d p = T.translation(), rpy = rollPitchYaw(T.linear());
  return "    <origin xyz=\"" + num(p.x()) + " " + num(p.y()) + " " + num(p.z()) + "\" rpy=\"" + num(rpy[0]) + " " +
         num(rpy[1]) + " " + num(rpy[2]) + "\"/>\n";
}

std::string jointElement(const DhJoint& j, const std::string& parent, const std::string& child, const Pose& origin) {
  const bool rev = j.type == JointType::kRevolute;
  const bool limited = j.q_min > -1e299 || j.q_max < 1e299;
  const std::string type = !rev ? "prismatic" : limited ? "revolute" : "continuous";
  std::string s = "  <joint name=\"" + escapeMarkup(j.name) + "\" type=\"" + type + "\">\n";
  s += "    <parent link=\"" + parent + "\"/>\n    <child link=\"" + child + "\"/>\n";
  s += originElement(origin);
  s += "    <axis xyz=\"" + num(j.axis.x()) + " " + num(j.axis.y()) + " " + num(j.axis.z()) + "\"/>\n";
  if (type != "continuous") {
    s += "    <limit lower=\"" + num(j.q_min) + "\" upper=\"" + num(j.q_max) + "\" effort=\"0\" velocity=\"0\"/>\n";
  }
  return s + "  </joint>\n";
}

}  // namespace

bool looksLikeUrdf(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char c = 0;
  while (in.get(c)) {
    if (c == '<') return true;
    if (!std::isspace(static_cast<unsigned char>(c)) && static_cast<unsigned char>(c) != 0xEF &&
        static_cast<unsigned char>(c) != 0xBB && static_cast<unsigned char>(c) != 0xBF) {
      return false;  // (the UTF-8 byte-order mark is skipped)
    }
  }
  return false;
}

RobotModel robotModelFromUrdf(const std::string& xml, const std::string& where, const std::string& base,
                              const std::string& tip) {
  const UrdfIndex idx = indexUrdf(xml, where);
  const urdf::ModelInterfaceSharedPtr model = parseQuietly(xml);
  if (!model) {
    throw InputError(where +
                     ": not a valid URDF (the URDF parser refused it; check the <robot name>, every "
                     "<link>/<joint> name, <origin>/<axis>/<limit> values and <mimic>/<calibration> "
                     "elements against the URDF specification)");
  }
  const std::string b = base.empty() ? model->getRoot()->name : base;
  const std::string t = tip.empty() ? defaultTip(*model, where) : tip;
  return chainModel(*model, idx, b, t, where);
}

RobotModel loadUrdfRobot(const std::filesystem::path& path, const std::string& base, const std::string& tip) {
  return robotModelFromUrdf(readPlainTextFile(path), path.string(), base, tip);
}

std::string robotModelToUrdf(const RobotModel& model) {
  model.validate("robotModelToUrdf");
  const RobotModel m = jointOriginModel(model);
  std::string s = "<?xml version=\"1.0\"?>\n<!-- written by armcal from the robot model '" + escapeMarkup(m.name) +
                  "' (docs/formats/urdf.md); the ee is the link ee_link -->\n";
  s += "<robot name=\"" + escapeMarkup(m.name) + "\">\n  <link name=\"base_link\"/>\n";
  const int n = m.dof();
  for (int i = 1; i <= n; ++i) s += "  <link name=\"link_" + std::to_string(i) + "\"/>\n";
  s += "  <link name=\"ee_link\"/>\n";
  for (int i = 0; i < n; ++i) {
    const std::string parent = i == 0 ? "base_link" : "link_" + std::to_string(i);
    const Pose origin = i == 0 ? Pose(m.base_T_0 * m.joints[0].origin) : m.joints[i].origin;
    s += jointElement(m.joints[i], parent, "link_" + std::to_string(i + 1), origin);
  }
  s += "  <joint name=\"ee_fixed_joint\" type=\"fixed\">\n    <parent link=\"link_" + std::to_string(n) +
       "\"/>\n    <child link=\"ee_link\"/>\n" + originElement(m.n_T_ee) + "  </joint>\n</robot>\n";
  return s;
}

void saveUrdf(const std::filesystem::path& path, const RobotModel& model, Overwrite policy) {
  writeTextAtomically(path, robotModelToUrdf(model), policy);
}

}  // namespace armcal
