#include "armcal/calibration/identification.hpp"

#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>
#include <random>
#include <sstream>

#include "armcal/core/error.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"

namespace armcal {

namespace {

constexpr int kPoseSize = 6;
constexpr int kIntrSize = 4;
constexpr double kLengthScale = 1e-3;  // 1 mm
constexpr double kAngleScale = 1e-3;   // 1 mrad
constexpr double kPixelScale = 1.0;    // 1 px

/// R = Rz(c)·Ry(b)·Rx(a) for any scalar.
template <typename T>
Eigen::Matrix<T, 3, 3> rotZYX(const T& a, const T& b, const T& c) {
  using std::cos;
  using std::sin;
  const T ca = cos(a), sa = sin(a), cb = cos(b), sb = sin(b), cc = cos(c), sc = sin(c);
  Eigen::Matrix<T, 3, 3> R;
  R(0, 0) = cc * cb;
  R(0, 1) = cc * sb * sa - sc * ca;
  R(0, 2) = cc * sb * ca + sc * sa;
  R(1, 0) = sc * cb;
  R(1, 1) = sc * sb * sa + cc * ca;
  R(1, 2) = sc * sb * ca - cc * sa;
  R(2, 0) = -sb;
  R(2, 1) = cb * sa;
  R(2, 2) = cb * ca;
  return R;
}

/// Pose from (x, y, z, rx, ry, rz): translation (x, y, z), rotation Rz(rz)·Ry(ry)·Rx(rx)·R0.
template <typename T>
Isometry3<T> poseFromIncrement(const T* p, const Eigen::Matrix3d& R0) {
  Isometry3<T> X = Isometry3<T>::Identity();
  X.linear() = rotZYX(p[3], p[4], p[5]) * R0.cast<T>();
  X.translation() << p[0], p[1], p[2];
  return X;
}

Pose poseFromIncrementD(const double* p, const Eigen::Matrix3d& R0) {
  Pose out = Pose::Identity();
  out.matrix() = poseFromIncrement<double>(p, R0).matrix();
  return out;
}

/// Residuals of one group of corners in one sample: the 4 corners of a marker, or one corner of a
/// board (MapObservation::corners_per_id); 2 per corner.
struct MarkerResidual {
  const RobotModel* model;
  Eigen::VectorXd q;
  Eigen::Matrix3d R0_ee, R0_map;
  LensModel lens;
  std::array<double, kMaxLensCoefficients> dist;
  std::array<Eigen::Vector3d, 4> map_p;
  std::array<Eigen::Vector2d, 4> q_px;
  double weight = 1;  // 1 / σ_px
  int corners = 4;    // corners used of map_p / q_px (1..4)

  template <typename T>
  bool operator()(T const* const* p, T* r) const {
    std::vector<T> q_t(static_cast<std::size_t>(q.size()));
    for (Eigen::Index i = 0; i < q.size(); ++i) q_t[static_cast<std::size_t>(i)] = T(q(i)) + p[4][i];
    const Isometry3<T> base_T_ee = model->base_T_0.cast<T>() * dhChainTransform<T, T>(*model, p[0], q_t.data());
    const Isometry3<T> ee_T_cam = poseFromIncrement(p[1], R0_ee);
    const Isometry3<T> base_T_map = poseFromIncrement(p[2], R0_map);
    const Isometry3<T> cam_T_map = (base_T_ee * ee_T_cam).inverse(Eigen::Isometry) * base_T_map;
    T dist_t[kMaxLensCoefficients];
    for (int k = 0; k < kMaxLensCoefficients; ++k) dist_t[k] = T(dist[static_cast<std::size_t>(k)]);
    for (int j = 0; j < corners; ++j) {
      const Eigen::Matrix<T, 3, 1> cam_p = cam_T_map * map_p[j].cast<T>();
      if (!(cam_p(2) > T(1e-9))) return false;
      T px[2];
      projectToPixel(lens, p[3], dist_t, cam_p.data(), px);
      r[2 * j] = (px[0] - T(q_px[j].x())) * weight;
      r[2 * j + 1] = (px[1] - T(q_px[j].y())) * weight;
    }
    return true;
  }
};

/// Prior on one sample's joint corrections: r = δq / σ_q.
class JointPrior : public ceres::CostFunction {
 public:
  JointPrior(int n, double weight) : weight_(weight) {
    set_num_residuals(n);
    mutable_parameter_block_sizes()->push_back(n);
  }
  bool Evaluate(double const* const* p, double* r, double** J) const override {
    const int n = num_residuals();
    for (int i = 0; i < n; ++i) r[i] = weight_ * p[0][i];
    if (J && J[0]) {
      for (int i = 0; i < n * n; ++i) J[0][i] = 0;
      for (int i = 0; i < n; ++i) J[0][i * n + i] = weight_;
    }
    return true;
  }

 private:
  double weight_;
};

/// The parameter vectors, the cost functions, and their evaluation.
struct ResidualModel {
  const RobotModel* model = nullptr;
  std::vector<double> dh;  // 4n
  double ee[kPoseSize] = {0};
  double map[kPoseSize] = {0};
  double intr[kIntrSize] = {0};
  Eigen::Matrix3d R0_ee = Eigen::Matrix3d::Identity(), R0_map = Eigen::Matrix3d::Identity();
  // Joint corrections (rad) of every sample in one array, sample s at dq[s * dof]: so the blocks'
  // addresses, by which Ceres orders the Schur elimination within a group (and so the order of its
  // sums), follow the sample order and not the heap's history — with one vector per sample, `run`
  // (after multi-threaded stages) gave other digits than `identify` on the same input (issue 11).
  std::vector<double> dq;
  std::size_t dof = 0;
  double* dqBlock(std::size_t sample) { return dq.data() + sample * dof; }
  std::size_t sampleCount() const { return dof ? dq.size() / dof : 0; }
  double weight = 1;  // 1 / σ_px
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  std::vector<std::size_t> cost_sample;  // sample index of each cost
  std::vector<Eigen::Index> cost_row;    // first residual row of each cost (2 per corner), and the total last

  std::size_t n_dh() const { return dh.size(); }
  std::size_t n_params() const { return dh.size() + 2 * kPoseSize + kIntrSize; }
  std::vector<double*> blocks(std::size_t sample) { return {dh.data(), ee, map, intr, dqBlock(sample)}; }

