#include "armcal/calibration/pose_selection.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "armcal/calibration/identification.hpp"
#include "armcal/calibration/map_observation.hpp"
#include "armcal/core/error.hpp"

namespace armcal {

namespace {

double logDet(const Eigen::MatrixXd& A) {
  Eigen::LLT<Eigen::MatrixXd> llt(A);
  if (llt.info() != Eigen::Success) return -std::numeric_limits<double>::infinity();
  double s = 0;
  for (Eigen::Index i = 0; i < A.rows(); ++i) s += std::log(llt.matrixL()(i, i));
  return 2 * s;
}

double o1FromLogDet(double logdet, std::size_t L, std::size_t N) {
  return std::exp(logdet / (2.0 * static_cast<double>(L))) / std::sqrt(static_cast<double>(N));
}

}  // namespace

PoseSelection selectPoses(const RobotModel& model, const CameraModel& camera, const MarkerMap& map,
                          const Pose& ee_T_cam, const Pose& base_T_map, const std::vector<Eigen::VectorXd>& candidates,
                          const PoseSelectionOptions& options) {
  const std::size_t M = candidates.size();
  const std::size_t N = options.count;
  if (N < 1) throw InputError("pose selection: count must be at least 1");
  if (M < N) {
    throw InputError("pose selection: " + std::to_string(M) + " candidates, fewer than the " + std::to_string(N) +
                     " requested");
  }
  // Predicted observations and per-candidate scaled Jacobians (all unknowns but intrinsics).
  std::vector<Eigen::MatrixXd> J(M), Jq(M);
  std::vector<std::string> names;
  const std::size_t steps = M + N * (1 + static_cast<std::size_t>(std::max(options.exchange_passes, 0)));
  std::size_t step = 0;
  const auto advance = [&](const std::string& what) {
    ++step;
    if (options.progress) options.progress(step, steps, what);
  };
  for (std::size_t c = 0; c < M; ++c) {
    IdentificationSample s;
    s.name = "candidate " + std::to_string(c);
    s.q = candidates[c];
    const Pose cam_T_map = baseTCam(model, s.q, ee_T_cam).inverse() * base_T_map;
    s.observation = projectMap(map, camera, cam_T_map);
    if (s.observation.q_px.empty()) throw InputError("pose selection: " + s.name + " does not see the map");
    J[c] = scaledJacobian(model, camera, ee_T_cam, base_T_map, {s}, false, &names, &Jq[c]);
    advance("Jacobian of candidate " + std::to_string(c + 1) + " of " + std::to_string(M));
  }
  // Identifiable columns: the analysis identifyKinematics runs, on all candidates stacked.
  Eigen::Index rows = 0;
  for (const auto& j : J) rows += j.rows();
  Eigen::MatrixXd Jall(rows, J[0].cols());
  rows = 0;
  for (const auto& j : J) {
    Jall.middleRows(rows, j.rows()) = j;
    rows += j.rows();
  }
  std::vector<std::size_t> order;
  for (std::size_t k : identificationPriority(static_cast<std::size_t>(model.dof())))
    if (k < static_cast<std::size_t>(Jall.cols())) order.push_back(k);
  const IdentifiabilityAnalysis ana = analyseIdentifiability(Jall, names, options.rank_tolerance, {}, order);
  std::vector<Eigen::Index> keep;
  PoseSelection sel;
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (ana.identifiable[k]) {
      keep.push_back(static_cast<Eigen::Index>(k));
      sel.parameters.push_back(names[k]);
    }
  }
  const std::size_t L = keep.size();
  std::vector<Eigen::MatrixXd> A(M);
  Eigen::MatrixXd Amean = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(L), static_cast<Eigen::Index>(L));
  for (std::size_t c = 0; c < M; ++c) {
    Eigen::MatrixXd Jk(J[c].rows(), static_cast<Eigen::Index>(L));
    for (std::size_t k = 0; k < L; ++k) Jk.col(static_cast<Eigen::Index>(k)) = J[c].col(keep[k]);
    A[c] = sampleInformation(Jk, Jq[c], options.pixel_sigma, options.joint_sigma);
    Amean += A[c] / static_cast<double>(M);
  }
  // A tiny ridge keeps det finite while fewer than L/6 samples are chosen.
  const Eigen::MatrixXd ridge =
      Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(L), static_cast<Eigen::Index>(L)) * 1e-9 * Amean.trace();

  std::vector<bool> in(M, false);
  Eigen::MatrixXd S = ridge;
  for (std::size_t n = 0; n < N; ++n) {
    double best = -std::numeric_limits<double>::infinity();
    std::size_t best_c = M;
    for (std::size_t c = 0; c < M; ++c) {
      if (in[c]) continue;
      const double v = logDet(S + A[c]);
      if (v > best) {
        best = v;
        best_c = c;
      }
    }
    in[best_c] = true;
    sel.chosen.push_back(best_c);
    S += A[best_c];
    advance("greedy choice " + std::to_string(n + 1) + " of " + std::to_string(N));
  }
  double current = logDet(S - ridge);
  for (int pass = 0; pass < options.exchange_passes; ++pass) {
    int swaps = 0;
    for (std::size_t k = 0; k < sel.chosen.size(); ++k) {
      const std::size_t out = sel.chosen[k];
      const Eigen::MatrixXd base = S - ridge - A[out];
      double best = current;
      std::size_t best_c = M;
      for (std::size_t c = 0; c < M; ++c) {
        if (in[c]) continue;
        const double v = logDet(base + A[c]);
        if (v > best + 1e-9) {
          best = v;
          best_c = c;
        }
      }
      if (best_c < M) {
        in[out] = false;
        in[best_c] = true;
        sel.chosen[k] = best_c;
        S = base + A[best_c] + ridge;
        current = best;
        ++swaps;
      }
      advance("exchange pass " + std::to_string(pass + 1) + ", pose " + std::to_string(k + 1) + " of " +
              std::to_string(N));
    }
    sel.exchanges += swaps;
    if (swaps == 0) break;
  }
  if (options.progress && step < steps) options.progress(steps, steps, "exchange passes done");
  sel.o1 = o1FromLogDet(current, L, N);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(S - ridge);
  const double lmin = std::max(eig.eigenvalues()(0), 0.0);
  sel.condition_number = lmin > 0 ? std::sqrt(eig.eigenvalues()(eig.eigenvalues().size() - 1) / lmin)
                                  : std::numeric_limits<double>::infinity();
  // Random subsets of the same size, for comparison.
  std::mt19937 rng(options.seed);
  std::vector<std::size_t> idx(M);
  std::iota(idx.begin(), idx.end(), 0);
  double sum = 0;
  for (unsigned t = 0; t < options.random_trials; ++t) {
    std::shuffle(idx.begin(), idx.end(), rng);
    Eigen::MatrixXd R = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(L), static_cast<Eigen::Index>(L));
    for (std::size_t n = 0; n < N; ++n) R += A[idx[n]];
    const double ld = logDet(R);
    sum += std::isfinite(ld) ? o1FromLogDet(ld, L, N) : 0.0;
  }
  sel.random_o1_mean = options.random_trials ? sum / options.random_trials : 0;
  return sel;
}

}  // namespace armcal
