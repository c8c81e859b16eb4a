// Forward kinematics and Jacobian: paper closed forms (eqs. 16–18, eq. 20), numeric derivatives,
// a hand-solved 2R planar arm, Jets through the templated DH chain, modified DH.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"

namespace armcal {
namespace {

using armcal::units::kPi;

Eigen::VectorXd randomQ(std::mt19937& rng, int n, double span = kPi) {
  std::uniform_real_distribution<double> u(-span, span);
  Eigen::VectorXd q(n);
  for (int i = 0; i < n; ++i) q[i] = u(rng);
  return q;
}

TEST(ForwardKinematics, ReactorMatchesPaperClosedFormsEq16to20) {
  const RobotModel arm = phantomxReactor();
  RobotData data(arm);
  std::mt19937 rng(16);
  for (int trial = 0; trial < 500; ++trial) {
    Eigen::VectorXd q = randomQ(rng, 5);
    if (trial == 0) q.setZero();
    if (trial == 1) q << kPi, kPi / 2, -kPi / 2, kPi, -kPi;
    const double s1 = std::sin(q[0]), c1 = std::cos(q[0]), s2 = std::sin(q[1]), c2 = std::cos(q[1]);
    const double s5 = std::sin(q[4]), c5 = std::cos(q[4]);
    const double s23 = std::sin(q[1] + q[2]), c23 = std::cos(q[1] + q[2]);
    const double s234 = std::sin(q[1] + q[2] + q[3]), c234 = std::cos(q[1] + q[2] + q[3]);
    // Eqs. 16-18 in cm.
    const double px = 3.34 * s1 + 4.71 * s234 * c1 + 14.52 * c1 * c2 + 14.37 * c1 * c23;
    const double py = 4.71 * s1 * s234 + 14.52 * s1 * c2 + 14.37 * s1 * c23 - 3.34 * c1;
    const double pz = 14.52 * s2 + 14.37 * s23 - 4.71 * c234 + 3.82;
    Eigen::Matrix3d Q;                                                   // eq. 20
    Q << s1 * s5 + c1 * c5 * c234, s1 * c5 - s5 * c1 * c234, s234 * c1,  //
        s1 * c5 * c234 - s5 * c1, -s1 * s5 * c234 - c1 * c5, s1 * s234,  //
        s234 * c5, -s5 * s234, -c234;
    const Pose T = forwardKinematics(arm, data, q);
    EXPECT_NEAR((T.translation() - Eigen::Vector3d(px, py, pz) * 0.01).norm(), 0.0, 1e-12);
    const Eigen::Matrix3d R = T.linear();
    EXPECT_NEAR((R - Q).norm(), 0.0, 1e-12) << "trial " << trial << "\nR=\n" << R << "\nQ=\n" << Q;
  }
}

TEST(ForwardKinematics, AllFramesAreConsistentAndTemplatedPathAgrees) {
  const RobotModel arm = phantomxReactor();
  RobotData data(arm);
  std::mt19937 rng(3);
  const std::vector<double> dh = arm.dhParameters();
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = randomQ(rng, 5);
    const Pose T = forwardKinematics(arm, data, q);
    ASSERT_EQ(data.base_T_frame.size(), 6u);
    EXPECT_TRUE(data.base_T_frame[5].isApprox(T, 1e-14));
    Isometry3<double> frames[5];
    const Isometry3<double> Tt = dhChainTransform(arm, dh.data(), q.data(), frames);
    EXPECT_NEAR((Tt.matrix() - T.matrix()).norm(), 0.0, 1e-13);
    for (int i = 0; i < 5; ++i) {
      // Each frame is the product of the previous one and the DH row.
      const DhJoint& j = arm.joints[i];
      const Isometry3<double> step = dhJointTransform(arm.convention, q[i] + j.theta_offset, j.b, j.a, j.alpha);
      EXPECT_NEAR(((data.base_T_frame[i] * step).matrix() - data.base_T_frame[i + 1].matrix()).norm(), 0, 1e-13);
      EXPECT_NEAR((frames[i].matrix() - data.base_T_frame[i + 1].matrix()).norm(), 0, 1e-13);
    }
    EXPECT_NEAR((forwardKinematicsUnchecked(arm, q.data()).matrix() - T.matrix()).norm(), 0, 1e-15);
  }
}

TEST(ForwardKinematics, HandSolvedPlanar2R) {
  RobotModel arm;
  arm.name = "planar_2r";
  DhJoint j1, j2;
  j1.a = 0.7;
  j2.a = 0.3;
  arm.joints = {j1, j2};
  RobotData data(arm);
  Eigen::VectorXd q(2);
  q << kPi / 2, -kPi / 2;
  Pose T = forwardKinematics(arm, data, q);
  // Elbow at (0, 0.7), tip at (0.3, 0.7), pointing along +x.
  EXPECT_NEAR((data.base_T_frame[1].translation() - Eigen::Vector3d(0, 0.7, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((T.translation() - Eigen::Vector3d(0.3, 0.7, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((T.linear() - Eigen::Matrix3d::Identity()).norm(), 0, 1e-15);
  // J = [[-l1 s1 - l2 s12, -l2 s12], [l1 c1 + l2 c12, l2 c12]], angular rows (0, 0, 1).
  const auto& J = geometricJacobian(arm, data, q);
  Eigen::Matrix<double, 6, 2> Je;
  Je << -0.7, 0.0,  //
      0.3, 0.3,     //
      0, 0, 0, 0, 0, 0, 1, 1;
  EXPECT_NEAR((J - Je).norm(), 0, 1e-15) << J;
}

// Numeric Jacobian: linear part = dp/dq, angular part from (R(q+h) R(q-h)^T) / 2h.
Eigen::Matrix<double, 6, Eigen::Dynamic> numericJacobian(const RobotModel& arm, const Eigen::VectorXd& q, bool tool) {
  const int n = arm.dof();
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, n);
  const double h = 1e-6;
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    const Pose Tp = tool ? forwardKinematicsTool(arm, qp) : forwardKinematics(arm, qp);
    const Pose Tm = tool ? forwardKinematicsTool(arm, qm) : forwardKinematics(arm, qm);
    J.col(i).head<3>() = (Tp.translation() - Tm.translation()) / (2 * h);
    const Eigen::AngleAxisd aa(Tp.linear() * Tm.linear().transpose());
    J.col(i).tail<3>() = aa.axis() * aa.angle() / (2 * h);
  }
  return J;
}

TEST(ForwardKinematics, JacobianMatchesNumericDifferentiation) {
  RobotModel arm = phantomxReactor();
  arm.base_T_0.translation() << 0.1, -0.2, 0.05;
  arm.base_T_0.linear() = fromRollPitchYaw(0.1, -0.2, 0.3);
  arm.ee_T_tool.translation() << 0.02, 0.01, 0.05;
  arm.ee_T_tool.linear() = fromRollPitchYaw(0.5, 0.1, -0.4);
  // Also a prismatic joint and a modified-DH chain.
  RobotModel mixed = arm;
  mixed.joints[2].type = JointType::kPrismatic;
  RobotModel modified = arm;
  modified.convention = DhConvention::kModified;
  modified.joints[0].alpha = 0.3;
  modified.joints[3].a = 0.05;
  RobotData data;
  std::mt19937 rng(7);
  for (const RobotModel* m : {&arm, &mixed, &modified}) {
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::VectorXd q = randomQ(rng, 5, 2.5);
      for (bool tool : {false, true}) {
        const auto J = geometricJacobian(*m, data, q, tool ? JacobianPoint::kTool : JacobianPoint::kEe);
        const auto Jn = numericJacobian(*m, q, tool);
        EXPECT_NEAR((J - Jn).norm(), 0.0, 1e-8) << "J=\n" << J << "\nJn=\n" << Jn;
      }
    }
  }
}

TEST(ForwardKinematics, ModifiedDhMatchesExplicitProduct) {
  RobotModel arm = phantomxReactor();
  arm.convention = DhConvention::kModified;
  std::mt19937 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = randomQ(rng, 5);
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    for (int i = 0; i < 5; ++i) {
      const DhJoint& j = arm.joints[i];
      Eigen::Affine3d X = Eigen::Affine3d::Identity();
      X.rotate(Eigen::AngleAxisd(j.alpha, Eigen::Vector3d::UnitX()));
      X.translate(Eigen::Vector3d(j.a, 0, 0));
      X.rotate(Eigen::AngleAxisd(q[i] + j.theta_offset, Eigen::Vector3d::UnitZ()));
      X.translate(Eigen::Vector3d(0, 0, j.b));
      T = T * X.matrix();
    }
    EXPECT_NEAR((forwardKinematics(arm, q).matrix() - T).norm(), 0, 1e-13);
  }
}

TEST(ForwardKinematics, JetsDifferentiateWithRespectToDhParameters) {
  using Jet = ceres::Jet<double, 20>;
  const RobotModel arm = phantomxReactor();
  const std::vector<double> dh = arm.dhParameters();
  std::vector<Jet> dh_j(20);
  for (int k = 0; k < 20; ++k) dh_j[k] = Jet(dh[k], k);
  Eigen::VectorXd q(5);
  q << 0.3, -0.4, 1.1, 0.2, -0.7;
  const Isometry3<Jet> T = dhChainTransform(arm, dh_j.data(), q.data());
  const double h = 1e-7;
  for (int k = 0; k < 20; ++k) {
    RobotModel p = arm, m = arm;
    std::vector<double> dp = dh, dm = dh;
    dp[k] += h;
    dm[k] -= h;
    p.setDhParameters(dp);
    m.setDhParameters(dm);
    const Eigen::Matrix4d d = (forwardKinematics(p, q).matrix() - forwardKinematics(m, q).matrix()) / (2 * h);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) EXPECT_NEAR(T.matrix()(r, c).v[k], d(r, c), 1e-7) << "param " << k;
  }
  // Jets in q through forwardKinematicsT agree with the geometric Jacobian's linear rows.
  using Jq = ceres::Jet<double, 5>;
  Jq qj[5];
  for (int i = 0; i < 5; ++i) qj[i] = Jq(q[i], i);
  const Isometry3<Jq> Tq = forwardKinematicsT(arm, qj);
  RobotData data(arm);
  const auto& J = geometricJacobian(arm, data, q);
  for (int r = 0; r < 3; ++r)
    for (int i = 0; i < 5; ++i) EXPECT_NEAR(Tq.translation()[r].v[i], J(r, i), 1e-13);
}

TEST(ForwardKinematics, RejectsWrongSizeAndNonFinite) {
  const RobotModel arm = phantomxReactor();
  RobotData data(arm);
  EXPECT_THROW(forwardKinematics(arm, data, Eigen::VectorXd::Zero(4)), InputError);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(5);
  q[2] = std::nan("");
  EXPECT_THROW(forwardKinematics(arm, data, q), InputError);
  q[2] = INFINITY;
  try {
    forwardKinematics(arm, q);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("joint 3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace armcal
