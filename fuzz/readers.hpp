// The readers armcal fuzzes (docs/testing.md): one row per file kind, shared by the libFuzzer
// harnesses (fuzz_reader.cpp, one executable fuzz_<name> per row) and by the GoogleTest suite
// tests/readers/, which replays every committed input in fuzz/corpus/<name>/ and
// fuzz/regressions/<name>/ through the same row.
//
// A row names the file the bytes are written to (inside a scratch folder: the name matters to
// readers that look at extensions or at neighbouring files) and calls the reader exactly as the
// CLI does. The contract for every input: the reader returns, or throws an armcal::Error whose
// message contains `scratch` (it names the file or its folder). A crash, a sanitizer report, a
// hang, a foreign exception (OpenCV, yaml-cpp, nlohmann-json, std) or an anonymous error is a bug.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "armcal/calibration/dataset.hpp"
#include "armcal/calibration/hand_eye_file.hpp"
#include "armcal/camera/camera_io.hpp"
#include "armcal/camera/image_file.hpp"
#include "armcal/capture/planned_capture.hpp"
#include "armcal/core/error.hpp"
#include "armcal/devices/joint_map.hpp"
#include "armcal/kinematics/robot_model.hpp"
#include "armcal/kinematics/urdf_robot.hpp"
#include "armcal/markers/marker_map.hpp"
#include "armcal/pipeline/run_config.hpp"
#include "armcal/pipeline/stage_stamp.hpp"
#include "armcal/report/calibration_report.hpp"
#include "armcal/report/detection_report.hpp"
#include "armcal/report/fk_check_report.hpp"
#include "armcal/report/ik_targets_report.hpp"
#include "armcal/report/kinematics_report.hpp"
#include "armcal/sim/render_truth.hpp"

namespace armcal::fuzz {

/// Writes `text` to `path` (creating folders), replacing it; false when that fails.
inline bool writeBytes(const std::filesystem::path& path, const char* data, std::size_t size) {
  std::error_code ec;
  std::filesystem::create_directories(path.parent_path(), ec);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data, static_cast<std::streamsize>(size));
  return static_cast<bool>(out);
}

/// One fuzzed reader.
struct Reader {
  const char* name;  ///< Harness fuzz_<name>, corpus fuzz/corpus/<name>/.
  const char* file;  ///< Where the input goes, relative to the scratch folder.
  /// Files written beside it once (relative path, content), e.g. a CSV a dataset may name.
  std::vector<std::pair<const char*, const char*>> fixtures;
  /// Calls the reader on the input at `path` (inside `scratch`).
  void (*read)(const std::filesystem::path& path);
};

