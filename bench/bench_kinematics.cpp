// Kinematics benchmarks, side by side with Orocos KDL in the same binary (when KDL is found):
//   FK:          armcal forwardKinematics vs KDL::ChainFkSolverPos_recursive on the same DH chain
//                (KDL segments built with Frame::DH) — the PhantomX Reactor of Table 4;
//   closed-form: solveReactorIk, all solutions, random reachable 6-D poses;
//   numeric IK:  10,000 random reachable 5-D targets (position + approach) — armcal's LM vs
//                KDL::ChainIkSolverPos_LMA with a 5-D weighting (rotation about the approach axis
//                weighted 0, by expressing the chain in a frame whose z is the target approach).
//                Success = FK (armcal) within 1e-6 m and 1e-6 rad of the target and every joint
//                inside the limits (KDL's result wrapped to (-pi, pi] first).
// Run: build/bench/bench_kinematics  (ratios in docs/kinematics.md).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "armcal/core/units.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/kinematics/numeric_ik.hpp"
#include "armcal/kinematics/reactor_ik.hpp"

#ifdef ARMCAL_HAVE_KDL
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/frames.hpp>
#endif

namespace {

using namespace armcal;
using armcal::units::kPi;

std::vector<Eigen::VectorXd> randomConfigurations(const RobotModel& m, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<Eigen::VectorXd> out;
  for (int k = 0; k < count; ++k) {
    Eigen::VectorXd q(m.dof());
    for (int i = 0; i < m.dof(); ++i) {
      q[i] = std::uniform_real_distribution<double>(m.joints[i].q_min, m.joints[i].q_max)(rng);
    }
    out.push_back(q);
  }
  return out;
}

void BM_Fk_Armcal(benchmark::State& state) {
  const RobotModel arm = phantomxReactor();
  const auto qs = randomConfigurations(arm, 1024, 1);
  std::size_t k = 0;
  for (auto _ : state) {
    const Pose T = forwardKinematicsUnchecked(arm, qs[k++ & 1023].data());
    benchmark::DoNotOptimize(T);
  }
}
BENCHMARK(BM_Fk_Armcal);

void BM_Fk_ArmcalCheckedAllFrames(benchmark::State& state) {
  const RobotModel arm = phantomxReactor();
  RobotData data(arm);
  const auto qs = randomConfigurations(arm, 1024, 1);
  std::size_t k = 0;
  for (auto _ : state) {
    const Pose T = forwardKinematics(arm, data, qs[k++ & 1023]);
    benchmark::DoNotOptimize(T);
  }
}
BENCHMARK(BM_Fk_ArmcalCheckedAllFrames);

void BM_Fk_ArmcalTemplatedDh(benchmark::State& state) {
  const RobotModel arm = phantomxReactor();
  const std::vector<double> dh = arm.dhParameters();
  const auto qs = randomConfigurations(arm, 1024, 1);
  std::size_t k = 0;
  for (auto _ : state) {
    const Isometry3<double> T = dhChainTransform(arm, dh.data(), qs[k++ & 1023].data());
    benchmark::DoNotOptimize(T);
  }
}
BENCHMARK(BM_Fk_ArmcalTemplatedDh);

void BM_Jacobian_Armcal(benchmark::State& state) {
  const RobotModel arm = phantomxReactor();
  RobotData data(arm);
  const auto qs = randomConfigurations(arm, 1024, 1);
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(geometricJacobian(arm, data, qs[k++ & 1023]).data());
}
BENCHMARK(BM_Jacobian_Armcal);

void BM_IkClosedFormAllSolutions_Armcal(benchmark::State& state) {
  const RobotModel arm = phantomxReactor();
  const auto qs = randomConfigurations(arm, 1024, 2);
  std::vector<IkPoseTarget> targets;
  for (const auto& q : qs) targets.push_back(IkPoseTarget::fromPose(forwardKinematics(arm, q)));
  std::size_t k = 0, sols = 0;
  for (auto _ : state) {
    const ReactorIkResult r = solveReactorIk(arm, targets[k++ & 1023]);
    sols += r.solutions.size() + r.other_branch.size();
    benchmark::DoNotOptimize(r);
  }
  state.counters["configurations_per_call"] = static_cast<double>(sols) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_IkClosedFormAllSolutions_Armcal);

constexpr int kNumericTargets = 10000;

struct Target5D {
  Eigen::Vector3d p, a;
  Pose full;
};

std::vector<Target5D> numericTargets(const RobotModel& arm) {
  std::vector<Target5D> out;
  for (const auto& q : randomConfigurations(arm, kNumericTargets, 3)) {
    const Pose T = forwardKinematics(arm, q);
    out.push_back({T.translation(), T.linear().col(2), T});
  }
  return out;
}

bool success5D(const RobotModel& arm, Eigen::VectorXd q, const Target5D& t) {
  for (int i = 0; i < q.size(); ++i) q[i] = std::remainder(q[i], 2 * kPi);
  if (!jointsOutsideLimits(arm, q).empty()) return false;
  const Pose T = forwardKinematics(arm, q);
  return (T.translation() - t.p).norm() < 1e-6 && T.linear().col(2).cross(t.a).norm() < 1e-6 &&
         T.linear().col(2).dot(t.a) > 0;
}

void BM_NumericIk5D_Armcal(benchmark::State& state) {
  const RobotModel arm = phantomxReactor();
  const auto targets = numericTargets(arm);
  NumericIkOptions opt;
  int ok = 0, starts = 0;
  double seconds = 0;
  for (auto _ : state) {
    ok = 0, starts = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < kNumericTargets; ++k) {
      opt.seed = k + 1;
      const NumericIkResult r =
          solveNumericIk(arm, NumericIkTarget::positionDirection(targets[k].p, targets[k].a), Eigen::VectorXd(), opt);
      ok += r.converged && success5D(arm, r.q, targets[k]);
      starts += r.starts;
    }
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  state.counters["success_pct"] = 100.0 * ok / kNumericTargets;
  state.counters["us_per_target"] = 1e6 * seconds / kNumericTargets;
  state.counters["starts_per_target"] = static_cast<double>(starts) / kNumericTargets;
}
BENCHMARK(BM_NumericIk5D_Armcal)->Iterations(1)->Unit(benchmark::kMillisecond);

#ifdef ARMCAL_HAVE_KDL

KDL::Chain kdlChain(const RobotModel& arm) {
  KDL::Chain chain;
  for (const DhJoint& j : arm.joints) {
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame::DH(j.a, j.alpha, j.b, j.theta_offset)));
  }
  return chain;
}

