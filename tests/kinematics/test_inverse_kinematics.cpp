// solveIk, the one closed-form-or-numeric choice: a Reactor-class arm gets every closed-form
// configuration, another arm (the UR5e) or force_numeric gets numeric IK; every configuration is
// checked against forward kinematics at the target, not against the solver's own residuals.
#include <gtest/gtest.h>

#include <random>

#include "armcal/core/error.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/kinematics/ik_seeds.hpp"
#include "armcal/kinematics/inverse_kinematics.hpp"
#include "support/random_joints.hpp"

namespace armcal {
namespace {

// Position and rotation distance of FK(q) from `target`.
void expectReaches(const RobotModel& arm, const Eigen::VectorXd& q, const Pose& target, double tol_m, double tol_rad) {
  const Pose reached = forwardKinematics(arm, q);
  EXPECT_LT((reached.translation() - target.translation()).norm(), tol_m);
  EXPECT_LT(rotationAngleBetween(reached.linear(), target.linear()), tol_rad);
}

TEST(InverseKinematics, ReactorClassArmIsSolvedInClosedFormWithEveryBranch) {
  const RobotModel arm = phantomxReactor();
  std::mt19937 rng(12);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q_true = test::randomInLimits(arm, rng);
    const Pose target = forwardKinematics(arm, q_true);
    const IkResult r = solveIk(arm, IkPoseTarget::fromPose(target), Eigen::VectorXd());
    ASSERT_EQ(r.method, IkMethod::kClosedForm);
    EXPECT_TRUE(r.closed_form_inapplicable.empty());
    EXPECT_TRUE(r.converged);
    EXPECT_LT(r.position_residual, 1e-9);
    ASSERT_FALSE(r.solutions.empty());
    bool found_truth = false;
    for (const IkSolution& s : r.solutions) {
      expectReaches(arm, s.q, target, 1e-9, 1e-8);
      found_truth = found_truth || (s.q - q_true).norm() < 1e-7;
    }
    EXPECT_TRUE(found_truth) << "trial " << trial
                             << ": the configuration the target came from is not among the solutions";
  }
}

TEST(InverseKinematics, OtherArmsAndForcedNumericUseNumericIk) {
  std::mt19937 rng(5);
  for (const RobotModel& arm : {ur5e(), phantomxReactor()}) {
    const bool reactor = arm.dof() == 5;
    const Eigen::VectorXd q_true = test::randomInLimits(arm, rng);
    const Pose target = forwardKinematics(arm, q_true);
    IkOptions o;
    o.force_numeric = reactor;
    const IkResult r = solveIk(arm, IkPoseTarget::fromPose(target), Eigen::VectorXd(), o);
    ASSERT_EQ(r.method, IkMethod::kNumeric) << arm.name;
    EXPECT_EQ(r.closed_form_inapplicable.empty(), reactor) << arm.name;
    EXPECT_TRUE(r.converged) << arm.name;
    EXPECT_GE(r.starts, 1);
    EXPECT_TRUE(r.other_branch.empty());
    ASSERT_EQ(r.solutions.size(), 1u);
    expectReaches(arm, r.solutions[0].q, target, 1e-8, 1e-7);
    EXPECT_LT((r.reached.translation() - target.translation()).norm(), 1e-8);
  }
}

// A Reactor whose twists and a4 are a little off, as identification leaves them: outside the class.
RobotModel nearReactor() {
  RobotModel arm = phantomxReactor();
  arm.joints[0].alpha += 0.004;
  arm.joints[1].alpha += -0.003;
  arm.joints[2].alpha += 0.002;
  arm.joints[3].alpha += -0.005;
  arm.joints[3].a = 0.0012;
  return arm;
}

TEST(InverseKinematics, RefinedIdealisationListsEveryBranchOfANearReactorArm) {
  const RobotModel arm = nearReactor();
  ASSERT_FALSE(reactorIkInapplicableReason(arm).empty());
  ASSERT_EQ(reactorIdealisation(arm).dof(), 5);
  IkOptions o;
  o.refine_idealised = true;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q_true = test::randomInLimits(arm, rng);
    const Pose target = forwardKinematics(arm, q_true);
    const IkResult r = solveIk(arm, IkPoseTarget::fromPose(target), Eigen::VectorXd(), o);
    ASSERT_EQ(r.method, IkMethod::kRefinedIdealisation);
    EXPECT_FALSE(r.closed_form_inapplicable.empty());
    EXPECT_TRUE(r.converged);
    EXPECT_TRUE(r.other_branch.empty());
    EXPECT_GE(r.starts, 2);
    ASSERT_FALSE(r.solutions.empty()) << "trial " << trial;
    bool found_truth = false;
    for (std::size_t i = 0; i < r.solutions.size(); ++i) {
      const IkSolution& s = r.solutions[i];
      // The recorded errors are FK's against the target. Only the configuration the pose came from
      // need reach it exactly: outside the class the other branches generally reach a pose a little
      // off (a 5-DOF arm's reachable poses are 5-D), within the 5 mm that admits a branch.
      const Pose fk = forwardKinematics(arm, s.q);
      EXPECT_NEAR(s.position_error, (fk.translation() - target.translation()).norm(), 1e-12);
      EXPECT_NEAR(s.angle_error, rotationAngleBetween(fk.linear(), target.linear()), 1e-9);
      EXPECT_LT(s.position_error, kIkRefinedBranchMaxPositionError);
      EXPECT_EQ(s.within_limits, jointsOutsideLimits(arm, s.q).empty());
      RobotData data(arm);
      forwardKinematics(arm, data, s.q);
      EXPECT_EQ(s.elbow_height, data.base_T_frame[2].translation().z());
      for (std::size_t j = 0; j < i; ++j) EXPECT_GT(wrappedJointDistance(arm, s.q, r.solutions[j].q), 1e-6);
      if (wrappedJointDistance(arm, s.q, q_true) < 1e-6) {
        found_truth = true;
        expectReaches(arm, s.q, target, 1e-8, 1e-7);
      }
    }
    EXPECT_TRUE(found_truth) << "trial " << trial << ": the configuration the target came from is not listed";
    EXPECT_LT(r.position_residual, 1e-8);
    EXPECT_LT((r.reached.translation() - target.translation()).norm(), 1e-8);
  }
}

