#include "armcal/camera/calibration.hpp"

#include <ceres/jet.h>
#include <ceres/rotation.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <numeric>
#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "armcal/camera/image_file.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/parallel.hpp"

namespace armcal {
namespace fs = std::filesystem;

namespace {

std::string fmt(double v, int precision = 3) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(precision);
  s << v;
  return s.str();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The Gauss–Newton covariance σ²·(JᵀJ)⁻¹ of m calibration unknowns with every view's pose (6
// unknowns) eliminated by the Schur complement; σ² = SSE / (residuals − unknowns); inverted after
// scaling to a unit diagonal.
struct SchurCovariance {
  explicit SchurCovariance(int m) : m(m), S(Eigen::MatrixXd::Zero(m, m)) {}
  int m;
  Eigen::MatrixXd S;
  double sse = 0;
  long residuals = 0;
  long views = 0;

  // One view: Ji (rows × m) over the calibration unknowns, Je (rows × 6) over its pose.
  void addView(const Eigen::MatrixXd& Ji, const Eigen::MatrixXd& Je) {
    residuals += Ji.rows();
    ++views;
    const Eigen::MatrixXd W = Ji.transpose() * Je;  // m × 6
    const Eigen::Matrix<double, 6, 6> V = Je.transpose() * Je;
    S += Ji.transpose() * Ji - W * V.ldlt().solve(W.transpose());
  }