void BM_Fk_Kdl(benchmark::State& state) {
  const RobotModel arm = phantomxReactor();
  const KDL::Chain chain = kdlChain(arm);
  KDL::ChainFkSolverPos_recursive fk(chain);
  const auto qs = randomConfigurations(arm, 1024, 1);
  std::vector<KDL::JntArray> kq;
  for (const auto& q : qs) {
    KDL::JntArray a(5);
    a.data = q;
    kq.push_back(a);
  }
  // Same chain, same result (checked once here so the comparison is of equal work).
  KDL::Frame F;
  fk.JntToCart(kq[0], F);
  const Pose T = forwardKinematics(arm, qs[0]);
  if (std::abs(F.p.x() - T.translation().x()) + std::abs(F.M(0, 2) - T.linear()(0, 2)) > 1e-12) {
    state.SkipWithError("KDL chain differs from the armcal model");
    return;
  }
  std::size_t k = 0;
  for (auto _ : state) {
    fk.JntToCart(kq[k++ & 1023], F);
    benchmark::DoNotOptimize(F);
  }
}
BENCHMARK(BM_Fk_Kdl);

// KDL LMA with a 5-D weighting. KDL weighs the error twist in the chain's base frame, so the chain
// is prefixed by a fixed segment expressing it in a frame A whose z is the target approach; the
// weight of rotation about A's z is 0, i.e. the roll about the approach is free.
void kdlNumeric(benchmark::State& state, int max_starts) {
  const RobotModel arm = phantomxReactor();
  const auto targets = numericTargets(arm);
  const KDL::Chain base_chain = kdlChain(arm);
  Eigen::Matrix<double, 6, 1> L;
  L << 1, 1, 1, 0.1, 0.1, 0.0;
  int ok = 0, starts_total = 0;
  double seconds = 0;
  for (auto _ : state) {
    ok = 0, starts_total = 0, seconds = 0;
    for (int k = 0; k < kNumericTargets; ++k) {
      const Target5D& t = targets[k];
      Eigen::Vector3d x = Eigen::Vector3d::UnitZ().cross(t.a);
      if (x.norm() < 1e-9) x = Eigen::Vector3d::UnitX();
      x.normalize();
      Eigen::Matrix3d A;
      A.col(0) = x;
      A.col(1) = t.a.cross(x);
      A.col(2) = t.a;
      const Eigen::Matrix3d At = A.transpose();
      const KDL::Frame a_T_base(
          KDL::Rotation(At(0, 0), At(0, 1), At(0, 2), At(1, 0), At(1, 1), At(1, 2), At(2, 0), At(2, 1), At(2, 2)));
      KDL::Chain chain;
      chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), a_T_base));
      chain.addChain(base_chain);
      KDL::ChainIkSolverPos_LMA solver(chain, L, 1e-10, 500, 1e-15);
      KDL::Frame goal;
      for (int r = 0; r < 3; ++r) {
        goal.p(r) = t.full.translation()[r];
        for (int c = 0; c < 3; ++c) goal.M(r, c) = t.full.linear()(r, c);
      }
      goal = a_T_base * goal;
      std::mt19937_64 rng(k + 1);
      KDL::JntArray q0(5), q(5);
      const auto t0 = std::chrono::steady_clock::now();
      bool success = false;
      int s = 0;
      for (; s < max_starts && !success; ++s) {
        if (s == 0) {
          q0.data.setZero();
        } else {
          for (int i = 0; i < 5; ++i)
            q0(i) = std::uniform_real_distribution<double>(arm.joints[i].q_min, arm.joints[i].q_max)(rng);
        }
        solver.CartToJnt(q0, goal, q);
        success = success5D(arm, q.data, t);
      }
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ok += success;
      starts_total += s;
    }
  }
  state.counters["success_pct"] = 100.0 * ok / kNumericTargets;
  state.counters["us_per_target"] = 1e6 * seconds / kNumericTargets;
  state.counters["starts_per_target"] = static_cast<double>(starts_total) / kNumericTargets;
}

void BM_NumericIk5D_KdlLma(benchmark::State& state) { kdlNumeric(state, 1); }
BENCHMARK(BM_NumericIk5D_KdlLma)->Iterations(1)->Unit(benchmark::kMillisecond);
// The same restart budget as armcal (1 + 50 starts, uniform in the limits).
void BM_NumericIk5D_KdlLmaRestarts(benchmark::State& state) { kdlNumeric(state, 51); }
BENCHMARK(BM_NumericIk5D_KdlLmaRestarts)->Iterations(1)->Unit(benchmark::kMillisecond);

#endif  // ARMCAL_HAVE_KDL

}  // namespace

BENCHMARK_MAIN();
