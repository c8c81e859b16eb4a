// armcal/camera/camera_model.hpp — the pinhole camera with Brown–Conrady lens distortion.
//
// The model is OpenCV's 5-coefficient model, the one the paper calibrates (eqs. 2, 4–8):
//
//   cam_p = (X, Y, Z), Z > 0            point in the camera frame (x right, y down, z forward), metres
//   x = X/Z, y = Y/Z, r² = x² + y²      normalised (undistorted) image coordinates
//   radial = 1 + k1 r² + k2 r⁴ + k3 r⁶
//   xd = x·radial + 2 p1 x y + p2 (r² + 2x²)
//   yd = y·radial + p1 (r² + 2y²) + 2 p2 x y
//   u = fx·xd + cx,  v = fy·yd + cy     pixel q_px; integer coordinates are pixel centres (OpenCV)
//
// The free templates `distortNormalized` and `projectToPixel` are written once for any scalar type,
// so Ceres can differentiate them with Jets; CameraModel wraps them for plain doubles and adds the
// inverse (`unproject`, Newton's method to 1e-12 in normalised units).
//
//   armcal::CameraModel cam = armcal::paperBaslerCamera();
//   Eigen::Vector2d q_px = cam.project(Eigen::Vector3d(0.1, 0.05, 1.1));
//   armcal::Unprojection u = cam.unproject(q_px);   // u.xy ≈ (0.1/1.1, 0.05/1.1), u.converged
#pragma once

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <string>

namespace armcal {

/// Lens distortion in normalised coordinates. `dist` = {k1, k2, p1, p2, k3} (OpenCV order).
/// (x, y) undistorted normalised → (xd, yd) distorted normalised.
template <typename T>
inline void distortNormalized(const T* dist, const T& x, const T& y, T* xd, T* yd) {
  const T& k1 = dist[0];
  const T& k2 = dist[1];
  const T& p1 = dist[2];
  const T& p2 = dist[3];
  const T& k3 = dist[4];
  const T r2 = x * x + y * y;
  const T radial = T(1) + r2 * (k1 + r2 * (k2 + r2 * k3));
  *xd = x * radial + T(2) * p1 * x * y + p2 * (r2 + T(2) * x * x);
  *yd = y * radial + p1 * (r2 + T(2) * y * y) + T(2) * p2 * x * y;
}

/// Projects a camera-frame point to pixels. `intrinsics` = {fx, fy, cx, cy} (pixels),
/// `dist` = {k1, k2, p1, p2, k3}, `cam_p` = {X, Y, Z} (metres, Z > 0), output `q_px` = {u, v}.
template <typename T>
inline void projectToPixel(const T* intrinsics, const T* dist, const T* cam_p, T* q_px) {
  const T x = cam_p[0] / cam_p[2];
  const T y = cam_p[1] / cam_p[2];
  T xd, yd;
  distortNormalized(dist, x, y, &xd, &yd);
  q_px[0] = intrinsics[0] * xd + intrinsics[2];
  q_px[1] = intrinsics[1] * yd + intrinsics[3];
}

/// Result of CameraModel::unproject.
struct Unprojection {
  Eigen::Vector2d xy{0, 0};  ///< Undistorted normalised coordinates (x/z, y/z).
  bool converged = false;    ///< |distort(xy) − xd| < 1e-12 reached.
  int iterations = 0;        ///< Newton iterations used.
  double residual = 0;       ///< Final |distort(xy) − xd| in normalised units.
  /// ∂(xd, yd)/∂(x, y), the distortion Jacobian at (or within one Newton step of) `xy`;
  /// its inverse times diag(1/fx, 1/fy) maps pixel offsets to normalised offsets.
  Eigen::Matrix2d jacobian = Eigen::Matrix2d::Identity();
};

/// A calibrated camera: image size, intrinsics and 5 distortion coefficients.
struct CameraModel {
  int width = 0;                          ///< Image width, pixels.
  int height = 0;                         ///< Image height, pixels.
  double fx = 0, fy = 0;                  ///< Focal lengths, pixels.
  double cx = 0, cy = 0;                  ///< Principal point, pixels (pixel-centre convention).
  std::array<double, 5> dist{0, 0, 0, 0, 0};  ///< k1, k2, p1, p2, k3.

  /// {fx, fy, cx, cy}, the layout `projectToPixel` expects.
  std::array<double, 4> intrinsics() const { return {fx, fy, cx, cy}; }

  /// Pixel of a camera-frame point (metres). The caller ensures cam_p.z() > 0.
  Eigen::Vector2d project(const Eigen::Vector3d& cam_p) const;

  /// Distorted pixel of undistorted normalised coordinates (x/z, y/z).
  Eigen::Vector2d projectNormalized(const Eigen::Vector2d& xy) const;

  /// Undistorted normalised coordinates of a pixel, by Newton's method on the distortion
  /// (analytic 2×2 Jacobian), to 1e-12 normalised units or `converged = false`.
  Unprojection unproject(const Eigen::Vector2d& q_px, int max_iterations = 50) const;

  /// As unproject(q_px), but Newton starts from `xy_guess` (undistorted normalised coordinates),
  /// e.g. the solution of a neighbouring pixel: converges in 1–2 iterations when the guess is close.
  Unprojection unproject(const Eigen::Vector2d& q_px, const Eigen::Vector2d& xy_guess,
                         int max_iterations = 50) const;

  /// ∂(xd, yd)/∂(x, y): Jacobian of the distortion (normalised units) at undistorted `xy`.
  Eigen::Matrix2d distortionJacobian(const Eigen::Vector2d& xy) const;

  /// 3×3 camera matrix K (CV_64F), as OpenCV expects it.
  cv::Mat cameraMatrix() const;

  /// 1×5 distortion coefficients (CV_64F): k1 k2 p1 p2 k3.
  cv::Mat distCoeffs() const;

  /// Builds a model from OpenCV matrices; throws InputError naming `what` on wrong shapes
  /// (K must be 3×3; distortion 4, 5 or more coefficients — coefficients past k3 must be zero).
  static CameraModel fromOpenCV(const cv::Mat& K, const cv::Mat& dist, int width, int height,
                                const std::string& what);

  /// Throws InputError naming `what` if sizes or focal lengths are not positive or any value
  /// is not finite.
  void validate(const std::string& what) const;
};

/// The camera of the paper (eqs. 9–10): Basler aCA2440-20gc + 12 mm lens at 2430×1984,
/// fx 7567, fy 7590, cx 1239, cy 1023, distortion (−0.263, −4.48, −2.89e−3, −6.08e−4, 51.3).
CameraModel paperBaslerCamera();

}  // namespace armcal