  // σ of each unknown; false without spare degrees of freedom or when S is not positive definite.
  bool stdDev(std::vector<double>* out) const {
    const long dof = residuals - m - 6 * views;
    if (dof <= 0) return false;
    const Eigen::VectorXd d = S.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
    const Eigen::MatrixXd Sn = d.asDiagonal() * S * d.asDiagonal();
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(Sn);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return false;
    const Eigen::MatrixXd cov = (sse / static_cast<double>(dof)) * d.asDiagonal() *
                                ldlt.solve(Eigen::MatrixXd::Identity(m, m)) * d.asDiagonal();
    out->assign(static_cast<std::size_t>(m), 0.0);
    for (int j = 0; j < m; ++j) {
      const double var = cov(j, j);
      if (!std::isfinite(var) || var < 0) return false;
      (*out)[static_cast<std::size_t>(j)] = std::sqrt(var);
    }
    return true;
  }
};

// Which of fx fy cx cy and the model's coefficients the flags leave free (rational, rational+prism;
// fisheye is solved with every parameter free).
std::vector<bool> freeLensParameters(LensModel model, int flags) {
  std::vector<bool> free(static_cast<std::size_t>(4 + lensCoefficientCount(model)), true);
  if (model == LensModel::kFisheye) return free;
  if (flags & cv::CALIB_FIX_ASPECT_RATIO) free[0] = false;
  if (flags & cv::CALIB_FIX_FOCAL_LENGTH) free[0] = free[1] = false;
  if (flags & cv::CALIB_FIX_PRINCIPAL_POINT) free[2] = free[3] = false;
  if (flags & (cv::CALIB_ZERO_TANGENT_DIST | cv::CALIB_FIX_TANGENT_DIST)) free[6] = free[7] = false;
  const int fix_k[6] = {cv::CALIB_FIX_K1, cv::CALIB_FIX_K2, cv::CALIB_FIX_K3,
                        cv::CALIB_FIX_K4, cv::CALIB_FIX_K5, cv::CALIB_FIX_K6};
  const int k_index[6] = {4, 5, 8, 9, 10, 11};
  for (int i = 0; i < 6; ++i)
    if ((flags & fix_k[i]) && static_cast<std::size_t>(k_index[i]) < free.size())
      free[static_cast<std::size_t>(k_index[i])] = false;
  if ((flags & cv::CALIB_FIX_S1_S2_S3_S4) && free.size() == 16) free[12] = free[13] = free[14] = free[15] = false;
  return free;
}

// Standard deviations of fx fy cx cy k1 k2 p1 p2 k3 from the Gauss–Newton covariance at the
// solution, σ²·(JᵀJ)⁻¹ with σ² = SSE / (2·corners − unknowns): the intrinsic block of the inverse
// by the Schur complement over the per-view poses (6 unknowns each), inverted after scaling to a
// unit diagonal. OpenCV 4.6's own figures are not used because they divide the SSE by
// (corners − unknowns), which inflates every σ by about √2, and invert JᵀJ by an SVD
// pseudo-inverse that gives the weakly determined k2–k3 direction of a long lens almost no
// variance (σ(k3) 0.018 where the spread is ~5). Fixed parameters (flags) get 0; with a fixed
// aspect ratio σ(fx) = (fx/fy)·σ(fy). Returns false when the problem has no spare degrees of
// freedom or the matrix is not positive definite.
bool gaussNewtonIntrinsicStdDev(const std::vector<std::vector<cv::Point3f>>& object_points,
                                const std::vector<std::vector<cv::Point2f>>& image_points,
                                const std::vector<cv::Mat>& rvecs, const std::vector<cv::Mat>& tvecs, const cv::Mat& K,
                                const cv::Mat& D, int flags, std::array<double, 9>& std_dev) {
  const std::vector<bool> free = freeLensParameters(LensModel::kBrown, flags);
  std::vector<int> cols;  // intrinsic index (0..8) of each unknown
  for (int k = 0; k < 9; ++k)
    if (free[static_cast<std::size_t>(k)]) cols.push_back(k);
  const int m = static_cast<int>(cols.size());
  if (m == 0) return false;
  const double aspect = (flags & cv::CALIB_FIX_ASPECT_RATIO) ? K.at<double>(0, 0) / K.at<double>(1, 1) : 0;
  cv::Mat D5 = cv::Mat::zeros(1, 5, CV_64F);
  for (int k = 0; k < 5 && k < static_cast<int>(D.total()); ++k) D5.at<double>(k) = D.at<double>(k);

  SchurCovariance acc(m);
  for (std::size_t v = 0; v < object_points.size(); ++v) {
    std::vector<cv::Point2f> projected;
    cv::Mat J;  // 2n × 15: rvec, tvec, (fx, fy), (cx, cy), k1 k2 p1 p2 k3
    cv::projectPoints(object_points[v], rvecs[v], tvecs[v], K, D5, projected, J, aspect);
    const int rows = J.rows;
    Eigen::MatrixXd Ji(rows, m), Je(rows, 6);
    for (int r = 0; r < rows; ++r) {
      const double* row = J.ptr<double>(r);
      for (int c = 0; c < 6; ++c) Je(r, c) = row[c];
      for (int j = 0; j < m; ++j) Ji(r, j) = row[6 + cols[static_cast<std::size_t>(j)]];
    }
    for (std::size_t k = 0; k < projected.size(); ++k) {
      const double ex = projected[k].x - image_points[v][k].x, ey = projected[k].y - image_points[v][k].y;
      acc.sse += ex * ex + ey * ey;
    }
    acc.addView(Ji, Je);
  }
  std::vector<double> sd;
  if (!acc.stdDev(&sd)) return false;
  std::array<double, 9> out{};
  for (int j = 0; j < m; ++j)
    out[static_cast<std::size_t>(cols[static_cast<std::size_t>(j)])] = sd[static_cast<std::size_t>(j)];
  if (aspect != 0 && free[1]) out[0] = aspect * out[1];
  std_dev = out;
  return true;
}

// σ of fx fy cx cy and the coefficients of a lens model other than brown: the covariance of
// gaussNewtonIntrinsicStdDev with its Jacobian by automatic differentiation of armcal's own
// projection (cv::projectPoints knows no fisheye). With a fixed aspect ratio σ(fx) = (fx/fy)·σ(fy).
bool lensModelStdDev(const CameraModel& cam, const std::vector<std::vector<cv::Point3f>>& object_points,
                     const std::vector<std::vector<cv::Point2f>>& image_points, const std::vector<cv::Mat>& rvecs,
                     const std::vector<cv::Mat>& tvecs, int flags, std::vector<double>* std_dev) {
  using Jet = ceres::Jet<double, 4 + kMaxLensCoefficients + 6>;
  constexpr int kPose = 4 + kMaxLensCoefficients;  // derivative index of the pose
  const std::vector<bool> free = freeLensParameters(cam.lens, flags);
  std::vector<int> cols;
  for (std::size_t k = 0; k < free.size(); ++k)
    if (free[k]) cols.push_back(static_cast<int>(k));
  const int m = static_cast<int>(cols.size());
  const bool fixed_aspect = (flags & cv::CALIB_FIX_ASPECT_RATIO) && cam.lens != LensModel::kFisheye;
  const double aspect = cam.fx / cam.fy;
  SchurCovariance acc(m);
  Jet K[4] = {Jet(cam.fx, 0), Jet(cam.fy, 1), Jet(cam.cx, 2), Jet(cam.cy, 3)};
  if (fixed_aspect) K[0] = Jet(aspect) * K[1];  // fx follows fy
  Jet D[kMaxLensCoefficients];
  for (int i = 0; i < kMaxLensCoefficients; ++i) D[i] = Jet(cam.dist[static_cast<std::size_t>(i)], 4 + i);
  for (std::size_t v = 0; v < object_points.size(); ++v) {
    Jet pose[6];
    for (int k = 0; k < 3; ++k) {
      pose[k] = Jet(rvecs[v].at<double>(k), kPose + k);
      pose[3 + k] = Jet(tvecs[v].at<double>(k), kPose + 3 + k);
    }
    const Eigen::Index rows = 2 * static_cast<Eigen::Index>(object_points[v].size());
    Eigen::MatrixXd Ji(rows, m), Je(rows, 6);
    for (std::size_t i = 0; i < object_points[v].size(); ++i) {
      const cv::Point3f& o = object_points[v][i];
      const Jet P[3] = {Jet(o.x), Jet(o.y), Jet(o.z)};
      Jet c[3];
      ceres::AngleAxisRotatePoint(pose, P, c);
      for (int k = 0; k < 3; ++k) c[k] += pose[3 + k];
      Jet q[2];
      projectToPixel(cam.lens, K, D, c, q);
      const double ex = q[0].a - image_points[v][i].x, ey = q[1].a - image_points[v][i].y;
      acc.sse += ex * ex + ey * ey;
      for (int a = 0; a < 2; ++a) {
        const Eigen::Index r = 2 * static_cast<Eigen::Index>(i) + a;
        for (int j = 0; j < m; ++j) Ji(r, j) = q[a].v(cols[static_cast<std::size_t>(j)]);
        for (int k = 0; k < 6; ++k) Je(r, k) = q[a].v(kPose + k);
      }
    }
    acc.addView(Ji, Je);
  }
  std::vector<double> sd;
  if (!acc.stdDev(&sd)) return false;
  std_dev->assign(free.size(), 0.0);
  for (int j = 0; j < m; ++j)
    (*std_dev)[static_cast<std::size_t>(cols[static_cast<std::size_t>(j)])] = sd[static_cast<std::size_t>(j)];
  if (fixed_aspect && free[1]) (*std_dev)[0] = aspect * (*std_dev)[1];
  return true;
}

// Pixels of a view's object points: cv::projectPoints for brown (as before), armcal's projection
// for the other models.
std::vector<cv::Point2f> projectView(const CameraModel& cam, const std::vector<cv::Point3f>& object,
                                     const cv::Mat& rvec, const cv::Mat& tvec, const cv::Mat& K, const cv::Mat& D) {
  std::vector<cv::Point2f> projected;
  if (cam.lens == LensModel::kBrown) {
    cv::projectPoints(object, rvec, tvec, K, D, projected);
    return projected;
  }
  const Pose T = fromRvecTvec(cv::Vec3d(rvec), cv::Vec3d(tvec));
  for (const auto& o : object) {
    const Eigen::Vector2d q = cam.project(T * Eigen::Vector3d(o.x, o.y, o.z));
    projected.emplace_back(static_cast<float>(q.x()), static_cast<float>(q.y()));
  }
  return projected;
}

// cv::fisheye::calibrate on the views (both patterns through their corners' board coordinates).
double calibrateFisheye(const std::vector<std::vector<cv::Point3f>>& object_points,
                        const std::vector<std::vector<cv::Point2f>>& image_points, const cv::Size& size,
                        const cv::TermCriteria& criteria, cv::Mat& K, cv::Mat& D, std::vector<cv::Mat>& rvecs,
                        std::vector<cv::Mat>& tvecs) {
  std::vector<cv::Mat> obj, img;
  for (std::size_t v = 0; v < object_points.size(); ++v) {
    cv::Mat o, i;
    cv::Mat(object_points[v]).convertTo(o, CV_64FC3);
    cv::Mat(image_points[v]).convertTo(i, CV_64FC2);
    obj.push_back(o);
    img.push_back(i);
  }
  const int flags = cv::fisheye::CALIB_RECOMPUTE_EXTRINSIC | cv::fisheye::CALIB_FIX_SKEW;
  cv::Matx33d K33;
  cv::Vec4d D4;
  const double rms = cv::fisheye::calibrate(obj, img, size, K33, D4, rvecs, tvecs, flags, criteria);
  K = cv::Mat(K33).clone();
  D = cv::Mat(D4).reshape(1, 1).clone();
  return rms;
}

}  // namespace

CameraFileInfo CameraCalibrationResult::fileInfo() const {
  CameraFileInfo info;
  info.avg_reprojection_error = rms_px;
  info.views_used = views_used;
  return info;
}

namespace {

/// Re-refines interpolated ChArUco corners on the full image (CameraCalibrationOptions::
/// refine_charuco_corners): OpenCV 4.6's interpolateCornersCharuco returns them (+0.49, +0.49) px off
/// the true saddle on sharp renders of known truth (a 7×5 board of 60 px squares: mean offset
/// 0.494 px before, < 1e-5 px after). The cornerSubPix half window is
/// 40 % of the white gap between a corner and the nearest marker (the detected corners' smallest
/// spacing × (square − marker) / square), clamped to [2, detector.subpix_half_window], so the
/// window never takes in a marker's edge.
void refineCharucoCorners(const cv::Mat& gray, const CalibrationPattern& pattern,
                          const CameraCalibrationOptions& options, std::vector<cv::Point2f>& corners) {
  if (corners.size() < 2) return;
  double spacing = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < corners.size(); ++i)
    for (std::size_t j = i + 1; j < corners.size(); ++j)
      spacing = std::min(spacing, static_cast<double>(cv::norm(corners[i] - corners[j])));
  const double gap = spacing * (pattern.square - pattern.marker) / pattern.square;
  const int half = std::max(2, std::min(options.detector.subpix_half_window, static_cast<int>(std::floor(0.4 * gap))));
  cv::cornerSubPix(gray, corners, cv::Size(half, half), cv::Size(-1, -1), options.detector.subpix_criteria);
}

}  // namespace

