// URDF chains and joint-origin models: DH → joint origins → URDF → back gives the same FK
// (Reactor, UR5e, modified DH with a prismatic joint), FK against Orocos KDL built from urdfdom's
// parse of the same file, Jacobian derivative checks, Jets, numeric IK, bad files with clear errors
// and nothing printed by urdfdom.
#include <ceres/jet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <fstream>
#include <random>

#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/kinematics/numeric_ik.hpp"
#include "armcal/kinematics/urdf_robot.hpp"
#include "support/test_support.hpp"

#ifdef ARMCAL_HAVE_KDL
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#endif

namespace armcal {
namespace {

using armcal::units::kPi;

// A 6-joint chain with what real URDFs have: a fixed world link, rpy origins, axes that are not z
// (one not of unit length), a continuous and a prismatic joint, a fixed joint inside the chain, two
// fixed joints after the last moving one, and a side branch (so the tip must be named).
const char* kTestUrdf = R"(<?xml version="1.0"?>
<robot name="test_arm">
  <link name="world"/>
  <link name="base_link"/>
  <link name="l1"/><link name="l2"/><link name="l2b"/><link name="l3"/><link name="l4"/>
  <link name="l5"/><link name="l6"/><link name="flange"/><link name="tool0"/><link name="camera_link"/>
  <joint name="world_joint" type="fixed">
    <parent link="world"/><child link="base_link"/>
    <origin xyz="0.1 -0.2 0.05" rpy="0 0 0.3"/>
  </joint>
  <joint name="j1" type="revolute">
    <parent link="base_link"/><child link="l1"/>
    <origin xyz="0 0 0.16" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" effort="10" velocity="1"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0 0.13 0" rpy="0 1.5707963267948966 0"/><axis xyz="0 2 0"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/>
  </joint>
  <joint name="j2_fixed" type="fixed">
    <parent link="l2"/><child link="l2b"/>
    <origin xyz="0.02 0 0.01" rpy="0.1 -0.2 0.3"/>
  </joint>
  <joint name="j3" type="continuous">
    <parent link="l2b"/><child link="l3"/>
    <origin xyz="0 -0.12 0.42" rpy="0.01 0.02 -0.03"/><axis xyz="0.6 0 0.8"/>
  </joint>
  <joint name="j4" type="prismatic">
    <parent link="l3"/><child link="l4"/>
    <origin xyz="0 0 0.39" rpy="-1.2 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.2" effort="10" velocity="1"/>
  </joint>
  <joint name="j5" type="revolute">
    <parent link="l4"/><child link="l5"/>
    <origin xyz="0 0.11 0" rpy="0 0 1.5707963267948966"/><axis xyz="0 0 -1"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/>
  </joint>
  <joint name="j6" type="revolute">
    <parent link="l5"/><child link="l6"/>
    <origin xyz="0 0 0.1" rpy="1.5707963267948966 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-6.28" upper="6.28" effort="10" velocity="1"/>
  </joint>
  <joint name="flange_joint" type="fixed">
    <parent link="l6"/><child link="flange"/>
    <origin xyz="0 0.08 0" rpy="0 0 -1.5707963267948966"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="flange"/><child link="tool0"/>
    <origin xyz="0 0 0.03" rpy="1.5707963267948966 0 1.5707963267948966"/>
  </joint>
  <joint name="camera_joint" type="fixed">
    <parent link="l2"/><child link="camera_link"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
  </joint>
</robot>
)";

Eigen::VectorXd randomQ(const RobotModel& m, std::mt19937& rng) {
  Eigen::VectorXd q(m.dof());
  for (int i = 0; i < m.dof(); ++i) {
    const double lo = std::max(m.joints[i].q_min, -kPi), hi = std::min(m.joints[i].q_max, kPi);
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

// Pose from a translation [m] and roll, pitch, yaw [rad] (R = Rz·Ry·Rx, the URDF rpy).
Pose pose(double x, double y, double z, double roll, double pitch, double yaw) {
  Pose T = Pose::Identity();
  T.linear() = fromRollPitchYaw(roll, pitch, yaw);
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

double positionGap(const Pose& a, const Pose& b) { return (a.translation() - b.translation()).norm(); }
double rotationGap(const Pose& a, const Pose& b) { return (a.linear() - b.linear()).norm(); }

// Largest FK gap (position [m], rotation matrix) between two models on `n` random configurations.
std::pair<double, double> fkGap(const RobotModel& a, const RobotModel& b, int n, unsigned seed) {
  std::mt19937 rng(seed);
  double dp = 0, dr = 0;
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd q = randomQ(a, rng);
    const Pose Ta = forwardKinematics(a, q), Tb = forwardKinematics(b, q);
    dp = std::max(dp, positionGap(Ta, Tb));
    dr = std::max(dr, rotationGap(Ta, Tb));
  }
  return {dp, dr};
}

RobotModel modifiedDhWithPrismatic() {
  RobotModel m;
  m.name = "modified_test";
  m.convention = DhConvention::kModified;
  const double a[4] = {0.0, 0.3, 0.25, 0.05}, al[4] = {0.0, kPi / 2, -0.3, 1.1}, b[4] = {0.2, 0.0, 0.1, 0.07};
  for (int i = 0; i < 4; ++i) {
    DhJoint j;
    j.name = "m" + std::to_string(i + 1);
    j.type = i == 2 ? JointType::kPrismatic : JointType::kRevolute;
    j.a = a[i], j.alpha = al[i], j.b = b[i], j.theta_offset = 0.1 * i;
    j.q_min = i == 2 ? -0.2 : -kPi, j.q_max = i == 2 ? 0.3 : kPi;
    m.joints.push_back(j);
  }
  m.base_T_0 = pose(0.1, 0.2, -0.3, 0.2, -0.4, 0.5);
  m.ee_T_tool = pose(0, 0, 0.05, 0, 0, kPi / 2);
  return m;
}

RobotModel roundTripThroughUrdf(const RobotModel& m, const std::string& file) {
  const std::filesystem::path path = test::scratchDir("urdf_round_trip") / file;
  saveUrdf(path, m, Overwrite::kAllow);
  return loadUrdfRobot(path);
}

TEST(UrdfRobot, DhModelsAsJointOriginsGiveTheSameFkAndJacobian) {
  for (const RobotModel& dh : {phantomxReactor(), ur5e(), modifiedDhWithPrismatic()}) {
    const RobotModel go = jointOriginModel(dh);
    ASSERT_FALSE(go.isDh());
    const auto [dp, dr] = fkGap(dh, go, 1000, 7);
    EXPECT_LT(dp, 1e-12) << dh.name;
    EXPECT_LT(dr, 1e-12) << dh.name;
    RobotData da(dh), dg(go);
    std::mt19937 rng(8);
    for (int k = 0; k < 100; ++k) {
      const Eigen::VectorXd q = randomQ(dh, rng);
      const Eigen::MatrixXd Jd = geometricJacobian(dh, da, q, JacobianPoint::kTool);
      const Eigen::MatrixXd Jg = geometricJacobian(go, dg, q, JacobianPoint::kTool);
      EXPECT_LT((Jd - Jg).norm(), 1e-12) << dh.name;
    }
  }
}

TEST(UrdfRobot, ReactorAndUr5eWrittenAsUrdfReadBackWithTheSameFk) {
  for (const RobotModel& dh : {phantomxReactor(), ur5e(), modifiedDhWithPrismatic()}) {
    const RobotModel back = roundTripThroughUrdf(dh, dh.name + ".urdf");
    EXPECT_EQ(back.dof(), dh.dof());
    EXPECT_EQ(back.name, dh.name);
    for (int i = 0; i < dh.dof(); ++i) {
      EXPECT_EQ(back.joints[i].name, dh.joints[i].name);
      EXPECT_EQ(back.joints[i].type, dh.joints[i].type);
      EXPECT_EQ(back.joints[i].q_min, dh.joints[i].q_min);
      EXPECT_EQ(back.joints[i].q_max, dh.joints[i].q_max);
    }
    const auto [dp, dr] = fkGap(dh, back, 1000, 11);
    std::cout << "[          ] " << dh.name << " DH vs its URDF read back, 1000 configurations: max position gap " << dp
              << " m, rotation gap " << dr << "\n";
    EXPECT_LT(dp, 1e-12) << dh.name;
    EXPECT_LT(dr, 1e-12) << dh.name;
  }
}

TEST(UrdfRobot, ReadsTheChainFoldingFixedJoints) {
  const RobotModel m = robotModelFromUrdf(kTestUrdf, "test.urdf", "", "tool0");
  ASSERT_EQ(m.dof(), 6);
  EXPECT_EQ(m.name, "test_arm");
  EXPECT_EQ(m.joints[2].name, "j3");
  EXPECT_EQ(m.joints[3].type, JointType::kPrismatic);
  EXPECT_NEAR(m.joints[1].axis.norm(), 1.0, 1e-15);  // "0 2 0" normalised
  EXPECT_GT(m.joints[2].q_max, 1e299);               // continuous: unlimited
  EXPECT_DOUBLE_EQ(m.joints[3].q_min, -0.1);
  // Fixed joints fold into the next origin (world_joint into j1, j2_fixed into j3) and after the
  // last joint into n_T_ee (flange_joint · tool_joint); at q = 0 the ee is the product of all.
  const double h = kPi / 2;
  const Pose world = pose(0.1, -0.2, 0.05, 0, 0, 0.3), o1 = pose(0, 0, 0.16, 0, 0, 0);
  const Pose o2 = pose(0, 0.13, 0, 0, h, 0), fixed2 = pose(0.02, 0, 0.01, 0.1, -0.2, 0.3);
  const Pose o3 = pose(0, -0.12, 0.42, 0.01, 0.02, -0.03), o4 = pose(0, 0, 0.39, -1.2, 0, 0);
  const Pose o5 = pose(0, 0.11, 0, 0, 0, h), o6 = pose(0, 0, 0.1, h, 0, 0);
  const Pose tail = pose(0, 0.08, 0, 0, 0, -h) * pose(0, 0, 0.03, h, 0, h);
  EXPECT_LT((m.joints[0].origin.matrix() - (world * o1).matrix()).norm(), 1e-15);
  EXPECT_LT((m.joints[2].origin.matrix() - (fixed2 * o3).matrix()).norm(), 1e-15);
  EXPECT_LT((m.n_T_ee.matrix() - tail.matrix()).norm(), 1e-15);
  const Pose T0 = forwardKinematics(m, Eigen::VectorXd::Zero(6));
  EXPECT_LT((T0.matrix() - (world * o1 * o2 * fixed2 * o3 * o4 * o5 * o6 * tail).matrix()).norm(), 1e-14);
  EXPECT_LT((m.joints[2].axis - Eigen::Vector3d(0.6, 0, 0.8)).norm(), 1e-15);
  // The same chain by base/tip names, and the base moved up one link.
  const RobotModel from_base = robotModelFromUrdf(kTestUrdf, "test.urdf", "base_link", "tool0");
  EXPECT_TRUE(from_base.joints[0].origin.translation().isApprox(Eigen::Vector3d(0, 0, 0.16)));
  // Saved as robot YAML (format version 2) and read back: bit-identical FK.
  const RobotModel yaml = robotModelFromYaml(robotModelToYaml(m), "m.yaml");
  std::mt19937 rng(3);
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd q = randomQ(m, rng);
    EXPECT_EQ(forwardKinematics(m, q).matrix(), forwardKinematics(yaml, q).matrix());
  }
  EXPECT_NE(robotModelToYaml(m).find("format_version: 2"), std::string::npos);
}

#ifdef ARMCAL_HAVE_KDL
// KDL chain from urdfdom's parse of the file: each joint on the path is a segment whose joint sits
// at the origin frame, axis origin·axis, and whose tip is the origin (the kdl_parser layout), fixed
// joints as KDL::Joint::None segments.
KDL::Chain kdlChain(const std::string& xml, const std::string& base, const std::string& tip) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  EXPECT_TRUE(model);
  std::vector<urdf::JointConstSharedPtr> path;
  for (std::string link = tip; link != base;) {
    const auto j = model->getLink(link)->parent_joint;
    path.insert(path.begin(), j);
    link = j->parent_link_name;
  }
  KDL::Chain chain;
  for (const auto& j : path) {
    const auto& o = j->parent_to_joint_origin_transform;
    const KDL::Frame F(KDL::Rotation::Quaternion(o.rotation.x, o.rotation.y, o.rotation.z, o.rotation.w),
                       KDL::Vector(o.position.x, o.position.y, o.position.z));
    const KDL::Vector axis = F.M * KDL::Vector(j->axis.x, j->axis.y, j->axis.z);
    KDL::Joint kj(j->name, KDL::Joint::None);
    if (j->type == urdf::Joint::REVOLUTE || j->type == urdf::Joint::CONTINUOUS) {
      kj = KDL::Joint(j->name, F.p, axis, KDL::Joint::RotAxis);
    } else if (j->type == urdf::Joint::PRISMATIC) {
      kj = KDL::Joint(j->name, F.p, axis, KDL::Joint::TransAxis);
    }
    chain.addSegment(KDL::Segment(j->child_link_name, kj, F));
  }
  return chain;
}

double kdlGap(const std::string& xml, const std::string& base, const std::string& tip, const RobotModel& m) {
  const KDL::Chain chain = kdlChain(xml, base, tip);
  EXPECT_EQ(static_cast<int>(chain.getNrOfJoints()), m.dof());
  KDL::ChainFkSolverPos_recursive fk(chain);
  std::mt19937 rng(21);
  double gap = 0;
  for (int k = 0; k < 1000; ++k) {
    const Eigen::VectorXd q = randomQ(m, rng);
    KDL::JntArray jq(m.dof());
    for (int i = 0; i < m.dof(); ++i) jq(i) = q[i];
    KDL::Frame F;
    EXPECT_GE(fk.JntToCart(jq, F), 0);
    const Pose T = forwardKinematics(m, q);
    for (int r = 0; r < 3; ++r) {
      gap = std::max(gap, std::abs(T.translation()[r] - F.p(r)));
      for (int c = 0; c < 3; ++c) gap = std::max(gap, std::abs(T.linear()(r, c) - F.M(r, c)));
    }
  }
  return gap;
}

TEST(UrdfRobot, FkAgreesWithOrocosKdlBuiltFromTheSameUrdf) {
  const RobotModel m = robotModelFromUrdf(kTestUrdf, "test.urdf", "world", "tool0");
  const double gap = kdlGap(kTestUrdf, "world", "tool0", m);
  std::cout << "[          ] test_arm (6 joints, fixed joints folded) vs KDL, 1000 configurations: max gap " << gap
            << "\n";
  EXPECT_LT(gap, 1e-12);
  const std::string ur = robotModelToUrdf(ur5e());
  const double ur_gap = kdlGap(ur, "base_link", "ee_link", robotModelFromUrdf(ur, "ur5e.urdf"));
  std::cout << "[          ] ur5e URDF vs KDL, 1000 configurations: max gap " << ur_gap << "\n";
  EXPECT_LT(ur_gap, 1e-12);
}
#else
TEST(UrdfRobot, FkAgreesWithOrocosKdlBuiltFromTheSameUrdf) { GTEST_SKIP() << "built without Orocos KDL"; }
#endif

// Central differences of the FK (position; rotation through R(q+h)·R(q−h)ᵀ) against the Jacobian.
TEST(UrdfRobot, JacobianMatchesNumericDerivativesAndJets) {
  const RobotModel m = robotModelFromUrdf(kTestUrdf, "test.urdf", "world", "tool0");
  RobotModel with_tool = m;
  with_tool.ee_T_tool = pose(0.02, -0.01, 0.07, 0.1, 0.2, -0.3);
  RobotData data(with_tool);
  std::mt19937 rng(5);
  const double h = 1e-6;
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd q = randomQ(m, rng);
    for (JacobianPoint point : {JacobianPoint::kEe, JacobianPoint::kTool}) {
      const Eigen::MatrixXd J = geometricJacobian(with_tool, data, q, point);
      auto at = [&](const Eigen::VectorXd& x) {
        const Pose T = forwardKinematics(with_tool, x);
        return point == JacobianPoint::kEe ? T : Pose(T * with_tool.ee_T_tool);
      };
      for (int i = 0; i < m.dof(); ++i) {
        Eigen::VectorXd qp = q, qm = q;
        qp[i] += h, qm[i] -= h;
        const Pose Tp = at(qp), Tm = at(qm);
        const Eigen::Vector3d v = (Tp.translation() - Tm.translation()) / (2 * h);
        const Eigen::AngleAxisd dR(Tp.linear() * Tm.linear().transpose());
        const Eigen::Vector3d w = dR.angle() * dR.axis() / (2 * h);
        EXPECT_LT((J.col(i).head<3>() - v).norm(), 1e-8) << "joint " << i;
        EXPECT_LT((J.col(i).tail<3>() - w).norm(), 1e-8) << "joint " << i;
      }
    }
    // Jets through the templated chain: value and position derivative.
    using Jet = ceres::Jet<double, 6>;
    Jet qj[6];
    for (int i = 0; i < 6; ++i) qj[i] = Jet(q[i], i);
    const Isometry3<Jet> Tj = forwardKinematicsT<Jet>(m, qj);
    const Pose T = forwardKinematics(m, q);
    const Eigen::MatrixXd Jee = geometricJacobian(m, data, q, JacobianPoint::kEe);
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR(Tj.translation()[r].a, T.translation()[r], 1e-14);
      for (int i = 0; i < 6; ++i) EXPECT_NEAR(Tj.translation()[r].v[i], Jee(r, i), 1e-12);
    }
  }
}

