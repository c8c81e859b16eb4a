// Hand-eye files, the append-only line log, and the estimate tables/JSON.
#include <gtest/gtest.h>

#include <fstream>

#include "armcal/calibration/dataset.hpp"
#include "armcal/calibration/hand_eye_file.hpp"
#include "armcal/core/error.hpp"
#include "armcal/estimation/line_log.hpp"
#include "armcal/report/estimate_report.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

namespace fs = std::filesystem;

Pose somePose(double a, double b) {
  Pose T = Pose::Identity();
  T.linear() = fromRollPitchYaw(a, -0.3 * b, 0.7);
  T.translation() = Eigen::Vector3d(a, b, -0.75);
  return T;
}

std::string readAll(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(HandEyeFile, RoundTripAndSimulationTruth) {
  const fs::path dir = test::scratchDir("he");
  HandEye he;
  he.ee_T_cam = somePose(0.03, 0.01);
  he.base_T_map = somePose(0.2, -0.1);
  saveHandEye(dir / "he.yaml", he, Overwrite::kRefuse);
  EXPECT_THROW(saveHandEye(dir / "he.yaml", he, Overwrite::kRefuse), InputError);
  const HandEye back = loadHandEye(dir / "he.yaml");
  EXPECT_EQ(back.source_format, "armcal.hand_eye");
  EXPECT_TRUE(back.ee_T_cam.isApprox(he.ee_T_cam, 1e-15));
  EXPECT_TRUE(back.base_T_map.isApprox(he.base_T_map, 1e-15));
  EXPECT_TRUE(back.model_covariance.empty());

  // With a model covariance: written, and read back exactly.
  he.model_covariance.parameters = {"q2.a", "ee_T_cam.z", "base_T_map.rz"};
  Eigen::Matrix3d C;
  C << 4e-9, 1e-10, -2e-11, 1e-10, 9e-8, 3e-12, -2e-11, 3e-12, 2.5e-7;
  he.model_covariance.covariance = C;
  saveHandEye(dir / "he_cov.yaml", he, Overwrite::kRefuse);
  const HandEye back_cov = loadHandEye(dir / "he_cov.yaml");
  EXPECT_EQ(back_cov.model_covariance.parameters, he.model_covariance.parameters);
  ASSERT_EQ(back_cov.model_covariance.covariance.rows(), 3);
  EXPECT_TRUE(back_cov.model_covariance.covariance.isApprox(C, 1e-15));

  SimulationTruth truth;
  truth.robot_file = "robot_true.yaml";
  truth.ee_T_cam = he.ee_T_cam;
  truth.base_T_map = he.base_T_map;
  saveSimulationTruth(dir / "truth.yaml", truth, Overwrite::kRefuse);
  const HandEye t = loadHandEye(dir / "truth.yaml");
  EXPECT_EQ(t.source_format, "armcal.simulation_truth");
  EXPECT_TRUE(t.ee_T_cam.isApprox(he.ee_T_cam, 1e-12));
}

TEST(HandEyeFile, ErrorsNameFileAndField) {
  const fs::path dir = test::scratchDir("he_bad");
  std::ofstream(dir / "a.yaml") << "format: x\nee_T_cam: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n";
  try {
    loadHandEye(dir / "a.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("base_T_map"), std::string::npos);
  }
  std::ofstream(dir / "b.yaml") << "ee_T_cam: [2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n"
                                   "base_T_map: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n";
  EXPECT_THROW(loadHandEye(dir / "b.yaml"), InputError);  // not a rotation
}

TEST(HandEyeFile, ReadsTheIdentificationsModelCovariance) {
  const fs::path dir = test::scratchDir("he_cov");
  const std::string poses =
      "ee_T_cam: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n"
      "base_T_map: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n";
  std::ofstream(dir / "ok.yaml") << "format: armcal.identification\nformat_version: 2\n"
                                 << poses
                                 << "model_covariance:\n  parameters: [q2.a, ee_T_cam.rz]\n"
                                    "  matrix: [4.0e-9, 1.0e-10, 1.0e-10, 9.0e-8]\n";
  const HandEye he = loadHandEye(dir / "ok.yaml");
  ASSERT_EQ(he.model_covariance.parameters, (std::vector<std::string>{"q2.a", "ee_T_cam.rz"}));
  EXPECT_DOUBLE_EQ(he.model_covariance.covariance(0, 0), 4.0e-9);
  EXPECT_DOUBLE_EQ(he.model_covariance.covariance(1, 0), 1.0e-10);
  EXPECT_DOUBLE_EQ(he.model_covariance.covariance(1, 1), 9.0e-8);
  EXPECT_TRUE(loadHandEye(dir / "ok.yaml").model_covariance.covariance.isApprox(he.model_covariance.covariance));
  // A file without one (a simulation truth) gives an empty covariance.
  std::ofstream(dir / "none.yaml") << poses;
  EXPECT_TRUE(loadHandEye(dir / "none.yaml").model_covariance.empty());
  // Wrong size and asymmetric matrices are refused, naming the field.
  std::ofstream(dir / "size.yaml") << poses << "model_covariance:\n  parameters: [q2.a, q3.a]\n  matrix: [1, 0, 0]\n";
  std::ofstream(dir / "asym.yaml") << poses
                                   << "model_covariance:\n  parameters: [q2.a, q3.a]\n  matrix: [1, 0.5, 0, 1]\n";
  for (const char* f : {"size.yaml", "asym.yaml"}) {
    try {
      loadHandEye(dir / f);
      FAIL() << f;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("model_covariance"), std::string::npos) << e.what();
    }
  }
}

TEST(LineLog, RefusesExistingFilesAndKeepsCompleteLines) {
  const fs::path dir = test::scratchDir("log");
  {
    LineLog log(dir / "t.csv", Overwrite::kRefuse);
    log.writeLine("a,b");
    log.writeLine("1,2");
    // Complete after every line, before the log is closed.
    EXPECT_EQ(readAll(dir / "t.csv"), "a,b\n1,2\n");
  }
  EXPECT_THROW(LineLog(dir / "t.csv", Overwrite::kRefuse), InputError);
  EXPECT_EQ(readAll(dir / "t.csv"), "a,b\n1,2\n");
  {
    LineLog log(dir / "t.csv", Overwrite::kAllow);
    log.writeLine("x");
  }
  EXPECT_EQ(readAll(dir / "t.csv"), "x\n");
  EXPECT_THROW(LineLog(dir / "missing_dir" / "t.csv", Overwrite::kAllow), InputError);
}

TEST(EstimateReport, TableAndJsonCarryEveryField) {
  RobotModel arm = phantomxReactor();
  JointEstimate ok;
  ok.status = EstimateStatus::kOk;
  ok.q = Eigen::VectorXd::LinSpaced(5, 0.1, 0.5);
  ok.sigma = Eigen::VectorXd::Constant(5, 1e-4);
  ok.covariance = Eigen::MatrixXd::Identity(5, 5) * 1e-8;
  JointSolution s;
  s.q = ok.q;
  s.branch = "shoulder front, elbow up";
  s.rms_px = 0.07;
  s.converged = true;
  ok.solutions = {s};
  ok.chosen = 0;
  JointEstimate missing;
  missing.status = EstimateStatus::kMapNotFound;
  std::vector<EstimateRecord> recs{makeEstimateRecord("a.png", ok, 6), makeEstimateRecord("b.png", missing, 0)};
  recs[0].reading = ok.q + Eigen::VectorXd::Constant(5, 0.001);
  const Table t = estimatesTable(arm, recs, AngleUnit::kDeg);
  const std::string csv = t.toCsv();
  EXPECT_NE(csv.find("q1-reading [deg]"), std::string::npos) << csv;
  EXPECT_NE(csv.find("map_not_found"), std::string::npos);
  EXPECT_NEAR(std::get<double>(t.rows()[0][3]), 0.1 * 180 / M_PI, 1e-12);
  EXPECT_NEAR(std::get<double>(t.rows()[0][13]), -0.001 * 180 / M_PI, 1e-12);
  const nlohmann::json j = estimatesJson(arm, recs, {{"robot", "r.yaml"}});
  EXPECT_EQ(j["format"], "armcal.estimates");
  EXPECT_EQ(j["format_version"], 1);
  EXPECT_EQ(j["estimates"][0]["status"], "ok");
  EXPECT_NEAR(j["estimates"][0]["minus_reading"][2].get<double>(), -0.001, 1e-15);
  EXPECT_EQ(j["estimates"][1]["status"], "map_not_found");
  EXPECT_FALSE(j["estimates"][1].contains("q"));
  const Table sum = estimateSummaryTable(arm, recs, AngleUnit::kRad);
  EXPECT_NEAR(std::get<double>(sum.rows()[0][2]), 0.001, 1e-12);
}

}  // namespace
}  // namespace armcal
