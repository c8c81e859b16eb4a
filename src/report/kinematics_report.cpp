#include "armcal/report/kinematics_report.hpp"

#include <iomanip>
#include <sstream>

#include "armcal/core/error.hpp"
#include "armcal/core/json_document.hpp"
#include "armcal/core/transform.hpp"
#include "armcal/core/units.hpp"
#include "json_read.hpp"

namespace armcal {

namespace {

using armcal::units::kRadPerDeg;

std::string fmtG(double v, int prec = 3) {
  std::ostringstream s;
  s << std::setprecision(prec) << v;
  return s.str();
}

}  // namespace

double jointForDisplay(const RobotModel& m, int i, double q, bool deg) {
  return deg && m.joints[i].type == JointType::kRevolute ? q / kRadPerDeg : q;
}

std::string jointUnit(const RobotModel& m, int i, bool deg) {
  if (m.joints[i].type == JointType::kPrismatic) return "m";
  return deg ? "deg" : "rad";
}

std::string robotDescription(const RobotModel& arm) {
  return arm.name + " (" + std::to_string(arm.dof()) + " joints, " +
         (arm.convention == DhConvention::kStandard ? "standard DH"
          : arm.isDh()                              ? "modified DH"
                                                    : "joint origins (URDF)") +
         ")";
}

Table fkTransformTable(const Pose& base_T_ee) {
  Table htm("base_T_ee (homogeneous transform, translation in m)");
  for (int c = 0; c < 4; ++c) htm.addColumn(c < 3 ? std::string("r") + "xyz"[c] : "t", "", 6);
  for (int r = 0; r < 4; ++r) {
    htm.addRow(
        {base_T_ee.matrix()(r, 0), base_T_ee.matrix()(r, 1), base_T_ee.matrix()(r, 2), base_T_ee.matrix()(r, 3)});
  }
  return htm;
}

Table fkFramesTable(const RobotModel& arm, const RobotData& data, const Pose& base_T_ee, bool deg, bool all_frames) {
  const bool has_tool = !arm.ee_T_tool.isApprox(Pose::Identity(), 1e-15);
  const double ak = deg ? 1.0 / kRadPerDeg : 1.0;
  const std::string au = deg ? "deg" : "rad";
  Table poses("Frames in the base frame");
  poses.addColumn("frame").addColumn("x", "m", 6).addColumn("y", "m", 6).addColumn("z", "m", 6);
  poses.addColumn("roll", au, deg ? 3 : 6).addColumn("pitch", au, deg ? 3 : 6).addColumn("yaw", au, deg ? 3 : 6);
  auto addPose = [&](const std::string& name, const Pose& T) {
    const Eigen::Vector3d rpy = rollPitchYaw(T.linear()) * ak;
    poses.addRow({name, T.translation().x(), T.translation().y(), T.translation().z(), rpy[0], rpy[1], rpy[2]});
  };
  if (all_frames) {
    for (int i = 0; i < arm.dof(); ++i) addPose("frame " + std::to_string(i), data.base_T_frame[i]);
  }
  addPose("ee (frame " + std::to_string(arm.dof()) + ")", base_T_ee);
  if (has_tool) addPose("tool", base_T_ee * arm.ee_T_tool);
  poses.addNote("roll, pitch, yaw: R = Rz(yaw) Ry(pitch) Rx(roll) (docs/conventions.md)");
  return poses;
}

nlohmann::json fkJson(const RobotModel& arm, const Eigen::VectorXd& q, const RobotData& data, const Pose& base_T_ee) {
  const bool has_tool = !arm.ee_T_tool.isApprox(Pose::Identity(), 1e-15);
  nlohmann::json doc = jsonDocument("armcal.fk", 1);
  doc["robot"] = arm.name;
  doc["q"] = std::vector<double>(q.data(), q.data() + q.size());
  doc["base_T_ee"] = poseToRowMajor(base_T_ee);
  doc["position_m"] = {base_T_ee.translation().x(), base_T_ee.translation().y(), base_T_ee.translation().z()};
  const Eigen::Vector3d rpy = rollPitchYaw(base_T_ee.linear());
  doc["rpy_rad"] = {rpy[0], rpy[1], rpy[2]};
  if (has_tool) doc["base_T_tool"] = poseToRowMajor(base_T_ee * arm.ee_T_tool);
  nlohmann::json frames = nlohmann::json::array();
  for (const Pose& F : data.base_T_frame) frames.push_back(poseToRowMajor(F));
  doc["base_T_frames"] = frames;
  doc["outside_limits"] = describeLimitViolations(arm, q);
  return doc;
}

IkReport makeIkReport(const RobotModel& arm, const IkPoseTarget& target, const IkResult& result,
                      const Eigen::VectorXd& q_current, IkPreference preference, double tolerance_m,
                      double angle_tolerance_deg) {
  IkReport report;
  report.arm = &arm;
  report.target = target;
  report.result = result;
  report.preference = preference;
  ReactorIkResult pick;
  pick.solutions = result.solutions;
  report.preferred = preferredSolution(pick, q_current, preference);
  report.tolerance_m = tolerance_m;
  report.angle_tolerance_deg = angle_tolerance_deg;
  report.reachable = result.position_residual <= tolerance_m &&
                     result.angle_residual <= angle_tolerance_deg * kRadPerDeg && result.converged;
  return report;
}

std::string ikMethodText(const IkResult& r) {
  if (r.method == IkMethod::kClosedForm) return "closed form (Reactor class)";
  if (r.method == IkMethod::kRefinedIdealisation) {
    return "refined closed form (Reactor-class idealisation, " + std::to_string(r.starts) + " seeds)";
  }
  return "numeric (Levenberg-Marquardt, " + std::to_string(r.starts) + " starts)" +
         (r.closed_form_inapplicable.empty() ? "" : "; closed form not applicable: " + r.closed_form_inapplicable);
}

namespace {

const RobotModel& armOf(const IkReport& rep) {
  if (rep.arm == nullptr) throw Error("IK report without a robot model");
  return *rep.arm;
}

std::vector<IkSolution> otherRows(const IkReport& rep) {
  return rep.show_other_branch ? rep.result.other_branch : std::vector<IkSolution>();
}

}  // namespace

Table ikSolutionsTable(const IkReport& rep) {
  const RobotModel& arm = armOf(rep);
  const int n = arm.dof();
  const IkResult& ik = rep.result;
  const bool closed = ik.method != IkMethod::kNumeric;  // branches named
  const bool six_d = rep.target.base_v_x.has_value();
  const std::vector<IkSolution> others = otherRows(rep);
  Table table(std::string("Inverse kinematics of ") + arm.name + " — " + ikMethodText(ik));
  table.addColumn("solution").addColumn("branch");
  for (int i = 0; i < n; ++i) table.addColumn("q" + std::to_string(i + 1), jointUnit(arm, i, rep.deg), rep.deg ? 2 : 5);
  table.addColumn("x", "m", 4).addColumn("y", "m", 4).addColumn("z", "m", 4);
  table.addColumn("FK position error", "m", -1).addColumn(six_d ? "FK rotation error" : "FK approach error", "deg", -1);
  table.addColumn("limits").addColumn("preferred");
  auto addRows = [&](const std::vector<IkSolution>& list, const std::string& prefix, bool mark) {
    for (std::size_t k = 0; k < list.size(); ++k) {
      const IkSolution& s = list[k];
      const Pose fk = forwardKinematics(arm, s.q);
      std::vector<Cell> row{prefix + std::to_string(k + 1), closed ? branchName(s) : std::string("numeric")};
      for (int i = 0; i < n; ++i) row.emplace_back(jointForDisplay(arm, i, s.q[i], rep.deg));
      row.emplace_back(fk.translation().x());
      row.emplace_back(fk.translation().y());
      row.emplace_back(fk.translation().z());
      row.emplace_back(s.position_error);
      row.emplace_back(s.angle_error / kRadPerDeg);
      const std::string v = describeLimitViolations(arm, s.q);
      row.emplace_back(v.empty() ? std::string("ok") : v);
      row.emplace_back(mark && static_cast<int>(k) == rep.preferred ? std::string("*") : std::string());
      table.addRow(row);
    }
  };
  addRows(ik.solutions, "", true);
  addRows(others, "other ", false);
  const IkPoseTarget& target = rep.target;
  std::ostringstream note;
  note << "target: position (" << target.base_p_ee.transpose() << ") m, approach ("
       << target.base_v_approach.transpose() << ")"
       << (six_d ? ", x axis (" + fmtG(target.base_v_x->x(), 6) + " " + fmtG(target.base_v_x->y(), 6) + " " +
                       fmtG(target.base_v_x->z(), 6) + ")"
                 : std::string(", roll free (q5 from --current)"));
  table.addNote(note.str());
  std::ostringstream res;
  res << "closest reachable pose: " << fmtG(ik.position_residual) << " m and " << fmtG(ik.angle_residual / kRadPerDeg)
      << " deg from the target"
      << (rep.reachable ? " (within --tolerance " + fmtG(rep.tolerance_m) + " m / --angle-tolerance-deg " +
                              fmtG(rep.angle_tolerance_deg) + " deg)"
                        : "");
  table.addNote(res.str());
  if (closed && !others.empty()) {
    table.addNote(
        "'other' rows: the other shoulder root of the position; they reach a different pose (cf. the paper's Table 5 "
        "rows 1-2)");
  }
  table.addNote(
      std::string("preferred: ") +
      (rep.preference == IkPreference::kNearest ? "nearest to --current" : "lowest elbow (links closer to the base)") +
      ", among solutions within the joint limits");
  return table;
}

nlohmann::json ikJson(const IkReport& rep) {
  const RobotModel& arm = armOf(rep);
  const IkResult& ik = rep.result;
  const IkPoseTarget& target = rep.target;
  const bool closed = ik.method != IkMethod::kNumeric;  // branches named
  nlohmann::json doc = jsonDocument("armcal.ik", kIkFormatVersion);
  doc["robot"] = arm.name;
  doc["method"] = ikMethodText(ik);
  doc["target"] = {{"position_m", {target.base_p_ee.x(), target.base_p_ee.y(), target.base_p_ee.z()}},
                   {"approach", {target.base_v_approach.x(), target.base_v_approach.y(), target.base_v_approach.z()}}};
  if (target.base_v_x) doc["target"]["x_axis"] = {target.base_v_x->x(), target.base_v_x->y(), target.base_v_x->z()};
  doc["reachable"] = rep.reachable;
  doc["position_residual_m"] = ik.position_residual;
  doc["angle_residual_rad"] = ik.angle_residual;
  auto solJson = [&](const std::vector<IkSolution>& list) {
    nlohmann::json a = nlohmann::json::array();
    for (const IkSolution& s : list) {
      a.push_back({{"q", std::vector<double>(s.q.data(), s.q.data() + s.q.size())},
                   {"branch", closed ? branchName(s) : std::string("numeric")},
                   {"position_error_m", s.position_error},
                   {"angle_error_rad", s.angle_error},
                   {"within_limits", s.within_limits},
                   {"elbow_height_m", s.elbow_height}});
    }
    return a;
  };
  doc["solutions"] = solJson(ik.solutions);
  const std::vector<IkSolution> others = otherRows(rep);
  if (!others.empty()) doc["other_branch"] = solJson(others);
  doc["preferred"] = rep.preferred;
  if (!closed) doc["iterations"] = ik.iterations;
  return doc;
}

namespace {

using report_detail::field;
using report_detail::fieldAs;

std::vector<IkDocumentSolution> ikSolutionsFromJson(const nlohmann::json& a, const std::string& where) {
  if (!a.is_array()) throw InputError(where + ": expected an array");
  std::vector<IkDocumentSolution> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string w = where + "[" + std::to_string(i) + "]";
    IkDocumentSolution d;
    const std::vector<double> q = fieldAs<std::vector<double>>(a[i], "q", w);
    d.solution.q = Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size()));
    d.branch = fieldAs<std::string>(a[i], "branch", w);
    d.solution.position_error = fieldAs<double>(a[i], "position_error_m", w);
    d.solution.angle_error = fieldAs<double>(a[i], "angle_error_rad", w);
    d.solution.within_limits = fieldAs<bool>(a[i], "within_limits", w);
    d.solution.elbow_height = fieldAs<double>(a[i], "elbow_height_m", w);
    out.push_back(std::move(d));
  }
  return out;
}