ViewObservation detectPattern(const cv::Mat& gray, const std::string& name, const CalibrationPattern& pattern,
                              const CameraCalibrationOptions& options) {
  ViewObservation view;
  view.name = name;
  view.image_size = gray.size();
  if (pattern.kind == PatternKind::kChessboard) {
    ChessboardDetectorOptions det = options.detector;
    det.cols = pattern.cols;
    det.rows = pattern.rows;
    const ChessboardDetection d = detectChessboard(gray, det);
    if (!d.found) {
      view.rejection = "chessboard " + std::to_string(pattern.cols) + "x" + std::to_string(pattern.rows) + " not found";
      return view;
    }
    view.image_points = d.corners;
    view.object_points = pattern.chessboardPoints();
    view.usable = true;
    return view;
  }
  const cv::Ptr<cv::aruco::CharucoBoard> board = pattern.charucoBoard();
  std::vector<std::vector<cv::Point2f>> marker_corners, rejected;
  std::vector<int> marker_ids;
  cv::Ptr<cv::aruco::DetectorParameters> params = cv::aruco::DetectorParameters::create();
  cv::aruco::detectMarkers(gray, pattern.dictionary, marker_corners, marker_ids, params, rejected);
  if (marker_ids.empty()) {
    view.rejection = "no ArUco marker of " + pattern.dictionary_name + " found";
    return view;
  }
  if (options.refine_markers) cv::aruco::refineDetectedMarkers(gray, board, marker_corners, marker_ids, rejected);
  std::vector<cv::Point2f> corners;
  std::vector<int> ids;
  cv::aruco::interpolateCornersCharuco(marker_corners, marker_ids, gray, board, corners, ids);
  if (options.refine_charuco_corners) refineCharucoCorners(gray, pattern, options, corners);
  if (static_cast<int>(ids.size()) < options.min_charuco_corners) {
    view.rejection = "only " + std::to_string(ids.size()) + " ChArUco corners found (" +
                     std::to_string(marker_ids.size()) + " markers); need " +
                     std::to_string(options.min_charuco_corners);
    return view;
  }
  view.image_points = corners;
  view.ids = ids;
  for (int id : ids) view.object_points.push_back(board->chessboardCorners[static_cast<std::size_t>(id)]);
  view.usable = true;
  return view;
}

