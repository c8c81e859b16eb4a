#include "armcal/kinematics/reactor_ik.hpp"

#include <algorithm>
#include <cmath>

#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "fast_trig.hpp"

namespace armcal {

namespace {

using armcal::units::kPi;

// a mod 2π in [−π, π] (std::remainder is a slow libm call; this is exact enough for |a| < 1e6).
double wrapPi(double a) {
  constexpr double kTwoPi = 2 * kPi;
  if (!(std::abs(a) < 1e6)) return std::remainder(a, kTwoPi);
  const double t = a / kTwoPi;
  const long k = static_cast<long>(t + (t >= 0 ? 0.5 : -0.5));
  return a - kTwoPi * static_cast<double>(k);
}

// The representative of angle `a` (mod 2π) inside [lo, hi] nearest to `ref`, or the wrapped angle
// when no representative is inside.
double fitAngle(double a, double lo, double hi, double ref) {
  a = wrapPi(a);
  double best = a;
  bool best_in = a >= lo && a <= hi;
  for (double k : {-2.0, -1.0, 1.0, 2.0}) {
    const double c = a + k * 2 * kPi;
    const bool in = c >= lo && c <= hi;
    if (in && (!best_in || std::abs(c - ref) < std::abs(best - ref))) {
      best = c;
      best_in = true;
    }
  }
  return best;
}

bool near(double v, double target) { return std::abs(v - target) < 1e-12; }

Eigen::Matrix3d rotX(double t) { return Eigen::AngleAxisd(t, Eigen::Vector3d::UnitX()).toRotationMatrix(); }

double angleBetween(const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

}  // namespace

IkPoseTarget IkPoseTarget::fromPose(const Pose& base_T_ee) {
  IkPoseTarget t;
  t.base_p_ee = base_T_ee.translation();
  t.base_v_approach = base_T_ee.linear().col(2);
  t.base_v_x = Eigen::Vector3d(base_T_ee.linear().col(0));
  return t;
}

IkPoseTarget IkPoseTarget::fromPositionApproach(const Eigen::Vector3d& base_p, const Eigen::Vector3d& approach) {
  if (!(approach.norm() > 1e-12) || !approach.allFinite()) {
    throw InputError("approach: expected a non-zero finite direction");
  }
  IkPoseTarget t;
  t.base_p_ee = base_p;
  t.base_v_approach = approach.normalized();
  return t;
}

IkPoseTarget IkPoseTarget::fromPositionApproachRoll(const Eigen::Vector3d& base_p, const Eigen::Vector3d& approach,
                                                    double roll) {
  IkPoseTarget t = fromPositionApproach(base_p, approach);
  const Eigen::Vector3d& z = t.base_v_approach;
  Eigen::Vector3d x0 = Eigen::Vector3d::UnitZ().cross(z);
  if (x0.norm() < 1e-9) x0 = Eigen::Vector3d::UnitX();  // vertical approach
  x0.normalize();
  const Eigen::Vector3d y0 = z.cross(x0);
  t.base_v_x = Eigen::Vector3d(std::cos(roll) * x0 + std::sin(roll) * y0);
  return t;
}

Pose IkPoseTarget::pose() const {
  if (!base_v_x) throw InputError("IkPoseTarget::pose: the target has no x axis (roll is free)");
  Pose T = Pose::Identity();
  const Eigen::Vector3d z = base_v_approach.normalized();
  const Eigen::Vector3d x = (*base_v_x - base_v_x->dot(z) * z).normalized();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = base_p_ee;
  return T;
}

std::string reactorIkInapplicableReason(const RobotModel& m) {
  if (m.dof() != 5) return "the closed-form solver needs 5 joints, the model has " + std::to_string(m.dof());
  if (m.convention != DhConvention::kStandard) return "the closed-form solver needs standard DH";
  for (const DhJoint& j : m.joints) {
    if (j.type != JointType::kRevolute) return "the closed-form solver needs 5 revolute joints";
  }
  const auto& J = m.joints;
  if (!near(std::abs(wrapPi(J[0].alpha)), kPi / 2)) return "the closed-form solver needs alpha1 = +-90 deg";
  if (!near(wrapPi(J[1].alpha), 0) || !near(wrapPi(J[2].alpha), 0)) {
    return "the closed-form solver needs alpha2 = alpha3 = 0 (parallel shoulder, elbow and wrist-pitch axes)";
  }
  if (!near(J[3].a, 0)) return "the closed-form solver needs a4 = 0";
  if (!near(std::abs(wrapPi(J[3].alpha)), kPi / 2)) return "the closed-form solver needs alpha4 = +-90 deg";
  if (!(J[1].a > 0 || J[1].a < 0) || !(J[2].a > 0 || J[2].a < 0)) {
    return "the closed-form solver needs non-zero a2 and a3";
  }
  return "";
}

namespace {

// The constants of a Reactor-class model the solution uses (signs and trig of the twists, the
// plane offset d = b2 + b3 + b4, the link lengths).
struct ReactorGeometry {
  double s1 = 1, s4 = 1;  // signs of sin α1, sin α4
  double ca1 = 0, sa1 = 1, ca4 = 0, sa4 = 1;
  double d = 0;  // offset of the arm's plane along z1
  double a1 = 0, b1 = 0, a2 = 0, a3 = 0, b5 = 0;
  bool has_c = false;  // joint 5 has a constant tail C = Tx(a5)·Rx(α5)
};

ReactorGeometry reactorGeometry(const RobotModel& m) {
  const auto& J = m.joints;
  ReactorGeometry g;
  g.s1 = J[0].alpha > 0 ? 1.0 : -1.0;
  g.s4 = J[3].alpha > 0 ? 1.0 : -1.0;
  g.ca1 = std::cos(J[0].alpha), g.sa1 = std::sin(J[0].alpha);
  g.ca4 = std::cos(J[3].alpha), g.sa4 = std::sin(J[3].alpha);
  g.d = J[1].b + J[2].b + J[3].b;
  g.a1 = J[0].a, g.b1 = J[0].b, g.a2 = J[1].a, g.a3 = J[2].a, g.b5 = J[4].b;
  // Constant tail of joint 5: frame5 = [Rz(θ5)·Tz(b5)]·C, C = Tx(a5)·Rx(α5).
  g.has_c = !near(J[4].a, 0) || !near(wrapPi(J[4].alpha), 0);
  return g;
}

// The target in frame 0, for the frame 5' = frame5 · C⁻¹ (whose z is the joint-5 axis).
struct FrameZeroTarget {
  Eigen::Vector3d p, a;                                    // position and approach of 5'
  Eigen::Matrix3d R0t = Eigen::Matrix3d::Identity();       // requested rotation of 5' (6-D)
  Eigen::Matrix3d target_R = Eigen::Matrix3d::Identity();  // requested ee rotation, base frame (6-D)
  bool six_d = false;
};

FrameZeroTarget targetInFrameZero(const RobotModel& m, const IkPoseTarget& target, const ReactorGeometry& g) {
  const bool has_base = !m.base_T_0.matrix().isIdentity(0.0);
  const Pose zero_T_base = has_base ? Pose(m.base_T_0.inverse()) : Pose::Identity();
  FrameZeroTarget t;
  t.six_d = target.base_v_x.has_value();
  if (t.six_d) {
    const Pose base_T_target = target.pose();
    t.target_R = base_T_target.linear();
    Pose zero_T_5p = has_base ? Pose(zero_T_base * base_T_target) : base_T_target;
    if (g.has_c) {
      Pose C = Pose::Identity();
      C.linear() = rotX(m.joints[4].alpha);
      C.translation() = Eigen::Vector3d(m.joints[4].a, 0, 0);
      zero_T_5p = zero_T_5p * C.inverse();
    }
    t.p = zero_T_5p.translation();
    t.a = zero_T_5p.linear().col(2);
    t.R0t = zero_T_5p.linear();
  } else {
    t.p = zero_T_base * target.base_p_ee;
    t.a = (zero_T_base.linear() * target.base_v_approach).normalized();
  }
  return t;
}

// ψ = θ2 + θ3 + θ4 (with sin/cos) of the closest reachable approach in the arm's plane of one θ1
// root: the approach a1v (frame 1) projected onto the plane, moved to the nearest ψ whose wrist
// lies in the 2R annulus when the projection's does not (the position stays exact).
struct Psi {
  double psi, spsi, cpsi;
};

Psi reachablePsi(const RobotModel& m, const ReactorGeometry& g, const Eigen::Vector3d& p1, const Eigen::Vector3d& a1v,
                 const double qref[5]) {
  const auto& J = m.joints;
  const double s4 = g.s4, b5 = g.b5;
  // Project the approach onto the arm plane (drop its z1 component).
  Eigen::Vector2d ap(a1v.x(), a1v.y());
  double psi, spsi, cpsi;
  const double apn = ap.norm();
  if (apn < 1e-12) {
    // Approach along z1: no direction in the plane is closer than another; keep the reference ψ.
    psi = qref[1] + qref[2] + qref[3] + J[1].theta_offset + J[2].theta_offset + J[3].theta_offset;
    detail::fastSinCos(psi, &spsi, &cpsi);
  } else {
    // e(ψ) = s4·(sin ψ, −cos ψ) = ap / |ap|.
    spsi = s4 * ap.x() / apn;
    cpsi = -s4 * ap.y() / apn;
    psi = std::atan2(spsi, cpsi);
  }
  // The wrist w(ψ) = p1 − b5·e(ψ) must lie in the 2R annulus [|a2 − a3|, a2 + a3]. If the
  // projected ψ puts it outside while some other ψ does not, move ψ to the nearest feasible one:
  // that keeps the position exact with the closest reachable approach.
  if (std::abs(b5) > 0) {
    const double P = p1.x(), Q = p1.y(), R = std::hypot(P, Q);
    const double rmin = std::abs(g.a2 - g.a3), rmax = g.a2 + g.a3;
    // |w|² = R² + b5² − 2·b5·s4·R·sin(ψ − γ)  ∈ [rmin², rmax²]
    const double k2 = 2 * b5 * s4 * R;
    if (std::abs(k2) > 1e-15) {
      const double x1 = (R * R + b5 * b5 - rmax * rmax) / k2, x2 = (R * R + b5 * b5 - rmin * rmin) / k2;
      const double lo = std::max(-1.0, std::min(x1, x2)), hi = std::min(1.0, std::max(x1, x2));
      const double sv = (spsi * P - cpsi * Q) / R;  // sin(ψ − γ), γ = atan2(Q, P)
      if (lo <= hi && (sv < lo - 1e-12 || sv > hi + 1e-12)) {
        const double gam = std::atan2(Q, P);
        double best_psi = psi, best_d = 1e9;
        for (double x : {lo, hi}) {
          for (double c : {gam + std::asin(x), gam + kPi - std::asin(x)}) {
            const double dd = std::abs(wrapPi(c - psi));
            if (dd < best_d) best_d = dd, best_psi = c;
          }
        }
        psi = best_psi;
        detail::fastSinCos(psi, &spsi, &cpsi);
      }
    }
  }
  return {psi, spsi, cpsi};
}

// The configurations of one θ1 root (up to 2: elbow up/down) and the pose its first one reaches.
struct RootSolutions {
  IkSolution cand[2];
  int n = 0;
  double position_residual = 0, angle_residual = 0;
  Pose reached;
};

void solveRoot(const RobotModel& m, const ReactorGeometry& g, const FrameZeroTarget& t, const IkPoseTarget& target,
               double th1, bool shoulder_front, const double qref[5], RootSolutions& out) {
  const auto& J = m.joints;
  const double a2 = g.a2, a3 = g.a3, b5 = g.b5, s4 = g.s4;
  const Eigen::Vector3d up = m.base_T_0.linear().transpose().col(2);  // base z in frame 0
  double st1, ct1;
  detail::fastSinCos(th1, &st1, &ct1);
  Eigen::Matrix3d R01;
  R01 << ct1, -st1 * g.ca1, st1 * g.sa1, st1, ct1 * g.ca1, -ct1 * g.sa1, 0, g.sa1, g.ca1;
  const Eigen::Vector3d o1(g.a1 * ct1, g.a1 * st1, g.b1);
  const Eigen::Vector3d p1 = R01.transpose() * (t.p - o1);
  const Eigen::Vector3d a1v = R01.transpose() * t.a;
  const auto [psi, spsi, cpsi] = reachablePsi(m, g, p1, a1v, qref);
  // Wrist point in the plane: p1 − b5·e(ψ), e(ψ) = s4·(sin ψ, −cos ψ).
  const double u = p1.x() - b5 * s4 * spsi, v = p1.y() + b5 * s4 * cpsi;
  const double c3 = std::clamp((u * u + v * v - a2 * a2 - a3 * a3) / (2 * a2 * a3), -1.0, 1.0);
  const double th3a = std::acos(c3);
  const double theta3s[2] = {th3a, -th3a};
  const double s3a = std::sqrt(std::max(0.0, 1.0 - c3 * c3));
  const int n_theta3 = (th3a < 1e-12 || kPi - th3a < 1e-12) ? 1 : 2;
  // θ5: maximise tr(R1tᵀ · Rz(ψ)Rx(α4)Rz(θ5)).
  double th5 = qref[4] + J[4].theta_offset;
  if (t.six_d) {
    Eigen::Matrix3d R14;  // Rz(ψ)·Rx(α4)
    R14 << cpsi, -spsi * g.ca4, spsi * g.sa4, spsi, cpsi * g.ca4, -cpsi * g.sa4, 0, g.sa4, g.ca4;
    const Eigen::Matrix3d M = (R01 * R14).transpose() * t.R0t;
    th5 = std::atan2(M(1, 0) - M(0, 1), M(0, 0) + M(1, 1));
  }
  const Eigen::Vector3d o1b = o1 + J[1].b * R01.col(2);
  const Eigen::Vector3d sw = R01 * Eigen::Vector3d(u, v, 0);  // shoulder → wrist
  Eigen::Vector3d nrm = R01.col(2).cross(sw);                 // in-plane normal of that line
  if (nrm.dot(up) < 0) nrm = -nrm;
  const bool line_vertical = std::abs(nrm.dot(up)) <= 1e-12 * nrm.norm();
  for (int ei = 0; ei < n_theta3; ++ei) {
    const double th3 = theta3s[ei];
    // θ2 = atan2(v, u) − atan2(a3 s3, a2 + a3 c3), as one atan2 (also giving cos/sin θ2).
    const double s3 = ei == 0 ? s3a : -s3a, k1 = a2 + a3 * c3, k2 = a3 * s3;
    const double X = u * k1 + v * k2, Y = v * k1 - u * k2;
    const double th2 = std::atan2(Y, X);
    const double h = std::sqrt(X * X + Y * Y);
    const double c2 = h > 0 ? X / h : 1.0, s2 = h > 0 ? Y / h : 0.0;
    const double th4 = psi - th2 - th3;
    const double theta[5] = {th1, th2, th3, th4, th5};
    IkSolution& s = out.cand[out.n++];
    s.q.resize(5);
    s.within_limits = true;
    for (int i = 0; i < 5; ++i) {
      s.q[i] = fitAngle(theta[i] - J[i].theta_offset, J[i].q_min, J[i].q_max, qref[i]);
      s.within_limits = s.within_limits && s.q[i] >= J[i].q_min && s.q[i] <= J[i].q_max;
    }
    // Elbow origin (frame 2) in frame 0: o1b + R01·(a2 c2, a2 s2, 0).
    const Eigen::Vector3d se = R01 * Eigen::Vector3d(a2 * c2, a2 * s2, 0);
    s.elbow_height = (m.base_T_0 * (o1b + se)).z();
    // Elbow "up": on the upper side of the shoulder–wrist line, seen in the base frame.
    s.elbow_up = line_vertical ? th3 < 0 : se.dot(nrm) > 0;
    s.shoulder_front = shoulder_front;
    const Pose fk = forwardKinematicsUnchecked(m, s.q.data());
    s.position_error = (fk.translation() - target.base_p_ee).norm();
    if (t.six_d) {
      // Rotation angle from the chord: |Ra − Rb|_F = 2·√2·sin(θ/2) (accurate near 0).
      const double chord = (fk.linear() - t.target_R).norm();
      s.angle_error = 2.0 * std::asin(std::min(1.0, chord / (2.0 * std::sqrt(2.0))));
    } else {
      s.angle_error = angleBetween(fk.linear().col(2), target.base_v_approach);
    }
    if (out.n == 1) {
      out.reached = fk;
      out.position_residual = s.position_error;
      out.angle_residual = s.angle_error;
    }
  }
}

// The θ1 root with the smaller residual (position first, then angle) is the closest reachable
// pose; with equal residuals (vertical approach) both roots' solutions are kept.
ReactorIkResult closestRoot(RootSolutions roots[2], int n_theta1) {
  ReactorIkResult res;
  int best = 0;
  if (n_theta1 == 2 && (roots[1].position_residual < roots[0].position_residual - 1e-12 ||
                        (std::abs(roots[1].position_residual - roots[0].position_residual) <= 1e-12 &&
                         roots[1].angle_residual < roots[0].angle_residual - 1e-12))) {
    best = 1;
  }
  res.reached = roots[best].reached;
  res.position_residual = roots[best].position_residual;
  res.angle_residual = roots[best].angle_residual;
  res.solutions.reserve(4);
  for (int bi = 0; bi < n_theta1; ++bi) {
    const bool same = std::abs(roots[bi].position_residual - res.position_residual) <= 1e-10 &&
                      std::abs(roots[bi].angle_residual - res.angle_residual) <= 1e-10;
    auto& dst = (bi == best || same) ? res.solutions : res.other_branch;
    for (int e = 0; e < roots[bi].n; ++e) dst.push_back(std::move(roots[bi].cand[e]));
  }
  return res;
}

}  // namespace

ReactorIkResult solveReactorIk(const RobotModel& m, const IkPoseTarget& target, const Eigen::VectorXd& q_reference) {
  const std::string why = reactorIkInapplicableReason(m);
  if (!why.empty()) throw InputError(m.name + ": " + why + " (use the numeric solver)");
  if (!target.base_p_ee.allFinite() || !target.base_v_approach.allFinite() ||
      (target.base_v_x && !target.base_v_x->allFinite())) {
    throw InputError("inverse kinematics: the target has non-finite values");
  }
  if (q_reference.size() != 0 && q_reference.size() != 5) {
    throw InputError("inverse kinematics: the reference configuration needs 5 joint values, got " +
                     std::to_string(q_reference.size()));
  }
  double qref[5] = {0, 0, 0, 0, 0};
  if (q_reference.size() == 5) {
    for (int i = 0; i < 5; ++i) qref[i] = q_reference[i];
  }
  const ReactorGeometry g = reactorGeometry(m);
  if (g.has_c && !target.base_v_x) {
    throw InputError(m.name + ": a 5-D (position + approach) target needs a5 = 0 and alpha5 = 0; give a full pose");
  }
  const FrameZeroTarget t = targetInFrameZero(m, target, g);

  // θ1 roots from the position: r·sin(θ1 − φ) = s1·d.
  const double r = std::hypot(t.p.x(), t.p.y());
  const double phi = std::atan2(t.p.y(), t.p.x());
  const double k = r > 0 ? std::clamp(g.s1 * g.d / r, -1.0, 1.0) : 0.0;
  const double asn = std::asin(k);
  const double theta1s[2] = {phi + asn, phi + kPi - asn};
  const int n_theta1 = std::abs(std::abs(k) - 1.0) < 1e-15 ? 1 : 2;  // 1: on the θ1-singular cylinder

  RootSolutions roots[2];
  for (int bi = 0; bi < n_theta1; ++bi) solveRoot(m, g, t, target, theta1s[bi], bi == 0, qref, roots[bi]);
  return closestRoot(roots, n_theta1);
}

std::string branchName(const IkSolution& s) {
  return std::string(s.shoulder_front ? "shoulder front" : "shoulder back") + ", elbow " + (s.elbow_up ? "up" : "down");
}

int preferredSolution(const ReactorIkResult& r, const Eigen::VectorXd& q_current, IkPreference preference) {
  int best = -1;
  bool best_in = false;
  double best_score = 0;
  for (std::size_t i = 0; i < r.solutions.size(); ++i) {
    const IkSolution& s = r.solutions[i];
    double score = 0;
    if (preference == IkPreference::kLowElbow) {
      score = s.elbow_height;
    } else {
      for (int j = 0; j < s.q.size(); ++j) {
        const double c = j < q_current.size() ? q_current[j] : 0.0;
        score += (s.q[j] - c) * (s.q[j] - c);
      }
    }
    const bool better = best < 0 || (s.within_limits && !best_in) || (s.within_limits == best_in && score < best_score);
    if (better) {
      best = static_cast<int>(i);
      best_in = s.within_limits;
      best_score = score;
    }
  }
  return best;
}

}  // namespace armcal
