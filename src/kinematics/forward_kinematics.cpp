#include "armcal/kinematics/forward_kinematics.hpp"

#include <algorithm>
#include <cmath>

#include "armcal/core/error.hpp"
#include "fast_trig.hpp"

namespace armcal {

namespace {

constexpr double kHalfPi = 1.57079632679489661923;
const double kCosHalfPi = std::cos(kHalfPi);  // 6.1e-17, exactly what std::cos gives

// cos α, sin α — without trig for the twists real arms use (0, ±90°), bit-identical to std::cos/sin.
inline void twistTrig(double alpha, double& ca, double& sa) {
  if (alpha == 0.0) {
    ca = 1.0, sa = 0.0;
  } else if (alpha == kHalfPi) {
    ca = kCosHalfPi, sa = 1.0;
  } else if (alpha == -kHalfPi) {
    ca = kCosHalfPi, sa = -1.0;
  } else {
    ::sincos(alpha, &sa, &ca);
  }
}

// Post-multiplies the frame (R column-major in r[0..8], origin in p[0..2]) by one DH row,
// exploiting the row's structure instead of a general 4x4 product: standard
// Rz(θ)Tz(b)Tx(a)Rx(α) costs 24 multiplications (a general frame product: 36).
inline void applyDhRow(DhConvention conv, double ct, double st, double ca, double sa, double a, double b, double* r,
                       double* p) {
  double* r0 = r;
  double* r1 = r + 3;
  double* r2 = r + 6;
  if (conv == DhConvention::kStandard) {
    for (int k = 0; k < 3; ++k) {
      const double c0 = ct * r0[k] + st * r1[k];
      const double t = ct * r1[k] - st * r0[k];
      p[k] += a * c0 + b * r2[k];
      r0[k] = c0;
      r1[k] = ca * t + sa * r2[k];
      r2[k] = ca * r2[k] - sa * t;
    }
  } else {
    for (int k = 0; k < 3; ++k) {
      const double c1 = ca * r1[k] + sa * r2[k];
      const double c2 = ca * r2[k] - sa * r1[k];
      p[k] += a * r0[k] + b * c2;
      const double n0 = ct * r0[k] + st * c1;
      r1[k] = ct * c1 - st * r0[k];
      r0[k] = n0;
      r2[k] = c2;
    }
  }
}

inline Pose toPose(const double* r, const double* p) {
  Pose T;
  double* m = T.matrix().data();  // column-major 4x4
  for (int c = 0; c < 3; ++c) {
    m[4 * c] = r[3 * c], m[4 * c + 1] = r[3 * c + 1], m[4 * c + 2] = r[3 * c + 2], m[4 * c + 3] = 0.0;
  }
  m[12] = p[0], m[13] = p[1], m[14] = p[2], m[15] = 1.0;
  return T;
}

template <bool kStoreFrames>
Pose chain(const RobotModel& model, const double* q, Pose* frames) {
  double r[9], p[3];
  const Eigen::Matrix3d& R0 = model.base_T_0.linear();
  for (int c = 0; c < 3; ++c) {
    for (int k = 0; k < 3; ++k) r[3 * c + k] = R0(k, c);
    p[c] = model.base_T_0.translation()[c];
  }
  if (kStoreFrames) frames[0] = model.base_T_0;
  const int n = model.dof();
  const DhJoint* joints = model.joints.data();
  // All joint trig first (independent of each other, so the pipeline overlaps them), then the chain.
  constexpr int kBlock = 8;
  double st[kBlock], ct[kBlock];
  for (int i0 = 0; i0 < n; i0 += kBlock) {
    const int i1 = std::min(n, i0 + kBlock);
    for (int i = i0; i < i1; ++i) {
      const DhJoint& j = joints[i];
      const double theta = j.type == JointType::kRevolute ? q[i] + j.theta_offset : j.theta_offset;
      detail::fastSinCos(theta, &st[i - i0], &ct[i - i0]);
    }
    for (int i = i0; i < i1; ++i) {
      const DhJoint& j = joints[i];
      const double b = j.type == JointType::kRevolute ? j.b : j.b + q[i];
      double ca, sa;
      twistTrig(j.alpha, ca, sa);
      applyDhRow(model.convention, ct[i - i0], st[i - i0], ca, sa, j.a, b, r, p);
      if (kStoreFrames) frames[i + 1] = toPose(r, p);
    }
  }
  return toPose(r, p);
}

// Joint-origin chain: base_T_0 · Π origin_i · M_i(q_i) · n_T_ee; frames[i+1] = joint frame i+1
// after its motion for i < n−1, frames[n] = the ee.
template <bool kStoreFrames>
Pose originChain(const RobotModel& model, const double* q, Pose* frames) {
  Pose X = model.base_T_0;
  if (kStoreFrames) frames[0] = X;
  const int n = model.dof();
  for (int i = 0; i < n; ++i) {
    const DhJoint& j = model.joints[i];
    X = X * j.origin * jointMotion<double>(j.type, j.axis, q[i]);
    if (kStoreFrames && i + 1 < n) frames[i + 1] = X;
  }
  X = X * model.n_T_ee;
  if (kStoreFrames) frames[n] = X;
  return X;
}

template <bool kStoreFrames>
Pose anyChain(const RobotModel& model, const double* q, Pose* frames) {
  return model.isDh() ? chain<kStoreFrames>(model, q, frames) : originChain<kStoreFrames>(model, q, frames);
}

}  // namespace

Pose forwardKinematicsUnchecked(const RobotModel& model, const double* q) { return anyChain<false>(model, q, nullptr); }

Pose forwardKinematics(const RobotModel& model, RobotData& data, const Eigen::VectorXd& q) {
  checkJointVector(model, q, "forwardKinematics");
  if (data.base_T_frame.size() != model.joints.size() + 1) data = RobotData(model);
  return anyChain<true>(model, q.data(), data.base_T_frame.data());
}

Pose forwardKinematics(const RobotModel& model, const Eigen::VectorXd& q) {
  checkJointVector(model, q, "forwardKinematics");
  return anyChain<false>(model, q.data(), nullptr);
}

Pose forwardKinematicsTool(const RobotModel& model, const Eigen::VectorXd& q) {
  return forwardKinematics(model, q) * model.ee_T_tool;
}

const Eigen::Matrix<double, 6, Eigen::Dynamic>& geometricJacobian(const RobotModel& model, RobotData& data,
                                                                  const Eigen::VectorXd& q, JacobianPoint point) {
  const Pose base_T_ee = forwardKinematics(model, data, q);
  const Eigen::Vector3d base_p =
      point == JacobianPoint::kEe ? base_T_ee.translation() : (base_T_ee * model.ee_T_tool).translation();
  const int n = model.dof();
  data.jacobian.resize(6, n);
  const Pose last_joint = model.isDh() ? Pose::Identity() : Pose(base_T_ee * model.n_T_ee.inverse());
  for (int i = 0; i < n; ++i) {
    // Joint i+1 moves about/along z of frame i (standard DH) or of frame i+1 (modified DH), or
    // about/along its axis in joint frame i+1 (joint origins; the last one is the ee · ee_T_n).
    Eigen::Vector3d z, o;
    if (model.isDh()) {
      const Pose& F = data.base_T_frame[model.convention == DhConvention::kStandard ? i : i + 1];
      z = F.linear().col(2);
      o = F.translation();
    } else {
      const Pose& F = i + 1 < n ? data.base_T_frame[i + 1] : last_joint;
      z = F.linear() * model.joints[i].axis;
      o = F.translation();
    }
    if (model.joints[i].type == JointType::kRevolute) {
      data.jacobian.col(i).head<3>() = z.cross(base_p - o);
      data.jacobian.col(i).tail<3>() = z;
    } else {
      data.jacobian.col(i).head<3>() = z;
      data.jacobian.col(i).tail<3>().setZero();
    }
  }
  return data.jacobian;
}

}  // namespace armcal
