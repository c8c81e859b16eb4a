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

TEST(Dataset, ToolPosesRoundTripInMillimetresWithoutARobot) {
  const auto dir = test::scratchDir("ds_tool");
  std::mt19937 rng(5);
  Dataset ds;
  ds.folder = dir;
  ds.camera_file = "camera.yaml";
  ds.map_file = "map.yaml";
  ds.setup = HandEyeSetup::kEyeToHand;
  ds.pose_length_units = "mm";
  ds.pose_angle_units = "deg";
  ds.pose_sigma_position = 2e-4;
  ds.pose_sigma_rotation = 0.02 * M_PI / 180;
  for (int i = 0; i < 4; ++i) {
    DatasetSample s;
    s.name = "s" + std::to_string(i);
    s.image = "images/" + s.name + ".png";
    s.base_T_tool = randomPose(rng);
    ds.samples.push_back(s);
  }
  saveDataset(ds, Overwrite::kRefuse);
  const Dataset back = loadDataset(dir);
  EXPECT_TRUE(back.robot_file.empty());
  EXPECT_TRUE(back.hasToolPoses());
  EXPECT_EQ(back.setup, HandEyeSetup::kEyeToHand);
  EXPECT_NEAR(back.pose_sigma_position, 2e-4, 1e-15);
  EXPECT_NEAR(back.pose_sigma_rotation, 0.02 * M_PI / 180, 1e-15);
  ASSERT_EQ(back.samples.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_TRUE(back.samples[i].q.empty());
    EXPECT_LT((back.samples[i].base_T_tool->matrix() - ds.samples[i].base_T_tool->matrix()).norm(), 1e-12);
  }
  EXPECT_THROW(back.robotPath(), InputError);
  try {
    validateJointCount(back, 5);
    FAIL() << "a sample without joints passed the joint count";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no joint readings"), std::string::npos) << e.what();
  }
}

TEST(Dataset, EveryToolRotationFormGivesTheSamePose) {
  // One pose: translation (0.4, -0.05, 0.3) m, rotation 120° about (1, 1, 1)/√3 — as a matrix,
  // a quaternion, ROS roll-pitch-yaw and a rotation vector, in mm and degrees.
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 1, 1).normalized();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(2 * M_PI / 3, axis).toRotationMatrix();
  const Eigen::Quaterniond qn(R);
  const Eigen::Vector3d rpy = rollPitchYaw(R) * 180 / M_PI;
  const Eigen::Vector3d rv = axis * 120.0;
  char body[2048];
  std::snprintf(body, sizeof body,
                "format: armcal.dataset\nformat_version: 1\ncamera: c.yaml\nmap: m.yaml\n"
                "pose_units: {length: mm, angle: deg}\nsamples:\n"
                "  - {image: a.png, base_T_tool: [%.17g, %.17g, %.17g, 400, %.17g, %.17g, %.17g, -50, %.17g, %.17g, "
                "%.17g, 300, 0, 0, 0, 1]}\n"
                "  - {image: b.png, tool_position: [400, -50, 300], tool_quaternion: [%.17g, %.17g, %.17g, %.17g]}\n"
                "  - {image: c.png, tool_position: [400, -50, 300], tool_rpy: [%.17g, %.17g, %.17g]}\n"
                "  - {image: d.png, tool_position: [400, -50, 300], tool_rotation_vector: [%.17g, %.17g, %.17g]}\n",
                R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2), qn.x(), qn.y(), qn.z(),
                qn.w(), rpy.x(), rpy.y(), rpy.z(), rv.x(), rv.y(), rv.z());
  const auto dir = test::scratchDir("ds_forms");
  write(dir / "dataset.yaml", body);
  const Dataset ds = loadDataset(dir);
  ASSERT_EQ(ds.samples.size(), 4u);
  for (const auto& s : ds.samples) {
    ASSERT_TRUE(s.base_T_tool) << s.name;
    EXPECT_LT((s.base_T_tool->linear() - R).norm(), 1e-9) << s.name;
    EXPECT_LT((s.base_T_tool->translation() - Eigen::Vector3d(0.4, -0.05, 0.3)).norm(), 1e-12) << s.name;
  }
}

TEST(Dataset, BadToolPosesNameTheFileTheSampleAndTheField) {
  const auto dir = test::scratchDir("ds_bad_tool");
  const std::string head = "format: armcal.dataset\nformat_version: 1\ncamera: c.yaml\nmap: m.yaml\nsamples:\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"  - {name: p, image: a.png, tool_position: [1, 2, 3], tool_quaternion: [0, 0, 0, 2]}\n",
       "sample 'p': field 'tool_quaternion': expected a unit quaternion"},
      {"  - {name: p, image: a.png, tool_position: [1, 2, 3]}\n", "needs exactly one of"},
      {"  - {name: p, image: a.png, tool_quaternion: [0, 0, 0, 1]}\n", "no 'tool_position'"},
      {"  - {name: p, image: a.png, base_T_tool: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1], "
       "tool_position: [1, 2, 3], tool_rpy: [0, 0, 0]}\n",
       "either as 'base_T_tool' or as 'tool_position'"},
      {"  - {name: p, image: a.png, base_T_tool: [2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}\n", "base_T_tool"},
      {"  - {name: p, image: a.png, q: [1, 2]}\n", "field 'robot' is required"},
  };
  for (const auto& [sample, expected] : cases) {
    write(dir / "dataset.yaml", head + sample);
    try {
      loadDataset(dir);
      ADD_FAILURE() << "accepted: " << sample;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("dataset.yaml"), std::string::npos) << e.what();
    }
  }
  write(dir / "dataset.yaml",
        head + "  - {image: a.png, tool_position: [1, 2, 3], tool_rpy: [0, 0, 0]}\n" + "pose_units: {length: inch}\n");
  EXPECT_THROW(loadDataset(dir), InputError);
  write(dir / "dataset.yaml",
        head + "  - {image: a.png, tool_position: [1, 2, 3], tool_rpy: [0, 0, 0]}\n" + "setup: eye_on_hand\n");
  EXPECT_THROW(loadDataset(dir), InputError);
}

}  // namespace
}  // namespace armcal