IkDocument ikDocumentFromJson(const nlohmann::json& doc, const std::string& where) {
  IkDocument d;
  d.robot = fieldAs<std::string>(doc, "robot", where);
  d.method = fieldAs<std::string>(doc, "method", where);
  const nlohmann::json& t = field(doc, "target", where);
  d.target.base_p_ee =
      report_detail::vector3FromJson(field(t, "position_m", where + ": target"), where + ": target: position_m");
  d.target.base_v_approach =
      report_detail::vector3FromJson(field(t, "approach", where + ": target"), where + ": target: approach");
  if (t.contains("x_axis")) d.target.base_v_x = report_detail::vector3FromJson(t["x_axis"], where + ": target: x_axis");
  d.reachable = fieldAs<bool>(doc, "reachable", where);
  d.position_residual_m = fieldAs<double>(doc, "position_residual_m", where);
  d.angle_residual_rad = fieldAs<double>(doc, "angle_residual_rad", where);
  d.solutions = ikSolutionsFromJson(field(doc, "solutions", where), where + ": solutions");
  if (doc.contains("other_branch")) d.other_branch = ikSolutionsFromJson(doc["other_branch"], where + ": other_branch");
  d.preferred = fieldAs<int>(doc, "preferred", where);
  if (d.preferred < -1 || d.preferred >= static_cast<int>(d.solutions.size())) {
    throw InputError(where + ": field 'preferred': " + std::to_string(d.preferred) + " is not an index into " +
                     std::to_string(d.solutions.size()) + " solutions (or -1)");
  }
  return d;
}

}  // namespace

IkDocument readIkDocument(const std::filesystem::path& file) {
  return report_detail::readDocument(file, "armcal.ik", kIkFormatVersion, "IK document", "docs/kinematics.md",
                                     ikDocumentFromJson);
}

}  // namespace armcal
