// Closed-form IK of the Reactor class: FK round trips, all branches, the paper's Table 5, the
// closest reachable pose for unreachable targets, variants of the class, preferences.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/kinematics/paper_table5.hpp"
#include "armcal/kinematics/reactor_ik.hpp"
#include "support/random_joints.hpp"

namespace armcal {
namespace {

using armcal::units::kPi;
using armcal::units::kRadPerDeg;

using test::randomInLimits;

double jointDistance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double s = 0;
  for (int i = 0; i < a.size(); ++i) s = std::max(s, std::abs(std::remainder(a[i] - b[i], 2 * kPi)));
  return s;
}

// Every solution's FK equals `target` (the requested pose, or r.reached for unreachable ones).
void expectAllSolutionsReach(const RobotModel& m, const ReactorIkResult& r, const Pose& target, double tol = 1e-9) {
  for (const IkSolution& s : r.solutions) {
    const Pose fk = forwardKinematics(m, s.q);
    EXPECT_LT((fk.translation() - target.translation()).norm(), tol) << branchName(s);
    EXPECT_LT(rotationAngleBetween(fk.linear(), target.linear()), tol) << branchName(s);
    // The reported errors are FK vs the requested target, i.e. the residuals.
    EXPECT_NEAR(s.position_error, r.position_residual, tol);
    EXPECT_NEAR(s.angle_error, r.angle_residual, tol);
  }
}

TEST(ReactorIk, RandomReachablePosesGiveAllBranchesAndTheOriginal) {
  const RobotModel arm = phantomxReactor();
  std::mt19937 rng(42);
  int found = 0, n = 2000;
  for (int trial = 0; trial < n; ++trial) {
    const Eigen::VectorXd q = randomInLimits(arm, rng);
    const Pose T = forwardKinematics(arm, q);
    const ReactorIkResult r = solveReactorIk(arm, IkPoseTarget::fromPose(T));
    ASSERT_GE(r.solutions.size(), 1u);
    EXPECT_LE(r.solutions.size(), 4u);
    EXPECT_LT(r.position_residual, 1e-9);
    EXPECT_LT(r.angle_residual, 1e-9);
    expectAllSolutionsReach(arm, r, T);
    // Generic poses (approach not vertical) have exactly the two elbow solutions of one shoulder.
    if (std::abs(T.linear()(2, 2)) < 0.999) {
      EXPECT_EQ(r.solutions.size(), 2u) << q.transpose();
    }
    bool has_original = false;
    for (const IkSolution& s : r.solutions) has_original = has_original || jointDistance(s.q, q) < 1e-7;
    found += has_original;
    EXPECT_TRUE(has_original) << "q = " << q.transpose() / kRadPerDeg;
    // The solutions of the other shoulder reach a different pose and say so.
    for (const IkSolution& s : r.other_branch) EXPECT_GT(s.position_error + s.angle_error, 1e-9);
  }
  EXPECT_EQ(found, n);
}

TEST(ReactorIk, VerticalApproachHasFourSolutions) {
  const RobotModel arm = phantomxReactor();
  Eigen::VectorXd q(5);
  q << 30 * kRadPerDeg, 40 * kRadPerDeg, 70 * kRadPerDeg, -20 * kRadPerDeg,
      10 * kRadPerDeg;                    // θ2+θ3+θ4 = 90° ... pointing down
  q[3] = 180 * kRadPerDeg - q[1] - q[2];  // ψ = 180°: approach (0, 0, 1)·(−cos ψ) = +z
  q[3] = std::remainder(q[3], 2 * kPi);
  const Pose T = forwardKinematics(arm, q);
  ASSERT_NEAR(std::abs(T.linear()(2, 2)), 1.0, 1e-12);
  const ReactorIkResult r = solveReactorIk(arm, IkPoseTarget::fromPose(T));
  EXPECT_EQ(r.solutions.size(), 4u);
  expectAllSolutionsReach(arm, r, T);
  int front = 0, up = 0;
  for (const IkSolution& s : r.solutions) front += s.shoulder_front, up += s.elbow_up;
  EXPECT_EQ(front, 2);
  EXPECT_EQ(up, 2);
}

// The paper's Table 5 as printed and its target (armcal/kinematics/paper_table5.hpp).
const Eigen::Vector3d kTable5Target = paperTable5Target();
Eigen::VectorXd table5Row(int i) { return paperTable5PrintedColumn(i); }

TEST(ReactorIk, Table5OnlyRow3SatisfiesThePapersOwnForwardKinematics) {
  const RobotModel arm = phantomxReactor();
  for (int i = 0; i < 4; ++i) {
    const double err = (forwardKinematics(arm, table5Row(i)).translation() - kTable5Target).norm();
    if (i == 2) {
      EXPECT_LT(err, 1e-4) << "row 3 reaches the target to the table's 0.1 mm print precision";
    } else {
      EXPECT_GT(err, 0.05) << "row " << i + 1 << " is an erratum: FK is " << err << " m from the target";
    }
  }
  // Rows 1 and 2 do reach the point the table prints for them, (0.0334, 0.0966, 0.1834): a
  // different point (the other θ1 root of the position, with a wrong approach).
  for (int i : {0, 1}) {
    EXPECT_LT((forwardKinematics(arm, table5Row(i)).translation() - Eigen::Vector3d(0.0334, 0.0966, 0.1834)).norm(),
              1e-4);
  }
}

TEST(ReactorIk, Table5TargetAllTrueSolutions) {
  const RobotModel arm = phantomxReactor();
  Pose target = forwardKinematics(arm, table5Row(2));
  target.translation() = kTable5Target;  // the printed position with row 3's orientation
  const ReactorIkResult r = solveReactorIk(arm, IkPoseTarget::fromPose(target));
  // The printed (rounded) position is 2.5e-5 m off row 3's plane: the closest reachable pose keeps
  // the position and turns the approach by ~1.3e-4 rad.
  EXPECT_LT(r.position_residual, 1e-12);
  EXPECT_GT(r.angle_residual, 1e-5);
  EXPECT_LT(r.angle_residual, 1e-3);
  ASSERT_EQ(r.solutions.size(), 2u);
  expectAllSolutionsReach(arm, r, r.reached);
  bool has_row3 = false;
  for (const IkSolution& s : r.solutions) {
    EXPECT_LT(s.position_error, 1e-9);
    has_row3 = has_row3 || jointDistance(s.q, table5Row(2)) < 0.02 * kRadPerDeg;
    // θ5 = ±180° is outside the AX-12's ±150°.
    EXPECT_FALSE(s.within_limits);
  }
  EXPECT_TRUE(has_row3);
  // The exact pose of row 3 is reached exactly by row 3 itself and one other elbow.
  const Pose exact = forwardKinematics(arm, table5Row(2));
  const ReactorIkResult re = solveReactorIk(arm, IkPoseTarget::fromPose(exact));
  ASSERT_EQ(re.solutions.size(), 2u);
  expectAllSolutionsReach(arm, re, exact);
  // As a 5-D target (position + approach), θ5 is free and taken from the reference (0): in limits.
  const ReactorIkResult r5 =
      solveReactorIk(arm, IkPoseTarget::fromPositionApproach(kTable5Target, exact.linear().col(2)));
  ASSERT_EQ(r5.solutions.size(), 2u);
  for (const IkSolution& s : r5.solutions) {
    EXPECT_LT(s.position_error, 1e-9);
    EXPECT_TRUE(s.within_limits);
    EXPECT_NEAR(s.q[4], 0.0, 1e-15);
  }
}

TEST(ReactorIk, FiveDTargetsFromRandomConfigurations) {
  const RobotModel arm = phantomxReactor();
  std::mt19937 rng(9);
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::VectorXd q = randomInLimits(arm, rng);
    const Pose T = forwardKinematics(arm, q);
    const ReactorIkResult r =
        solveReactorIk(arm, IkPoseTarget::fromPositionApproach(T.translation(), T.linear().col(2)), q);
    ASSERT_GE(r.solutions.size(), 1u);
    bool has_original = false;
    for (const IkSolution& s : r.solutions) {
      const Pose fk = forwardKinematics(arm, s.q);
      EXPECT_LT((fk.translation() - T.translation()).norm(), 1e-9);
      EXPECT_LT(std::acos(std::min(1.0, fk.linear().col(2).dot(T.linear().col(2)))), 1e-7);
      has_original = has_original || jointDistance(s.q, q) < 1e-7;
    }
    EXPECT_TRUE(has_original);
  }
}

