#include "armcal/markers/map_pose.hpp"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "armcal/camera/pixel_residual.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/plausibility.hpp"

namespace armcal {
namespace {

// Reprojection residual of one map point through the full camera model; the pose block is
// (rvec[3], tvec[3]) of cam_T_map.
struct CornerReprojectionCost {
  CornerReprojectionCost(const Eigen::Vector2d& q_px, const Eigen::Vector3d& map_p, const CameraModel& cam)
      : q_px_(q_px), map_p_(map_p), cam_(cam) {}

  template <typename T>
  bool operator()(const T* pose, T* residual) const {
    const T map_p[3] = {T(map_p_.x()), T(map_p_.y()), T(map_p_.z())};
    T cam_p[3];
    ceres::AngleAxisRotatePoint(pose, map_p, cam_p);
    cam_p[0] += pose[3];
    cam_p[1] += pose[4];
    cam_p[2] += pose[5];
    pixelResidual(cam_, cam_p, q_px_, residual);
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector2d& q_px, const Eigen::Vector3d& map_p,
                                     const CameraModel& cam) {
    return new ceres::AutoDiffCostFunction<CornerReprojectionCost, 2, 6>(new CornerReprojectionCost(q_px, map_p, cam));
  }

  Eigen::Vector2d q_px_;
  Eigen::Vector3d map_p_;
  CameraModel cam_;
};

std::array<double, 6> toParams(const Pose& T) {
  cv::Vec3d r, t;
  toRvecTvec(T, r, t);
  return {r[0], r[1], r[2], t[0], t[1], t[2]};
}

Pose fromParams(const double* p) { return fromRvecTvec(cv::Vec3d(p[0], p[1], p[2]), cv::Vec3d(p[3], p[4], p[5])); }

double markerRms(const CameraModel& cam, const Pose& cam_T_map, const MarkerMap& map, const MarkerDetection& d) {
  const auto obj = map.cornersInMap(static_cast<std::size_t>(d.map_index));
  return reprojectionRms(cam, cam_T_map, obj.data(), d.corners_px.data(), 4);
}

struct Refinement {
  std::array<double, 6> params;
  int iterations = 0;
  bool ok = false;
  Eigen::MatrixXd jacobian;  // 2N × 6 (unit weights)
  Eigen::VectorXd residuals;
};

Refinement refinePose(const std::vector<const MarkerDetection*>& used, const MarkerMap& map, const CameraModel& cam,
                      const Pose& start, const MapPoseOptions& o, bool want_jacobian) {
  Refinement r;
  r.params = toParams(start);
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  for (const MarkerDetection* d : used) {
    const auto obj = map.cornersInMap(static_cast<std::size_t>(d->map_index));
    for (int k = 0; k < 4; ++k) {
      problem.AddResidualBlock(CornerReprojectionCost::Create(d->corners_px[k], obj[k], cam),
                               new ceres::HuberLoss(o.huber_px), r.params.data());
    }
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.function_tolerance = 1e-12;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-12;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  r.iterations = static_cast<int>(summary.iterations.size());
  r.ok = summary.IsSolutionUsable() &&
         std::all_of(r.params.begin(), r.params.end(), [](double v) { return std::isfinite(v); });
  if (r.ok && want_jacobian) {
    // Unweighted Jacobian and residuals for the covariance (the Huber loss is quadratic for inliers).
    const int n = static_cast<int>(used.size()) * 4;
    r.jacobian.resize(2 * n, 6);
    r.residuals.resize(2 * n);
    int row = 0;
    for (const MarkerDetection* d : used) {
      const auto obj = map.cornersInMap(static_cast<std::size_t>(d->map_index));
      for (int k = 0; k < 4; ++k) {
        std::unique_ptr<ceres::CostFunction> f(CornerReprojectionCost::Create(d->corners_px[k], obj[k], cam));
        double res[2];
        double jac[12];
        double* jacs[1] = {jac};
        const double* params[1] = {r.params.data()};
        f->Evaluate(params, res, jacs);
        for (int i = 0; i < 2; ++i) {
          r.residuals(row + i) = res[i];
          for (int j = 0; j < 6; ++j) r.jacobian(row + i, j) = jac[i * 6 + j];
        }
        row += 2;
      }
    }
  }
  return r;
}

// Plausibility gate: the spacing of the markers (in the camera frame, from each marker's own pose,
// which scales with the marker size the map file gives) against their spacing in the map file. A
// map file whose marker size differs from the print scales every single-marker distance but not
// the layout: the median ratio over all pairs then departs from 1. Throws ImplausibleError naming
// the likely cause; does nothing with fewer than two markers.
void checkMarkerScale(const std::vector<MarkerDetection>& markers, const MarkerMap& map) {
  std::vector<double> ratios;
  for (std::size_t i = 0; i < markers.size(); ++i) {
    for (std::size_t j = i + 1; j < markers.size(); ++j) {
      const auto& a = markers[i];
      const auto& b = markers[j];
      const Eigen::Vector3d ta = a.pose.cam_T_marker[0].translation(), tb = b.pose.cam_T_marker[0].translation();
      if (ta.z() <= 0 || tb.z() <= 0) continue;  // no single-marker pose computed
      const double d_map = (map.mapTMarker(static_cast<std::size_t>(a.map_index)).translation() -
                            map.mapTMarker(static_cast<std::size_t>(b.map_index)).translation())
                               .norm();
      const double d_cam = (ta - tb).norm();
      if (d_map > 0) ratios.push_back(d_cam / d_map);
    }
  }
  if (ratios.empty()) return;
  std::nth_element(ratios.begin(), ratios.begin() + static_cast<long>(ratios.size() / 2), ratios.end());
  const double k = ratios[ratios.size() / 2];  // > 1: the markers look smaller than their spacing says
  if (k > 0.8 && k < 1.25) return;
  const double size = map.markers[static_cast<std::size_t>(markers.front().map_index)].size;
  std::ostringstream m;
  m.precision(3);
  m << "map '" << map.name << "': the markers disagree about scale: seen from the camera, their spacing is " << k
    << " times the spacing in the map file, for the marker size the map file gives (" << size * 1e3
    << " mm). Likely cause: the marker size in the map file does not match the print (the printed markers are about "
    << size * 1e3 / k << " mm: measure a black square and fix marker_size, or print the map at 100 % scale)";
  throw ImplausibleError(m.str());
}

}  // namespace

bool MapPoseOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(outlier_threshold_px > 0)) return fail("outlier_threshold_px must be > 0");
  if (!(huber_px > 0)) return fail("huber_px must be > 0");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  return true;
}

