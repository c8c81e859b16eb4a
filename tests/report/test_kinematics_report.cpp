// The FK/IK writers of `armcal fk` / `armcal ik`: display units, the armcal.fk document's frames
// and matrices, the armcal.ik document and table for closed-form and numeric results.
#include <gtest/gtest.h>

#include "armcal/core/units.hpp"
#include "armcal/report/kinematics_report.hpp"

namespace armcal {
namespace {

using armcal::units::kPi;

TEST(KinematicsReport, DisplayUnitsAndFkDocument) {
  RobotModel arm = phantomxReactor();
  EXPECT_DOUBLE_EQ(jointForDisplay(arm, 0, kPi / 2, true), 90.0);
  EXPECT_DOUBLE_EQ(jointForDisplay(arm, 0, kPi / 2, false), kPi / 2);
  EXPECT_EQ(jointUnit(arm, 0, true), "deg");
  EXPECT_EQ(jointUnit(arm, 0, false), "rad");
  arm.joints[1].type = JointType::kPrismatic;
  EXPECT_DOUBLE_EQ(jointForDisplay(arm, 1, 0.25, true), 0.25);
  EXPECT_EQ(jointUnit(arm, 1, true), "m");

  const RobotModel reactor = phantomxReactor();
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(5, 0.2);
  RobotData data(reactor);
  const Pose base_T_ee = forwardKinematics(reactor, data, q);
  const nlohmann::json doc = fkJson(reactor, q, data, base_T_ee);
  EXPECT_EQ(doc.at("format"), "armcal.fk");
  ASSERT_EQ(doc.at("base_T_frames").size(), 6u);  // frames 0..5
  const auto m = doc.at("base_T_ee").get<std::vector<double>>();
  ASSERT_EQ(m.size(), 16u);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_EQ(m[4 * r + c], base_T_ee.matrix()(r, c));
  EXPECT_EQ(doc.at("position_m")[2].get<double>(), base_T_ee.translation().z());
  EXPECT_EQ(doc.at("outside_limits"), "");
  EXPECT_FALSE(doc.contains("base_T_tool"));
  const Table frames = fkFramesTable(reactor, data, base_T_ee, true, true);
  EXPECT_NE(frames.toText().find("ee (frame 5)"), std::string::npos);
  EXPECT_NE(frames.toText().find("frame 4"), std::string::npos);
}

TEST(KinematicsReport, IkDocumentAndTableForBothMethods) {
  const RobotModel arm = phantomxReactor();
  const Pose target = forwardKinematics(arm, Eigen::VectorXd::Constant(5, 0.3));
  IkReport rep;
  rep.arm = &arm;
  rep.target = IkPoseTarget::fromPose(target);
  rep.result = solveIk(arm, rep.target, Eigen::VectorXd());
  rep.show_other_branch = true;
  rep.preferred = 0;
  rep.reachable = true;
  const nlohmann::json closed = ikJson(rep);
  EXPECT_EQ(closed.at("method"), "closed form (Reactor class)");
  EXPECT_EQ(closed.at("solutions").size(), rep.result.solutions.size());
  EXPECT_EQ(closed.contains("other_branch"), !rep.result.other_branch.empty());
  EXPECT_FALSE(closed.contains("iterations"));
  EXPECT_TRUE(closed.at("target").contains("x_axis"));
  const std::string text = ikSolutionsTable(rep).toText();
  EXPECT_NE(text.find("Inverse kinematics of " + arm.name + " — closed form (Reactor class)"), std::string::npos);
  EXPECT_NE(text.find("shoulder"), std::string::npos);

  IkOptions numeric;
  numeric.force_numeric = true;
  rep.result = solveIk(arm, rep.target, Eigen::VectorXd(), numeric);
  const nlohmann::json num = ikJson(rep);
  EXPECT_EQ(num.at("method"), "numeric (Levenberg-Marquardt, " + std::to_string(rep.result.starts) + " starts)");
  EXPECT_EQ(num.at("solutions").size(), 1u);
  EXPECT_EQ(num.at("solutions")[0].at("branch"), "numeric");
  EXPECT_EQ(num.at("iterations"), rep.result.iterations);
}

}  // namespace
}  // namespace armcal
