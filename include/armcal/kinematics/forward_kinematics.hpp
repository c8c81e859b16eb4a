// armcal/kinematics/forward_kinematics.hpp — forward kinematics of DH and joint-origin (URDF)
// chains, templated on the scalar type.
//
// One implementation serves plain doubles and Ceres Jets: `dhJointTransform<T>` is the transform
// of one DH row, `dhChainTransform<T>` chains n rows whose DH parameters are themselves scalars of
// type T (4 per joint: θ offset, b, a, α — the layout of RobotModel::dhParameters()). Kinematic
// identification differentiates through it with respect to the DH parameters:
//
//   struct EeResidual {                       // a Ceres autodiff functor
//     template <typename T> bool operator()(const T* dh, T* r) const {
//       const armcal::Isometry3<T> zero_T_ee = armcal::dhChainTransform(*model, dh, q.data());
//       ...
//     }
//     const armcal::RobotModel* model; Eigen::VectorXd q;
//   };
//
// For doubles, `forwardKinematics(model, data, q)` fills every frame base_T_i (i = 0..n) into the
// RobotData workspace and returns base_T_ee = base_T_0 · 0_T_1(q1) ⋯ (n−1)_T_n(qn); it checks the
// size and finiteness of q (InputError) but not joint limits (see jointsOutsideLimits()).
// `geometricJacobian` gives the 6×n Jacobian in the base frame, linear rows first:
// [v; ω] = J(q) · q̇, for the ee origin (or the tool point). All of these work on joint-origin
// models (RobotModel::isDh() false) too; `dhChainTransform` is DH only.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "armcal/kinematics/robot_model.hpp"