std::vector<ViewObservation> detectPatternInFiles(const std::vector<fs::path>& files, const CalibrationPattern& pattern,
                                                  const CameraCalibrationOptions& options,
                                                  const ProgressCallback& progress) {
  pattern.validate();
  if (files.empty()) throw InputError("no images given");
  for (const auto& f : files) {  // fail fast on a typo before any long work
    std::error_code ec;
    if (!fs::exists(f, ec)) throw InputError(f.string() + ": no such file");
  }
  std::vector<ViewObservation> views(files.size());
  std::vector<std::string> errors(files.size());
  std::mutex progress_mutex;
  std::size_t done = 0;
  parallelFor(
      files.size(),
      [&](std::size_t i) {
        try {
          const cv::Mat gray = readGrayImage(files[i]);
          views[i] = detectPattern(gray, files[i].string(), pattern, options);
        } catch (const InputError& e) {
          errors[i] = e.what();
        } catch (const cv::Exception& e) {
          errors[i] = files[i].string() + ": the pattern search failed on this image (" + e.err + ")";
        }
        if (progress) {
          std::lock_guard<std::mutex> lock(progress_mutex);
          progress(++done, files.size(), files[i].filename().string());
        }
      },
      options.threads);
  for (const std::string& e : errors) {
    if (!e.empty()) throw InputError(e);
  }
  for (std::size_t i = 1; i < views.size(); ++i) {
    if (views[i].image_size != views[0].image_size) {
      std::ostringstream m;
      m << files[i].string() << ": image is " << views[i].image_size.width << "x" << views[i].image_size.height
        << " but " << files[0].string() << " is " << views[0].image_size.width << "x" << views[0].image_size.height
        << "; all images of a calibration must come from the same camera at the same resolution";
      throw InputError(m.str());
    }
  }
  return views;
}

