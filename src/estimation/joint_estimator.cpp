#include "armcal/estimation/joint_estimator.hpp"

#include <ceres/ceres.h>

#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "armcal/calibration/identification.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/kinematics/ik_seeds.hpp"
#include "armcal/kinematics/numeric_ik.hpp"

namespace armcal {

namespace {

using armcal::units::kPi;

// Wraps revolute joints into (−π, π], then by ±2π into the limits where that helps; with a
// reference, a joint whose limits span more than a turn (a UR arm's ±360°) takes the turn
// nearest to the reference among those inside the limits.
Eigen::VectorXd wrapIntoLimits(const RobotModel& model, Eigen::VectorXd q, const Eigen::VectorXd& q_reference) {
  for (int i = 0; i < model.dof(); ++i) {
    if (model.joints[i].type != JointType::kRevolute) continue;
    q[i] = wrapToPi(q[i]);
    const DhJoint& j = model.joints[i];
    for (double shift : {2 * kPi, -2 * kPi}) {
      if ((q[i] < j.q_min || q[i] > j.q_max) && q[i] + shift >= j.q_min && q[i] + shift <= j.q_max) q[i] += shift;
    }
    if (q_reference.size() != model.dof() || j.q_max - j.q_min <= 2 * kPi) continue;
    const double base = q[i];
    for (double k : {-2.0, -1.0, 1.0, 2.0}) {
      const double c = base + k * 2 * kPi;
      if (c >= j.q_min && c <= j.q_max && std::abs(c - q_reference[i]) < std::abs(q[i] - q_reference[i])) q[i] = c;
    }
  }
  return q;
}

// Reprojection residuals of all used corners with the joint angles as the only unknowns.
struct JointReprojection {
  const RobotModel* model;
  const CameraModel* camera;
  Pose ee_T_cam;
  std::vector<Eigen::Vector3d> base_p;  // corner positions in the base frame (via base_T_map)
  std::vector<Eigen::Vector2d> q_px;    // detected corners

  template <typename T>
  bool operator()(T const* const* params, T* residuals) const {
    const T* q = params[0];
    const Isometry3<T> base_T_cam = forwardKinematicsT<T>(*model, q) * ee_T_cam.cast<T>();
    const Eigen::Matrix<T, 3, 3> R = base_T_cam.linear();
    const Eigen::Matrix<T, 3, 1> t = base_T_cam.translation();
    const std::array<double, 4> k = camera->intrinsics();
    const T intr[4] = {T(k[0]), T(k[1]), T(k[2]), T(k[3])};
    T dist[kMaxLensCoefficients];
    for (int i = 0; i < kMaxLensCoefficients; ++i) dist[i] = T(camera->dist[static_cast<std::size_t>(i)]);
    for (std::size_t i = 0; i < base_p.size(); ++i) {
      const Eigen::Matrix<T, 3, 1> cam_p = R.transpose() * (base_p[i].cast<T>() - t);
      T px[2];
      projectToPixel(camera->lens, intr, dist, cam_p.data(), px);
      residuals[2 * i] = px[0] - T(q_px[i].x());
      residuals[2 * i + 1] = px[1] - T(q_px[i].y());
    }
    return true;
  }
};

struct Refined {
  Eigen::VectorXd q;
  bool converged = false;
  Eigen::VectorXd residuals;
  Eigen::MatrixXd jacobian;  // 2N × n
};

std::unique_ptr<ceres::DynamicAutoDiffCostFunction<JointReprojection, 8>> makeCost(const JointReprojection& functor,
                                                                                   int n) {
  auto cost =
      std::make_unique<ceres::DynamicAutoDiffCostFunction<JointReprojection, 8>>(new JointReprojection(functor));
  cost->AddParameterBlock(n);
  cost->SetNumResiduals(static_cast<int>(2 * functor.q_px.size()));
  return cost;
}

// Residuals and Jacobian ∂r/∂q at q.
bool evaluateAt(const ceres::CostFunction& cost, const Eigen::VectorXd& q, Refined& out) {
  const int n = static_cast<int>(q.size());
  const int m = cost.num_residuals();
  out.residuals.resize(m);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> J(m, n);
  const double* params[1] = {q.data()};
  double* jac[1] = {J.data()};
  const bool ok = cost.Evaluate(params, out.residuals.data(), jac);
  out.jacobian = J;
  return ok;
}

Refined refineOnPixels(const JointReprojection& functor, const Eigen::VectorXd& seed, int max_iterations) {
  const int n = static_cast<int>(seed.size());
  Refined out;
  out.q = seed;
  std::unique_ptr<ceres::CostFunction> cost_owner = makeCost(functor, n);
  ceres::CostFunction* cost = cost_owner.get();
  ceres::Problem::Options popt;
  popt.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(popt);
  problem.AddResidualBlock(cost, nullptr, out.q.data());
  ceres::Solver::Options opt;
  opt.linear_solver_type = ceres::DENSE_QR;
  opt.max_num_iterations = max_iterations;
  opt.function_tolerance = 1e-14;
  opt.parameter_tolerance = 1e-14;
  opt.gradient_tolerance = 1e-16;
  opt.logging_type = ceres::SILENT;
  opt.minimizer_progress_to_stdout = false;
  opt.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(opt, &problem, &summary);
  out.converged = summary.IsSolutionUsable() && out.q.allFinite();
  if (!evaluateAt(*cost, out.q, out)) out.converged = false;
  return out;
}

double elbowHeight(const RobotModel& model, const Eigen::VectorXd& q) {
  RobotData data(model);
  forwardKinematics(model, data, q);
  const std::size_t k = std::min<std::size_t>(2, data.base_T_frame.size() - 1);
  return data.base_T_frame[k].translation().z();
}

}  // namespace

bool JointEstimatorOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!map_pose.IsValid(error)) return false;
  if (max_iterations < 1) return fail("max_iterations must be ≥ 1");
  if (!(equal_fit_px >= 0)) return fail("equal_fit_px must be ≥ 0");
  if (!(unreachable_rms_px > 0)) return fail("unreachable_rms_px must be > 0");
  if (!(unreachable_ratio >= 1)) return fail("unreachable_ratio must be ≥ 1");
  if (!(min_sigma_px >= 0)) return fail("min_sigma_px must be ≥ 0");
  return true;
}

