// Seeded random joint vectors for the kinematics test suites.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <random>

#include "armcal/core/units.hpp"
#include "armcal/kinematics/robot_model.hpp"

namespace armcal::test {

/// A joint vector drawn uniformly inside `m`'s joint limits, each clipped to [-π, π] (radians).
inline Eigen::VectorXd randomInLimits(const RobotModel& m, std::mt19937& rng) {
  using armcal::units::kPi;
  Eigen::VectorXd q(m.dof());
  for (int i = 0; i < m.dof(); ++i) {
    std::uniform_real_distribution<double> u(std::max(m.joints[i].q_min, -kPi), std::min(m.joints[i].q_max, kPi));
    q[i] = u(rng);
  }
  return q;
}

}  // namespace armcal::test