TEST(ReactorIk, UnreachableOrientationGivesClosestApproachAndResidual) {
  const RobotModel arm = phantomxReactor();
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> ang(-kPi, kPi);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd q = randomInLimits(arm, rng);
    Pose T = forwardKinematics(arm, q);
    T.linear() = fromRollPitchYaw(ang(rng), ang(rng) / 2, ang(rng));  // random orientation
    const ReactorIkResult r = solveReactorIk(arm, IkPoseTarget::fromPose(T));
    ASSERT_FALSE(r.solutions.empty());
    expectAllSolutionsReach(arm, r, r.reached);
    EXPECT_LT(r.position_residual, 1e-9) << "the position is kept when inside the workspace";
    EXPECT_NEAR(r.angle_residual, rotationAngleBetween(r.reached.linear(), T.linear()), 1e-12);
    // The reached approach is the closest one reachable at this position: brute force over both
    // θ1 roots' planes (approaches in a plane perpendicular to z1).
    const Eigen::Vector3d a = T.linear().col(2);
    const Eigen::Vector3d p = T.translation();
    const double rr = std::hypot(p.x(), p.y()), phi = std::atan2(p.y(), p.x());
    const double asn = std::asin(0.0334 / rr);
    double best = 10;
    for (double th1 : {phi + asn, phi + kPi - asn}) {
      // Brute force over ψ: the approach of frame 1 plane, with the wrist inside the 2R annulus.
      const Eigen::Matrix3d R01 =
          (Eigen::AngleAxisd(th1, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()))
              .toRotationMatrix();
      const Eigen::Vector3d p1 = R01.transpose() * (p - Eigen::Vector3d(0, 0, 0.0382));
      for (int k = 0; k < 20000; ++k) {
        const double psi = -kPi + 2 * kPi * k / 20000;
        const Eigen::Vector3d e1(std::sin(psi), -std::cos(psi), 0);
        const double wr = std::hypot(p1.x() - 0.0471 * e1.x(), p1.y() - 0.0471 * e1.y());
        if (wr > 0.1452 + 0.1437 || wr < 0.1452 - 0.1437) continue;
        best = std::min(best, std::acos(std::clamp((R01 * e1).dot(a), -1.0, 1.0)));
      }
    }
    const double got = std::acos(std::clamp(r.reached.linear().col(2).dot(a), -1.0, 1.0));
    EXPECT_LE(got, best + 1e-9);
    EXPECT_GE(got, best - 1e-3);  // grid resolution 3e-4 rad
  }
}