std::string toString(EstimateStatus status) {
  switch (status) {
    case EstimateStatus::kOk:
      return "ok";
    case EstimateStatus::kMapNotFound:
      return "map_not_found";
    case EstimateStatus::kUnreachable:
      return "unreachable";
    case EstimateStatus::kNotConverged:
      return "not_converged";
    case EstimateStatus::kSingular:
      return "singular";
  }
  return "unknown";
}

namespace {

// "q2, q3 and q4 (they move together without changing the image)" or "q4 (sigma 75 deg)": the
// joints whose σ is not finite — those of the null space of the pixel Jacobian J — or above
// kUndeterminedSigma; "" if none.
std::string undeterminedJoints(const RobotModel& model, const Eigen::VectorXd& sigma, const Eigen::MatrixXd& J) {
  std::vector<std::string> names;
  const auto name = [&](int i) { return model.joints[static_cast<std::size_t>(i)].name; };
  if (!sigma.allFinite()) {
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullV);
    const Eigen::VectorXd& sv = svd.singularValues();
    for (int i = 0; i < model.dof(); ++i) {
      bool in_null = false;
      for (int k = 0; k < static_cast<int>(J.cols()); ++k) {
        const double value = k < sv.size() ? sv[k] : 0.0;
        if (value <= 1e-7 * sv[0] && std::abs(svd.matrixV()(i, k)) > 0.05) in_null = true;
      }
      if (in_null) names.push_back(name(i));
    }
    if (names.empty()) return "";
    std::string out;
    for (std::size_t k = 0; k < names.size(); ++k)
      out += (k == 0 ? "" : k + 1 == names.size() ? " and " : ", ") + names[k];
    return out + (names.size() > 1 ? " (they move together without changing the image)"
                                   : " (it moves without changing the image)");
  }
  std::string out;
  for (int i = 0; i < model.dof(); ++i) {
    if (sigma[i] <= kUndeterminedSigma) continue;
    const bool revolute = model.joints[static_cast<std::size_t>(i)].type == JointType::kRevolute;
    char value[48];
    std::snprintf(value, sizeof value, revolute ? "%.0f deg" : "%.3f m",
                  revolute ? sigma[i] * units::kDegPerRad : sigma[i]);
    out += (out.empty() ? "" : ", ") + name(i) + " (sigma " + value + ")";
  }
  return out;
}

