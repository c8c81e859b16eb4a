#include <gtest/gtest.h>

#include <random>

#include "armcal/core/atomic_file.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/transform.hpp"
#include "support/test_support.hpp"

TEST(Transform, RollPitchYawRoundTrip) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> a(-M_PI, M_PI), p(-M_PI / 2 + 1e-3, M_PI / 2 - 1e-3);
  for (int i = 0; i < 1000; ++i) {
    const double r = a(rng), pi = p(rng), y = a(rng);
    const Eigen::Vector3d rpy = armcal::rollPitchYaw(armcal::fromRollPitchYaw(r, pi, y));
    EXPECT_NEAR(rpy[0], r, 1e-9);
    EXPECT_NEAR(rpy[1], pi, 1e-9);
    EXPECT_NEAR(rpy[2], y, 1e-9);
  }
  // Gimbal lock still reproduces the rotation.
  const Eigen::Matrix3d R = armcal::fromRollPitchYaw(0.3, M_PI / 2, -0.2);
  const Eigen::Vector3d rpy = armcal::rollPitchYaw(R);
  EXPECT_LT((armcal::fromRollPitchYaw(rpy[0], rpy[1], rpy[2]) - R).norm(), 1e-9);
}

TEST(Transform, RvecTvecRoundTrip) {
  const armcal::Pose T = armcal::fromRvecTvec(cv::Vec3d(0.1, -0.7, 2.0), cv::Vec3d(0.1, 0.2, 1.3));
  cv::Vec3d r, t;
  armcal::toRvecTvec(T, r, t);
  EXPECT_NEAR(r[1], -0.7, 1e-12);
  EXPECT_NEAR(t[2], 1.3, 1e-12);
}

TEST(AtomicFile, RefusesOverwriteAndLeavesNoTempOnFailure) {
  const auto dir = armcal::test::scratchDir("atomic");
  const auto p = dir / "out.txt";
  armcal::writeTextAtomically(p, "one", armcal::Overwrite::kRefuse);
  EXPECT_THROW(armcal::writeTextAtomically(p, "two", armcal::Overwrite::kRefuse), armcal::InputError);
  EXPECT_EQ(armcal::readTextFile(p), "one");
  EXPECT_THROW(
      armcal::writeAtomically(
          p, [](const std::filesystem::path&) { throw std::runtime_error("boom"); }, armcal::Overwrite::kAllow),
      std::runtime_error);
  EXPECT_EQ(armcal::readTextFile(p), "one");
  int files = 0;
  for (auto& e : std::filesystem::directory_iterator(dir)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
  EXPECT_THROW(armcal::checkWritable(dir / "nodir" / "x.txt", armcal::Overwrite::kAllow), armcal::InputError);
}