  void init(const RobotModel& m, const CameraModel& cam, const Pose& ee_T_cam, const Pose& base_T_map,
            const std::vector<IdentificationSample>& samples, double w = 1.0) {
    model = &m;
    weight = w;
    dof = static_cast<std::size_t>(m.dof());
    dq.assign(samples.size() * dof, 0.0);
    dh = m.dhParameters();
    R0_ee = ee_T_cam.linear();
    R0_map = base_T_map.linear();
    for (int k = 0; k < 3; ++k) {
      ee[k] = ee_T_cam.translation()(k);
      map[k] = base_T_map.translation()(k);
      ee[k + 3] = map[k + 3] = 0;
    }
    const auto K = cam.intrinsics();
    std::copy(K.begin(), K.end(), intr);
    cost_row.assign(1, 0);
    for (std::size_t s = 0; s < samples.size(); ++s) {
      const auto& obs = samples[s].observation;
      const int g = static_cast<int>(obs.corners_per_id);
      for (std::size_t m0 = 0; m0 + static_cast<std::size_t>(g) <= obs.q_px.size(); m0 += static_cast<std::size_t>(g)) {
        auto* f = new MarkerResidual{&m, samples[s].q, R0_ee, R0_map, cam.lens, cam.dist, {}, {}, weight, g};
        for (int j = 0; j < g; ++j) {
          f->map_p[static_cast<std::size_t>(j)] = obs.map_p[m0 + static_cast<std::size_t>(j)];
          f->q_px[static_cast<std::size_t>(j)] = obs.q_px[m0 + static_cast<std::size_t>(j)];
        }
        auto* cost = new ceres::DynamicAutoDiffCostFunction<MarkerResidual, 16>(f);
        cost->AddParameterBlock(static_cast<int>(dh.size()));
        cost->AddParameterBlock(kPoseSize);
        cost->AddParameterBlock(kPoseSize);
        cost->AddParameterBlock(kIntrSize);
        cost->AddParameterBlock(m.dof());
        cost->SetNumResiduals(2 * g);
        costs.emplace_back(cost);
        cost_sample.push_back(s);
        cost_row.push_back(cost_row.back() + 2 * g);
      }
    }
  }

  /// Residuals (weighted) and optionally the Jacobians (weighted, unscaled): J over the model
  /// parameters (all columns) and Jq over each row's own joint corrections (n columns).
  bool evaluate(Eigen::VectorXd* r, Eigen::MatrixXd* J, Eigen::MatrixXd* Jq = nullptr) {
    const std::size_t m = static_cast<std::size_t>(cost_row.back());
    const int n = model->dof();
    r->resize(static_cast<Eigen::Index>(m));
    if (J) J->setZero(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(n_params()));
    if (Jq) Jq->setZero(static_cast<Eigen::Index>(m), n);
    const int sizes[5] = {static_cast<int>(dh.size()), kPoseSize, kPoseSize, kIntrSize, n};
    std::vector<std::vector<double>> jac(5);
    for (int k = 0; k < 5; ++k) jac[k].resize(8 * sizes[k]);
    double* jp[5] = {jac[0].data(), jac[1].data(), jac[2].data(), jac[3].data(), jac[4].data()};
    for (std::size_t c = 0; c < costs.size(); ++c) {
      double res[8];
      std::vector<double*> b = blocks(cost_sample[c]);
      if (!costs[c]->Evaluate(b.data(), res, (J || Jq) ? jp : nullptr)) return false;
      const Eigen::Index row0 = cost_row[c];
      const int rows = static_cast<int>(cost_row[c + 1] - row0);
      for (int i = 0; i < rows; ++i) (*r)(row0 + i) = res[i];
      if (J) {
        int col0 = 0;
        for (int k = 0; k < 4; ++k) {
          for (int i = 0; i < rows; ++i)
            for (int j = 0; j < sizes[k]; ++j) (*J)(row0 + i, col0 + j) = jac[k][i * sizes[k] + j];
          col0 += sizes[k];
        }
      }
      if (Jq) {
        for (int i = 0; i < rows; ++i)
          for (int j = 0; j < n; ++j) (*Jq)(row0 + i, j) = jac[4][i * n + j];
      }
    }
    return true;
  }

  /// All parameters in table order: DH, ee_T_cam increments, base_T_map increments, intrinsics.
  std::vector<double> values() const {
    std::vector<double> v = dh;
    v.insert(v.end(), ee, ee + kPoseSize);
    v.insert(v.end(), map, map + kPoseSize);
    v.insert(v.end(), intr, intr + kIntrSize);
    return v;
  }
  Pose eeTCam() const { return poseFromIncrementD(ee, R0_ee); }
  Pose baseTMap() const { return poseFromIncrementD(map, R0_map); }
};

std::vector<std::string> parameterNames(const RobotModel& m) {
  std::vector<std::string> names;
  for (int i = 0; i < m.dof(); ++i) {
    const std::string j = m.joints[i].name.empty() ? "q" + std::to_string(i + 1) : m.joints[i].name;
    for (const char* p : {".theta_offset", ".b", ".a", ".alpha"}) names.push_back(j + p);
  }
  for (const char* g : {"ee_T_cam", "base_T_map"})
    for (const char* p : {".x", ".y", ".z", ".rx", ".ry", ".rz"}) names.push_back(std::string(g) + p);
  for (const char* p : {"fx", "fy", "cx", "cy"}) names.push_back(p);
  return names;
}

std::vector<double> parameterScales(const RobotModel& m) {
  std::vector<double> s;
  for (int i = 0; i < m.dof(); ++i) {
    const bool rev = m.joints[i].type == JointType::kRevolute;
    (void)rev;
    s.insert(s.end(), {kAngleScale, kLengthScale, kLengthScale, kAngleScale});
  }
  for (int g = 0; g < 2; ++g)
    s.insert(s.end(), {kLengthScale, kLengthScale, kLengthScale, kAngleScale, kAngleScale, kAngleScale});
  s.insert(s.end(), {kPixelScale, kPixelScale, kPixelScale, kPixelScale});
  return s;
}

std::vector<std::string> parameterUnits(const RobotModel& m) {
  std::vector<std::string> u;
  for (int i = 0; i < m.dof(); ++i) u.insert(u.end(), {"rad", "m", "m", "rad"});
  for (int g = 0; g < 2; ++g) u.insert(u.end(), {"m", "m", "m", "rad", "rad", "rad"});
  u.insert(u.end(), {"px", "px", "px", "px"});
  return u;
}

Eigen::MatrixXd scaleColumns(Eigen::MatrixXd J, const std::vector<double>& scales) {
  for (Eigen::Index c = 0; c < J.cols(); ++c) J.col(c) *= scales[static_cast<std::size_t>(c)];
  return J;
}

void checkSamples(const RobotModel& model, const std::vector<IdentificationSample>& samples) {
  for (const auto& s : samples) {
    if (s.q.size() != model.dof()) {
      throw InputError("sample '" + s.name + "': expected " + std::to_string(model.dof()) +
                       " joint values for robot '" + model.name + "', got " + std::to_string(s.q.size()));
    }
    if (!s.q.allFinite()) throw InputError("sample '" + s.name + "': non-finite joint value");
    const std::size_t g = s.observation.corners_per_id;
    if (g < 1 || g > 4) {
      throw InputError("sample '" + s.name + "': corners per id must be 1 to 4, got " + std::to_string(g));
    }
    if (s.observation.q_px.empty() || s.observation.q_px.size() % g != 0 ||
        s.observation.map_p.size() != s.observation.q_px.size()) {
      throw InputError("sample '" + s.name + "': expected target corners in groups of " + std::to_string(g) + ", got " +
                       std::to_string(s.observation.q_px.size()));
    }
  }
}

/// "+0.69·a −0.66·b +0.23·c": the components of a unit vector above 0.15 (at most 5).
std::string describeDirection(const Eigen::VectorXd& v, const std::vector<std::string>& names) {
  std::vector<Eigen::Index> idx(static_cast<std::size_t>(v.size()));
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](Eigen::Index a, Eigen::Index b) { return std::abs(v(a)) > std::abs(v(b)); });
  std::ostringstream os;
  os.precision(2);
  for (std::size_t k = 0; k < std::min<std::size_t>(5, idx.size()); ++k) {
    if (k > 0 && std::abs(v(idx[k])) < 0.15) break;
    if (k) os << " ";
    os << (v(idx[k]) >= 0 ? "+" : "") << v(idx[k]) << "·" << names[static_cast<std::size_t>(idx[k])];
  }
  return os.str();
}

}  // namespace