CameraCalibrationResult calibrateCameraFromViews(const std::vector<ViewObservation>& views,
                                                 const CalibrationPattern& pattern,
                                                 const CameraCalibrationOptions& options) {
  pattern.validate();
  const int unsupported = cv::CALIB_RATIONAL_MODEL | cv::CALIB_THIN_PRISM_MODEL | cv::CALIB_TILTED_MODEL;
  if (options.flags & unsupported) {
    throw InputError(
        "calibration flags: the lens model is chosen by the model option (brown, rational, "
        "rational+prism, fisheye), not by OpenCV's model flags");
  }
  if (options.model == LensModel::kFisheye && options.flags != 0) {
    throw InputError(
        "calibration flags: the fisheye model takes no OpenCV calibration flags (fix-aspect, fix-k3, "
        "zero-tangent are brown/rational options)");
  }
  if (views.empty()) throw InputError("no views to calibrate from");
  const cv::Size size = views[0].image_size;
  CameraCalibrationResult result;
  result.pattern = pattern.describe();
  std::vector<std::size_t> used;
  for (std::size_t i = 0; i < views.size(); ++i) {
    if (views[i].image_size != size) {
      throw InputError(views[i].name + ": image size differs from " + views[0].name);
    }
    ViewReport vr;
    vr.name = views[i].name;
    vr.corners = static_cast<int>(views[i].image_points.size());
    vr.rejection = views[i].rejection;
    if (views[i].usable) {
      vr.used = true;
      used.push_back(i);
    }
    result.views.push_back(vr);
  }
  if (static_cast<int>(used.size()) < options.min_views) {
    std::ostringstream m;
    m << "only " << used.size() << " usable view(s) of " << views.size() << "; a calibration needs at least "
      << options.min_views << " (" << pattern.describe() << ")";
    for (const auto& v : views)
      if (!v.usable) m << "\n  " << v.name << ": " << v.rejection;
    throw NotFoundError(m.str());
  }

  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> image_points;
  std::vector<std::vector<int>> ids;
  for (std::size_t i : used) {
    object_points.push_back(views[i].object_points);
    image_points.push_back(views[i].image_points);
    ids.push_back(views[i].ids);
  }
  cv::Mat K, D, std_intrinsics, std_extrinsics, per_view;
  std::vector<cv::Mat> rvecs, tvecs;
  double rms = 0;
  int flags = options.flags | (options.lu_solver ? cv::CALIB_USE_LU : 0);
  if (options.model == LensModel::kRational) flags |= cv::CALIB_RATIONAL_MODEL;
  if (options.model == LensModel::kRationalPrism) flags |= cv::CALIB_RATIONAL_MODEL | cv::CALIB_THIN_PRISM_MODEL;
  if (options.model == LensModel::kFisheye) {
    try {
      rms = calibrateFisheye(object_points, image_points, size, options.criteria, K, D, rvecs, tvecs);
    } catch (const cv::Exception&) {
      throw NotConvergedError(
          "fisheye calibration failed (OpenCV's cv::fisheye::calibrate stopped on an "
          "ill-conditioned view); check the views and the pattern size");
    }
  } else if (pattern.kind == PatternKind::kChessboard) {
    rms = cv::calibrateCamera(object_points, image_points, size, K, D, rvecs, tvecs, std_intrinsics, std_extrinsics,
                              per_view, flags, options.criteria);
  } else {
    rms = cv::aruco::calibrateCameraCharuco(image_points, ids, pattern.charucoBoard(), size, K, D, rvecs, tvecs,
                                            std_intrinsics, std_extrinsics, per_view, flags, options.criteria);
  }
  if (!std::isfinite(rms) || !cv::checkRange(K) || !cv::checkRange(D)) {
    throw NotConvergedError("calibration did not converge (non-finite result); check the views and the pattern size");
  }
  result.camera = CameraModel::fromOpenCV(K, D, options.model, size.width, size.height, "calibration result");
  result.rms_px = rms;
  result.views_used = static_cast<int>(used.size());
  const int n_lens = lensCoefficientCount(options.model);
  if (options.model == LensModel::kBrown) {
    if (!gaussNewtonIntrinsicStdDev(object_points, image_points, rvecs, tvecs, K, D, flags, result.std_dev)) {
      for (int k = 0; k < 9 && k < std_intrinsics.rows * std_intrinsics.cols; ++k) {
        result.std_dev[static_cast<std::size_t>(k)] = std_intrinsics.at<double>(k);
      }
    }
    result.lens_std_dev.assign(result.std_dev.begin() + 4, result.std_dev.end());
  } else {
    std::vector<double> sd;
    if (!lensModelStdDev(result.camera, object_points, image_points, rvecs, tvecs, flags, &sd)) {
      sd.assign(static_cast<std::size_t>(4 + n_lens), 0.0);  // OpenCV's own (not for fisheye) as the fallback
      for (int k = 0; k < 4 + n_lens && k < static_cast<int>(std_intrinsics.total()); ++k) {
        sd[static_cast<std::size_t>(k)] = std_intrinsics.at<double>(k);
      }
    }
    for (int k = 0; k < 9 && k < 4 + n_lens; ++k)
      result.std_dev[static_cast<std::size_t>(k)] = sd[static_cast<std::size_t>(k)];
    result.lens_std_dev.assign(sd.begin() + 4, sd.end());
  }

  // Residuals per view: per-view RMS, worst residual, coverage of the image.
  const int mask_scale = 8;
  cv::Mat1b mask(std::max(1, size.height / mask_scale), std::max(1, size.width / mask_scale), uchar(0));
  const double band_x = options.edge_band * size.width, band_y = options.edge_band * size.height;
  std::vector<double> view_rms;
  for (std::size_t k = 0; k < used.size(); ++k) {
    ViewReport& vr = result.views[used[k]];
    const std::vector<cv::Point2f> projected = projectView(result.camera, object_points[k], rvecs[k], tvecs[k], K, D);
    double sum = 0, worst = 0;
    for (std::size_t j = 0; j < projected.size(); ++j) {
      const double e = cv::norm(projected[j] - image_points[k][j]);
      sum += e * e;
      worst = std::max(worst, e);
      const cv::Point2f& q = image_points[k][j];
      result.coverage.left |= q.x < band_x;
      result.coverage.right |= q.x > size.width - band_x;
      result.coverage.top |= q.y < band_y;
      result.coverage.bottom |= q.y > size.height - band_y;
    }
    vr.rms_px = std::sqrt(sum / std::max<std::size_t>(1, projected.size()));
    vr.worst_px = worst;
    vr.cam_T_target = fromRvecTvec(cv::Vec3d(rvecs[k]), cv::Vec3d(tvecs[k]));
    for (std::size_t j = 0; j < image_points[k].size(); ++j) {
      const cv::Point3f& P = object_points[k][j];
      const cv::Point2f& p = image_points[k][j];
      const Eigen::Vector2d q = result.camera.project(vr.cam_T_target * Eigen::Vector3d(P.x, P.y, P.z));
      vr.corners_px.emplace_back(p.x, p.y);
      vr.residuals_px.emplace_back(p.x - q.x(), p.y - q.y());
    }
    result.corners_used += static_cast<int>(projected.size());
    view_rms.push_back(vr.rms_px);
    if (worst > result.worst_px) {
      result.worst_px = worst;
      result.worst_view = vr.name;
    }
    std::vector<cv::Point> hull_in, hull;
    for (const auto& q : image_points[k]) hull_in.emplace_back(cvRound(q.x / mask_scale), cvRound(q.y / mask_scale));
    cv::convexHull(hull_in, hull);
    cv::fillConvexPoly(mask, hull, cv::Scalar(255));
  }
  result.coverage.fraction = static_cast<double>(cv::countNonZero(mask)) / static_cast<double>(mask.total());

  // Outlier views: far above the median view RMS (robust spread by the MAD).
  const double med = median(view_rms);
  std::vector<double> dev;
  for (double r : view_rms) dev.push_back(std::abs(r - med));
  const double sigma = 1.4826 * median(dev);
  for (std::size_t k = 0; k < used.size(); ++k) {
    ViewReport& vr = result.views[used[k]];
    vr.outlier = vr.rms_px > options.outlier_factor * med && vr.rms_px > med + 5 * sigma;
    if (vr.outlier) {
      result.warnings.push_back(vr.name + ": outlier view, RMS " + fmt(vr.rms_px) + " px vs median " + fmt(med) +
                                " px (motion blur? board not flat? wrong corner order?)");
    }
  }
  const std::pair<bool, const char*> edges[] = {{result.coverage.left, "left"},
                                                {result.coverage.right, "right"},
                                                {result.coverage.top, "top"},
                                                {result.coverage.bottom, "bottom"}};
  for (const auto& [covered, side] : edges) {
    if (!covered) {
      result.warnings.push_back(std::string("no corner within ") + fmt(100 * options.edge_band, 0) + " % of the " +
                                side +
                                " edge: the distortion there is extrapolated; add views with the board "
                                "near that edge");
    }
  }
  if (result.views_used < 10) {
    result.warnings.push_back("only " + std::to_string(result.views_used) +
                              " views used; 15-25 views at varied tilts give a more reliable calibration");
  }
  return result;
}

}  // namespace armcal
