#include "armcal/core/transform.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "armcal/core/error.hpp"

namespace armcal {

Eigen::Vector3d rollPitchYaw(const Eigen::Matrix3d& R) {
  const double cp = std::hypot(R(0, 0), R(1, 0));
  const double pitch = std::atan2(-R(2, 0), cp);
  double roll = 0.0, yaw = 0.0;
  if (cp > 1e-10) {
    roll = std::atan2(R(2, 1), R(2, 2));
    yaw = std::atan2(R(1, 0), R(0, 0));
  } else {
    // Gimbal lock: only yaw - sign(pitch)*roll is defined; take roll = 0.
    yaw = std::atan2(-R(0, 1), R(1, 1));
  }
  return {roll, pitch, yaw};
}

Eigen::Matrix3d fromRollPitchYaw(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Pose fromRvecTvec(const cv::Vec3d& rvec, const cv::Vec3d& tvec) {
  cv::Matx33d Rcv;
  cv::Rodrigues(rvec, Rcv);
  Pose T = Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = Rcv(r, c);
    T.translation()(r) = tvec[r];
  }
  return T;
}

void toRvecTvec(const Pose& T, cv::Vec3d& rvec, cv::Vec3d& tvec) {
  cv::Matx33d Rcv;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) Rcv(r, c) = T.linear()(r, c);
  cv::Rodrigues(Rcv, rvec);
  tvec = cv::Vec3d(T.translation().x(), T.translation().y(), T.translation().z());
}

double rotationAngleBetween(const Eigen::Matrix3d& Ra, const Eigen::Matrix3d& Rb) {
  return Eigen::AngleAxisd(Ra.transpose() * Rb).angle();
}

Pose poseFromMatrix(const Eigen::Matrix4d& M, const std::string& what) {
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  if (!M.allFinite()) throw InputError(what + ": matrix has non-finite entries");
  const double orth = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  if (orth > 1e-6 || R.determinant() < 0) {
    throw InputError(what + ": upper-left 3x3 is not a rotation (|RᵀR − I| = " + std::to_string(orth) +
                     ", det = " + std::to_string(R.determinant()) + ")");
  }
  if ((M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9) {
    throw InputError(what + ": last row must be 0 0 0 1");
  }
  Pose T = Pose::Identity();
  // Re-orthonormalise so downstream algebra stays exact.
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  T.linear() = svd.matrixU() * svd.matrixV().transpose();
  T.translation() = M.topRightCorner<3, 1>();
  return T;
}

std::vector<double> poseToRowMajor(const Pose& T) {
  std::vector<double> m(16);
  const Eigen::Matrix4d M = T.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[r * 4 + c] = M(r, c);
  return m;
}

Eigen::Matrix4d matrixFromRowMajor(const std::vector<double>& m, const std::string& what) {
  if (m.size() != 16) throw InputError(what + ": expected 16 numbers (row-major 4x4), got " + std::to_string(m.size()));
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = m[r * 4 + c];
  return M;
}

Pose poseFromRowMajor(const std::vector<double>& m, const std::string& what) {
  return poseFromMatrix(matrixFromRowMajor(m, what), what);
}

}  // namespace armcal