RobustLoss parseRobustLoss(const std::string& name, const std::string& what) {
  if (name == "none") return RobustLoss::kNone;
  if (name == "huber") return RobustLoss::kHuber;
  if (name == "cauchy") return RobustLoss::kCauchy;
  throw InputError(what + ": expected 'none', 'huber' or 'cauchy', got '" + name + "'");
}

bool IdentificationOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& e) {
    if (error) *error = e;
    return false;
  };
  if (!(loss_scale_px > 0) || !std::isfinite(loss_scale_px)) return fail("loss_scale_px must be > 0");
  if (!(rank_tolerance > 0 && rank_tolerance < 1)) return fail("rank_tolerance must be in (0, 1)");
  if (!(target_length_m > 0) || !(target_angle_rad > 0) || !(target_px > 0))
    return fail("accuracy targets must be > 0");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (threads < 1) return fail("threads must be >= 1");
  return true;
}

std::size_t minimumSamples(std::size_t unknowns) { return (2 * unknowns + 5) / 6; }

std::vector<std::size_t> identificationPriority(std::size_t n_joints) {
  const std::size_t n_dh = 4 * n_joints;
  std::vector<std::size_t> order;
  for (std::size_t k = 0; k < 6; ++k) order.push_back(n_dh + 6 + k);   // base_T_map
  for (std::size_t k = 0; k < 6; ++k) order.push_back(n_dh + k);       // ee_T_cam
  for (std::size_t k = 0; k < 4; ++k) order.push_back(n_dh + 12 + k);  // intrinsics
  for (std::size_t k = 0; k < n_dh; ++k) order.push_back(k);           // DH, joint by joint
  return order;
}

IdentifiabilityAnalysis analyseIdentifiability(const Eigen::MatrixXd& J, const std::vector<std::string>& names,
                                               double tol, const std::vector<bool>& excluded,
                                               const std::vector<std::size_t>& order_in) {
  const std::size_t n = static_cast<std::size_t>(J.cols());
  std::vector<std::size_t> order = order_in;
  if (order.empty()) {
    order.resize(n);
    std::iota(order.begin(), order.end(), 0);
  }
  IdentifiabilityAnalysis a;
  a.identifiable.assign(n, false);
  a.absorbed_into.assign(n, "");
  Eigen::MatrixXd Q(J.rows(), 0);
  std::vector<std::size_t> kept;
  for (std::size_t c : order) {
    if (!excluded.empty() && excluded[c]) continue;
    const Eigen::VectorXd col = J.col(static_cast<Eigen::Index>(c));
    const double norm = col.norm();
    if (norm <= 0) {
      a.absorbed_into[c] = "(no effect on the residuals)";
      continue;
    }
    Eigen::VectorXd res = col;
    for (int pass = 0; pass < 2; ++pass) res -= Q * (Q.transpose() * res);  // re-orthogonalised
    if (res.norm() > tol * norm) {
      Q.conservativeResize(Eigen::NoChange, Q.cols() + 1);
      Q.col(Q.cols() - 1) = res / res.norm();
      kept.push_back(c);
      a.identifiable[c] = true;
      continue;
    }
    // Which kept parameters absorb it: least-squares fit of its column by theirs.
    Eigen::MatrixXd Jk(J.rows(), static_cast<Eigen::Index>(kept.size()));
    for (std::size_t k = 0; k < kept.size(); ++k)
      Jk.col(static_cast<Eigen::Index>(k)) = J.col(static_cast<Eigen::Index>(kept[k]));
    const Eigen::VectorXd w = Jk.colPivHouseholderQr().solve(col);
    std::vector<std::size_t> idx(kept.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(), [&](std::size_t x, std::size_t y) { return std::abs(w(x)) > std::abs(w(y)); });
    std::ostringstream os;
    os.precision(3);
    const double wmax = idx.empty() ? 0 : std::abs(w(idx[0]));
    int shown = 0;
    for (std::size_t k : idx) {
      if (shown == 4 || std::abs(w(k)) < 0.1 * wmax) break;
      if (shown++) os << ", ";
      os << names[kept[k]] << " (" << w(k) << ")";
    }
    a.absorbed_into[c] = os.str();
  }
  return a;
}

namespace {

// Condition number, O1 and the weakest direction from the singular values (descending) of the
// scaled Jacobian and the unit vector of the smallest one.
Observability observabilityFromSpectrum(const Eigen::VectorXd& singular_values, const Eigen::VectorXd& weakest,
                                        const std::vector<std::string>& names, std::size_t samples) {
  Observability o;
  o.singular_values = singular_values;
  const Eigen::Index L = singular_values.size();
  const double smin = singular_values(L - 1);
  o.condition_number = smin > 0 ? singular_values(0) / smin : std::numeric_limits<double>::infinity();
  double log_sum = 0;
  for (Eigen::Index i = 0; i < L; ++i) log_sum += std::log(std::max(singular_values(i), 1e-300));
  o.o1 = std::exp(log_sum / static_cast<double>(L)) / std::sqrt(static_cast<double>(std::max<std::size_t>(1, samples)));
  std::vector<Eigen::Index> idx(static_cast<std::size_t>(weakest.size()));
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(),
            [&](Eigen::Index a, Eigen::Index b) { return std::abs(weakest(a)) > std::abs(weakest(b)); });
  std::ostringstream os;
  os.precision(2);
  for (std::size_t k = 0; k < std::min<std::size_t>(3, idx.size()); ++k) {
    if (k) os << " ";
    os << (weakest(idx[k]) >= 0 ? "+" : "") << weakest(idx[k]) << "·" << names[static_cast<std::size_t>(idx[k])];
  }
  o.weakest_direction = os.str();
  return o;
}

}  // namespace

