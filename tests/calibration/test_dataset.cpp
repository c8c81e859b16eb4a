// Dataset files: round trips (radians and degrees, truth, CSV readings) and the bad-input messages.
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "armcal/calibration/dataset.hpp"
#include "armcal/core/error.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

void write(const std::filesystem::path& p, const std::string& text) {
  std::ofstream f(p);
  f << text;
}

Pose randomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  Pose T = Pose::Identity();
  T.linear() = fromRollPitchYaw(u(rng), u(rng) / 2, u(rng));
  T.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.1;
  return T;
}

TEST(Dataset, RoundTripInDegreesKeepsEverything) {
  const auto dir = test::scratchDir("ds");
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.6, 2.6);
  Dataset ds;
  ds.folder = dir;
  ds.robot_file = "robot.yaml";
  ds.camera_file = "camera.yaml";
  ds.map_file = "maps/a.yaml";
  ds.truth_file = "truth.yaml";
  ds.joint_units = "deg";
  ds.joint_resolution = 300.0 / 1024 * M_PI / 180;
  for (int i = 0; i < 7; ++i) {
    DatasetSample s;
    s.name = "s" + std::to_string(i);
    s.image = "images/s" + std::to_string(i) + ".png";
    for (int j = 0; j < 5; ++j) s.q.push_back(i == 0 ? (j == 0 ? M_PI : -M_PI) : u(rng));  // edge: ±180°
    s.held_out = i % 3 == 0;
    if (i % 2) {
      s.q_true = s.q;
      s.base_T_cam_true = randomPose(rng);
    }
    ds.samples.push_back(s);
  }
  saveDataset(ds, Overwrite::kRefuse);
  EXPECT_THROW(saveDataset(ds, Overwrite::kRefuse), InputError);  // no silent overwrite
  const Dataset back = loadDataset(dir);
  EXPECT_EQ(back.robot_file, ds.robot_file);
  EXPECT_EQ(back.map_file, ds.map_file);
  EXPECT_EQ(back.truth_file, ds.truth_file);
  EXPECT_NEAR(back.joint_resolution, ds.joint_resolution, 1e-12);
  ASSERT_EQ(back.samples.size(), ds.samples.size());
  for (std::size_t i = 0; i < ds.samples.size(); ++i) {
    EXPECT_EQ(back.samples[i].name, ds.samples[i].name);
    EXPECT_EQ(back.samples[i].image, ds.samples[i].image);
    EXPECT_EQ(back.samples[i].held_out, ds.samples[i].held_out);
    for (std::size_t j = 0; j < 5; ++j) EXPECT_NEAR(back.samples[i].q[j], ds.samples[i].q[j], 1e-10);
    ASSERT_EQ(back.samples[i].base_T_cam_true.has_value(), ds.samples[i].base_T_cam_true.has_value());
    if (ds.samples[i].base_T_cam_true) {
      EXPECT_TRUE(back.samples[i].base_T_cam_true->isApprox(*ds.samples[i].base_T_cam_true, 1e-10));
    }
  }
  EXPECT_EQ(back.calibrationIndices().size() + back.heldOutIndices().size(), ds.samples.size());
  EXPECT_EQ(back.resolve("images/x.png"), dir / "images/x.png");
}

TEST(Dataset, TruthFileRoundTrip) {
  const auto dir = test::scratchDir("truth");
  std::mt19937 rng(5);
  SimulationTruth t;
  t.robot_file = "robot_true.yaml";
  t.ee_T_cam = randomPose(rng);
  t.base_T_map = randomPose(rng);
  t.joint_quantum = 0.005;
  t.floor_mean_m = 4e-4;
  t.floor_max_m = 9e-4;
  t.floor_all_mean_m = 4.2e-4;
  saveSimulationTruth(dir / "truth.yaml", t, Overwrite::kRefuse);
  const SimulationTruth b = loadSimulationTruth(dir / "truth.yaml");
  EXPECT_TRUE(b.ee_T_cam.isApprox(t.ee_T_cam, 1e-12));
  EXPECT_TRUE(b.base_T_map.isApprox(t.base_T_map, 1e-12));
  EXPECT_DOUBLE_EQ(b.floor_mean_m, t.floor_mean_m);
  EXPECT_EQ(b.robot_file, t.robot_file);
}

TEST(Dataset, JointReadingsFromCsv) {
  const auto dir = test::scratchDir("csv");
  write(dir / "dataset.yaml",
        "format: armcal.dataset\nformat_version: 1\nrobot: r.yaml\ncamera: c.yaml\nmap: m.yaml\n"
        "joint_units: deg\njoints_csv: joints.csv\n");
  write(dir / "joints.csv",
        "# captured 2026-12-12\nsample,image,q1,q2,q3\na,img/a.png,90,0,-45\nb,img/b.png,1.5,2,3\n");
  const Dataset ds = loadDataset(dir / "dataset.yaml");
  ASSERT_EQ(ds.samples.size(), 2u);
  EXPECT_NEAR(ds.samples[0].q[0], M_PI / 2, 1e-12);
  EXPECT_NEAR(ds.samples[0].q[2], -M_PI / 4, 1e-12);
  EXPECT_EQ(ds.samples[1].image, "img/b.png");
  // CSV written by saveJointCsv reads back.
  saveJointCsv(dir / "out.csv", {{0.1, 0.2, 0.3}}, {"x"}, {"x.png"}, "rad", Overwrite::kRefuse);
  const auto back = loadJointCsv(dir / "out.csv", "rad");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_NEAR(back[0].q[1], 0.2, 1e-12);
}

TEST(Dataset, BadInputNamesFileAndSample) {
  const auto dir = test::scratchDir("bad");
  const std::string head = "format: armcal.dataset\nformat_version: 1\nrobot: r.yaml\ncamera: c.yaml\nmap: m.yaml\n";
  auto message = [&](const std::string& yaml, std::size_t n_joints = 0) {
    write(dir / "dataset.yaml", yaml);
    try {
      const Dataset ds = loadDataset(dir);
      if (n_joints) validateJointCount(ds, n_joints);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(head + "samples:\n  - {name: a, image: a.png, q: [1, 2, 3, 4, 5]}\n  - {name: b, image: b.png, q: "
                           "[1, 2, 3, 4]}\n",
                    5)
                .find("dataset.yaml: sample 'b': expected 5 joint values"),
            std::string::npos);
  EXPECT_NE(message(head + "samples:\n  - {name: a, image: a.png, q: [1, x]}\n")
                .find("sample 'a': field 'q[1]': expected a number, got 'x'"),
            std::string::npos);
  EXPECT_NE(message(head + "joint_units: grad\nsamples: []\n").find("joint units"), std::string::npos);
  EXPECT_NE(message("format: armcal.dataset\nformat_version: 7\n").find("format_version"), std::string::npos);
  EXPECT_NE(message(head + "samples: []\n").find("no samples"), std::string::npos);
  EXPECT_NE(message(head + "samples:\n  - {name: a, image: a.png, q: [1]}\n  - {name: a, image: b.png, q: [1]}\n")
                .find("duplicate sample name 'a'"),
            std::string::npos);
  EXPECT_NE(message(head + "samples:\n  - {name: a, image: a.png, q: [1], role: test}\n").find("role"),
            std::string::npos);
  write(dir / "j.csv", "sample,image,q1,q2\na,a.png,1,2\nb,b.png,1\n");
  try {
    loadJointCsv(dir / "j.csv", "deg");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("j.csv: line 3 (sample 'b'): expected 2 joint values"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace armcal