MapPose estimateMapPose(const std::vector<MarkerDetection>& markers, const MarkerMap& map, const CameraModel& cam,
                        const MapPoseOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError("map pose options: " + why);
  if (markers.empty()) throw NotFoundError("no marker of map '" + map.name + "' to estimate its pose from");
  for (const auto& d : markers) {
    if (d.map_index < 0 || d.map_index >= static_cast<int>(map.markers.size()) || map.markers[d.map_index].id != d.id) {
      std::ostringstream m;
      m << "estimateMapPose: detection of id " << d.id << " does not belong to map '" << map.name << "'";
      throw InputError(m.str());
    }
  }
  checkMarkerScale(markers, map);
  // 1. Seed: the single-marker candidate that the most markers agree with.
  Pose best_seed = Pose::Identity();
  int best_inliers = -1;
  double best_cost = std::numeric_limits<double>::infinity();
  for (const auto& d : markers) {
    const Pose map_T_marker = map.mapTMarker(static_cast<std::size_t>(d.map_index));
    for (int k = 0; k < 2; ++k) {
      const Pose cam_T_map = d.pose.cam_T_marker[k] * map_T_marker.inverse();
      int inliers = 0;
      double cost = 0;
      for (const auto& other : markers) {
        const double e = markerRms(cam, cam_T_map, map, other);
        if (e < o.outlier_threshold_px * 4) {  // loose: the seed rests on one marker's noisy pose
          ++inliers;
          cost += e * e;
        }
      }
      if (inliers > best_inliers || (inliers == best_inliers && cost < best_cost)) {
        best_inliers = inliers;
        best_cost = cost;
        best_seed = cam_T_map;
      }
    }
  }
  // 2./3. Refine on the inliers, re-check every marker, repeat until the set is stable.
  std::vector<char> inlier(markers.size(), 0);
  for (std::size_t i = 0; i < markers.size(); ++i)
    inlier[i] = markerRms(cam, best_seed, map, markers[i]) < o.outlier_threshold_px * 4;
  Pose cam_T_map = best_seed;
  Refinement ref;
  for (int round = 0; round < 5; ++round) {
    std::vector<const MarkerDetection*> used;
    for (std::size_t i = 0; i < markers.size(); ++i)
      if (inlier[i]) used.push_back(&markers[i]);
    if (used.empty()) break;
    ref = refinePose(used, map, cam, cam_T_map, o, true);
    if (!ref.ok) throw NotConvergedError("map pose of '" + map.name + "': Levenberg-Marquardt failed");
    cam_T_map = fromParams(ref.params.data());
    std::vector<char> next(markers.size(), 0);
    for (std::size_t i = 0; i < markers.size(); ++i)
      next[i] = markerRms(cam, cam_T_map, map, markers[i]) <= o.outlier_threshold_px;
    if (next == inlier) break;
    if (std::none_of(next.begin(), next.end(), [](char c) { return c != 0; })) break;
    inlier = next;
  }

  if (std::none_of(inlier.begin(), inlier.end(), [](char c) { return c != 0; })) {
    // No marker fits any pose its neighbours suggest: a wrong camera or lens model, markers of
    // another size, or detections that are not this map. A pose resting on nothing is no pose.
    std::ostringstream m;
    m.precision(3);
    m << "map '" << map.name << "': none of the " << markers.size()
      << " detected markers is consistent with one map pose (best single-marker pose: corner RMS above "
      << o.outlier_threshold_px * 4
      << " px for every marker); check the camera's lens model, the marker size and the map";
    throw NotFoundError(m.str());
  }
  MapPose out;
  out.cam_T_map = cam_T_map;
  out.iterations = ref.iterations;
  const Pose map_T_cam = cam_T_map.inverse();
  out.map_p_cam = map_T_cam.translation();
  out.map_rpy_cam = rollPitchYaw(map_T_cam.rotation());
  double sum2 = 0;
  int n_used = 0;
  for (std::size_t i = 0; i < markers.size(); ++i) {
    const auto& d = markers[i];
    const auto obj = map.cornersInMap(static_cast<std::size_t>(d.map_index));
    double m2 = 0;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d cam_p = cam_T_map * obj[k];
      const Eigen::Vector2d r = cam_p.z() > 0 ? Eigen::Vector2d(d.corners_px[k] - cam.project(cam_p))
                                              : Eigen::Vector2d(std::numeric_limits<double>::infinity(), 0);
      out.residuals.push_back({d.id, k, r, inlier[i] != 0});
      m2 += r.squaredNorm();
      if (inlier[i]) {
        sum2 += r.squaredNorm();
        out.max_px = std::max(out.max_px, r.norm());
        ++n_used;
      }
    }
    const double rms = std::sqrt(m2 / 4);
    if (inlier[i]) {
      out.used_ids.push_back(d.id);
    } else {
      std::ostringstream m;
      m.precision(3);
      m << "marker " << d.id << ": corner RMS " << rms << " px under the map pose exceeds " << o.outlier_threshold_px
        << " px (mis-detected, or not where the map says)";
      out.rejected.push_back({d.id, rms, m.str()});
    }
  }
  std::sort(out.used_ids.begin(), out.used_ids.end());
  out.rms_px = n_used ? std::sqrt(sum2 / n_used) : 0;
  if (o.compute_covariance && ref.jacobian.rows() > 6) {
    const int dof = static_cast<int>(ref.jacobian.rows()) - 6;
    const double s2 = ref.residuals.squaredNorm() / dof;
    out.sigma_px = std::sqrt(s2);
    const Eigen::Matrix<double, 6, 6> JtJ = ref.jacobian.transpose() * ref.jacobian;
    Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(JtJ);
    if (lu.isInvertible()) {
      out.covariance = s2 * lu.inverse();
      // Propagate to P_c = −Rᵀt by central differences of the parameterisation.
      Eigen::Matrix<double, 3, 6> G;
      for (int j = 0; j < 6; ++j) {
        std::array<double, 6> a = ref.params, b = ref.params;
        const double h = 1e-7;
        a[j] += h;
        b[j] -= h;
        G.col(j) =
            (fromParams(a.data()).inverse().translation() - fromParams(b.data()).inverse().translation()) / (2 * h);
      }
      out.map_p_cam_covariance = G * out.covariance * G.transpose();
    }
  }
  return out;
}

}  // namespace armcal