Observability observability(const Eigen::MatrixXd& J, const std::vector<std::string>& names, std::size_t samples) {
  if (J.cols() == 0) return {};
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinV);
  const Eigen::Index L = svd.singularValues().size();
  return observabilityFromSpectrum(svd.singularValues(), svd.matrixV().col(L - 1), names, samples);
}

Eigen::MatrixXd sampleInformation(const Eigen::MatrixXd& Jm, const Eigen::MatrixXd& Jq, double pixel_sigma,
                                  double joint_sigma) {
  const double w2 = 1.0 / (pixel_sigma * pixel_sigma);
  Eigen::MatrixXd A = Jm.transpose() * Jm * w2;
  if (joint_sigma > 0 && Jq.cols() > 0) {
    const Eigen::MatrixXd B = Jm.transpose() * Jq * w2;
    Eigen::MatrixXd C = Jq.transpose() * Jq * w2;
    C.diagonal().array() += 1.0 / (joint_sigma * joint_sigma);
    A -= B * C.ldlt().solve(B.transpose());
  }
  return A;
}

Observability observabilityFromInformation(const Eigen::MatrixXd& I, const std::vector<std::string>& names,
                                           std::size_t samples) {
  if (I.cols() == 0) return {};
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (I + I.transpose()));
  const Eigen::Index L = I.cols();
  Eigen::VectorXd singular_values(L);
  for (Eigen::Index i = 0; i < L; ++i) singular_values(i) = std::sqrt(std::max(0.0, eig.eigenvalues()(L - 1 - i)));
  return observabilityFromSpectrum(singular_values, eig.eigenvectors().col(0), names, samples);
}

Eigen::MatrixXd scaledJacobian(const RobotModel& model, const CameraModel& camera, const Pose& ee_T_cam,
                               const Pose& base_T_map, const std::vector<IdentificationSample>& samples,
                               bool with_intrinsics, std::vector<std::string>* parameter_names,
                               Eigen::MatrixXd* J_joints) {
  if (!model.isDh()) {
    throw InputError(
        "identification: '" + model.name +
        "' is a joint-origin (URDF) chain; identification takes a DH robot (robot YAML or preset) for now");
  }
  ResidualModel rm;
  rm.init(model, camera, ee_T_cam, base_T_map, samples);
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  if (!rm.evaluate(&r, &J, J_joints)) throw InputError("scaledJacobian: a map corner is behind the camera");
  J = scaleColumns(J, parameterScales(model));
  if (parameter_names) *parameter_names = parameterNames(model);
  if (!with_intrinsics) {
    J.conservativeResize(Eigen::NoChange, J.cols() - kIntrSize);
    if (parameter_names) parameter_names->resize(parameter_names->size() - kIntrSize);
  }
  return J;
}

