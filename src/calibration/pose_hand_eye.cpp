#include "armcal/calibration/pose_hand_eye.hpp"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <cmath>
#include <memory>

#include "armcal/camera/pixel_residual.hpp"
#include "armcal/core/error.hpp"

namespace armcal {

namespace {

template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;
template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;

/// Exp(w)·R0 for a rotation vector w (left perturbation, base-frame axes).
template <typename T>
Mat3<T> leftRotate(const T* w, const Eigen::Matrix3d& R0) {
  Mat3<T> E;
  ceres::AngleAxisToRotationMatrix(w, E.data());  // column-major, as Eigen's default storage
  return E * R0.cast<T>();
}

/// A pose's parameter block (t, w) about a reference rotation: R = Exp(w)·R0, t as it is.
struct PoseBlock {
  double p[6] = {0, 0, 0, 0, 0, 0};
  Eigen::Matrix3d R0 = Eigen::Matrix3d::Identity();
  void set(const Pose& T) {
    for (int k = 0; k < 3; ++k) p[k] = T.translation()(k), p[k + 3] = 0;
    R0 = T.linear();
  }
  Pose pose() const {
    Pose T = Pose::Identity();
    T.linear() = leftRotate<double>(p + 3, R0);
    T.translation() << p[0], p[1], p[2];
    return T;
  }
  /// Moves the reference to the current rotation (w = 0), where the parametrisation is the
  /// documented local one.
  void recentre() { set(pose()); }
};

struct Fit {
  PoseBlock X, Z;
  std::vector<std::array<double, 6>> d;  // per fitted sample
  std::vector<std::size_t> fitted;       // sample indices
};

/// The N corners of one id in one image (a map marker's 4, a board's single corner): 2N residuals
/// (q_px − projection) / σ_px, over X, Z and the sample's robot-pose correction δ = (δt, δω).
template <int N>
struct CornerCost {
  const CameraModel* camera;
  const PoseBlock* X;
  const PoseBlock* Z;
  Pose base_T_tool;  // measured
  HandEyeSetup setup;
  std::array<Eigen::Vector3d, N> target_p;
  std::array<Eigen::Vector2d, N> q_px;
  double weight;  // 1 / σ_px