// The refined branches are the closed form's on the idealisation, moved a little: the same branch
// names (elbow heights within millimetres of the idealisation's).
TEST(InverseKinematics, RefinedBranchesKeepTheClosedFormsNames) {
  const RobotModel arm = nearReactor(), ideal = reactorIdealisation(arm);
  const Eigen::VectorXd q(Eigen::VectorXd::Map(std::vector<double>{0.3, 1.1, -0.6, -0.4, 0.2}.data(), 5));
  const Pose target = forwardKinematics(arm, q);
  IkOptions o;
  o.refine_idealised = true;
  const IkResult r = solveIk(arm, IkPoseTarget::fromPose(target), Eigen::VectorXd(), o);
  const IkResult c = solveIk(ideal, IkPoseTarget::fromPose(target), Eigen::VectorXd());
  ASSERT_EQ(c.method, IkMethod::kClosedForm);
  ASSERT_FALSE(r.solutions.empty());
  for (const IkSolution& s : r.solutions) {
    bool named = false;
    for (const auto* list : {&c.solutions, &c.other_branch}) {
      for (const IkSolution& k : *list) {
        if (k.shoulder_front != s.shoulder_front || k.elbow_up != s.elbow_up) continue;
        named = true;
        EXPECT_NEAR(k.elbow_height, s.elbow_height, 0.005) << branchName(s);
      }
    }
    EXPECT_TRUE(named) << branchName(s);
  }
}

// The option changes nothing for an arm in the class (closed form) or without an idealisation
// (numeric, as without it); --numeric wins over it.
TEST(InverseKinematics, RefineIdealisedLeavesOtherArmsAlone) {
  IkOptions refine;
  refine.refine_idealised = true;
  const RobotModel reactor = phantomxReactor();
  const IkPoseTarget t = IkPoseTarget::fromPose(forwardKinematics(reactor, Eigen::VectorXd::Constant(5, 0.3)));
  const IkResult plain = solveIk(reactor, t, Eigen::VectorXd()), with = solveIk(reactor, t, Eigen::VectorXd(), refine);
  EXPECT_EQ(with.method, IkMethod::kClosedForm);
  ASSERT_EQ(with.solutions.size(), plain.solutions.size());
  for (std::size_t i = 0; i < plain.solutions.size(); ++i) EXPECT_EQ(with.solutions[i].q, plain.solutions[i].q);
  const RobotModel ur = ur5e();
  const IkPoseTarget tu = IkPoseTarget::fromPose(forwardKinematics(ur, Eigen::VectorXd::Constant(6, 0.4)));
  const IkResult u = solveIk(ur, tu, Eigen::VectorXd(), refine), u0 = solveIk(ur, tu, Eigen::VectorXd());
  EXPECT_EQ(u.method, IkMethod::kNumeric);
  ASSERT_EQ(u.solutions.size(), 1u);
  EXPECT_EQ(u.solutions[0].q, u0.solutions[0].q);
  refine.force_numeric = true;
  EXPECT_EQ(solveIk(nearReactor(), t, Eigen::VectorXd(), refine).method, IkMethod::kNumeric);
}

// A 5-D target a near-Reactor arm cannot take exactly (its approach is off the arm's plane): every
// branch keeps the position and gives way on the approach, as the closed form's closest reachable
// pose does; the residuals are the best solution's.
TEST(InverseKinematics, RefinedFiveDTargetKeepsThePosition) {
  const RobotModel arm = nearReactor();
  IkOptions o;
  o.refine_idealised = true;
  const Eigen::Vector3d p(0.05, -0.18, 0.17), approach(0.3, -0.9, 0.2);
  const IkResult r = solveIk(arm, IkPoseTarget::fromPositionApproach(p, approach), Eigen::VectorXd(), o);
  ASSERT_EQ(r.method, IkMethod::kRefinedIdealisation);
  ASSERT_FALSE(r.solutions.empty());
  double best_angle = 1e9;
  for (const IkSolution& s : r.solutions) {
    EXPECT_LT((forwardKinematics(arm, s.q).translation() - p).norm(), 1e-6);
    best_angle = std::min(best_angle, s.angle_error);
  }
  EXPECT_EQ(r.angle_residual, best_angle);  // positions all ~0: the balanced cost picks the best approach
  EXPECT_GT(r.angle_residual, 1e-4);        // the approach is not exactly reachable
}

TEST(InverseKinematics, ReferenceOfTheWrongSizeIsAnInputError) {
  EXPECT_THROW(solveIk(ur5e(), IkPoseTarget::fromPose(Pose::Identity()), Eigen::VectorXd::Zero(3)), InputError);
}

}  // namespace
}  // namespace armcal