namespace {

// Parameters held at their start before the fit: the intrinsics unless refined and the user's
// fixed names (InputError listing the parameters for an unknown one); `reason` says why.
std::vector<bool> heldParameters(const std::vector<std::string>& names, const IdentificationOptions& options,
                                 std::vector<std::string>& reason) {
  std::vector<bool> excluded(names.size(), false);
  if (!options.refine_intrinsics) {
    for (std::size_t k = names.size() - kIntrSize; k < names.size(); ++k) {
      excluded[k] = true;
      reason[k] = "intrinsics not refined";
    }
  }
  for (const auto& f : options.fixed) {
    const auto it = std::find(names.begin(), names.end(), f);
    if (it == names.end()) {
      std::string all;
      for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
      throw InputError("fixed parameter '" + f + "' is not a parameter of this model (parameters: " + all + ")");
    }
    excluded[static_cast<std::size_t>(it - names.begin())] = true;
    reason[static_cast<std::size_t>(it - names.begin())] = "fixed by user";
  }
  return excluded;
}

// The fit, solved in place on rm's parameter blocks: Ceres over the estimated parameters (a subset
// manifold where a block is partly estimated) with the robust loss, and with noisy readings the
// per-sample joint corrections under their prior, eliminated first (DENSE_SCHUR).
ceres::Solver::Summary solveFit(ResidualModel& rm, const std::vector<bool>& estimated,
                                const IdentificationOptions& options, double loss_scale) {
  const bool eiv = options.joint_sigma > 0;
  const std::size_t n_dh = rm.n_dh();
  const int dof = static_cast<int>(rm.dof);
  ceres::Problem::Options popt;
  popt.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  popt.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  popt.manifold_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem cp(popt);
  for (std::size_t c = 0; c < rm.costs.size(); ++c) {
    ceres::LossFunction* loss = nullptr;
    if (options.loss == RobustLoss::kHuber) loss = new ceres::HuberLoss(loss_scale);
    if (options.loss == RobustLoss::kCauchy) loss = new ceres::CauchyLoss(loss_scale);
    cp.AddResidualBlock(rm.costs[c].get(), loss, rm.blocks(rm.cost_sample[c]));
  }
  std::vector<std::unique_ptr<ceres::CostFunction>> priors;
  for (std::size_t s = 0; s < rm.sampleCount(); ++s) {
    if (eiv) {
      priors.emplace_back(new JointPrior(dof, 1.0 / options.joint_sigma));
      cp.AddResidualBlock(priors.back().get(), nullptr, rm.dqBlock(s));
    } else {
      cp.SetParameterBlockConstant(rm.dqBlock(s));
    }
  }
  const std::size_t offsets[4] = {0, n_dh, n_dh + kPoseSize, n_dh + 2 * kPoseSize};
  const int sizes[4] = {static_cast<int>(n_dh), kPoseSize, kPoseSize, kIntrSize};
  double* model_blocks[4] = {rm.dh.data(), rm.ee, rm.map, rm.intr};
  for (int b = 0; b < 4; ++b) {
    std::vector<int> constant;
    for (int j = 0; j < sizes[b]; ++j)
      if (!estimated[offsets[b] + static_cast<std::size_t>(j)]) constant.push_back(j);
    if (static_cast<int>(constant.size()) == sizes[b]) {
      cp.SetParameterBlockConstant(model_blocks[b]);
    } else if (!constant.empty()) {
      cp.SetManifold(model_blocks[b], new ceres::SubsetManifold(sizes[b], constant));
    }
  }
  ceres::Solver::Options sopt;
  sopt.linear_solver_type = ceres::DENSE_QR;
  if (eiv) {
    sopt.linear_solver_type = ceres::DENSE_SCHUR;
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    for (std::size_t s = 0; s < rm.sampleCount(); ++s) ordering->AddElementToGroup(rm.dqBlock(s), 0);
    for (double* b : model_blocks) ordering->AddElementToGroup(b, 1);
    sopt.linear_solver_ordering = ordering;
  }
  sopt.max_num_iterations = options.max_iterations;
  sopt.num_threads = options.threads;
  sopt.function_tolerance = 1e-12;
  sopt.parameter_tolerance = 1e-12;
  sopt.gradient_tolerance = 1e-14;
  sopt.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(sopt, &cp, &summary);
  return summary;
}

// Residual count, pixel RMS and maximum, and the markers (a board's corners) beyond 3 loss scales, of
// the residuals `r` (σ units, rm.cost_row's groups).
void pixelStatistics(const ResidualModel& rm, const Eigen::VectorXd& r, const IdentificationOptions& options,
                     IdentificationResult& result) {
  const std::size_t m = static_cast<std::size_t>(r.size());
  result.residual_count = m;
  const Eigen::VectorXd r_px = r * options.pixel_sigma;
  double max_sq = 0;
  for (Eigen::Index i = 0; i + 1 < r_px.size(); i += 2)
    max_sq = std::max(max_sq, r_px(i) * r_px(i) + r_px(i + 1) * r_px(i + 1));
  result.rms_px = std::sqrt(r_px.squaredNorm() / static_cast<double>(m / 2));
  result.max_px = std::sqrt(max_sq);
  for (std::size_t c = 0; c < rm.costs.size(); ++c) {
    const Eigen::Index row0 = rm.cost_row[c], rows = rm.cost_row[c + 1] - row0;
    const double corners = static_cast<double>(rows / 2);
    if (std::sqrt(r_px.segment(row0, rows).squaredNorm() / corners) > 3 * options.loss_scale_px) {
      ++result.outlier_markers;
    }
  }
}

// The robust loss's weights at the solution (IRLS: ρ'(s) of each marker's squared residual s) applied
// to the residuals and both Jacobians: a marker the loss down-weights must not inflate s² nor add
// information (as Ceres' own covariance does with a loss function).
void applyRobustWeights(const ResidualModel& rm, const Eigen::VectorXd& r, const IdentificationOptions& options,
                        double loss_scale, Eigen::VectorXd& r_w, Eigen::MatrixXd& Je, Eigen::MatrixXd& Jq) {
  for (std::size_t c = 0; c < rm.costs.size(); ++c) {
    const Eigen::Index row0 = rm.cost_row[c], rows = rm.cost_row[c + 1] - row0;
    const double sq = r.segment(row0, rows).squaredNorm();
    const double a2 = loss_scale * loss_scale;
    double w = 1;
    if (options.loss == RobustLoss::kHuber && sq > a2) w = loss_scale / std::sqrt(sq);
    if (options.loss == RobustLoss::kCauchy) w = 1.0 / (1.0 + sq / a2);
    const double sw = std::sqrt(w);
    r_w.segment(row0, rows) *= sw;
    Je.middleRows(row0, rows) *= sw;
    Jq.middleRows(row0, rows) *= sw;
  }
}

// Marginal information of the model parameters, sample by sample (Schur complement of the joint
// corrections; joint_sigma 0 = exact readings). Je, Jq are already weighted by 1/σ_px.
Eigen::MatrixXd marginalInformation(const ResidualModel& rm, const Eigen::MatrixXd& Je, const Eigen::MatrixXd& Jq,
                                    double joint_sigma) {
  Eigen::MatrixXd info = Eigen::MatrixXd::Zero(Je.cols(), Je.cols());
  std::size_t c = 0;
  while (c < rm.costs.size()) {
    std::size_t e = c;
    while (e < rm.costs.size() && rm.cost_sample[e] == rm.cost_sample[c]) ++e;
    const Eigen::Index row0 = rm.cost_row[c], rows = rm.cost_row[e] - row0;
    info += sampleInformation(Je.middleRows(row0, rows), Jq.middleRows(row0, rows), 1.0, joint_sigma);
    c = e;
  }
  return info;
}

// The covariance in SI units and the local parametrisation (rotation vectors on the left): the
// increments (a, b, c) of R = Rz(c)·Ry(b)·Rx(a)·R0 have the left angular rate
// ω = E·(ȧ, ḃ, ċ), E = [Rz(c)Ry(b)e_x, Rz(c)e_y, e_z].
Eigen::MatrixXd covarianceInSiUnits(const Eigen::MatrixXd& cov, const ResidualModel& rm,
                                    const std::vector<std::size_t>& est_idx, const std::vector<double>& scales) {
  const Eigen::Index L = static_cast<Eigen::Index>(est_idx.size());
  const std::size_t n_dh = rm.n_dh();
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(L, L);
  for (Eigen::Index k = 0; k < L; ++k) T(k, k) = scales[est_idx[static_cast<std::size_t>(k)]];
  for (int g = 0; g < 2; ++g) {
    const double* inc = g == 0 ? rm.ee : rm.map;
    const std::size_t first = n_dh + static_cast<std::size_t>(g * kPoseSize) + 3;
    const Eigen::Matrix3d Rz = Eigen::AngleAxisd(inc[5], Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Matrix3d Ry = Eigen::AngleAxisd(inc[4], Eigen::Vector3d::UnitY()).toRotationMatrix();
    Eigen::Matrix3d E;
    E.col(0) = Rz * Ry * Eigen::Vector3d::UnitX();
    E.col(1) = Rz * Eigen::Vector3d::UnitY();
    E.col(2) = Eigen::Vector3d::UnitZ();
    // Rows/columns of the estimated rotation components of this pose (all or none in practice;
    // a user-fixed component keeps its row of E only where its partners are estimated).
    for (int i = 0; i < 3; ++i) {
      const auto ri = std::find(est_idx.begin(), est_idx.end(), first + static_cast<std::size_t>(i));
      if (ri == est_idx.end()) continue;
      for (int j = 0; j < 3; ++j) {
        const auto cj = std::find(est_idx.begin(), est_idx.end(), first + static_cast<std::size_t>(j));
        if (cj == est_idx.end()) continue;
        T(ri - est_idx.begin(), cj - est_idx.begin()) = E(i, j) * kAngleScale;
      }
    }
  }
  return T * cov * T.transpose();
}

// The weakly identifiable combinations: eigenvectors of the covariance in target units with 3σ > 1,
// weakest first, appended to `out`; returns them as columns scaled by their σ (for the parameter
// that each weak combination carries most).
Eigen::MatrixXd weakDirections(const Eigen::MatrixXd& covariance, const std::vector<std::size_t>& est_idx,
                               const std::vector<double>& targets, const std::vector<std::string>& est_names,
                               std::vector<WeakDirection>& out) {
  const Eigen::Index L = static_cast<Eigen::Index>(est_idx.size());
  Eigen::MatrixXd weak_v(L, 0);
  Eigen::VectorXd d(L);
  for (Eigen::Index k = 0; k < L; ++k) d(k) = 1.0 / targets[est_idx[static_cast<std::size_t>(k)]];
  const Eigen::MatrixXd Ct = d.asDiagonal() * covariance * d.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (Ct + Ct.transpose()));
  for (Eigen::Index k = L - 1; k >= 0; --k) {
    const double sig = std::sqrt(std::max(0.0, es.eigenvalues()(k)));
    if (3 * sig <= 1) break;
    WeakDirection w;
    w.sigma_target = sig;
    w.direction = es.eigenvectors().col(k);
    const Eigen::Index big = [&] {
      Eigen::Index i;
      w.direction.cwiseAbs().maxCoeff(&i);
      return i;
    }();
    if (w.direction(big) < 0) w.direction = -w.direction;
    w.description = describeDirection(w.direction, est_names);
    out.push_back(w);
    weak_v.conservativeResize(Eigen::NoChange, weak_v.cols() + 1);
    weak_v.col(weak_v.cols() - 1) = w.direction * sig;
  }
  return weak_v;
}

}  // namespace