// The corners of the markers the map pose rests on, in the base frame (through base_T_map), as
// the residuals of the joint refinement.
JointReprojection usedCorners(const std::vector<MarkerDetection>& markers, const CameraOnArm& setup,
                              const MapPose& map_pose) {
  JointReprojection functor{&setup.robot, &setup.camera, setup.ee_T_cam, {}, {}};
  for (const MarkerDetection& d : markers) {
    if (!std::binary_search(map_pose.used_ids.begin(), map_pose.used_ids.end(), d.id)) continue;
    const auto map_p = setup.map.cornersInMap(static_cast<std::size_t>(d.map_index));
    for (int c = 0; c < 4; ++c) {
      functor.base_p.push_back(setup.base_T_map * map_p[c]);
      functor.q_px.push_back(d.corners_px[c]);
    }
  }
  return functor;
}

// Seeds of the refinement: closed form on the idealised model (all branches), numeric IK
// otherwise, and the reference configuration itself.
std::vector<std::pair<Eigen::VectorXd, std::string>> refinementSeeds(const RobotModel& model, const Pose& base_T_ee,
                                                                     const Eigen::VectorXd& q_reference) {
  std::vector<std::pair<Eigen::VectorXd, std::string>> seeds;
  for (IkSeed& s : closedFormSeeds(model, IkPoseTarget::fromPose(base_T_ee), q_reference)) {
    seeds.emplace_back(std::move(s.q), std::move(s.branch));
  }
  if (seeds.empty()) {
    NumericIkOptions nopt;
    nopt.max_restarts = 20;
    nopt.position_tolerance = 1e-7;
    nopt.angle_tolerance = 1e-6;
    const NumericIkResult r = solveNumericIk(model, NumericIkTarget::pose(base_T_ee), q_reference, nopt);
    seeds.emplace_back(r.q, "numeric");
  }
  if (q_reference.size() == model.dof()) seeds.emplace_back(q_reference, "from reference");
  return seeds;
}

// A refined seed as a solution: joints wrapped into the limits, pixel RMS/max over the corners,
// and how far its camera pose is from the measured one.
JointSolution solutionOf(const Refined& ref, const std::string& branch, const CameraOnArm& setup, int corners,
                         const Pose& base_T_cam_measured, const Eigen::VectorXd& q_reference) {
  const RobotModel& model = setup.robot;
  JointSolution s;
  s.q = wrapIntoLimits(model, ref.q, q_reference);
  s.branch = branch;
  s.converged = ref.converged;
  s.within_limits = jointsOutsideLimits(model, s.q).empty();
  double sum2 = 0, max2 = 0;
  for (int i = 0; i < corners; ++i) {
    const double e2 = ref.residuals.segment<2>(2 * i).squaredNorm();
    sum2 += e2;
    max2 = std::max(max2, e2);
  }
  s.rms_px = corners ? std::sqrt(sum2 / corners) : 0;
  s.max_px = std::sqrt(max2);
  const Pose base_T_cam = forwardKinematics(model, s.q) * setup.ee_T_cam;
  s.position_residual_m = (base_T_cam.translation() - base_T_cam_measured.translation()).norm();
  s.angle_residual_rad = rotationAngleBetween(base_T_cam.linear(), base_T_cam_measured.linear());
  return s;
}

// Adds `s` unless it repeats a solution already found (a reference seed usually lands on one of
// the branches: the repeat then names the branch).
void addDistinct(const RobotModel& model, JointSolution s, std::vector<JointSolution>& solutions) {
  for (JointSolution& other : solutions) {
    if (wrappedJointDistance(model, other.q, s.q) < 1e-6) {
      if (other.branch == "from reference") other.branch = s.branch;
      return;
    }
  }
  solutions.push_back(std::move(s));
}

