// armcal/camera/pixel_residual.hpp — the reprojection residual of one measured pixel, for Ceres.
//
// Every cost that compares a detected corner with a projected point computes the same thing:
// the camera's intrinsics and lens coefficients as the cost's scalar type (CameraModel::distAs),
// projectToPixel through its lens model, measured minus projected. This is that, once.
//
//   pixelResidual(cam, cam_p, q_px, residual);   // residual[0..1] = q_px − project(cam_p) [px]
#pragma once

#include <Eigen/Core>
#include <array>

#include "armcal/camera/camera_model.hpp"

namespace armcal {

/// residual = q_px − projectToPixel(cam_p) through `cam` (lens, intrinsics and coefficients as T),
/// px; `cam_p` is the point in the camera frame (metres, z > 0).
template <typename T>
inline void pixelResidual(const CameraModel& cam, const T* cam_p, const Eigen::Vector2d& q_px, T* residual) {
  const std::array<double, 4> k = cam.intrinsics();
  const T K[4] = {T(k[0]), T(k[1]), T(k[2]), T(k[3])};
  const std::array<T, kMaxLensCoefficients> D = cam.distAs<T>();
  T q[2];
  projectToPixel(cam.lens, K, D.data(), cam_p, q);
  residual[0] = T(q_px.x()) - q[0];
  residual[1] = T(q_px.y()) - q[1];
}

}  // namespace armcal
