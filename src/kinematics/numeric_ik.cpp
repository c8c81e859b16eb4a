#include "armcal/kinematics/numeric_ik.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <random>

#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"

namespace armcal {

namespace {

using armcal::units::kPi;

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

double angleBetween(const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

struct Errors {
  double position = 0, angle = 0;
};

class Solver {
 public:
  Solver(const RobotModel& m, const NumericIkTarget& t, const NumericIkOptions& o)
      : limits(o.respect_limits), m_(m), t_(t), o_(o), data_(m), rows_(t.kind == IkTargetKind::kPosition ? 3 : 6) {}

  // Task error e (rows_) at q; fills errors.
  void error(const Pose& T, Eigen::Matrix<double, 6, 1>& e, Errors& err) const {
    e.head<3>() = t_.base_p_ee - T.translation();
    err.position = e.head<3>().norm();
    if (t_.kind == IkTargetKind::kPose) {
      const Eigen::AngleAxisd aa(t_.base_R_ee * T.linear().transpose());
      e.tail<3>() = o_.angle_weight * aa.angle() * aa.axis();
      err.angle = aa.angle();
    } else if (t_.kind == IkTargetKind::kPositionDirection) {
      const Eigen::Vector3d z = T.linear().col(2);
      e.tail<3>() = o_.angle_weight * (t_.base_v_approach - z);
      err.angle = angleBetween(z, t_.base_v_approach);
    } else {
      e.tail<3>().setZero();
      err.angle = 0;
    }
  }

  bool ok(const Errors& e) const { return e.position <= o_.position_tolerance && e.angle <= o_.angle_tolerance; }

  /// Whether descend() enforces the joint limits (the options' respect_limits by default).
  bool limits = true;

  void clamp(Eigen::VectorXd& q) const {
    if (!limits) return;
    for (int i = 0; i < q.size(); ++i) q[i] = std::clamp(q[i], m_.joints[i].q_min, m_.joints[i].q_max);
  }

  // One LM descent from q (in/out). Returns the final errors; adds to `iterations`.
  // GCC 12 reports -Warray-bounds inside Eigen's SSE packet loads for e.head(rows_).squaredNorm()
  // on a fixed 6-vector (it does not see that rows_ ≤ 6 bounds the loop): a known false positive
  // of GCC 12 with Eigen 3.4, silenced for this function only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
  Errors descend(Eigen::VectorXd& q, int& iterations) {
    const int n = m_.dof();
    Eigen::Matrix<double, 6, 1> e, e_new;
    Errors err, err_new;
    Pose T = forwardKinematicsUnchecked(m_, q.data());
    error(T, e, err);
    double cost = e.head(rows_).squaredNorm();
    double lambda = 1e-3;
    Eigen::MatrixXd A(n, n);
    Eigen::VectorXd g(n), dq(n), q_new(n);
    Eigen::Matrix<double, 6, Eigen::Dynamic> Jt(6, n);
    bool need_jacobian = true;
    for (int it = 0; it < o_.max_iterations && !ok(err); ++it) {
      ++iterations;
      if (need_jacobian) {
        const auto& J = geometricJacobian(m_, data_, q);
        Jt.topRows<3>() = J.topRows<3>();
        if (t_.kind == IkTargetKind::kPose) {
          Jt.bottomRows<3>() = o_.angle_weight * J.bottomRows<3>();
        } else if (t_.kind == IkTargetKind::kPositionDirection) {
          const Eigen::Vector3d z = data_.base_T_frame.back().linear().col(2);
          Jt.bottomRows<3>() = -o_.angle_weight * skew(z) * J.bottomRows<3>();
        }
        A = Jt.topRows(rows_).transpose() * Jt.topRows(rows_);
        g = Jt.topRows(rows_).transpose() * e.head(rows_);
        need_jacobian = false;
      }
      // Damped step; joints resting on a limit and pushed further out are frozen (active set),
      // so that a clamped joint does not stall the descent of the others.
      std::vector<bool> frozen(n, false);
      for (int pass = 0; pass <= n; ++pass) {
        Eigen::MatrixXd Ad = A;
        Eigen::VectorXd gd = g;
        Ad.diagonal().array() += lambda * (1.0 + A.diagonal().array());
        for (int i = 0; i < n; ++i) {
          if (!frozen[i]) continue;
          Ad.row(i).setZero();
          Ad.col(i).setZero();
          Ad(i, i) = 1.0;
          gd[i] = 0.0;
        }
        dq = Ad.ldlt().solve(gd);
        bool changed = false;
        if (limits) {
          for (int i = 0; i < n; ++i) {
            const DhJoint& j = m_.joints[i];
            if (!frozen[i] && ((q[i] <= j.q_min && dq[i] < 0) || (q[i] >= j.q_max && dq[i] > 0))) {
              frozen[i] = true;
              changed = true;
            }
          }
        }
        if (!changed) break;
      }
      q_new = q + dq;
      clamp(q_new);
      T = forwardKinematicsUnchecked(m_, q_new.data());
      error(T, e_new, err_new);
      const double cost_new = e_new.head(rows_).squaredNorm();
      if (cost_new < cost) {
        const bool tiny = (q_new - q).norm() < 1e-15;
        q = q_new;
        e = e_new;
        err = err_new;
        cost = cost_new;
        lambda = std::max(lambda * 0.2, 1e-12);
        need_jacobian = true;
        if (tiny) break;
      } else {
        lambda *= 8.0;
        if (lambda > 1e8) break;  // stuck in a local minimum or against a limit
      }
    }
    return err;
  }
#pragma GCC diagnostic pop

 private:
  const RobotModel& m_;
  const NumericIkTarget& t_;
  const NumericIkOptions& o_;
  RobotData data_;
  int rows_;
};

}  // namespace

NumericIkTarget NumericIkTarget::pose(const Pose& base_T_ee) {
  NumericIkTarget t;
  t.kind = IkTargetKind::kPose;
  t.base_p_ee = base_T_ee.translation();
  t.base_R_ee = base_T_ee.linear();
  t.base_v_approach = base_T_ee.linear().col(2);
  return t;
}

NumericIkTarget NumericIkTarget::position(const Eigen::Vector3d& base_p) {
  NumericIkTarget t;
  t.kind = IkTargetKind::kPosition;
  t.base_p_ee = base_p;
  return t;
}

NumericIkTarget NumericIkTarget::positionDirection(const Eigen::Vector3d& base_p, const Eigen::Vector3d& approach) {
  if (!(approach.norm() > 1e-12) || !approach.allFinite()) {
    throw InputError("approach: expected a non-zero finite direction");
  }
  NumericIkTarget t;
  t.kind = IkTargetKind::kPositionDirection;
  t.base_p_ee = base_p;
  t.base_v_approach = approach.normalized();
  return t;
}

bool NumericIkOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (max_restarts < 0) return fail("max_restarts must be >= 0");
  if (!(position_tolerance > 0) || !(angle_tolerance > 0)) return fail("tolerances must be > 0");
  if (!(angle_weight > 0) || !std::isfinite(angle_weight)) return fail("angle_weight must be > 0");
  return true;
}

NumericIkResult solveNumericIk(const RobotModel& model, const NumericIkTarget& target, const Eigen::VectorXd& q_start,
                               const NumericIkOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("numeric IK options: " + why);
  if (!target.base_p_ee.allFinite() || !target.base_R_ee.allFinite() || !target.base_v_approach.allFinite()) {
    throw InputError("numeric IK: the target has non-finite values");
  }
  const int n = model.dof();
  auto sampleRange = [&](int i, double& lo, double& hi) {
    const DhJoint& j = model.joints[i];
    const double span = j.type == JointType::kRevolute ? kPi : 1.0;
    lo = std::max(j.q_min, -span);
    hi = std::min(j.q_max, span);
    if (lo > hi) lo = hi = std::clamp(0.0, j.q_min, j.q_max);
  };
  Eigen::VectorXd q(n);
  if (q_start.size() == 0) {
    for (int i = 0; i < n; ++i) {
      double lo, hi;
      sampleRange(i, lo, hi);
      q[i] = 0.5 * (lo + hi);
    }
  } else {
    checkJointVector(model, q_start, "numeric IK start");
    q = q_start;
  }
  Solver solver(model, target, options);
  solver.clamp(q);
  std::mt19937_64 rng(options.seed);
  NumericIkResult best;
  bool have_best = false;
  int iterations = 0;
  for (int start = 0; start <= options.max_restarts; ++start) {
    if (start > 0) {
      for (int i = 0; i < n; ++i) {
        double lo, hi;
        sampleRange(i, lo, hi);
        q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
      }
    }
    // Phase 1: descend without limits (clamping stalls many descents), then move each revolute
    // joint by multiples of 2π into its limits. Phase 2, if that is not a solution inside the
    // limits: descend again from there with the limits enforced (active set).
    Errors e;
    bool conv = false;
    if (options.respect_limits) {
      solver.limits = false;
      Eigen::VectorXd q1 = q;
      e = solver.descend(q1, iterations);
      for (int i = 0; i < n; ++i) {
        const DhJoint& j = model.joints[i];
        if (j.type != JointType::kRevolute) continue;
        q1[i] = std::remainder(q1[i], 2 * kPi);
        for (double k : {-1.0, 1.0}) {
          if (q1[i] < j.q_min || q1[i] > j.q_max) {
            const double c = q1[i] + k * 2 * kPi;
            if (c >= j.q_min && c <= j.q_max) q1[i] = c;
          }
        }
      }
      conv = solver.ok(e) && jointsOutsideLimits(model, q1).empty();
      solver.limits = true;
      if (conv) {
        q = q1;
      } else {
        // Start phase 2 from the limit-clamped phase-1 end point when it got close, else from q.
        if (solver.ok(e)) q = q1;
        solver.clamp(q);
        e = solver.descend(q, iterations);
        conv = solver.ok(e);
      }
    } else {
      e = solver.descend(q, iterations);
      conv = solver.ok(e);
    }
    // Keep the best: converged first, then the smaller weighted residual.
    const double score = e.position + options.angle_weight * e.angle;
    const double best_score = best.position_error + options.angle_weight * best.angle_error;
    if (!have_best || (conv && !best.converged) || (conv == best.converged && score < best_score)) {
      best.q = q;
      best.position_error = e.position;
      best.angle_error = e.angle;
      best.converged = conv;
      have_best = true;
    }
    best.starts = start + 1;
    if (conv) break;
  }
  best.iterations = iterations;
  best.message = best.converged ? "converged"
                                : "not converged after " + std::to_string(best.starts) +
                                      " starts: best position error " + std::to_string(best.position_error) +
                                      " m, angle error " + std::to_string(best.angle_error) + " rad";
  return best;
}

}  // namespace armcal