// Among the converged solutions that fit as well as the best (within equal_fit_px), those inside
// the limits if any; then the one nearest to the reference, else (kLowElbow) the lowest elbow,
// else the first.
int chooseSolution(const JointEstimate& est, const RobotModel& model, const Eigen::VectorXd& q_reference,
                   double best_rms, const JointEstimatorOptions& options) {
  std::vector<int> candidates;
  for (int i = 0; i < static_cast<int>(est.solutions.size()); ++i) {
    const JointSolution& s = est.solutions[i];
    if (s.converged && s.rms_px <= best_rms + options.equal_fit_px) candidates.push_back(i);
  }
  std::vector<int> inside;
  for (int i : candidates)
    if (est.solutions[i].within_limits) inside.push_back(i);
  const std::vector<int>& pool = inside.empty() ? candidates : inside;
  int chosen = pool.front();
  if (q_reference.size() == model.dof()) {
    double best = std::numeric_limits<double>::infinity();
    for (int i : pool) {
      const double d = wrappedJointDistance(model, est.solutions[i].q, q_reference);
      if (d < best) best = d, chosen = i;
    }
  } else if (options.preference == IkPreference::kLowElbow) {
    double best = std::numeric_limits<double>::infinity();
    for (int i : pool) {
      const double h = elbowHeight(model, est.solutions[i].q);
      if (h < best - 1e-9) best = h, chosen = i;
    }
  }
  return chosen;
}

// The calibrated model's own uncertainty propagated into q, to first order: the refined q moves by
// δq = −(JᵀJ)⁻¹Jᵀ·J_θ·δθ when the model parameters θ move by δθ, so Σ_q += G·Σ_θ·Gᵀ.
Eigen::MatrixXd modelCovarianceOfJoints(const std::vector<MarkerDetection>& markers, const CameraOnArm& setup,
                                        const JointEstimate& est) {
  const RobotModel& model = setup.robot;
  const ModelCovariance& mc = setup.model_covariance;
  IdentificationSample sample;
  sample.q = est.q;
  for (const MarkerDetection& d : markers) {
    if (!std::binary_search(est.map_pose.used_ids.begin(), est.map_pose.used_ids.end(), d.id)) continue;
    const auto map_p = setup.map.cornersInMap(static_cast<std::size_t>(d.map_index));
    sample.observation.marker_ids.push_back(d.id);
    for (int c = 0; c < 4; ++c) {
      sample.observation.map_p.push_back(map_p[c]);
      sample.observation.q_px.push_back(d.corners_px[c]);
    }
  }
  std::vector<std::string> names;
  Eigen::MatrixXd Jq;
  // Columns scaled to 1 mm, 1 mrad, 1 px (scaledJacobian); the pose columns are rotation
  // vectors on the left about the given poses — the covariance's parametrisation.
  const Eigen::MatrixXd Jall =
      scaledJacobian(model, setup.camera, setup.ee_T_cam, setup.base_T_map, {sample}, true, &names, &Jq);
  Eigen::MatrixXd Jt(Jall.rows(), static_cast<Eigen::Index>(mc.parameters.size()));
  for (std::size_t k = 0; k < mc.parameters.size(); ++k) {
    const auto it = std::find(names.begin(), names.end(), mc.parameters[k]);
    if (it == names.end()) {
      throw InputError("model covariance: parameter '" + mc.parameters[k] + "' is not a parameter of robot '" +
                       model.name + "' (a covariance from another model?)");
    }
    const bool pixel = *it == "fx" || *it == "fy" || *it == "cx" || *it == "cy";
    Jt.col(static_cast<Eigen::Index>(k)) = Jall.col(it - names.begin()) / (pixel ? 1.0 : 1e-3);
  }
  const Eigen::MatrixXd G = (Jq.transpose() * Jq).ldlt().solve(Jq.transpose() * Jt);
  return G * mc.covariance * G.transpose();
}

// Covariance at the chosen solution: Σ = s²·(JᵀJ)⁻¹ (s the residuals' RMS, at least min_sigma_px),
// plus the model's share when the setup carries a model covariance; sets est.sigma_px,
// covariance, model_covariance and sigma, and returns J (for the undetermined joints).
Eigen::MatrixXd estimateCovariance(const std::vector<MarkerDetection>& markers, const CameraOnArm& setup,
                                   const JointReprojection& functor, const JointEstimatorOptions& options,
                                   JointEstimate& est) {
  const int n = setup.robot.dof();
  Refined at;
  evaluateAt(*makeCost(functor, n), est.q, at);
  const Eigen::MatrixXd& J = at.jacobian;
  const int m = static_cast<int>(J.rows());
  const double dof_left = std::max(1, m - n);
  const double s2 = std::max(at.residuals.squaredNorm() / dof_left, options.min_sigma_px * options.min_sigma_px);
  est.sigma_px = std::sqrt(s2);
  const Eigen::MatrixXd JtJ = J.transpose() * J;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(JtJ);
  if (lu.isInvertible() && lu.rcond() > 1e-14) {
    est.covariance = s2 * lu.inverse();
  } else {
    est.covariance = Eigen::MatrixXd::Constant(n, n, std::numeric_limits<double>::infinity());
  }
  est.model_covariance = Eigen::MatrixXd::Zero(n, n);
  if (!setup.model_covariance.empty() && est.covariance.allFinite()) {
    est.model_covariance = modelCovarianceOfJoints(markers, setup, est);
    est.covariance += est.model_covariance;
  }
  est.sigma = est.covariance.diagonal().cwiseSqrt();
  return at.jacobian;
}