/// Every fuzzed reader.
inline const std::vector<Reader>& readers() {
  namespace fs = std::filesystem;
  static const std::vector<Reader> table = {
      {"marker_map", "map.yaml", {}, [](const fs::path& p) { (void)loadMarkerMap(p); }},
      {"dictionary", "dict.yml", {}, [](const fs::path& p) { (void)loadDictionary(p.string()); }},
      {"robot_model", "robot.yaml", {}, [](const fs::path& p) { (void)loadRobotModel(p); }},
      // A URDF's chain with the default base and tip (the root link, the single leaf).
      {"urdf", "arm.urdf", {}, [](const fs::path& p) { (void)loadUrdfRobot(p); }},
      // The servo ↔ joint map of the Dynamixel joint source (devices).
      {"joint_map", "joint_map.yaml", {}, [](const fs::path& p) { (void)loadJointMap(p); }},
      // dataset.yaml with a valid joints.csv beside it, for inputs that name `joints_csv: joints.csv`.
      {"dataset",
       "dataset/dataset.yaml",
       {{"dataset/joints.csv", "sample,image,q1,q2\ns0,img0.png,0.1,0.2\ns1,img1.png,0,-1\n"}},
       [](const fs::path& p) { (void)loadDataset(p.parent_path()); }},
      {"joints_csv", "joints.csv", {}, [](const fs::path& p) { (void)loadJointCsv(p, "deg"); }},
      {"simulation_truth", "truth.yaml", {}, [](const fs::path& p) { (void)loadSimulationTruth(p); }},
      // Both camera flavours (OpenCV FileStorage YAML/XML/JSON, ROS camera_info): loadCamera tells
      // them apart by content; corpus/camera holds seeds of each.
      {"camera",
       "camera.yaml",
       {},
       [](const fs::path& p) {
         CameraFileInfo info;
         (void)loadCamera(p, &info);
       }},
      {"hand_eye", "hand_eye.yaml", {}, [](const fs::path& p) { (void)loadHandEye(p); }},
      {"image", "image.img", {}, [](const fs::path& p) { (void)readGrayImage(p); }},
      {"render_truth", "view.json", {}, [](const fs::path& p) { (void)readRenderTruth(p); }},
      // The files the seed configs name exist (empty placeholders), so inputs get past the
      // existence checks into the option parsing.
      {"run_config",
       "run/run.yaml",
       {{"run/camera.yaml", ""},
        {"run/truth.yaml", ""},
        {"run/map.yaml", ""},
        {"run/robot.yaml", ""},
        {"run/dataset/dataset.yaml", ""},
        {"run/calib/a.png", ""},
        {"run/calib/b.png", ""},
        {"run/calib/c.png", ""},
        {"run/views/v1.png", ""}},
       [](const fs::path& p) { (void)loadRunConfig(p); }},
      // The JSON documents `detect`, `calibrate` and the run's fk stage write, which the run's later
      // stages and its report read back.
      {"detections", "detections.json", {}, [](const fs::path& p) { (void)readDetections(p); }},
      {"calibration_report", "calibration_report.json", {}, [](const fs::path& p) { (void)readCalibrationReport(p); }},
      {"fk_check", "fk_check.json", {}, [](const fs::path& p) { (void)readFkCheck(p); }},
      // A plan-poses CSV as `armcal capture --poses plan.csv --held-out-poses held.csv` takes it
      // (degrees, a 5-joint arm).
      {"capture_poses",
       "plan.csv",
       {{"held.csv", "sample,image,q1,q2,q3,q4,q5\nh900,images/h900.png,0,10,-20,30,5\n"}},
       [](const fs::path& p) { (void)loadCapturePoses(p, p.parent_path() / "held.csv", "deg", 5); }},
      // A run stage's record, read to decide whether a stage can be reused.
      {"stage_stamp", "stage/stamp.json", {}, [](const fs::path& p) { (void)readStageStamp(p.parent_path()); }},
      // The documents of `armcal ik --json` and the run's ik stage (one per target, and the list of
      // targets with the paper's Table 5 check), which the run's report reads back.
      {"ik", "target_1.json", {}, [](const fs::path& p) { (void)readIkDocument(p); }},
      {"ik_targets", "targets.json", {}, [](const fs::path& p) { (void)readIkTargets(p); }},
  };
  return table;
}

/// The row called `name`, or nullptr.
inline const Reader* findReader(const std::string& name) {
  for (const auto& r : readers())
    if (name == r.name) return &r;
  return nullptr;
}

/// Writes the row's fixtures under `scratch`.
inline void writeFixtures(const Reader& r, const std::filesystem::path& scratch) {
  for (const auto& [rel, text] : r.fixtures) writeBytes(scratch / rel, text, std::string(text).size());
}

/// The outcome of one input.
struct Outcome {
  bool ok = true;       ///< Loaded, or failed with an armcal::Error naming the scratch folder.
  std::string message;  ///< The error message (or what went wrong).
};

/// Runs the row's reader on `data` written to `scratch / r.file`.
inline Outcome runReader(const Reader& r, const std::filesystem::path& scratch, const char* data, std::size_t size) {
  const std::filesystem::path path = scratch / r.file;
  if (!writeBytes(path, data, size)) return {false, "cannot write " + path.string()};
  try {
    r.read(path);
  } catch (const armcal::Error& e) {
    const std::string msg = e.what();
    if (msg.find(scratch.string()) == std::string::npos) return {false, "error names no file: " + msg};
    return {true, msg};
  } catch (const std::exception& e) {
    return {false, std::string("foreign exception escaped: ") + e.what()};
  } catch (...) {
    return {false, "non-std exception escaped"};
  }
  return {true, ""};
}

}  // namespace armcal::fuzz
