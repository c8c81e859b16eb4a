// estimateAccuracy: the pooled RMS against readings and truth, the 3σ share, revolute wrapping and
// records that are not ok left out — on hand-made records with the expected values worked here.
#include <gtest/gtest.h>

#include <cmath>

#include "armcal/core/units.hpp"
#include "armcal/report/estimate_report.hpp"

namespace armcal {
namespace {

using armcal::units::kPi;

EstimateRecord record(EstimateStatus status, double q, double sigma, double reading, std::optional<double> truth) {
  EstimateRecord r;
  r.estimate.status = status;
  r.estimate.q = Eigen::VectorXd::Constant(5, q);
  r.estimate.sigma = Eigen::VectorXd::Constant(5, sigma);
  r.reading = Eigen::VectorXd::Constant(5, reading);
  if (truth) r.truth = Eigen::VectorXd::Constant(5, *truth);
  return r;
}

TEST(EstimateAccuracy, PooledOverJointsWrappedAndOnlyOkRecords) {
  const RobotModel arm = phantomxReactor();
  std::vector<EstimateRecord> records;
  // estimate − reading 0.1, estimate − truth −0.01 (inside 3σ = 0.015), reading − truth −0.11.
  records.push_back(record(EstimateStatus::kOk, 0.1, 0.005, 0.0, 0.11));
  // Across ±π: estimate − reading wraps to −0.1 (not 2π − 0.1); estimate − truth 0.05 (outside 3σ).
  records.push_back(record(EstimateStatus::kOk, kPi - 0.05, 0.01, -kPi + 0.05, kPi - 0.1));
  // Not ok: left out even with a reading and a truth.
  records.push_back(record(EstimateStatus::kNotConverged, 3.0, 0.01, 0.0, 0.0));
  const EstimateAccuracy a = estimateAccuracy(arm, records);
  EXPECT_EQ(a.ok, 2u);
  EXPECT_EQ(a.reading_values, 10u);
  EXPECT_EQ(a.truth_values, 10u);
  EXPECT_NEAR(a.rms_vs_reading, 0.1, 1e-12);
  EXPECT_NEAR(a.rms_vs_truth, std::sqrt((0.01 * 0.01 + 0.05 * 0.05) / 2), 1e-12);
  // reading − truth: −0.11, and −π + 0.05 − (π − 0.1) wrapped = 0.15.
  EXPECT_NEAR(a.rms_reading_vs_truth, std::sqrt((0.11 * 0.11 + 0.15 * 0.15) / 2), 1e-12);
  EXPECT_DOUBLE_EQ(a.percent_within_3sigma, 50.0);

  const EstimateAccuracy none = estimateAccuracy(arm, {records[2]});
  EXPECT_EQ(none.ok, 0u);
  EXPECT_EQ(none.rms_vs_reading, 0.0);
  EXPECT_EQ(none.percent_within_3sigma, 0.0);
}

}  // namespace
}  // namespace armcal