// Sets the estimate's status and message (the callers then return `est` itself: the IK timer
// writes into it on the way out).
void setStatus(JointEstimate& est, EstimateStatus status, std::string message) {
  est.status = status;
  est.message = std::move(message);
}

}  // namespace

JointEstimate estimateJoints(const std::vector<MarkerDetection>& markers, const CameraOnArm& setup,
                             const Eigen::VectorXd& q_reference, const JointEstimatorOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("joint estimator options: " + why);
  const RobotModel& model = setup.robot;
  if (q_reference.size() != 0) checkJointVector(model, q_reference, "reference joint configuration");

  JointEstimate est;
  if (markers.empty()) {
    setStatus(est, EstimateStatus::kMapNotFound, "no marker of the map in the image");
    return est;
  }
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  try {
    est.map_pose = estimateMapPose(markers, setup.map, setup.camera, options.map_pose);
  } catch (const NotFoundError& e) {
    setStatus(est, EstimateStatus::kMapNotFound, e.what());
    return est;
  } catch (const NotConvergedError& e) {
    setStatus(est, EstimateStatus::kNotConverged, std::string("map pose: ") + e.what());
    return est;
  }
  const auto t1 = Clock::now();
  est.pose_seconds = std::chrono::duration<double>(t1 - t0).count();
  struct IkTimer {
    JointEstimate& e;
    Clock::time_point start;
    ~IkTimer() { e.ik_seconds = std::chrono::duration<double>(Clock::now() - start).count(); }
  } ik_timer{est, t1};
  const Pose base_T_cam_measured = setup.base_T_map * est.map_pose.cam_T_map.inverse();
  est.base_T_ee_measured = base_T_cam_measured * setup.ee_T_cam.inverse();

  const JointReprojection functor = usedCorners(markers, setup, est.map_pose);
  est.corners = static_cast<int>(functor.q_px.size());
  for (const auto& [seed, branch] : refinementSeeds(model, est.base_T_ee_measured, q_reference)) {
    const Refined ref = refineOnPixels(functor, seed, options.max_iterations);
    if (!ref.q.allFinite()) continue;
    addDistinct(model, solutionOf(ref, branch, setup, est.corners, base_T_cam_measured, q_reference), est.solutions);
  }
  if (est.solutions.empty()) {
    setStatus(est, EstimateStatus::kNotConverged, "no IK seed could be refined");
    return est;
  }

  double best_rms = std::numeric_limits<double>::infinity();
  for (const JointSolution& s : est.solutions)
    if (s.converged) best_rms = std::min(best_rms, s.rms_px);
  if (!std::isfinite(best_rms)) {
    setStatus(est, EstimateStatus::kNotConverged, "the refinement on the pixels did not converge from any IK seed");
    return est;
  }
  if (best_rms > options.unreachable_rms_px && best_rms > options.unreachable_ratio * est.map_pose.rms_px) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "the arm cannot put the camera where the map pose says: best arm fit %.3f px RMS vs %.3f px "
                  "for the free camera pose",
                  best_rms, est.map_pose.rms_px);
    setStatus(est, EstimateStatus::kUnreachable, buf);
    return est;
  }

  est.chosen = chooseSolution(est, model, q_reference, best_rms, options);
  est.q = est.solutions[est.chosen].q;
  const Eigen::MatrixXd J = estimateCovariance(markers, setup, functor, options, est);
  const std::string undetermined = undeterminedJoints(model, est.sigma, J);
  if (!undetermined.empty()) {
    setStatus(est, EstimateStatus::kSingular,
              "the arm is at or near a singular configuration: the camera pose does not determine " + undetermined +
                  "; q is one of the configurations that fit the image");
    return est;
  }
  setStatus(est, EstimateStatus::kOk, "ok");
  return est;
}

}  // namespace armcal