  template <typename T>
  bool operator()(const T* x, const T* z, const T* d, T* r) const {
    const Mat3<T> Rx = leftRotate(x + 3, X->R0), Rz = leftRotate(z + 3, Z->R0);
    const Mat3<T> Ri = leftRotate(d + 3, base_T_tool.linear());
    const Vec3<T> tx(x[0], x[1], x[2]), tz(z[0], z[1], z[2]);
    const Vec3<T> ti = base_T_tool.translation().cast<T>() + Vec3<T>(d[0], d[1], d[2]);
    for (int j = 0; j < N; ++j) {
      const Vec3<T> in_z = Rz * target_p[j].template cast<T>() + tz;  // base (eye-in-hand) or tool frame
      const Vec3<T> in_x_parent =
          setup == HandEyeSetup::kEyeInHand ? Vec3<T>(Ri.transpose() * (in_z - ti)) : Vec3<T>(Ri * in_z + ti);
      const Vec3<T> cam_p = Rx.transpose() * (in_x_parent - tx);
      if (!(cam_p(2) > T(1e-9))) return false;
      pixelResidual(*camera, cam_p.data(), q_px[j], r + 2 * j);
      r[2 * j] *= T(weight);
      r[2 * j + 1] *= T(weight);
    }
    return true;
  }
};

/// The cost of the N corners from `first` of a sample's observation.
template <int N>
ceres::CostFunction* cornerCost(const CameraModel& cam, const Fit& f, const PoseHandEyeSample& s,
                                const PoseHandEyeOptions& o, std::size_t first) {
  auto* c = new CornerCost<N>{&cam, &f.X, &f.Z, s.base_T_tool, o.setup, {}, {}, 1.0 / o.pixel_sigma};
  for (int j = 0; j < N; ++j) {
    c->target_p[static_cast<std::size_t>(j)] = s.observation.map_p[first + static_cast<std::size_t>(j)];
    c->q_px[static_cast<std::size_t>(j)] = s.observation.q_px[first + static_cast<std::size_t>(j)];
  }
  return new ceres::AutoDiffCostFunction<CornerCost<N>, 2 * N, 6, 6, 6>(c);
}

/// The robot pose prior: r = (δt / σ_t, δω / σ_ω).
struct PosePrior {
  double wt, wr;  // 1/σ
  template <typename T>
  bool operator()(const T* d, T* r) const {
    for (int k = 0; k < 3; ++k) r[k] = d[k] * T(wt), r[k + 3] = d[k + 3] * T(wr);
    return true;
  }
};

void checkOptions(const PoseHandEyeOptions& o) {
  auto positive = [](double v, const char* what) {
    if (!(v > 0) || !std::isfinite(v)) {
      throw InputError(std::string("hand-eye: ") + what + ": expected a finite value > 0, got " + std::to_string(v));
    }
  };
  positive(o.pixel_sigma, "pixel σ");
  positive(o.position_sigma, "robot position σ");
  positive(o.rotation_sigma, "robot rotation σ");
  if (!(o.huber_scale >= 0) || !std::isfinite(o.huber_scale)) throw InputError("hand-eye: Huber scale: expected >= 0");
  if (o.max_iterations < 1) throw InputError("hand-eye: max iterations: expected >= 1");
}

/// The AX = ZB pair of the setup: A_i = base_T_tool_i (eye-in-hand) or its inverse (eye-to-hand).
Pose aOf(const PoseHandEyeSample& s, HandEyeSetup setup) {
  return setup == HandEyeSetup::kEyeInHand ? s.base_T_tool : s.base_T_tool.inverse();
}

/// cam_T_target of a sample from X, Z and its (corrected) robot pose.
Pose predictCamTTarget(const Pose& X, const Pose& Z, const Pose& base_T_tool, HandEyeSetup setup) {
  return setup == HandEyeSetup::kEyeInHand ? Pose(X.inverse() * base_T_tool.inverse() * Z)
                                           : Pose(X.inverse() * base_T_tool * Z);
}

Pose corrected(const Pose& measured, const double* d) {
  Pose T = measured;
  T.linear() = leftRotate<double>(d + 3, measured.linear());
  T.translation() += Eigen::Vector3d(d[0], d[1], d[2]);
  return T;
}

/// Pixel RMS of a sample's corners under cam_T_target.
double cornerRms(const MapObservation& obs, const CameraModel& cam, const Pose& cam_T_target) {
  return observationRms(obs, cam, cam_T_target);
}

/// Builds and solves the bundle; returns the Ceres summary.
ceres::Solver::Summary solveBundle(const std::vector<PoseHandEyeSample>& samples, const CameraModel& cam,
                                   const PoseHandEyeOptions& o, Fit& f, std::unique_ptr<ceres::Problem>& problem) {
  ceres::Problem::Options popt;
  problem = std::make_unique<ceres::Problem>(popt);
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  for (std::size_t k = 0; k < f.fitted.size(); ++k) {
    const PoseHandEyeSample& s = samples[f.fitted[k]];
    double* d = f.d[k].data();
    const std::size_t n = s.observation.corners_per_id == 1 ? 1 : 4;
    for (std::size_t m = 0; m + n <= s.observation.q_px.size(); m += n) {
      ceres::CostFunction* c = n == 1 ? cornerCost<1>(cam, f, s, o, m) : cornerCost<4>(cam, f, s, o, m);
      ceres::LossFunction* loss = o.huber_scale > 0 ? new ceres::HuberLoss(o.huber_scale) : nullptr;
      problem->AddResidualBlock(c, loss, f.X.p, f.Z.p, d);
    }
    problem->AddResidualBlock(
        new ceres::AutoDiffCostFunction<PosePrior, 6, 6>(new PosePrior{1.0 / o.position_sigma, 1.0 / o.rotation_sigma}),
        nullptr, d);
    ordering->AddElementToGroup(d, 0);
  }
  ordering->AddElementToGroup(f.X.p, 1);
  ordering->AddElementToGroup(f.Z.p, 1);
  ceres::Solver::Options sopt;
  sopt.linear_solver_type = ceres::DENSE_SCHUR;
  sopt.linear_solver_ordering = ordering;
  sopt.max_num_iterations = o.max_iterations;
  sopt.num_threads = 1;  // bit-identical results
  sopt.function_tolerance = 1e-12;
  sopt.parameter_tolerance = 1e-12;
  sopt.gradient_tolerance = 1e-14;
  sopt.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(sopt, problem.get(), &summary);
  return summary;
}

/// The 12×12 covariance of X and Z at the solution (the problem re-evaluated at w = 0).
Eigen::MatrixXd covarianceOf(ceres::Problem& problem, Fit& f) {
  f.X.recentre();
  f.Z.recentre();
  ceres::Covariance::Options copt;
  copt.algorithm_type = ceres::DENSE_SVD;
  copt.null_space_rank = -1;
  copt.num_threads = 1;
  ceres::Covariance cov(copt);
  const std::vector<std::pair<const double*, const double*>> blocks = {{f.X.p, f.X.p}, {f.X.p, f.Z.p}, {f.Z.p, f.Z.p}};
  Eigen::MatrixXd C = Eigen::MatrixXd::Constant(12, 12, std::numeric_limits<double>::infinity());
  if (!cov.Compute(blocks, &problem)) return C;
  Eigen::Matrix<double, 6, 6, Eigen::RowMajor> b;
  cov.GetCovarianceBlock(f.X.p, f.X.p, b.data());
  C.block<6, 6>(0, 0) = b;
  cov.GetCovarianceBlock(f.X.p, f.Z.p, b.data());
  C.block<6, 6>(0, 6) = b;
  C.block<6, 6>(6, 0) = b.transpose();
  cov.GetCovarianceBlock(f.Z.p, f.Z.p, b.data());
  C.block<6, 6>(6, 6) = b;
  return C;
}

Eigen::Vector3d sqrtDiag(const Eigen::MatrixXd& C, int first) {
  return Eigen::Vector3d(std::sqrt(C(first, first)), std::sqrt(C(first + 1, first + 1)),
                         std::sqrt(C(first + 2, first + 2)));
}

/// Per-sample figures, the RMS summaries, χ² and the suspects.
void summarise(const std::vector<PoseHandEyeSample>& samples, const CameraModel& cam, const PoseHandEyeOptions& o,
               const Fit& f, PoseHandEyeResult& r) {
  const Pose X = f.X.pose(), Z = f.Z.pose();
  double fit_sq = 0, chi2 = 0, held_sq = 0, gap_m = 0, gap_rad = 0;
  std::size_t fit_n = 0, held_n = 0, held_samples = 0;
  for (std::size_t k = 0; k < f.fitted.size(); ++k) {
    const PoseHandEyeSample& s = samples[f.fitted[k]];
    const double* d = f.d[k].data();
    PoseHandEyeSampleFit sf;
    sf.name = s.name;
    sf.markers = s.observation.markers();
    sf.corners = s.observation.q_px.size();
    sf.rms_px = cornerRms(s.observation, cam, predictCamTTarget(X, Z, corrected(s.base_T_tool, d), o.setup));
    const Eigen::Vector3d dt(d[0], d[1], d[2]), dw(d[3], d[4], d[5]);
    sf.correction_m = dt.norm();
    sf.correction_rad = dw.norm();
    const std::size_t n = s.observation.q_px.size();
    fit_sq += sf.rms_px * sf.rms_px * static_cast<double>(n);
    fit_n += n;
    chi2 += sf.rms_px * sf.rms_px * static_cast<double>(n) / (o.pixel_sigma * o.pixel_sigma) +
            dt.squaredNorm() / (o.position_sigma * o.position_sigma) +
            dw.squaredNorm() / (o.rotation_sigma * o.rotation_sigma);
    if (dt.cwiseAbs().maxCoeff() > 4 * o.position_sigma || dw.cwiseAbs().maxCoeff() > 4 * o.rotation_sigma) {
      r.suspect_samples.push_back(s.name);
    }
    r.samples.push_back(sf);
  }
  for (const PoseHandEyeSample& s : samples) {
    if (!s.held_out) continue;
    PoseHandEyeSampleFit sf;
    sf.name = s.name;
    sf.held_out = true;
    sf.markers = s.observation.markers();
    sf.corners = s.observation.q_px.size();
    const Pose predicted = predictCamTTarget(X, Z, s.base_T_tool, o.setup);
    sf.rms_px = cornerRms(s.observation, cam, predicted);
    const Pose vision = estimateCamTMap(s.observation, cam);
    const Pose gap = predicted.inverse() * vision;
    sf.vision_gap_m = gap.translation().norm();
    sf.vision_gap_rad = rotationAngleBetween(predicted.linear(), vision.linear());
    const std::size_t n = s.observation.q_px.size();
    held_sq += sf.rms_px * sf.rms_px * static_cast<double>(n);
    held_n += n;
    gap_m += sf.vision_gap_m * sf.vision_gap_m;
    gap_rad += sf.vision_gap_rad * sf.vision_gap_rad;
    ++held_samples;
    r.samples.push_back(sf);
  }
  r.rms_px = fit_n ? std::sqrt(fit_sq / static_cast<double>(fit_n)) : 0;
  if (held_samples) {
    r.held_out_rms_px = std::sqrt(held_sq / static_cast<double>(held_n));
    r.held_out_gap_m = std::sqrt(gap_m / static_cast<double>(held_samples));
    r.held_out_gap_rad = std::sqrt(gap_rad / static_cast<double>(held_samples));
  }
  const double dof =
      static_cast<double>(2 * fit_n + 6 * f.fitted.size()) - static_cast<double>(12 + 6 * f.fitted.size());
  r.reduced_chi2 = dof > 0 ? chi2 / dof : 0;
}

}  // namespace

PoseHandEyeResult solvePoseHandEye(const std::vector<PoseHandEyeSample>& samples, const CameraModel& camera,
                                   const PoseHandEyeOptions& o) {
  checkOptions(o);
  Fit f;
  std::vector<Pose> A, B;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const MapObservation& obs = samples[i].observation;
    if (obs.markers() == 0) {
      throw InputError("hand-eye: sample '" + samples[i].name + "' has no target marker in view");
    }
    if ((obs.corners_per_id != 1 && obs.corners_per_id != 4) || obs.map_p.size() != obs.q_px.size() ||
        obs.q_px.size() != obs.markers() * obs.corners_per_id) {
      throw InputError("hand-eye: sample '" + samples[i].name + "': an observation of " +
                       std::to_string(obs.markers()) + " ids in groups of " + std::to_string(obs.corners_per_id) +
                       " with " + std::to_string(obs.map_p.size()) + " target points and " +
                       std::to_string(obs.q_px.size()) + " pixels (expected groups of 4 or 1, all matching)");
    }
    if (samples[i].held_out) continue;
    f.fitted.push_back(i);
    A.push_back(aOf(samples[i], o.setup));
    B.push_back(estimateCamTMap(samples[i].observation, camera));
  }
  if (f.fitted.size() < 3) {
    throw InputError("hand-eye: " + std::to_string(f.fitted.size()) +
                     " fitted samples with the target in view; at least 3 are needed");
  }
  PoseHandEyeResult r;
  r.setup = o.setup;
  r.start = solveHandEye(A, B);
  f.X.set(r.start.best().ee_T_cam);
  f.Z.set(r.start.best().base_T_map);
  f.d.assign(f.fitted.size(), std::array<double, 6>{0, 0, 0, 0, 0, 0});
  std::unique_ptr<ceres::Problem> problem;
  const ceres::Solver::Summary summary = solveBundle(samples, camera, o, f, problem);
  r.converged = summary.termination_type == ceres::CONVERGENCE && summary.IsSolutionUsable();
  r.iterations = static_cast<int>(summary.iterations.size());
  r.X = f.X.pose();
  r.Z = f.Z.pose();
  r.covariance = covarianceOf(*problem, f);
  r.X_position_sigma = sqrtDiag(r.covariance, 0);
  r.X_rotation_sigma = sqrtDiag(r.covariance, 3);
  r.Z_position_sigma = sqrtDiag(r.covariance, 6);
  r.Z_rotation_sigma = sqrtDiag(r.covariance, 9);
  summarise(samples, camera, o, f, r);
  return r;
}

}  // namespace armcal