namespace {

// The model, options and sample count identification takes (InputError naming what is wrong).
void checkIdentificationInputs(const IdentificationProblem& problem, const IdentificationOptions& options) {
  std::string err;
  if (!options.IsValid(&err)) throw InputError("identification options: " + err);
  problem.nominal.validate("robot model");
  const RobotModel& model = problem.nominal;
  if (!model.isDh()) {
    throw InputError(
        "identification: '" + model.name +
        "' is a joint-origin (URDF) chain; identification takes a DH robot (robot YAML or preset) for now");
  }
  checkSamples(problem.nominal, problem.samples);
  const std::size_t P = parameterNames(problem.nominal).size() - (options.refine_intrinsics ? 0 : kIntrSize);
  const std::size_t needed = minimumSamples(P);
  if (problem.samples.size() < needed) {
    throw InputError(
        "too few samples: " + std::to_string(problem.samples.size()) + " given, at least " + std::to_string(needed) +
        " needed for " + std::to_string(P) +
        " unknowns (each image fixes at most 6 pose degrees of freedom; armcal asks for twice the unknowns)");
  }
}

// The parameters' names, scales (the unit each is estimated in) and SI units, in table order.
struct ParameterList {
  std::vector<std::string> names;
  std::vector<double> scales;
  std::vector<std::string> units;
};

ParameterList parameterList(const RobotModel& model) {
  return {parameterNames(model), parameterScales(model), parameterUnits(model)};
}

// Which parameters the fit estimates: those not held (intrinsics unless refined, the user's fixed
// names) and structurally identifiable at the starting point (Jacobian J there); `reason` says why
// each other one is not.
struct ParameterSelection {
  std::vector<bool> estimated;
  std::vector<std::string> reason;
  IdentifiabilityAnalysis analysis;
};

ParameterSelection selectParameters(const ParameterList& par, const Eigen::MatrixXd& J,
                                    const IdentificationOptions& options, int dof) {
  ParameterSelection sel;
  const std::size_t n = par.names.size();
  sel.reason.resize(n);
  const std::vector<bool> excluded = heldParameters(par.names, options, sel.reason);
  sel.analysis = analyseIdentifiability(scaleColumns(J, par.scales), par.names, options.rank_tolerance, excluded,
                                        identificationPriority(dof));
  sel.estimated.assign(n, false);
  for (std::size_t k = 0; k < n; ++k) {
    sel.estimated[k] = !excluded[k] && sel.analysis.identifiable[k];
    if (!excluded[k] && !sel.analysis.identifiable[k]) sel.reason[k] = "unidentifiable";
  }
  return sel;
}

// The fitted model, hand-eye, map pose and intrinsics of `rm` into `result`.
void storeFit(const IdentificationProblem& problem, const ResidualModel& rm, IdentificationResult& result) {
  result.model = problem.nominal;
  result.model.setDhParameters(rm.dh);
  result.ee_T_cam = rm.eeTCam();
  result.base_T_map = rm.baseTMap();
  result.camera = problem.camera;
  result.camera.fx = rm.intr[0];
  result.camera.fy = rm.intr[1];
  result.camera.cx = rm.intr[2];
  result.camera.cy = rm.intr[3];
}

// The covariance of the estimated parameters at the solution (scaled units, estimated order) with
// what it is made from: the robust-weighted residuals r_w and the estimated columns.
struct FitCovariance {
  std::vector<std::size_t> est_idx;
  std::vector<std::string> est_names;
  Eigen::VectorXd r_w;
  Eigen::MatrixXd cov;
};

// s²·info⁻¹ with the marginal information of the estimated parameters (joint corrections
// eliminated) and s² = χ²/(m − L) (the δq and their priors cancel out); sets the result's
// estimated count, observability and SI covariance.
FitCovariance fitCovariance(const ResidualModel& rm, const Eigen::VectorXd& r, const Eigen::MatrixXd& J,
                            Eigen::MatrixXd Jq, const std::vector<bool>& estimated, const ParameterList& par,
                            const IdentificationOptions& options, double loss_scale, std::size_t samples,
                            IdentificationResult& result) {
  const bool eiv = options.joint_sigma > 0;
  const std::size_t m = result.residual_count;
  double prior_sq = 0;
  for (double v : rm.dq) prior_sq += eiv ? (v / options.joint_sigma) * (v / options.joint_sigma) : 0.0;
  FitCovariance fc;
  for (std::size_t k = 0; k < par.names.size(); ++k)
    if (estimated[k]) fc.est_idx.push_back(k);
  result.estimated_count = fc.est_idx.size();
  const Eigen::Index L = static_cast<Eigen::Index>(fc.est_idx.size());
  Eigen::MatrixXd Je(J.rows(), L);
  for (std::size_t k = 0; k < fc.est_idx.size(); ++k) {
    Je.col(static_cast<Eigen::Index>(k)) = J.col(static_cast<Eigen::Index>(fc.est_idx[k])) * par.scales[fc.est_idx[k]];
    fc.est_names.push_back(par.names[fc.est_idx[k]]);
  }
  fc.r_w = r;
  applyRobustWeights(rm, r, options, loss_scale, fc.r_w, Je, Jq);
  const Eigen::MatrixXd info = marginalInformation(rm, Je, Jq, eiv ? options.joint_sigma : 0.0);
  result.observability = observabilityFromInformation(info, fc.est_names, samples);
  const double dof = static_cast<double>(m) - static_cast<double>(L);
  const double s2 = dof > 0 ? (fc.r_w.squaredNorm() + prior_sq) / dof : 0;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (info + info.transpose()));
  Eigen::VectorXd inv = eig.eigenvalues();
  for (Eigen::Index i = 0; i < inv.size(); ++i) inv(i) = inv(i) > 0 ? 1.0 / inv(i) : 0;
  fc.cov = eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose() * s2;
  // The covariance in SI units and the local parametrisation (rotation vectors on the left).
  result.covariance = covarianceInSiUnits(fc.cov, rm, fc.est_idx, par.scales);
  result.covariance_names = fc.est_names;
  return fc;
}

