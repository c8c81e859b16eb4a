// Numeric IK: full pose, position, position + direction on the Reactor and a 6-DOF chain; limits;
// unreachable targets never succeed; agreement with the closed-form solver.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/kinematics/numeric_ik.hpp"
#include "armcal/kinematics/reactor_ik.hpp"
#include "support/random_joints.hpp"

namespace armcal {
namespace {

using armcal::units::kPi;

using test::randomInLimits;

// A PUMA-like 6-DOF chain with limits ±170°.
RobotModel puma() {
  RobotModel m;
  m.name = "puma_like";
  const double d[6][3] = {{0.3, 0, kPi / 2},  {0, 0.4, 0},     {0, 0.02, kPi / 2},
                          {0.4, 0, -kPi / 2}, {0, 0, kPi / 2}, {0.1, 0, 0}};
  for (int i = 0; i < 6; ++i) {
    DhJoint j;
    j.name = "q" + std::to_string(i + 1);
    j.b = d[i][0];
    j.a = d[i][1];
    j.alpha = d[i][2];
    j.q_min = -170 * kPi / 180;
    j.q_max = 170 * kPi / 180;
    m.joints.push_back(j);
  }
  return m;
}

TEST(NumericIk, AllTargetKindsOnReactorAndPuma) {
  std::mt19937 rng(2024);
  for (const RobotModel& arm : {phantomxReactor(), puma()}) {
    for (IkTargetKind kind : {IkTargetKind::kPose, IkTargetKind::kPosition, IkTargetKind::kPositionDirection}) {
      int ok = 0;
      const int n = 300;
      for (int trial = 0; trial < n; ++trial) {
        const Eigen::VectorXd q_true = randomInLimits(arm, rng);
        const Pose T = forwardKinematics(arm, q_true);
        NumericIkTarget t = kind == IkTargetKind::kPose ? NumericIkTarget::pose(T)
                            : kind == IkTargetKind::kPosition
                                ? NumericIkTarget::position(T.translation())
                                : NumericIkTarget::positionDirection(T.translation(), T.linear().col(2));
        NumericIkOptions opt;
        opt.seed = trial + 1;
        const NumericIkResult r = solveNumericIk(arm, t, Eigen::VectorXd(), opt);
        ok += r.converged;
        if (!r.converged) continue;
        // Independent check of the claimed success with FK.
        const Pose fk = forwardKinematics(arm, r.q);
        EXPECT_LT((fk.translation() - T.translation()).norm(), 1e-9);
        if (kind == IkTargetKind::kPose) {
          EXPECT_LT(rotationAngleBetween(fk.linear(), T.linear()), 1e-9);
        }
        if (kind == IkTargetKind::kPositionDirection) {
          EXPECT_LT(fk.linear().col(2).cross(T.linear().col(2)).norm(), 1e-9);
          EXPECT_GT(fk.linear().col(2).dot(T.linear().col(2)), 0);
        }
        EXPECT_TRUE(jointsOutsideLimits(arm, r.q).empty());
      }
      EXPECT_EQ(ok, n) << arm.name << " kind " << static_cast<int>(kind);
    }
  }
}

TEST(NumericIk, UnreachableTargetsNeverSucceed) {
  const RobotModel arm = phantomxReactor();
  NumericIkOptions opt;
  opt.max_restarts = 10;
  // Too far.
  NumericIkResult r =
      solveNumericIk(arm, NumericIkTarget::position(Eigen::Vector3d(0.5, 0.2, 0.1)), Eigen::VectorXd(), opt);
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.position_error, 0.1);
  EXPECT_NE(r.message.find("not converged"), std::string::npos);
  // A 6-D pose a 5-DOF arm cannot take (approach out of every arm plane at that position).
  std::mt19937 rng(1);
  Pose T = forwardKinematics(arm, randomInLimits(arm, rng));
  T.linear() = fromRollPitchYaw(0.3, 0.2, 0.1) * T.linear();
  const ReactorIkResult cf = solveReactorIk(arm, IkPoseTarget::fromPose(T));
  ASSERT_GT(cf.angle_residual, 1e-3);
  r = solveNumericIk(arm, NumericIkTarget::pose(T), Eigen::VectorXd(), opt);
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.position_error + r.angle_error, 1e-4);
  // Reachable only outside the joint limits: q5 = 170° with limits ±150°.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(5);
  q << 0.2, 0.5, 0.4, 0.3, 170 * kPi / 180;
  r = solveNumericIk(arm, NumericIkTarget::pose(forwardKinematics(arm, q)), Eigen::VectorXd(), opt);
  EXPECT_FALSE(r.converged);
  opt.respect_limits = false;
  r = solveNumericIk(arm, NumericIkTarget::pose(forwardKinematics(arm, q)), q * 0.9, opt);
  EXPECT_TRUE(r.converged);
}

TEST(NumericIk, AgreesWithClosedForm) {
  const RobotModel arm = phantomxReactor();
  std::mt19937 rng(8);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q_true = randomInLimits(arm, rng);
    const Pose T = forwardKinematics(arm, q_true);
    const NumericIkResult r = solveNumericIk(arm, NumericIkTarget::pose(T), Eigen::VectorXd());
    ASSERT_TRUE(r.converged) << r.message << " q_true " << q_true.transpose() << " starts " << r.starts;
    const ReactorIkResult cf = solveReactorIk(arm, IkPoseTarget::fromPose(T));
    double best = 1e9;
    for (const IkSolution& s : cf.solutions) {
      double d = 0;
      for (int i = 0; i < 5; ++i) d = std::max(d, std::abs(std::remainder(s.q[i] - r.q[i], 2 * kPi)));
      best = std::min(best, d);
    }
    EXPECT_LT(best, 1e-7) << "the numeric solution is one of the closed-form ones";
  }
}

TEST(NumericIk, ReproducibleAndValidatesInput) {
  const RobotModel arm = phantomxReactor();
  const NumericIkTarget t = NumericIkTarget::position(Eigen::Vector3d(0.1, -0.15, 0.12));
  NumericIkOptions opt;
  opt.seed = 77;
  const NumericIkResult a = solveNumericIk(arm, t, Eigen::VectorXd(), opt);
  const NumericIkResult b = solveNumericIk(arm, t, Eigen::VectorXd(), opt);
  EXPECT_EQ(a.q, b.q);
  EXPECT_THROW(solveNumericIk(arm, t, Eigen::VectorXd::Zero(3), opt), InputError);
  opt.max_iterations = 0;
  EXPECT_THROW(solveNumericIk(arm, t, Eigen::VectorXd(), opt), InputError);
  NumericIkTarget bad = t;
  bad.base_p_ee.x() = INFINITY;
  EXPECT_THROW(solveNumericIk(arm, bad, Eigen::VectorXd()), InputError);
}

}  // namespace
}  // namespace armcal
