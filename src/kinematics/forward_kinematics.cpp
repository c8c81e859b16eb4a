#include "armcal/kinematics/forward_kinematics.hpp"

#include <cmath>

#include "armcal/core/error.hpp"

namespace armcal {

namespace {

// Post-multiplies (R, p) by one DH row, exploiting the row's structure (no full 4x4 product):
// standard Rz(θ)Tz(b)Tx(a)Rx(α) costs 18 multiplications instead of 36 for a general frame.
inline void applyDhRow(DhConvention conv, double ct, double st, double ca, double sa, double a,
                       double b, Eigen::Matrix3d& R, Eigen::Vector3d& p) {
  const Eigen::Vector3d r0 = R.col(0), r1 = R.col(1), r2 = R.col(2);
  if (conv == DhConvention::kStandard) {
    const Eigen::Vector3d c0 = ct * r0 + st * r1;
    const Eigen::Vector3d t = ct * r1 - st * r0;
    p += a * c0 + b * r2;
    R.col(0) = c0;
    R.col(1) = ca * t + sa * r2;
    R.col(2) = ca * r2 - sa * t;
  } else {
    const Eigen::Vector3d c1 = ca * r1 + sa * r2;
    const Eigen::Vector3d c2 = ca * r2 - sa * r1;
    p += a * r0 + b * c2;
    R.col(0) = ct * r0 + st * c1;
    R.col(1) = ct * c1 - st * r0;
    R.col(2) = c2;
  }
}

template <bool kStoreFrames>
Pose chain(const RobotModel& model, const double* q, Pose* frames) {
  Eigen::Matrix3d R = model.base_T_0.linear();
  Eigen::Vector3d p = model.base_T_0.translation();
  if (kStoreFrames) frames[0] = model.base_T_0;
  const int n = model.dof();
  for (int i = 0; i < n; ++i) {
    const DhJoint& j = model.joints[i];
    const bool rev = j.type == JointType::kRevolute;
    const double theta = rev ? q[i] + j.theta_offset : j.theta_offset;
    const double b = rev ? j.b : j.b + q[i];
    double st, ct;
    ::sincos(theta, &st, &ct);
    // Twists of real arms are almost always 0 or ±90°: skip the trig for those.
    double ca, sa;
    if (j.alpha == 0.0) {
      ca = 1.0, sa = 0.0;
    } else {
      ::sincos(j.alpha, &sa, &ca);
    }
    applyDhRow(model.convention, ct, st, ca, sa, j.a, b, R, p);
    if (kStoreFrames) {
      Pose& F = frames[i + 1];
      F.linear() = R;
      F.translation() = p;
      F.makeAffine();
    }
  }
  Pose T = Pose::Identity();
  T.linear() = R;
  T.translation() = p;
  return T;
}

}  // namespace

Pose forwardKinematicsUnchecked(const RobotModel& model, const double* q) {
  return chain<false>(model, q, nullptr);
}

Pose forwardKinematics(const RobotModel& model, RobotData& data, const Eigen::VectorXd& q) {
  checkJointVector(model, q, "forwardKinematics");
  if (data.base_T_frame.size() != model.joints.size() + 1) data = RobotData(model);
  return chain<true>(model, q.data(), data.base_T_frame.data());
}

Pose forwardKinematics(const RobotModel& model, const Eigen::VectorXd& q) {
  checkJointVector(model, q, "forwardKinematics");
  return chain<false>(model, q.data(), nullptr);
}

Pose forwardKinematicsTool(const RobotModel& model, const Eigen::VectorXd& q) {
  return forwardKinematics(model, q) * model.ee_T_tool;
}

const Eigen::Matrix<double, 6, Eigen::Dynamic>& geometricJacobian(const RobotModel& model, RobotData& data,
                                                                   const Eigen::VectorXd& q,
                                                                   JacobianPoint point) {
  const Pose base_T_ee = forwardKinematics(model, data, q);
  const Eigen::Vector3d base_p =
      point == JacobianPoint::kEe ? base_T_ee.translation() : (base_T_ee * model.ee_T_tool).translation();
  const int n = model.dof();
  data.jacobian.resize(6, n);
  for (int i = 0; i < n; ++i) {
    // Joint i+1 moves about/along z of frame i (standard DH) or of frame i+1 (modified DH).
    const Pose& F = data.base_T_frame[model.convention == DhConvention::kStandard ? i : i + 1];
    const Eigen::Vector3d z = F.linear().col(2);
    if (model.joints[i].type == JointType::kRevolute) {
      data.jacobian.col(i).head<3>() = z.cross(base_p - F.translation());
      data.jacobian.col(i).tail<3>() = z;
    } else {
      data.jacobian.col(i).head<3>() = z;
      data.jacobian.col(i).tail<3>().setZero();
    }
  }
  return data.jacobian;
}

}  // namespace armcal