namespace armcal {

/// A rigid transform with scalar T (double or a ceres::Jet).
template <typename T>
using Isometry3 = Eigen::Transform<T, 3, Eigen::Isometry>;

/// Transform of one DH row for scalar T: standard Rz(θ)·Tz(b)·Tx(a)·Rx(α), or modified
/// Rx(α)·Tx(a)·Rz(θ)·Tz(b). Angles in radians, lengths in metres.
template <typename T>
Isometry3<T> dhJointTransform(DhConvention convention, const T& theta, const T& b, const T& a, const T& alpha) {
  using std::cos;
  using std::sin;
  const T ct = cos(theta), st = sin(theta), ca = cos(alpha), sa = sin(alpha);
  Isometry3<T> X = Isometry3<T>::Identity();
  auto& M = X.matrix();
  const T zero(0.0);
  if (convention == DhConvention::kStandard) {
    M(0, 0) = ct;
    M(0, 1) = -st * ca;
    M(0, 2) = st * sa;
    M(0, 3) = a * ct;
    M(1, 0) = st;
    M(1, 1) = ct * ca;
    M(1, 2) = -ct * sa;
    M(1, 3) = a * st;
    M(2, 0) = zero;
    M(2, 1) = sa;
    M(2, 2) = ca;
    M(2, 3) = b;
  } else {
    M(0, 0) = ct;
    M(0, 1) = -st;
    M(0, 2) = zero;
    M(0, 3) = a;
    M(1, 0) = st * ca;
    M(1, 1) = ct * ca;
    M(1, 2) = -sa;
    M(1, 3) = -sa * b;
    M(2, 0) = st * sa;
    M(2, 1) = ct * sa;
    M(2, 2) = ca;
    M(2, 3) = ca * b;
  }
  return X;
}

/// 0_T_n for the chain of `model`'s joint types and convention, with the DH parameters taken from
/// `dh` (4 per joint: θ offset [rad], b [m], a [m], α [rad]) as scalars of type T, and the joint
/// values `q` (n values, radians or metres; any scalar convertible to T, e.g. double).
/// `frames`, if given, receives 0_T_i for i = 1..n (n entries). Does not apply base_T_0/ee_T_tool.
template <typename T, typename Q>
Isometry3<T> dhChainTransform(const RobotModel& model, const T* dh, const Q* q, Isometry3<T>* frames = nullptr) {
  Isometry3<T> zero_T_i = Isometry3<T>::Identity();
  for (int i = 0; i < model.dof(); ++i) {
    const T* p = dh + 4 * i;
    const T qi(q[i]);
    const bool revolute = model.joints[i].type == JointType::kRevolute;
    const T theta = revolute ? T(p[0] + qi) : T(p[0]);
    const T b = revolute ? T(p[1]) : T(p[1] + qi);
    zero_T_i = zero_T_i * dhJointTransform<T>(model.convention, theta, b, p[2], p[3]);
    if (frames) frames[i] = zero_T_i;
  }
  return zero_T_i;
}

/// Motion of a joint-origin joint for scalar T: rotation by q about the unit `axis` (Rodrigues)
/// for a revolute joint, translation q·axis for a prismatic one.
template <typename T>
Isometry3<T> jointMotion(JointType type, const Eigen::Vector3d& axis, const T& q) {
  Isometry3<T> X = Isometry3<T>::Identity();
  const Eigen::Matrix<T, 3, 1> u = axis.cast<T>();
  if (type == JointType::kPrismatic) {
    X.translation() = u * q;
    return X;
  }
  using std::cos;
  using std::sin;
  const T c = cos(q), s = sin(q), v = T(1.0) - c;
  Eigen::Matrix<T, 3, 3> R;
  R(0, 0) = c + u[0] * u[0] * v;
  R(0, 1) = u[0] * u[1] * v - u[2] * s;
  R(0, 2) = u[0] * u[2] * v + u[1] * s;
  R(1, 0) = u[1] * u[0] * v + u[2] * s;
  R(1, 1) = c + u[1] * u[1] * v;
  R(1, 2) = u[1] * u[2] * v - u[0] * s;
  R(2, 0) = u[2] * u[0] * v - u[1] * s;
  R(2, 1) = u[2] * u[1] * v + u[0] * s;
  R(2, 2) = c + u[2] * u[2] * v;
  X.linear() = R;
  return X;
}

/// base_T_ee of a joint-origin model for scalar T: base_T_0 · Π origin_i · M_i(qi) · n_T_ee.
template <typename T>
Isometry3<T> jointOriginChainT(const RobotModel& model, const T* q) {
  Isometry3<T> X = model.base_T_0.cast<T>();
  for (int i = 0; i < model.dof(); ++i) {
    const DhJoint& j = model.joints[i];
    X = X * j.origin.cast<T>() * jointMotion<T>(j.type, j.axis, q[i]);
  }
  return X * model.n_T_ee.cast<T>();
}

/// base_T_ee for scalar T with the model's own DH parameters (or joint origins) and base_T_0
/// (double constants cast to T) and joint values `q` of type T — e.g. Jets to differentiate with respect to q.
template <typename T>
Isometry3<T> forwardKinematicsT(const RobotModel& model, const T* q) {
  if (!model.isDh()) return jointOriginChainT<T>(model, q);
  const std::vector<double> dh = model.dhParameters();
  std::vector<T> dh_t(dh.begin(), dh.end());
  const Isometry3<T> base_T_0 = model.base_T_0.cast<T>();
  return base_T_0 * dhChainTransform<T, T>(model, dh_t.data(), q);
}

/// Fills data.base_T_frame[0..n] and returns base_T_ee(q) (for a joint-origin model frame i < n
/// is the joint frame i after its motion, frame n the ee = joint frame n · n_T_ee). Throws InputError when q has the wrong
/// size or a non-finite entry. Joint limits are not checked here.
Pose forwardKinematics(const RobotModel& model, RobotData& data, const Eigen::VectorXd& q);

/// base_T_ee(q) without a workspace (allocates one internally).
Pose forwardKinematics(const RobotModel& model, const Eigen::VectorXd& q);

/// base_T_tool(q) = base_T_ee(q) · ee_T_tool.
Pose forwardKinematicsTool(const RobotModel& model, const Eigen::VectorXd& q);

/// The fast double path used by the solvers: base_T_ee for `q` (n values), no checks, no frames.
Pose forwardKinematicsUnchecked(const RobotModel& model, const double* q);

/// Point at which the Jacobian's linear part is taken.
enum class JacobianPoint {
  kEe,    ///< Origin of the ee frame (the last DH frame).
  kTool,  ///< Origin of the tool frame (ee_T_tool).
};

/// Geometric Jacobian (6×n, base frame, rows vx vy vz ωx ωy ωz) at q; also fills `data`'s frames
/// and data.jacobian. Column i: revolute z×(p − o), z; prismatic z, 0 — with z, o the joint axis
/// and its origin (frame i−1 for standard DH, frame i for modified DH, joint frame i with the
/// model's axis for a joint-origin model).
const Eigen::Matrix<double, 6, Eigen::Dynamic>& geometricJacobian(const RobotModel& model, RobotData& data,
                                                                  const Eigen::VectorXd& q,
                                                                  JacobianPoint point = JacobianPoint::kEe);

}  // namespace armcal