// Each parameter's accuracy target, by its unit.
std::vector<double> parameterTargets(const ParameterList& par, const IdentificationOptions& options) {
  std::vector<double> targets(par.names.size());
  for (std::size_t k = 0; k < par.names.size(); ++k) {
    targets[k] = par.units[k] == "m"     ? options.target_length_m
                 : par.units[k] == "rad" ? options.target_angle_rad
                                         : options.target_px;
  }
  return targets;
}

// The parameter table: start and estimate in SI (pose rotations as increments about the frame
// axes), σ and target for the estimated ones (with the weak combination that carries most of a
// missed target's variance), what absorbed each unidentifiable one. Intrinsics only when refined.
std::vector<IdentifiedParameter> parameterTable(const ParameterList& par, const std::vector<double>& start,
                                                const std::vector<double>& value, const ParameterSelection& sel,
                                                const std::vector<double>& targets, const Eigen::MatrixXd& cov,
                                                const Eigen::MatrixXd& weak_v, const IdentificationOptions& options) {
  std::vector<IdentifiedParameter> table;
  std::size_t e = 0;
  for (std::size_t k = 0; k < par.names.size(); ++k) {
    if (!options.refine_intrinsics && k >= par.names.size() - kIntrSize) break;
    IdentifiedParameter p;
    p.name = par.names[k];
    p.unit = par.units[k];
    p.start = start[k];
    p.estimate = value[k];
    p.estimated = sel.estimated[k];
    p.reason = sel.reason[k];
    p.target = targets[k];
    if (sel.estimated[k]) {
      p.sigma =
          std::sqrt(std::max(0.0, cov(static_cast<Eigen::Index>(e), static_cast<Eigen::Index>(e)))) * par.scales[k];
      p.within_target = 3 * p.sigma <= p.target;
      if (!p.within_target && weak_v.cols() > 0) {
        Eigen::Index w;
        weak_v.row(static_cast<Eigen::Index>(e)).cwiseAbs().maxCoeff(&w);
        p.weak_direction = static_cast<int>(w);
      }
      ++e;
    } else {
      p.absorbed_into = sel.analysis.absorbed_into[k];
    }
    table.push_back(p);
  }
  return table;
}