TEST(UrdfRobot, NumericIkSolvesTheUrdfChainAndTheUr5e) {
  const RobotModel test_arm = robotModelFromUrdf(kTestUrdf, "test.urdf", "world", "tool0");
  const RobotModel ur = roundTripThroughUrdf(ur5e(), "ur5e_ik.urdf");
  for (const RobotModel* m : {&test_arm, &ur}) {
    std::mt19937 rng(17);
    int converged = 0;
    for (int k = 0; k < 20; ++k) {
      const Eigen::VectorXd q = randomQ(*m, rng);
      const Pose target = forwardKinematics(*m, q);
      const NumericIkResult r = solveNumericIk(*m, NumericIkTarget::pose(target), Eigen::VectorXd());
      if (!r.converged) continue;
      ++converged;
      const Pose T = forwardKinematics(*m, r.q);
      EXPECT_LT(positionGap(T, target), 1e-9);
      EXPECT_LT(rotationAngleBetween(T.linear(), target.linear()), 1e-9);
      EXPECT_TRUE(jointsOutsideLimits(*m, r.q).empty());
    }
    EXPECT_EQ(converged, 20) << m->name;
  }
}

std::string urdfError(const std::string& xml, const std::string& base = "", const std::string& tip = "") {
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  std::string what;
  try {
    robotModelFromUrdf(xml, "arm.urdf", base, tip);
  } catch (const InputError& e) {
    what = e.what();
  }
  const std::string printed = testing::internal::GetCapturedStderr() + testing::internal::GetCapturedStdout();
  EXPECT_EQ(printed, "") << "urdfdom printed to the console";
  return what;
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const std::size_t p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return p == std::string::npos ? s : s.replace(p, from.size(), to);
}

