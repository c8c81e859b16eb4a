// solveIk, the one closed-form-or-numeric choice: a Reactor-class arm gets every closed-form
// configuration, another arm (the UR5e) or force_numeric gets numeric IK; every configuration is
// checked against forward kinematics at the target, not against the solver's own residuals.
#include <gtest/gtest.h>

#include <random>

#include "armcal/core/error.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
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

TEST(InverseKinematics, ReferenceOfTheWrongSizeIsAnInputError) {
  EXPECT_THROW(solveIk(ur5e(), IkPoseTarget::fromPose(Pose::Identity()), Eigen::VectorXd::Zero(3)), InputError);
}

}  // namespace
}  // namespace armcal