TEST(ReactorIk, UnreachablePositionReportsResidual) {
  const RobotModel arm = phantomxReactor();
  Pose T = Pose::Identity();
  T.translation() << 0.6, 0.1, 0.2;  // far outside the ~0.33 m reach
  const ReactorIkResult r =
      solveReactorIk(arm, IkPoseTarget::fromPositionApproach(T.translation(), Eigen::Vector3d(1, 0, 0)));
  ASSERT_FALSE(r.solutions.empty());
  EXPECT_GT(r.position_residual, 0.2);
  EXPECT_FALSE(r.reachable(1e-4, 1e-3));
  for (const IkSolution& s : r.solutions) {
    EXPECT_NEAR(s.position_error, (forwardKinematics(arm, s.q).translation() - T.translation()).norm(), 1e-12);
  }
}

TEST(ReactorIk, VariantsOfTheClassWithOffsetsBaseAndSigns) {
  std::mt19937 rng(123);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int variant = 0; variant < 40; ++variant) {
    RobotModel arm = phantomxReactor();
    for (DhJoint& j : arm.joints) {
      j.theta_offset = 0.5 * u(rng);
      j.q_min = -kPi;
      j.q_max = kPi;
    }
    arm.joints[0].a = 0.02 * u(rng);
    arm.joints[0].alpha = variant % 2 ? -kPi / 2 : kPi / 2;
    arm.joints[3].alpha = variant % 4 >= 2 ? -kPi / 2 : kPi / 2;
    arm.joints[2].b = 0.01 * u(rng);
    arm.joints[3].b = 0.01 * u(rng);
    arm.joints[4].a = 0.01 * u(rng);
    arm.joints[4].alpha = 0.3 * u(rng);
    arm.base_T_0.translation() << u(rng), u(rng), u(rng);
    arm.base_T_0.linear() = fromRollPitchYaw(u(rng), u(rng), u(rng));
    ASSERT_EQ(reactorIkInapplicableReason(arm), "");
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::VectorXd q = randomInLimits(arm, rng);
      const Pose T = forwardKinematics(arm, q);
      const ReactorIkResult r = solveReactorIk(arm, IkPoseTarget::fromPose(T));
      expectAllSolutionsReach(arm, r, T, 1e-9);
      bool has_original = false;
      for (const IkSolution& s : r.solutions) has_original = has_original || jointDistance(s.q, q) < 1e-7;
      EXPECT_TRUE(has_original) << "variant " << variant;
    }
  }
}