// With noisy readings the joint prior's σ_q is known but the pixels' σ is a guess; a wrong guess
// mis-weights pixels against readings, and no single scale s² can fix both. So the pixel σ is
// estimated from the (robust-weighted) pixel residuals, σ̂² = Σr² / (m − L − N·n); returns σ̂ when
// the problem should be solved once more with it (it differs from the guess by more than 25 %),
// else 0.
double refitPixelSigma(const IdentificationProblem& problem, const IdentificationOptions& options,
                       const IdentificationResult& result, const FitCovariance& fc) {
  if (!(options.joint_sigma > 0 && options.estimate_pixel_sigma)) return 0;
  const double pixel_dof =
      static_cast<double>(result.residual_count) - static_cast<double>(fc.est_idx.size()) -
      static_cast<double>(problem.samples.size() * static_cast<std::size_t>(problem.nominal.dof()));
  const double sigma_hat = pixel_dof > 0 ? std::sqrt(fc.r_w.squaredNorm() / pixel_dof) * options.pixel_sigma : 0;
  return sigma_hat > 0 && std::abs(sigma_hat / options.pixel_sigma - 1) > 0.25 ? sigma_hat : 0;
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

IdentificationResult identifyKinematics(const IdentificationProblem& problem, const IdentificationOptions& options) {
  checkIdentificationInputs(problem, options);
  const auto t0 = std::chrono::steady_clock::now();
  const ParameterList par = parameterList(problem.nominal);
  ResidualModel rm;
  rm.init(problem.nominal, problem.camera, problem.ee_T_cam, problem.base_T_map, problem.samples,
          1.0 / options.pixel_sigma);
  Eigen::VectorXd r;
  Eigen::MatrixXd J, Jq;
  if (!rm.evaluate(&r, &J)) {
    throw InputError(
        "identification: at the starting point a map corner is behind the camera; check the "
        "hand-eye initialisation (ee_T_cam, base_T_map)");
  }
  IdentificationResult result;
  result.initial_rms_px = std::sqrt(r.squaredNorm() / static_cast<double>(r.size() / 2)) * options.pixel_sigma;
  const ParameterSelection sel = selectParameters(par, J, options, problem.nominal.dof());
  const std::vector<double> start = rm.values();

  const double loss_scale = options.loss_scale_px / options.pixel_sigma;  // residuals are in σ units
  const ceres::Solver::Summary summary = solveFit(rm, sel.estimated, options, loss_scale);
  result.converged = summary.termination_type == ceres::CONVERGENCE && summary.IsSolutionUsable();
  result.message = summary.message;
  result.iterations = static_cast<int>(summary.iterations.size()) - 1;
  storeFit(problem, rm, result);
  if (!rm.evaluate(&r, &J, &Jq)) {
    result.converged = false;
    result.message += " (a map corner ended behind the camera)";
    return result;
  }
  // Pixel statistics with the joint corrections applied (what the fit explains).
  pixelStatistics(rm, r, options, result);
  const FitCovariance fc =
      fitCovariance(rm, r, J, std::move(Jq), sel.estimated, par, options, loss_scale, problem.samples.size(), result);
  // Statistical identifiability against the accuracy targets.
  const std::vector<double> targets = parameterTargets(par, options);
  const Eigen::MatrixXd weak_v =
      weakDirections(result.covariance, fc.est_idx, targets, fc.est_names, result.weak_directions);
  result.parameters = parameterTable(par, start, rm.values(), sel, targets, fc.cov, weak_v, options);
  result.pixel_sigma_used = options.pixel_sigma;
  if (const double sigma_hat = refitPixelSigma(problem, options, result, fc); sigma_hat > 0) {
    IdentificationOptions again = options;
    again.pixel_sigma = sigma_hat;
    again.estimate_pixel_sigma = false;
    IdentificationResult second = identifyKinematics(problem, again);
    second.iterations += result.iterations;
    second.initial_rms_px = result.initial_rms_px;
    second.seconds = secondsSince(t0);
    return second;
  }
  result.seconds = secondsSince(t0);
  return result;
}

Pose baseTCam(const RobotModel& model, const Eigen::VectorXd& q, const Pose& ee_T_cam) {
  return forwardKinematics(model, q) * ee_T_cam;
}

double PoseErrors::mean_position_m() const {
  return position_m.empty() ? 0 : std::accumulate(position_m.begin(), position_m.end(), 0.0) / position_m.size();
}
double PoseErrors::max_position_m() const {
  return position_m.empty() ? 0 : *std::max_element(position_m.begin(), position_m.end());
}
double PoseErrors::mean_rotation_rad() const {
  return rotation_rad.empty() ? 0
                              : std::accumulate(rotation_rad.begin(), rotation_rad.end(), 0.0) / rotation_rad.size();
}
double PoseErrors::max_rotation_rad() const {
  return rotation_rad.empty() ? 0 : *std::max_element(rotation_rad.begin(), rotation_rad.end());
}

PoseErrors predictionErrors(const RobotModel& model, const Pose& ee_T_cam, const Pose& base_T_map,
                            const std::vector<Eigen::VectorXd>& q, const std::vector<Pose>& map_T_cam_ref) {
  if (q.size() != map_T_cam_ref.size()) throw InputError("predictionErrors: list sizes differ");
  PoseErrors e;
  const Pose map_T_base = base_T_map.inverse();
  for (std::size_t i = 0; i < q.size(); ++i) {
    const Pose map_T_cam = map_T_base * baseTCam(model, q[i], ee_T_cam);
    e.position_m.push_back((map_T_cam.translation() - map_T_cam_ref[i].translation()).norm());
    e.rotation_rad.push_back(rotationAngleBetween(map_T_cam.linear(), map_T_cam_ref[i].linear()));
  }
  return e;
}

double reprojectionRms(const RobotModel& model, const CameraModel& camera, const Pose& ee_T_cam, const Pose& base_T_map,
                       const std::vector<IdentificationSample>& samples) {
  double sum = 0;
  std::size_t n = 0;
  for (const auto& s : samples) {
    const Pose cam_T_map = baseTCam(model, s.q, ee_T_cam).inverse() * base_T_map;
    for (std::size_t i = 0; i < s.observation.q_px.size(); ++i) {
      const Eigen::Vector3d cam_p = cam_T_map * s.observation.map_p[i];
      if (cam_p.z() <= 0) return std::numeric_limits<double>::infinity();
      sum += (camera.project(cam_p) - s.observation.q_px[i]).squaredNorm();
      ++n;
    }
  }
  return n ? std::sqrt(sum / static_cast<double>(n)) : 0;
}

namespace {

// Σ over the samples' corners of Σ_j σ² |∂q_px/∂q_j|² (central differences, 1e-6 rad): the squared
// pixel error the joint reading noise alone gives when predicting at the readings.
double jointNoisePixelSq(const IdentificationResult& fit, const std::vector<IdentificationSample>& samples,
                         double sigma) {
  if (!(sigma > 0)) return 0;
  constexpr double kStep = 1e-6;
  auto project = [&](const Eigen::VectorXd& q, const IdentificationSample& s, std::vector<Eigen::Vector2d>* out) {
    const Pose cam_T_map = baseTCam(fit.model, q, fit.ee_T_cam).inverse() * fit.base_T_map;
    out->clear();
    for (const auto& p : s.observation.map_p) out->push_back(fit.camera.project(cam_T_map * p));
  };
  double sum = 0;
  std::vector<Eigen::Vector2d> plus, minus;
  for (const auto& s : samples) {
    for (Eigen::Index j = 0; j < s.q.size(); ++j) {
      Eigen::VectorXd qp = s.q, qm = s.q;
      qp[j] += kStep;
      qm[j] -= kStep;
      project(qp, s, &plus);
      project(qm, s, &minus);
      for (std::size_t i = 0; i < plus.size(); ++i)
        sum += sigma * sigma * ((plus[i] - minus[i]) / (2 * kStep)).squaredNorm();
    }
  }
  return sum;
}

}  // namespace

CrossValidation crossValidate(const IdentificationProblem& problem, const IdentificationOptions& options, int folds,
                              unsigned seed) {
  if (folds < 2) throw InputError("cross-validation: need at least 2 folds, got " + std::to_string(folds));
  const std::size_t n = problem.samples.size();
  if (static_cast<std::size_t>(folds) > n) {
    throw InputError("cross-validation: " + std::to_string(folds) + " folds but only " + std::to_string(n) +
                     " samples");
  }
  std::vector<std::size_t> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  std::mt19937 rng(seed);
  std::shuffle(idx.begin(), idx.end(), rng);
  CrossValidation cv;
  cv.folds = folds;
  double sum_sq = 0, sum_pos = 0, expected_sq = 0;
  std::size_t corners = 0, held = 0;
  for (int f = 0; f < folds; ++f) {
    const std::size_t b = n * static_cast<std::size_t>(f) / static_cast<std::size_t>(folds);
    const std::size_t e = n * static_cast<std::size_t>(f + 1) / static_cast<std::size_t>(folds);
    IdentificationProblem train = problem;
    train.samples.clear();
    std::vector<IdentificationSample> test;
    for (std::size_t k = 0; k < n; ++k) ((k >= b && k < e) ? test : train.samples).push_back(problem.samples[idx[k]]);
    IdentificationResult fit;
    try {
      fit = identifyKinematics(train, options);
    } catch (const InputError&) {
      ++cv.failed_folds;
      continue;
    }
    if (!fit.converged) {
      ++cv.failed_folds;
      continue;
    }
    const double rms = reprojectionRms(fit.model, fit.camera, fit.ee_T_cam, fit.base_T_map, test);
    expected_sq += jointNoisePixelSq(fit, test, options.joint_sigma);
    double pos = 0;
    std::size_t c = 0;
    for (const auto& s : test) {
      c += s.observation.q_px.size();
      const Pose map_T_cam_vision = estimateCamTMap(s.observation, fit.camera).inverse();
      const Pose map_T_cam = fit.base_T_map.inverse() * baseTCam(fit.model, s.q, fit.ee_T_cam);
      pos += (map_T_cam.translation() - map_T_cam_vision.translation()).norm();
    }
    cv.fold_rms_px.push_back(rms);
    cv.fold_position_m.push_back(test.empty() ? 0 : pos / static_cast<double>(test.size()));
    sum_sq += rms * rms * static_cast<double>(c);
    corners += c;
    sum_pos += pos;
    held += test.size();
  }
  cv.rms_px = corners ? std::sqrt(sum_sq / static_cast<double>(corners)) : 0;
  cv.expected_rms_px = corners ? std::sqrt(expected_sq / static_cast<double>(corners)) : 0;
  cv.mean_position_m = held ? sum_pos / static_cast<double>(held) : 0;
  return cv;
}

}  // namespace armcal
