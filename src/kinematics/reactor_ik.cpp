#include "armcal/kinematics/reactor_ik.hpp"

#include <algorithm>
#include <cmath>

#include "armcal/core/error.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"

namespace armcal {

namespace {

constexpr double kPi = 3.14159265358979323846;

double wrapPi(double a) {
  a = std::remainder(a, 2 * kPi);  // (-π, π]
  return a;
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

Eigen::Matrix3d rotZ(double t) {
  return Eigen::AngleAxisd(t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}
Eigen::Matrix3d rotX(double t) {
  return Eigen::AngleAxisd(t, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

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
  const auto& J = m.joints;
  Eigen::VectorXd qref = q_reference.size() == 5 ? q_reference : Eigen::VectorXd::Zero(5);
  const double s1 = J[0].alpha > 0 ? 1.0 : -1.0;  // sign of sin α1
  const double s4 = J[3].alpha > 0 ? 1.0 : -1.0;
  const double d = J[1].b + J[2].b + J[3].b;
  const double a1 = J[0].a, b1 = J[0].b, a2 = J[1].a, a3 = J[2].a, b5 = J[4].b;
  // Constant tail of joint 5: frame5 = [Rz(θ5)·Tz(b5)]·C, C = Tx(a5)·Rx(α5).
  Pose C = Pose::Identity();
  C.linear() = rotX(J[4].alpha);
  C.translation() = Eigen::Vector3d(J[4].a, 0, 0);
  const bool has_c = !near(J[4].a, 0) || !near(wrapPi(J[4].alpha), 0);
  if (has_c && !target.base_v_x) {
    throw InputError(m.name + ": a 5-D (position + approach) target needs a5 = 0 and alpha5 = 0; give a full pose");
  }

  // Target in frame 0, for the frame 5' = frame5 · C⁻¹ (whose z is the joint-5 axis).
  const Pose zero_T_base = m.base_T_0.inverse();
  Eigen::Vector3d p, a;
  std::optional<Eigen::Matrix3d> R0t;  // requested rotation of 5' in frame 0
  if (target.base_v_x) {
    const Pose zero_T_5p = zero_T_base * target.pose() * C.inverse();
    p = zero_T_5p.translation();
    a = zero_T_5p.linear().col(2);
    R0t = zero_T_5p.linear();
  } else {
    p = zero_T_base * target.base_p_ee;
    a = (zero_T_base.linear() * target.base_v_approach).normalized();
  }

  // θ1 roots from the position: r·sin(θ1 − φ) = s1·d.
  const double r = std::hypot(p.x(), p.y());
  const double phi = std::atan2(p.y(), p.x());
  const double k = r > 0 ? std::clamp(s1 * d / r, -1.0, 1.0) : 0.0;
  const double asn = std::asin(k);
  std::vector<double> theta1s = {phi + asn, phi + kPi - asn};
  if (std::abs(std::abs(k) - 1.0) < 1e-15) theta1s.resize(1);  // position on the θ1-singular cylinder

  struct Branch {
    std::vector<IkSolution> sols;
    double pos_res = 0, ang_res = 0;
    Pose reached;
  };
  std::vector<Branch> branches;
  const IkPoseTarget& T = target;
  std::optional<Eigen::Matrix3d> target_R;
  if (T.base_v_x) target_R = T.pose().linear();
  for (std::size_t bi = 0; bi < theta1s.size(); ++bi) {
    const double th1 = theta1s[bi];
    const Eigen::Matrix3d R01 = rotZ(th1) * rotX(J[0].alpha);
    const Eigen::Vector3d o1 = rotZ(th1) * Eigen::Vector3d(a1, 0, b1);
    const Eigen::Vector3d p1 = R01.transpose() * (p - o1);
    Eigen::Vector3d a1v = R01.transpose() * a;
    // Project the approach onto the arm plane (drop its z1 component).
    Eigen::Vector2d ap(a1v.x(), a1v.y());
    double psi;
    if (ap.norm() < 1e-12) {
      // Approach along z1: no direction in the plane is closer than another; keep the reference ψ.
      psi = qref[1] + qref[2] + qref[3] + J[1].theta_offset + J[2].theta_offset + J[3].theta_offset;
    } else {
      ap.normalize();
      psi = std::atan2(s4 * ap.x(), -s4 * ap.y());
    }
    // The wrist w(ψ) = p1 − b5·e(ψ) must lie in the 2R annulus [|a2 − a3|, a2 + a3]. If the
    // projected ψ puts it outside while some other ψ does not, move ψ to the nearest feasible one:
    // that keeps the position exact with the closest reachable approach.
    if (std::abs(b5) > 0) {
      const double P = p1.x(), Q = p1.y(), R = std::hypot(P, Q), gam = std::atan2(Q, P);
      const double rmin = std::abs(a2 - a3), rmax = a2 + a3;
      // |w|² = R² + b5² − 2·b5·s4·R·sin(ψ − γ)  ∈ [rmin², rmax²]
      const double k2 = 2 * b5 * s4 * R;
      if (std::abs(k2) > 1e-15) {
        double x1 = (R * R + b5 * b5 - rmax * rmax) / k2, x2 = (R * R + b5 * b5 - rmin * rmin) / k2;
        const double lo = std::max(-1.0, std::min(x1, x2)), hi = std::min(1.0, std::max(x1, x2));
        const double sv = std::sin(psi - gam);
        if (lo <= hi && (sv < lo - 1e-12 || sv > hi + 1e-12)) {
          double best_psi = psi, best_d = 1e9;
          for (double x : {lo, hi}) {
            for (double c : {gam + std::asin(x), gam + kPi - std::asin(x)}) {
              const double dd = std::abs(wrapPi(c - psi));
              if (dd < best_d) best_d = dd, best_psi = c;
            }
          }
          psi = best_psi;
        }
      }
    }
    const Eigen::Vector2d apsi(s4 * std::sin(psi), -s4 * std::cos(psi));
    // Wrist point in the plane.
    const double u = p1.x() - b5 * apsi.x(), v = p1.y() - b5 * apsi.y();
    double c3 = (u * u + v * v - a2 * a2 - a3 * a3) / (2 * a2 * a3);
    c3 = std::clamp(c3, -1.0, 1.0);
    const double th3a = std::acos(c3);
    std::vector<double> theta3s = {th3a, -th3a};
    if (th3a < 1e-12 || kPi - th3a < 1e-12) theta3s.resize(1);
    // θ5: maximise tr(R1tᵀ · Rz(ψ)Rx(α4)Rz(θ5)).
    double th5 = qref[4] + J[4].theta_offset;
    if (R0t) {
      const Eigen::Matrix3d M = (rotZ(psi) * rotX(J[3].alpha)).transpose() * R01.transpose() * *R0t;
      th5 = std::atan2(M(1, 0) - M(0, 1), M(0, 0) + M(1, 1));
    }
    Branch br;
    for (double th3 : theta3s) {
      const double th2 = std::atan2(v, u) - std::atan2(a3 * std::sin(th3), a2 + a3 * std::cos(th3));
      const double th4 = psi - th2 - th3;
      const double theta[5] = {th1, th2, th3, th4, th5};
      IkSolution s;
      s.q.resize(5);
      for (int i = 0; i < 5; ++i) s.q[i] = fitAngle(theta[i] - J[i].theta_offset, J[i].q_min, J[i].q_max, qref[i]);
      s.within_limits = jointsOutsideLimits(m, s.q).empty();
      // Elbow origin (frame 2) in frame 0: o1 + R01·(a2 c2, a2 s2, b2).
      const Eigen::Vector3d o2 = o1 + R01 * Eigen::Vector3d(a2 * std::cos(th2), a2 * std::sin(th2), J[1].b);
      s.elbow_height = (m.base_T_0 * o2).z();
      // Elbow "up" = the elbow on the upper side of the shoulder–wrist line, seen in the base frame.
      const Eigen::Vector3d w0 = o1 + R01 * Eigen::Vector3d(u, v, J[1].b);
      const Eigen::Vector3d o1b = o1 + R01 * Eigen::Vector3d(0, 0, J[1].b);
      const Eigen::Vector3d sw = w0 - o1b, se = o2 - o1b;
      const Eigen::Vector3d up = m.base_T_0.linear().transpose().col(2);  // base z in frame 0
      Eigen::Vector3d n = R01.col(2).cross(sw);  // in-plane normal of the shoulder–wrist line
      if (n.dot(up) < 0) n = -n;
      s.elbow_up = std::abs(n.dot(up)) > 1e-12 * n.norm() ? se.dot(n) > 0 : th3 < 0;
      s.shoulder_front = bi == 0;
      const Pose fk = forwardKinematicsUnchecked(m, s.q.data());
      s.position_error = (fk.translation() - T.base_p_ee).norm();
      s.angle_error = target_R ? rotationAngleBetween(fk.linear(), *target_R)
                               : angleBetween(fk.linear().col(2), T.base_v_approach);
      if (br.sols.empty()) {
        br.reached = fk;
        br.pos_res = s.position_error;
        br.ang_res = s.angle_error;
      }
      br.sols.push_back(s);
    }
    branches.push_back(br);
  }
  // The θ1 root with the smaller residual (position first, then angle) is the closest reachable
  // pose; with equal residuals (vertical approach) both roots' solutions are kept.
  ReactorIkResult res;
  std::size_t best = 0;
  for (std::size_t i = 1; i < branches.size(); ++i) {
    const Branch& b = branches[i];
    const Branch& c = branches[best];
    if (b.pos_res < c.pos_res - 1e-12 || (std::abs(b.pos_res - c.pos_res) <= 1e-12 && b.ang_res < c.ang_res - 1e-12)) best = i;
  }
  res.reached = branches[best].reached;
  res.position_residual = branches[best].pos_res;
  res.angle_residual = branches[best].ang_res;
  for (std::size_t i = 0; i < branches.size(); ++i) {
    const Branch& b = branches[i];
    const bool same = std::abs(b.pos_res - res.position_residual) <= 1e-10 && std::abs(b.ang_res - res.angle_residual) <= 1e-10;
    auto& dst = (i == best || same) ? res.solutions : res.other_branch;
    dst.insert(dst.end(), b.sols.begin(), b.sols.end());
  }
  return res;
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
    const bool better = best < 0 || (s.within_limits && !best_in) ||
                        (s.within_limits == best_in && score < best_score);
    if (better) {
      best = static_cast<int>(i);
      best_in = s.within_limits;
      best_score = score;
    }
  }
  return best;
}

}  // namespace armcal
