#include "armcal/report/ik_targets_report.hpp"

#include "armcal/core/error.hpp"
#include "armcal/core/json_document.hpp"
#include "armcal/core/transform.hpp"
#include "json_read.hpp"

namespace armcal {

namespace {

using report_detail::field;
using report_detail::fieldAs;

nlohmann::json vec(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

Eigen::VectorXd vecFromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array()) throw InputError(where + ": expected an array of numbers");
  const std::vector<double> v = report_detail::valueAs<std::vector<double>>(j, where);
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

nlohmann::json columnsJson(const std::vector<PaperTable5Column>& cols, bool with_branch) {
  nlohmann::json a = nlohmann::json::array();
  for (const PaperTable5Column& c : cols) {
    nlohmann::json j = {{"q", vec(c.q)},
                        {"reached", vec(c.reached)},
                        {"position_error_m", c.position_error_m},
                        {"approach_error_rad", c.approach_error_rad}};
    if (with_branch) j["branch"] = c.branch;
    a.push_back(j);
  }
  return a;
}

std::vector<PaperTable5Column> columnsFromJson(const nlohmann::json& a, const std::string& where, bool with_branch) {
  if (!a.is_array()) throw InputError(where + ": expected an array");
  std::vector<PaperTable5Column> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string w = where + "[" + std::to_string(i) + "]";
    PaperTable5Column c;
    c.q = vecFromJson(field(a[i], "q", w), w + ": q");
    if (c.q.size() != 5) throw InputError(w + ": q: expected 5 joint values");
    c.reached = report_detail::vector3FromJson(field(a[i], "reached", w), w + ": reached");
    c.position_error_m = fieldAs<double>(a[i], "position_error_m", w);
    c.approach_error_rad = fieldAs<double>(a[i], "approach_error_rad", w);
    if (with_branch) c.branch = fieldAs<std::string>(a[i], "branch", w);
    out.push_back(std::move(c));
  }
  return out;
}

IkTargetEntry entryFromJson(const nlohmann::json& j, const std::string& w) {
  IkTargetEntry e;
  e.name = fieldAs<std::string>(j, "name", w);
  e.kind = fieldAs<std::string>(j, "kind", w);
  if (e.kind != "paper" && e.kind != "held_out" && e.kind != "sample") {
    throw InputError(w + ": field 'kind': expected 'paper', 'held_out' or 'sample', got '" + e.kind + "'");
  }
  e.document = fieldAs<std::string>(j, "document", w);
  if (j.contains("htm")) {
    e.htm = report_detail::fieldAs<std::vector<double>>(j, "htm", w);
    (void)matrixFromRowMajor(e.htm, w + ": htm");
  } else {
    e.position_m = report_detail::vector3FromJson(field(j, "position_m", w), w + ": position_m");
    e.approach = report_detail::vector3FromJson(field(j, "approach", w), w + ": approach");
  }
  if (j.contains("q_reading")) {
    e.q_reading = vecFromJson(j["q_reading"], w + ": q_reading");
    e.distance_to_reading_rad = fieldAs<std::vector<double>>(j, "distance_to_reading_rad", w);
  }
  return e;
}

IkTargets ikTargetsFromJson(const nlohmann::json& doc, const std::string& where) {
  IkTargets t;
  t.robot_file = fieldAs<std::string>(doc, "robot_file", where);
  const nlohmann::json& targets = field(doc, "targets", where);
  if (!targets.is_array()) throw InputError(where + ": field 'targets': expected an array");
  for (std::size_t i = 0; i < targets.size(); ++i) {
    t.targets.push_back(entryFromJson(targets[i], where + ": targets[" + std::to_string(i) + "]"));
  }
  if (doc.contains("paper_table5")) {
    const std::string w = where + ": paper_table5";
    const nlohmann::json& j = doc["paper_table5"];
    PaperTable5Check c;
    c.target_m = report_detail::vector3FromJson(field(j, "target_m", w), w + ": target_m");
    c.printed = columnsFromJson(field(j, "printed", w), w + ": printed", false);
    c.closed_form = columnsFromJson(field(j, "true", w), w + ": true", true);
    t.paper_table5 = std::move(c);
  }
  return t;
}

}  // namespace

IkPoseTarget IkTargetEntry::target() const {
  if (!htm.empty()) return IkPoseTarget::fromPose(poseFromRowMajor(htm, "IK target '" + name + "': htm"));
  return IkPoseTarget::fromPositionApproach(position_m, approach);
}

nlohmann::json ikTargetsJson(const IkTargets& t) {
  nlohmann::json doc = jsonDocument("armcal.ik_targets", kIkTargetsFormatVersion);
  doc["robot_file"] = t.robot_file;
  nlohmann::json targets = nlohmann::json::array();
  for (const IkTargetEntry& e : t.targets) {
    nlohmann::json j = {{"name", e.name}, {"kind", e.kind}, {"document", e.document}};
    if (!e.htm.empty()) {
      j["htm"] = e.htm;
    } else {
      j["position_m"] = vec(e.position_m);
      j["approach"] = vec(e.approach);
    }
    if (e.q_reading.size()) {
      j["q_reading"] = vec(e.q_reading);
      j["distance_to_reading_rad"] = e.distance_to_reading_rad;
    }
    targets.push_back(j);
  }
  doc["targets"] = targets;
  if (t.paper_table5) {
    const PaperTable5Check& c = *t.paper_table5;
    doc["paper_table5"] = {{"target_m", vec(c.target_m)},
                           {"printed", columnsJson(c.printed, false)},
                           {"true", columnsJson(c.closed_form, true)}};
  }
  return doc;
}

IkTargets readIkTargets(const std::filesystem::path& file) {
  return report_detail::readDocument(file, "armcal.ik_targets", kIkTargetsFormatVersion, "IK targets document",
                                     "docs/formats/ik_targets.md", ikTargetsFromJson);
}

}  // namespace armcal