TEST(ReactorIk, RejectsModelsOutsideTheClassAndBadTargets) {
  RobotModel arm = phantomxReactor();
  arm.joints[1].alpha = 0.1;
  EXPECT_NE(reactorIkInapplicableReason(arm), "");
  EXPECT_THROW(solveReactorIk(arm, IkPoseTarget::fromPose(Pose::Identity())), InputError);
  IkPoseTarget t = IkPoseTarget::fromPose(Pose::Identity());
  t.base_p_ee.x() = std::nan("");
  EXPECT_THROW(solveReactorIk(phantomxReactor(), t), InputError);
  EXPECT_THROW(IkPoseTarget::fromPositionApproach(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()), InputError);
}

TEST(ReactorIk, PreferenceNearestAndLowElbow) {
  const RobotModel arm = phantomxReactor();
  std::mt19937 rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd q = randomInLimits(arm, rng);
    const ReactorIkResult r = solveReactorIk(arm, IkPoseTarget::fromPose(forwardKinematics(arm, q)));
    const int i = preferredSolution(r, q, IkPreference::kNearest);
    ASSERT_GE(i, 0);
    EXPECT_LT(jointDistance(r.solutions[i].q, q), 1e-7);
    const int lo = preferredSolution(r, q, IkPreference::kLowElbow);
    bool any_in = false;
    for (const IkSolution& s : r.solutions) any_in = any_in || s.within_limits;
    for (const IkSolution& s : r.solutions) {
      if (s.within_limits || !any_in) {
        EXPECT_LE(r.solutions[lo].elbow_height, s.elbow_height + 1e-15);
      }
    }
  }
}

TEST(ReactorIk, RollFromReferenceAxis) {
  const IkPoseTarget t =
      IkPoseTarget::fromPositionApproachRoll(Eigen::Vector3d(0.1, 0, 0.1), Eigen::Vector3d(1, 0, 0), 0.0);
  // x0 = z × approach = (0, 1, 0).
  EXPECT_NEAR((*t.base_v_x - Eigen::Vector3d(0, 1, 0)).norm(), 0, 1e-15);
  const IkPoseTarget t2 =
      IkPoseTarget::fromPositionApproachRoll(Eigen::Vector3d(0.1, 0, 0.1), Eigen::Vector3d(1, 0, 0), kPi / 2);
  EXPECT_NEAR((*t2.base_v_x - Eigen::Vector3d(1, 0, 0).cross(Eigen::Vector3d(0, 1, 0))).norm(), 0, 1e-15);
}

}  // namespace
}  // namespace armcal
