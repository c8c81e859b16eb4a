// armcal/camera/camera_model.hpp — the pinhole camera and its lens: Brown–Conrady (OpenCV's
// 5-coefficient model, the default), rational, rational + thin prism, and fisheye (equidistant).
//
//   cam_p = (X, Y, Z), Z > 0            point in the camera frame (x right, y down, z forward), metres
//   x = X/Z, y = Y/Z, r² = x² + y²      normalised (undistorted) image coordinates
//   (xd, yd) = distort(x, y)            distorted normalised coordinates, by the lens model:
//
//   brown (paper eqs. 2, 4–8; OpenCV's default):   dist = k1 k2 p1 p2 k3
//     radial = 1 + k1 r² + k2 r⁴ + k3 r⁶
//     xd = x·radial + 2 p1 x y + p2 (r² + 2x²),  yd = y·radial + p1 (r² + 2y²) + 2 p2 x y
//   rational (OpenCV CALIB_RATIONAL_MODEL):        dist = k1 k2 p1 p2 k3 k4 k5 k6
//     radial = (1 + k1 r² + k2 r⁴ + k3 r⁶) / (1 + k4 r² + k5 r⁴ + k6 r⁶), tangential as brown
//   rational+prism (+ CALIB_THIN_PRISM_MODEL):     dist = k1 … k6, s1 s2 s3 s4
//     xd += s1 r² + s2 r⁴,  yd += s3 r² + s4 r⁴
//   fisheye (equidistant, cv::fisheye):            dist = k1 k2 k3 k4
//     θ = atan(r), θd = θ (1 + k1 θ² + k2 θ⁴ + k3 θ⁶ + k4 θ⁸), (xd, yd) = (θd / r)·(x, y)
//
//   u = fx·xd + cx,  v = fy·yd + cy     pixel q_px; integer coordinates are pixel centres (OpenCV)
//
// `dist` is one fixed array of kMaxLensCoefficients in OpenCV's order (k1 k2 p1 p2 k3 k4 k5 k6 s1 s2
// s3 s4; fisheye k1 k2 k3 k4 in the first four), the coefficients a model does not use are zero. So
// dist[0..4] keep their meaning for the brown model, and every Ceres cost holds one block layout.
// The free templates `distortNormalized` and `projectToPixel` are written once for any scalar type,
// so Ceres can differentiate them with Jets; the brown branch is the original 5-coefficient code,
// bit for bit. CameraModel wraps them for plain doubles and adds the inverse (`unproject`, Newton's
// method to 1e-12 in normalised units).
//
//   armcal::CameraModel cam = armcal::paperBaslerCamera();
//   Eigen::Vector2d q_px = cam.project(Eigen::Vector3d(0.1, 0.05, 1.1));
//   armcal::Unprojection u = cam.unproject(q_px);   // u.xy ≈ (0.1/1.1, 0.05/1.1), u.converged
//
//   armcal::CameraModel fish = cam;                 // a fisheye lens
//   fish.lens = armcal::LensModel::kFisheye;
//   fish.dist = {0.02, -0.01, 0.003, -0.0005};
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace armcal {

/// The lens (distortion) model of a camera.
enum class LensModel {
  kBrown,          ///< Brown–Conrady, k1 k2 p1 p2 k3 (OpenCV's default, plumb_bob in ROS).
  kRational,       ///< Rational, k1 k2 p1 p2 k3 k4 k5 k6 (CALIB_RATIONAL_MODEL, ROS rational_polynomial).
  kRationalPrism,  ///< Rational + thin prism, k1 … k6 p1 p2 s1 … s4 (+ CALIB_THIN_PRISM_MODEL).
  kFisheye,        ///< Equidistant fisheye, k1 k2 k3 k4 (cv::fisheye, ROS equidistant).
};

/// Size of CameraModel::dist: the largest model's coefficient count (rational + thin prism).
constexpr int kMaxLensCoefficients = 12;

/// Number of coefficients a model uses (5, 8, 12, 4), the first entries of CameraModel::dist.
int lensCoefficientCount(LensModel model);

/// armcal's name of a model: "brown", "rational", "rational+prism", "fisheye" (the values of
/// `calibrate --model` and of the camera file's `distortion_model` key).
std::string lensModelName(LensModel model);

/// The model named by lensModelName (or by its ROS name: plumb_bob, rational_polynomial,
/// equidistant); std::nullopt for any other text.
std::optional<LensModel> lensModelFromName(const std::string& name);

/// Names of the model's coefficients in dist order, e.g. {"k1", "k2", "p1", "p2", "k3"}.
std::vector<std::string> lensCoefficientNames(LensModel model);

/// (xd, yd) = (x, y)·radial + the tangential terms of p1 = dist[2], p2 = dist[3] (r² = x² + y²).
template <typename T>
inline void radialTangential(const T* dist, const T& x, const T& y, const T& r2, const T& radial, T* xd, T* yd) {
  const T& p1 = dist[2];
  const T& p2 = dist[3];
  *xd = x * radial + T(2) * p1 * x * y + p2 * (r2 + T(2) * x * x);
  *yd = y * radial + p1 * (r2 + T(2) * y * y) + T(2) * p2 * x * y;
}

/// Lens distortion in normalised coordinates. `dist` = {k1, k2, p1, p2, k3} (OpenCV order).
/// (x, y) undistorted normalised → (xd, yd) distorted normalised.
template <typename T>
inline void distortNormalized(const T* dist, const T& x, const T& y, T* xd, T* yd) {
  const T& k1 = dist[0];
  const T& k2 = dist[1];
  const T& k3 = dist[4];
  const T r2 = x * x + y * y;
  const T radial = T(1) + r2 * (k1 + r2 * (k2 + r2 * k3));
  radialTangential(dist, x, y, r2, radial, xd, yd);
}

/// Fisheye (equidistant) distortion, `dist` = {k1, k2, k3, k4} (cv::fisheye). Exact at the axis:
/// below r² = 1e-16 the scale θd/r is 1 (its limit), so Jets see no 0/0.
template <typename T>
inline void distortFisheye(const T* dist, const T& x, const T& y, T* xd, T* yd) {
  using std::atan;
  using std::sqrt;
  const T r2 = x * x + y * y;
  if (!(r2 > T(1e-16))) {
    *xd = x;
    *yd = y;
    return;
  }
  const T r = sqrt(r2);
  const T theta = atan(r);
  const T t2 = theta * theta;
  const T theta_d = theta * (T(1) + t2 * (dist[0] + t2 * (dist[1] + t2 * (dist[2] + t2 * dist[3]))));
  const T scale = theta_d / r;
  *xd = x * scale;
  *yd = y * scale;
}

/// Rational distortion, optionally with the thin prism terms: `dist` = {k1, k2, p1, p2, k3, k4,
/// k5, k6, s1, s2, s3, s4} (OpenCV order; with `prism` false s1..s4 are not read).
template <typename T>
inline void distortRational(const T* dist, bool prism, const T& x, const T& y, T* xd, T* yd) {
  const T r2 = x * x + y * y;
  const T radial =
      (T(1) + r2 * (dist[0] + r2 * (dist[1] + r2 * dist[4]))) / (T(1) + r2 * (dist[5] + r2 * (dist[6] + r2 * dist[7])));
  radialTangential(dist, x, y, r2, radial, xd, yd);
  if (prism) {
    const T r4 = r2 * r2;
    *xd += dist[8] * r2 + dist[9] * r4;
    *yd += dist[10] * r2 + dist[11] * r4;
  }
}

/// Lens distortion of any model; `dist` holds kMaxLensCoefficients values (CameraModel::dist
/// layout). The brown branch is distortNormalized(dist, …) itself.
template <typename T>
inline void distortNormalized(LensModel model, const T* dist, const T& x, const T& y, T* xd, T* yd) {
  if (model == LensModel::kFisheye) {
    distortFisheye(dist, x, y, xd, yd);
  } else if (model == LensModel::kRational || model == LensModel::kRationalPrism) {
    distortRational(dist, model == LensModel::kRationalPrism, x, y, xd, yd);
  } else {
    distortNormalized(dist, x, y, xd, yd);
  }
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

/// projectToPixel through any lens model; `dist` holds kMaxLensCoefficients values.
template <typename T>
inline void projectToPixel(LensModel model, const T* intrinsics, const T* dist, const T* cam_p, T* q_px) {
  const T x = cam_p[0] / cam_p[2];
  const T y = cam_p[1] / cam_p[2];
  T xd, yd;
  distortNormalized(model, dist, x, y, &xd, &yd);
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

/// A calibrated camera: image size, intrinsics, lens model and its distortion coefficients.
struct CameraModel {
  int width = 0;                       ///< Image width, pixels.
  int height = 0;                      ///< Image height, pixels.
  double fx = 0, fy = 0;               ///< Focal lengths, pixels.
  double cx = 0, cy = 0;               ///< Principal point, pixels (pixel-centre convention).
  LensModel lens = LensModel::kBrown;  ///< Lens model; decides what `dist` means. Default brown.
  /// Distortion coefficients, OpenCV order: brown k1 k2 p1 p2 k3; rational + k4 k5 k6; prism
  /// + s1 s2 s3 s4; fisheye k1 k2 k3 k4 in the first four. Entries the model does not use are 0.
  std::array<double, kMaxLensCoefficients> dist{};

  /// The model's coefficients (lensCoefficientCount(lens) values of `dist`).
  std::vector<double> coefficients() const;

  /// Distortion coefficients as T (for Ceres costs): all kMaxLensCoefficients of `dist`.
  template <typename T>
  std::array<T, kMaxLensCoefficients> distAs() const {
    std::array<T, kMaxLensCoefficients> d;
    for (int i = 0; i < kMaxLensCoefficients; ++i)
      d[static_cast<std::size_t>(i)] = T(dist[static_cast<std::size_t>(i)]);
    return d;
  }

  /// {fx, fy, cx, cy}, the layout `projectToPixel` expects.
  std::array<double, 4> intrinsics() const { return {fx, fy, cx, cy}; }

  /// Pixel of a camera-frame point (metres). The caller ensures cam_p.z() > 0.
  Eigen::Vector2d project(const Eigen::Vector3d& cam_p) const;

  /// Distorted pixel of undistorted normalised coordinates (x/z, y/z).
  Eigen::Vector2d projectNormalized(const Eigen::Vector2d& xy) const;

  /// Undistorted normalised coordinates of a pixel, by Newton's method on the distortion
  /// (2×2 Jacobian, see distortionJacobian), to 1e-12 normalised units or `converged = false`.
  /// Fisheye: Newton starts from the equidistant inverse tan(θd)/θd·(xd, yd), and pixels at or
  /// beyond 90° off axis (no pinhole coordinates) come back not converged.
  Unprojection unproject(const Eigen::Vector2d& q_px, int max_iterations = 50) const;

  /// As unproject(q_px), but Newton starts from `xy_guess` (undistorted normalised coordinates),
  /// e.g. the solution of a neighbouring pixel: converges in 1–2 iterations when the guess is close.
  Unprojection unproject(const Eigen::Vector2d& q_px, const Eigen::Vector2d& xy_guess, int max_iterations = 50) const;

  /// ∂(xd, yd)/∂(x, y): Jacobian of the distortion (normalised units) at undistorted `xy`;
  /// analytic for brown, forward-mode automatic differentiation (Jets) for the other models.
  Eigen::Matrix2d distortionJacobian(const Eigen::Vector2d& xy) const;

  /// 3×3 camera matrix K (CV_64F), as OpenCV expects it.
  cv::Mat cameraMatrix() const;

  /// 1×n distortion coefficients (CV_64F) as OpenCV takes them for this model: brown 1×5 (k1 k2
  /// p1 p2 k3), rational 1×8, rational+prism 1×12 (for cv::calibrateCamera, projectPoints,
  /// undistort...), fisheye 1×4 (for cv::fisheye functions only).
  cv::Mat distCoeffs() const;

  /// Builds a model from OpenCV matrices, the model told by the number of coefficients as OpenCV
  /// does: 4 or 5 brown, 8 rational, 12 rational+prism, 14 accepted when the tilt terms are zero.
  /// Throws InputError naming `what` on wrong shapes (K must be 3×3).
  static CameraModel fromOpenCV(const cv::Mat& K, const cv::Mat& dist, int width, int height, const std::string& what);

  /// As fromOpenCV(K, dist, …) with the model given: `dist` must hold that model's count (brown
  /// also 4, k3 = 0; fisheye exactly 4), else InputError naming `what` and the model.
  static CameraModel fromOpenCV(const cv::Mat& K, const cv::Mat& dist, LensModel model, int width, int height,
                                const std::string& what);

  /// Throws InputError naming `what` if sizes or focal lengths are not positive or any value
  /// is not finite.
  void validate(const std::string& what) const;
};

/// The camera of the paper (eqs. 9–10): Basler aCA2440-20gc + 12 mm lens at 2430×1984,
/// fx 7567, fy 7590, cx 1239, cy 1023, distortion (−0.263, −4.48, −2.89e−3, −6.08e−4, 51.3).
CameraModel paperBaslerCamera();

}  // namespace armcal
