// The armcal.ik reader and the armcal.ik_targets writer/reader: documents written from solveIk's
// results (closed form and refined idealisation) and from the paper's Table 5 check read back bit
// for bit; a missing or wrong field is an InputError naming the file and the field.
#include <gtest/gtest.h>

#include <functional>

#include "armcal/core/atomic_file.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/json_document.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/report/ik_targets_report.hpp"
#include "armcal/report/kinematics_report.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

namespace fs = std::filesystem;

// The error message of reading `file` with `read`, "" when it reads.
template <class Read>
std::string readError(const fs::path& file, Read read) {
  try {
    read(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(IkTargetsReport, IkDocumentReadsBackBitForBit) {
  RobotModel arm = phantomxReactor();
  arm.joints[1].alpha += 0.003;  // outside the class: the refined idealisation
  const Eigen::VectorXd q_current = Eigen::VectorXd::Constant(5, 0.25);
  const IkPoseTarget target = IkPoseTarget::fromPose(forwardKinematics(arm, Eigen::VectorXd::Constant(5, 0.3)));
  IkOptions o;
  o.refine_idealised = true;
  const IkResult r = solveIk(arm, target, q_current, o);
  ASSERT_EQ(r.method, IkMethod::kRefinedIdealisation);
  const IkReport rep = makeIkReport(arm, target, r, q_current, IkPreference::kNearest, kIkDefaultToleranceM,
                                    kIkDefaultAngleToleranceDeg);
  EXPECT_TRUE(rep.reachable);
  ASSERT_GE(rep.preferred, 0);
  const nlohmann::json j = ikJson(rep);
  EXPECT_EQ(j.at("method"), "refined closed form (Reactor-class idealisation, " + std::to_string(r.starts) + " seeds)");
  EXPECT_FALSE(j.contains("iterations"));
  const fs::path file = test::scratchDir("ik_document_reader") / "ik.json";
  writeJsonAtomically(file, j, Overwrite::kAllow);
  const IkDocument d = readIkDocument(file);
  EXPECT_EQ(d.robot, arm.name);
  EXPECT_EQ(d.method, j.at("method").get<std::string>());
  EXPECT_EQ(d.target.base_p_ee, target.base_p_ee);
  EXPECT_EQ(d.target.base_v_approach, target.base_v_approach);
  ASSERT_TRUE(d.target.base_v_x.has_value());
  EXPECT_EQ(*d.target.base_v_x, *target.base_v_x);
  EXPECT_TRUE(d.reachable);
  EXPECT_EQ(d.position_residual_m, r.position_residual);
  EXPECT_EQ(d.angle_residual_rad, r.angle_residual);
  EXPECT_EQ(d.preferred, rep.preferred);
  EXPECT_TRUE(d.other_branch.empty());
  ASSERT_EQ(d.solutions.size(), r.solutions.size());
  for (std::size_t i = 0; i < d.solutions.size(); ++i) {
    EXPECT_EQ(d.solutions[i].solution.q, r.solutions[i].q);
    EXPECT_EQ(d.solutions[i].branch, branchName(r.solutions[i]));
    EXPECT_EQ(d.solutions[i].solution.position_error, r.solutions[i].position_error);
    EXPECT_EQ(d.solutions[i].solution.angle_error, r.solutions[i].angle_error);
    EXPECT_EQ(d.solutions[i].solution.within_limits, r.solutions[i].within_limits);
    EXPECT_EQ(d.solutions[i].solution.elbow_height, r.solutions[i].elbow_height);
  }

  // Each broken copy of the document is refused with the file, the field and what it must hold.
  const auto refusal = [&](const std::function<void(nlohmann::json&)>& breakIt) {
    nlohmann::json broken = j;
    breakIt(broken);
    writeJsonAtomically(file, broken, Overwrite::kAllow);
    return readError(file, readIkDocument);
  };
  std::string m = refusal([](nlohmann::json& b) { b["solutions"][0].erase("within_limits"); });
  EXPECT_NE(m.find(file.string() + ": solutions[0]: field 'within_limits' missing"), std::string::npos) << m;
  m = refusal([](nlohmann::json& b) { b["preferred"] = 17; });
  EXPECT_NE(m.find("field 'preferred': 17 is not an index"), std::string::npos) << m;
  m = refusal([](nlohmann::json& b) { b["reachable"] = "yes"; });
  EXPECT_NE(m.find(file.string() + ": field 'reachable': expected true or false"), std::string::npos) << m;
  // A boolean is no number (nlohmann's get<double> would take it as 1).
  m = refusal([](nlohmann::json& b) { b["solutions"][1]["position_error_m"] = true; });
  EXPECT_NE(m.find("solutions[1]: field 'position_error_m': expected a number"), std::string::npos) << m;
  m = refusal([](nlohmann::json& b) { b["preferred"] = 0.5; });
  EXPECT_NE(m.find("field 'preferred': expected an integer"), std::string::npos) << m;
  m = refusal([](nlohmann::json& b) { b["solutions"][0]["q"][2] = "x"; });
  EXPECT_NE(m.find("solutions[0]: field 'q': expected an array of numbers"), std::string::npos) << m;
}

TEST(IkTargetsReport, TargetsAndPaperTable5ReadBackBitForBit) {
  const RobotModel nominal = phantomxReactor();
  IkTargets t;
  t.robot_file = "/some/robot_calibrated.yaml";
  const Pose paper = paperTable5TargetPose(nominal);
  IkTargetEntry e;
  e.name = "paper Table 5 target";
  e.kind = "paper";
  e.document = "target_1.json";
  e.position_m = paper.translation();
  e.approach = paper.linear().col(2);
  t.targets.push_back(e);
  IkTargetEntry s;
  s.name = "s030";
  s.kind = "held_out";
  s.document = "target_2.json";
  s.htm = poseToRowMajor(forwardKinematics(nominal, Eigen::VectorXd::Constant(5, 0.1)));
  s.q_reading = Eigen::VectorXd::Constant(5, 0.1 + 1.0 / 3);
  s.distance_to_reading_rad = {0.1 / 3, 2.0 / 7};
  t.targets.push_back(s);
  t.paper_table5 = checkPaperTable5(nominal, paper);
  ASSERT_EQ(t.paper_table5->printed.size(), 4u);
  ASSERT_EQ(t.paper_table5->closed_form.size(), 4u);
  EXPECT_LT(t.paper_table5->printed[2].position_error_m, 1e-4);  // only column 3 reaches the target
  EXPECT_GT(t.paper_table5->printed[0].position_error_m, 0.05);

  const fs::path file = test::scratchDir("ik_targets_reader") / "targets.json";
  writeJsonAtomically(file, ikTargetsJson(t), Overwrite::kAllow);
  const IkTargets b = readIkTargets(file);
  EXPECT_EQ(b.robot_file, t.robot_file);
  ASSERT_EQ(b.targets.size(), 2u);
  EXPECT_EQ(b.targets[0].kind, "paper");
  EXPECT_TRUE(b.targets[0].htm.empty());
  EXPECT_EQ(b.targets[0].position_m, e.position_m);
  EXPECT_EQ(b.targets[0].approach, e.approach);
  EXPECT_EQ(b.targets[0].q_reading.size(), 0);
  EXPECT_EQ(b.targets[1].htm, s.htm);
  EXPECT_EQ(b.targets[1].q_reading, s.q_reading);
  EXPECT_EQ(b.targets[1].distance_to_reading_rad, s.distance_to_reading_rad);
  EXPECT_EQ(b.targets[1].document, "target_2.json");
  // The target `armcal ik --htm` makes of the 16 numbers: re-orthonormalised, as poseFromRowMajor does.
  const IkPoseTarget it = b.targets[1].target();
  EXPECT_EQ(it.base_p_ee, poseFromRowMajor(s.htm, "htm").translation());
  ASSERT_TRUE(b.paper_table5.has_value());
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(b.paper_table5->printed[k].q, t.paper_table5->printed[k].q);
    EXPECT_EQ(b.paper_table5->printed[k].reached, t.paper_table5->printed[k].reached);
    EXPECT_EQ(b.paper_table5->closed_form[k].approach_error_rad, t.paper_table5->closed_form[k].approach_error_rad);
    EXPECT_EQ(b.paper_table5->closed_form[k].branch, t.paper_table5->closed_form[k].branch);
    EXPECT_EQ(b.paper_table5->printed[k].branch, "");
  }

  nlohmann::json broken = ikTargetsJson(t);
  broken["targets"][1]["kind"] = "guess";
  writeJsonAtomically(file, broken, Overwrite::kAllow);
  std::string m = readError(file, readIkTargets);
  EXPECT_NE(m.find(file.string() + ": targets[1]: field 'kind': expected 'paper', 'held_out' or 'sample', got 'guess'"),
            std::string::npos)
      << m;
  broken = ikTargetsJson(t);
  broken["targets"][1].erase("distance_to_reading_rad");
  writeJsonAtomically(file, broken, Overwrite::kAllow);
  m = readError(file, readIkTargets);
  EXPECT_NE(m.find("targets[1]: field 'distance_to_reading_rad' missing"), std::string::npos) << m;
  broken = ikTargetsJson(t);
  broken["paper_table5"]["true"][0]["q"] = {1.0, 2.0};
  writeJsonAtomically(file, broken, Overwrite::kAllow);
  m = readError(file, readIkTargets);
  EXPECT_NE(m.find("paper_table5: true[0]: q: expected 5 joint values"), std::string::npos) << m;
  broken = ikTargetsJson(t);
  broken["targets"][0]["document"] = 7;
  writeJsonAtomically(file, broken, Overwrite::kAllow);
  m = readError(file, readIkTargets);
  EXPECT_NE(m.find("targets[0]: field 'document': expected a string"), std::string::npos) << m;
  broken = ikTargetsJson(t);
  broken["format"] = "armcal.ik";
  writeJsonAtomically(file, broken, Overwrite::kAllow);
  EXPECT_FALSE(readError(file, readIkTargets).empty());
}

}  // namespace
}  // namespace armcal
