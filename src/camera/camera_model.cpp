#include "armcal/camera/camera_model.hpp"

#include <ceres/jet.h>

#include <Eigen/LU>
#include <cmath>
#include <sstream>

#include "armcal/core/error.hpp"

namespace armcal {

int lensCoefficientCount(LensModel model) {
  switch (model) {
    case LensModel::kBrown:
      return 5;
    case LensModel::kRational:
      return 8;
    case LensModel::kRationalPrism:
      return 12;
    case LensModel::kFisheye:
      return 4;
  }
  return 5;
}

std::string lensModelName(LensModel model) {
  switch (model) {
    case LensModel::kBrown:
      return "brown";
    case LensModel::kRational:
      return "rational";
    case LensModel::kRationalPrism:
      return "rational+prism";
    case LensModel::kFisheye:
      return "fisheye";
  }
  return "brown";
}

std::optional<LensModel> lensModelFromName(const std::string& name) {
  if (name == "brown" || name == "plumb_bob") return LensModel::kBrown;
  if (name == "rational" || name == "rational_polynomial") return LensModel::kRational;
  if (name == "rational+prism") return LensModel::kRationalPrism;
  if (name == "fisheye" || name == "equidistant") return LensModel::kFisheye;
  return std::nullopt;
}

std::vector<std::string> lensCoefficientNames(LensModel model) {
  if (model == LensModel::kFisheye) return {"k1", "k2", "k3", "k4"};
  std::vector<std::string> all = {"k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6", "s1", "s2", "s3", "s4"};
  all.resize(static_cast<std::size_t>(lensCoefficientCount(model)));
  return all;
}

std::vector<double> CameraModel::coefficients() const {
  return std::vector<double>(dist.begin(), dist.begin() + lensCoefficientCount(lens));
}

Eigen::Vector2d CameraModel::project(const Eigen::Vector3d& cam_p) const {
  const auto K = intrinsics();
  Eigen::Vector2d q;
  projectToPixel(lens, K.data(), dist.data(), cam_p.data(), q.data());
  return q;
}

Eigen::Vector2d CameraModel::projectNormalized(const Eigen::Vector2d& xy) const {
  double xd, yd;
  distortNormalized(lens, dist.data(), xy.x(), xy.y(), &xd, &yd);
  return {fx * xd + cx, fy * yd + cy};
}

Eigen::Matrix2d CameraModel::distortionJacobian(const Eigen::Vector2d& xy) const {
  if (lens != LensModel::kBrown) {
    using Jet = ceres::Jet<double, 2>;
    const auto d = distAs<Jet>();
    const Jet x(xy.x(), 0), y(xy.y(), 1);
    Jet xd, yd;
    distortNormalized(lens, d.data(), x, y, &xd, &yd);
    Eigen::Matrix2d J;
    J << xd.v(0), xd.v(1), yd.v(0), yd.v(1);
    return J;
  }
  const double k1 = dist[0], k2 = dist[1], p1 = dist[2], p2 = dist[3], k3 = dist[4];
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double dradial_dr2 = k1 + r2 * (2 * k2 + 3 * k3 * r2);
  Eigen::Matrix2d J;
  J(0, 0) = radial + x * dradial_dr2 * 2 * x + 2 * p1 * y + p2 * 6 * x;
  J(0, 1) = x * dradial_dr2 * 2 * y + 2 * p1 * x + p2 * 2 * y;
  J(1, 0) = y * dradial_dr2 * 2 * x + p1 * 2 * x + 2 * p2 * y;
  J(1, 1) = radial + y * dradial_dr2 * 2 * y + p1 * 6 * y + 2 * p2 * x;
  return J;
}

Unprojection CameraModel::unproject(const Eigen::Vector2d& q_px, int max_iterations) const {
  const Eigen::Vector2d xd((q_px.x() - cx) / fx, (q_px.y() - cy) / fy);
  if (lens == LensModel::kFisheye) {
    // The equidistant inverse (exact when k1..k4 = 0): r = tan(θd), θd = |xd|.
    const double theta_d = xd.norm();
    if (!(theta_d < 1.5707963267948966)) return Unprojection{};  // at or beyond 90° off axis
    const double s = theta_d > 1e-12 ? std::tan(theta_d) / theta_d : 1.0;
    return unproject(q_px, xd * s, max_iterations);
  }
  return unproject(q_px, xd, max_iterations);
}

Unprojection CameraModel::unproject(const Eigen::Vector2d& q_px, const Eigen::Vector2d& xy_guess,
                                    int max_iterations) const {
  const Eigen::Vector2d target((q_px.x() - cx) / fx, (q_px.y() - cy) / fy);
  Unprojection out;
  Eigen::Vector2d xy = xy_guess;
  bool have_jacobian = false;
  for (int it = 0; it <= max_iterations; ++it) {
    Eigen::Vector2d f;
    distortNormalized(lens, dist.data(), xy.x(), xy.y(), &f.x(), &f.y());
    const Eigen::Vector2d err = f - target;
    out.residual = err.norm();
    out.iterations = it;
    if (out.residual < 1e-12) {
      out.converged = true;
      break;
    }
    if (it == max_iterations) break;
    out.jacobian = distortionJacobian(xy);
    have_jacobian = true;
    const double det = out.jacobian.determinant();
    if (!std::isfinite(det) || std::abs(det) < 1e-15) break;  // distortion not invertible here
    xy -= out.jacobian.inverse() * err;
    if (!xy.allFinite()) break;
  }
  out.xy = xy;
  if (!have_jacobian && xy.allFinite()) out.jacobian = distortionJacobian(xy);
  return out;
}

cv::Mat CameraModel::cameraMatrix() const { return (cv::Mat_<double>(3, 3) << fx, 0, cx, 0, fy, cy, 0, 0, 1); }

cv::Mat CameraModel::distCoeffs() const {
  if (lens == LensModel::kBrown) return (cv::Mat_<double>(1, 5) << dist[0], dist[1], dist[2], dist[3], dist[4]);
  const int n = lensCoefficientCount(lens);
  cv::Mat D(1, n, CV_64F);
  for (int i = 0; i < n; ++i) D.at<double>(0, i) = dist[static_cast<std::size_t>(i)];
  return D;
}

namespace {

// The model OpenCV infers from a coefficient count (calibrateCamera, projectPoints, undistort); a
// file whose coefficients past k3 are all zero is the brown camera (as armcal always read it).
LensModel modelOfCount(const cv::Mat& D64, const std::string& what) {
  const int n = D64.cols;
  bool beyond_k3 = false;
  for (int i = 5; i < n; ++i) beyond_k3 |= D64.at<double>(0, i) != 0.0;
  if (n >= 4 && !beyond_k3) return LensModel::kBrown;
  if (n == 8) return LensModel::kRational;
  if (n == 12) return LensModel::kRationalPrism;
  if (n == 14) {
    if (D64.at<double>(0, 12) != 0.0 || D64.at<double>(0, 13) != 0.0) {
      throw InputError(what +
                       ": distortion_coefficients: the tilted model (tauX, tauY, coefficients 13-14) "
                       "is not supported; they must be zero");
    }
    return LensModel::kRationalPrism;
  }
  throw InputError(what + ": distortion_coefficients: expected 4, 5, 8, 12 or 14 values (OpenCV's models), got " +
                   std::to_string(n));
}

}  // namespace

CameraModel CameraModel::fromOpenCV(const cv::Mat& K, const cv::Mat& D, int width, int height,
                                    const std::string& what) {
  LensModel model = LensModel::kBrown;
  if (!D.empty()) {
    cv::Mat D64;
    D.reshape(1, 1).convertTo(D64, CV_64F);
    model = modelOfCount(D64, what);
  }
  return fromOpenCV(K, D, model, width, height, what);
}

CameraModel CameraModel::fromOpenCV(const cv::Mat& K, const cv::Mat& D, LensModel model, int width, int height,
                                    const std::string& what) {
  if (K.rows != 3 || K.cols != 3 || K.channels() != 1) {
    std::ostringstream m;
    m << what << ": camera_matrix: expected 3x3 numbers, got " << K.rows << "x" << K.cols;
    if (K.channels() != 1) m << " with " << K.channels() << " channels";
    throw InputError(m.str());
  }
  cv::Mat K64, D64;
  K.convertTo(K64, CV_64F);
  CameraModel cam;
  cam.width = width;
  cam.height = height;
  cam.fx = K64.at<double>(0, 0);
  cam.fy = K64.at<double>(1, 1);
  cam.cx = K64.at<double>(0, 2);
  cam.cy = K64.at<double>(1, 2);
  const double* r2 = K64.ptr<double>(2);
  if (K64.at<double>(1, 0) != 0 || r2[0] != 0 || r2[1] != 0 || r2[2] != 1) {
    std::ostringstream m;
    m << what << ": camera_matrix: expected the last row 0 0 1 and K[1][0] = 0 (an upper-triangular pinhole "
      << "matrix [fx 0 cx; 0 fy cy; 0 0 1]), got last row " << r2[0] << " " << r2[1] << " " << r2[2];
    throw InputError(m.str());
  }
  if (std::abs(K64.at<double>(0, 1)) > 1e-9) {
    throw InputError(what + ": camera_matrix: non-zero skew is not supported");
  }
  cam.lens = model;
  if (!D.empty()) {
    D.reshape(1, 1).convertTo(D64, CV_64F);
    const int n = D64.cols, want = lensCoefficientCount(model);
    // OpenCV hands back 14 values for the rational models (the unused ones zero, checked below).
    const bool fits = model == LensModel::kFisheye ? n == want : (n >= want || (model == LensModel::kBrown && n == 4));
    if (!fits) {
      throw InputError(what + ": distortion_coefficients: the " + lensModelName(model) + " model has " +
                       std::to_string(want) + " coefficients (" +
                       [&] {
                         std::string names;
                         for (const auto& c : lensCoefficientNames(model)) names += (names.empty() ? "" : " ") + c;
                         return names;
                       }() +
                       "), got " + std::to_string(n));
    }
    for (int i = 0; i < std::min(n, want); ++i) cam.dist[static_cast<std::size_t>(i)] = D64.at<double>(0, i);
    for (int i = want; i < n; ++i) {
      if (D64.at<double>(0, i) != 0.0) {
        throw InputError(what + ": distortion_coefficients: coefficient " + std::to_string(i + 1) +
                         " is non-zero but the " + lensModelName(model) + " model has " + std::to_string(want));
      }
    }
  }
  cam.validate(what);
  return cam;
}

void CameraModel::validate(const std::string& what) const {
  if (width <= 0 || height <= 0 || width > 100000 || height > 100000) {
    throw InputError(what + ": fields 'image_width'/'image_height': expected 1 to 100000 px, got " +
                     std::to_string(width) + "x" + std::to_string(height));
  }
  if (!(fx > 0) || !(fy > 0) || !std::isfinite(fx) || !std::isfinite(fy)) {
    throw InputError(what + ": camera_matrix: focal lengths must be positive and finite");
  }
  if (!std::isfinite(cx) || !std::isfinite(cy)) {
    throw InputError(what + ": camera_matrix: principal point must be finite");
  }
  for (double d : dist) {
    if (!std::isfinite(d)) throw InputError(what + ": distortion_coefficients: non-finite value");
  }
  for (int i = lensCoefficientCount(lens); i < kMaxLensCoefficients; ++i) {
    if (dist[static_cast<std::size_t>(i)] != 0.0) {
      throw InputError(what + ": distortion_coefficients: the " + lensModelName(lens) + " model has " +
                       std::to_string(lensCoefficientCount(lens)) + " coefficients but coefficient " +
                       std::to_string(i + 1) + " is non-zero");
    }
  }
}

CameraModel paperBaslerCamera() {
  CameraModel cam;
  cam.width = 2430;
  cam.height = 1984;
  cam.fx = 7567;
  cam.fy = 7590;
  cam.cx = 1239;
  cam.cy = 1023;
  cam.dist = {-0.263, -4.48, -2.89e-3, -6.08e-4, 51.3};
  return cam;
}

}  // namespace armcal