TEST(UrdfRobot, BadFilesGiveClearErrorsNamingFileAndElement) {
  using testing::HasSubstr;
  const std::string good = kTestUrdf;
  // Several leaves and no --tip.
  EXPECT_THAT(urdfError(good), HasSubstr("leaf links (camera_link, tool0): name the chain's tip link (--tip)"));
  // A chain that does not connect base and tip.
  EXPECT_THAT(urdfError(good, "l3", "camera_link"),
              HasSubstr("arm.urdf: the chain does not connect base 'l3' and tip 'camera_link'"));
  EXPECT_THAT(urdfError(good, "base_link", "gripper"), HasSubstr("arm.urdf: no link named 'gripper' (--tip; links:"));
  // Floating, planar and mimic joints on the chain.
  EXPECT_THAT(
      urdfError(replaced(good, "name=\"j2_fixed\" type=\"fixed\"", "name=\"j2_fixed\" type=\"floating\""), "", "tool0"),
      HasSubstr("arm.urdf: line 21: joint 'j2_fixed': a floating joint is on the chain world -> tool0"));
  EXPECT_THAT(
      urdfError(replaced(good, "name=\"j2_fixed\" type=\"fixed\"", "name=\"j2_fixed\" type=\"planar\""), "", "tool0"),
      HasSubstr("joint 'j2_fixed': a planar joint is on the chain"));
  EXPECT_THAT(
      urdfError(replaced(good, "<axis xyz=\"0 0 -1\"/>", "<axis xyz=\"0 0 -1\"/><mimic joint=\"j1\"/>"), "", "tool0"),
      HasSubstr("arm.urdf: line 34: joint 'j5': a mimic joint is on the chain"));
  // ... but a floating joint off the chain is fine.
  EXPECT_NO_THROW(robotModelFromUrdf(
      replaced(good, "name=\"camera_joint\" type=\"fixed\"", "name=\"camera_joint\" type=\"floating\""), "arm.urdf", "",
      "tool0"));
  // A revolute joint without a limit, or with an incomplete one.
  EXPECT_THAT(urdfError(replaced(good, "<limit lower=\"-2\" upper=\"2\" effort=\"10\" velocity=\"1\"/>", "")),
              HasSubstr("arm.urdf: line 16: joint 'j2': a revolute joint needs <limit lower=... upper="));
  EXPECT_THAT(urdfError(replaced(good, "lower=\"-2\" upper=\"2\"", "upper=\"2\"")),
              HasSubstr("arm.urdf: line 19: joint 'j2': <limit>: attribute 'lower': expected a number"));
  // Malformed values and files.
  EXPECT_THAT(
      urdfError(replaced(good, "xyz=\"0 0.13 0\"", "xyz=\"0 0.13\"")),
      HasSubstr("arm.urdf: line 18: joint 'j2': <origin> attribute 'xyz': expected three numbers, got '0 0.13'"));
  EXPECT_THAT(urdfError(replaced(good, "<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 0 0\"/>")),
              HasSubstr("<axis xyz>: zero vector"));
  EXPECT_THAT(urdfError(replaced(good, "type=\"continuous\"", "type=\"spherical\"")),
              HasSubstr("joint 'j3': attribute 'type': expected revolute, continuous, prismatic, fixed, floating or "
                        "planar, got 'spherical'"));
  EXPECT_THAT(urdfError(replaced(good, "</robot>", "")), HasSubstr("arm.urdf: malformed XML at line"));
  EXPECT_THAT(urdfError("<robt name=\"x\"/>"),
              HasSubstr("arm.urdf: expected a URDF whose root element is <robot>, got <robt>"));
  EXPECT_THAT(urdfError(replaced(good, "<child link=\"l3\"/>", "<child link=\"l33\"/>")),
              HasSubstr("joint 'j3': child link 'l33' is not defined"));
  EXPECT_THAT(urdfError(replaced(good, "<parent link=\"l2\"/><child link=\"camera_link\"/>",
                                 "<parent link=\"l2\"/><child link=\"l3\"/>")),
              HasSubstr("link 'l3' is already the child of joint"));
  // Something only urdfdom checks (a <dynamics> damping that is not a number): refused, and nothing
  // printed; an <inertial> without <mass> urdfdom only complains about (on the console, captured).
  EXPECT_THAT(urdfError(replaced(good, "<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 1\"/><dynamics damping=\"wet\"/>")),
              HasSubstr("arm.urdf: not a valid URDF"));
  EXPECT_EQ(urdfError(replaced(good, "<link name=\"l1\"/>",
                               "<link name=\"l1\"><inertial><origin xyz=\"0 0 0\"/></inertial></link>"),
                      "", "tool0"),
            "");
}

TEST(UrdfRobot, RobotByNameTakesUrdfFilesWithBaseAndTip) {
  const std::filesystem::path path = test::scratchDir("urdf_by_name") / "arm.urdf";
  std::ofstream(path) << kTestUrdf;
  const RobotModel m = robotModelByName(path.string(), "base_link", "tool0");
  EXPECT_EQ(m.dof(), 6);
  EXPECT_EQ(robotModelByName("ur5e").dof(), 6);
  try {
    robotModelByName("phantomx_reactor", "", "tool0");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), ::testing::HasSubstr("--base/--tip: apply to a URDF robot only"));
  }
  try {
    loadRobotModel(path);  // the default chain: several leaves
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), ::testing::HasSubstr(path.string() + ": the URDF has 2 leaf links"));
  }
}

}  // namespace
}  // namespace armcal
