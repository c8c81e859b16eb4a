// `armcal demo --quick` and `armcal run` through the built executable: the demo-style report in
// headless Chromium, bad input (missing files, camera size ≠ image size, wrong map dictionary,
// foreign output folder) and a run killed mid-stage that resumes with intact outputs.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <yaml-cpp/yaml.h>
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <thread>

#include "armcal/kinematics/robot_model.hpp"
#include "support/browser_check.hpp"
#include "support/cli_run.hpp"
#include "support/console_width.hpp"
#include "support/test_support.hpp"

namespace {

using ::armcal::test::readFile;
namespace fs = std::filesystem;

using ::armcal::test::CliRun;
CliRun armcal(const std::string& args) { return ::armcal::test::runArmcalCli(args); }

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// One quick demo for every test here (half-size images, 8 views, 12 + 3 samples).
const fs::path& quickDemo() {
  static const fs::path dir = [] {
    const fs::path d = fs::path(ARMCAL_BINARY_DIR) / "test-scratch" / "cli_run_demo";
    fs::remove_all(d);
    const CliRun r = armcal("demo --quick --output " + q(d));
    EXPECT_EQ(r.code, 0) << r.output;
    armcal::test::expectConsoleFits(r.output, "armcal demo --quick");
    return d;
  }();
  return dir;
}

// A copy of the demo's config with `replace` substituted for `what`, in the demo's inputs folder.
fs::path variant(const std::string& name, const std::string& what, const std::string& replace) {
  const fs::path in = quickDemo() / "inputs";
  std::string text = readFile(in / "run.yaml");
  const auto at = text.find(what);
  EXPECT_NE(at, std::string::npos) << what;
  if (at != std::string::npos) text.replace(at, what.size(), replace);
  const fs::path out = in / (name + ".yaml");
  std::ofstream(out) << text;
  return out;
}

void quickDemoPrintsTheReportAndEveryStage() {
  SCOPED_TRACE("QuickDemoPrintsTheReportAndEveryStage");
  const fs::path d = quickDemo();
  ASSERT_TRUE(fs::exists(d / "report.html"));
  // A second run reuses everything.
  const CliRun r = armcal("demo --quick --output " + q(d));
  ASSERT_EQ(r.code, 0) << r.output;
  armcal::test::expectConsoleFits(r.output, "armcal demo --quick (again)");
  EXPECT_NE(r.output.find("[inputs] up to date"), std::string::npos) << r.output;
  for (const char* s : {"camera", "validate", "poses", "fk", "identify", "ik", "estimate", "report"}) {
    EXPECT_NE(r.output.find(std::string("[") + s + "] up to date"), std::string::npos) << s << "\n" << r.output;
  }
  EXPECT_NE(r.output.find("report: " + (fs::absolute(d) / "report.html").lexically_normal().string()),
            std::string::npos)
      << r.output;
}

void reportRendersInHeadlessChromium() {
  SCOPED_TRACE("ReportRendersInHeadlessChromium");
  const std::string exe = armcal::test::findChromium();
  if (exe.empty()) GTEST_SKIP() << "chromium not installed (scripts/install-deps.sh installs it)";
  const fs::path html = fs::absolute(quickDemo() / "report.html");
  const fs::path dir = armcal::test::scratchDir("browser");
  const fs::path shot = dir / "report.png";
  ASSERT_EQ(armcal::test::screenshot(exe, html, shot, 1280, 4000, dir / "profile1"), 0);
  const cv::Mat img = cv::imread(shot.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 1280);
  EXPECT_EQ(img.rows, 4000);
  cv::Mat grey, ink;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  cv::threshold(grey, ink, 245, 255, cv::THRESH_BINARY_INV);
  EXPECT_GT(cv::countNonZero(ink) / static_cast<double>(img.total()), 0.03) << "page looks blank";
  EXPECT_GT(armcal::test::countColor(img, 0x0072B2), 400);  // palette blue: plots are drawn

  const nlohmann::json check = armcal::test::probePage(exe, html, dir);
  SCOPED_TRACE(check.dump());
  // Reprojection per view, residuals over the image, residual histogram, map distances, DH corrections,
  // position error per sample, the arm in 3-D, estimated vs read joints, joint differences.
  EXPECT_EQ(check.at("plots").get<int>(), 9);
  EXPECT_EQ(check.at("plots_laid_out"), check.at("plots"));
  EXPECT_GE(check.at("images").get<int>(), 1);  // detection overlays
  EXPECT_EQ(check.at("images_decoded"), check.at("images"));
  EXPECT_EQ(check.at("resources"), 0);
  EXPECT_EQ(check.at("external"), 0);
  EXPECT_TRUE(check.at("errors").empty());
}

void missingFilesAreNamed() {
  SCOPED_TRACE("MissingFilesAreNamed");
  const fs::path cfg = variant("missing_dataset", "dataset: dataset", "dataset: no_such_dataset");
  CliRun r = armcal("run " + q(cfg) + " -o " + q(armcal::test::scratchDir("missing")));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("missing_dataset.yaml: field 'dataset': file not found"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no_such_dataset"), std::string::npos) << r.output;
  r = armcal("run " + q(quickDemo() / "inputs" / "absent.yaml"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("absent.yaml: config file not found"), std::string::npos) << r.output;
}

void cameraOfAnotherSizeIsRefused() {
  SCOPED_TRACE("CameraOfAnotherSizeIsRefused");
  const fs::path in = quickDemo() / "inputs";
  // The full-size paper camera against half-size images.
  std::ofstream(in / "camera_full.yaml")
      << "%YAML:1.0\n---\nimage_width: 2430\nimage_height: 1984\n"
         "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
         "   data: [7567., 0., 1239., 0., 7590., 1023., 0., 0., 1.]\n"
         "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
         "   data: [0., 0., 0., 0., 0.]\n";
  const std::string body = readFile(in / "run.yaml");
  const auto a = body.find("camera:"), b = body.find("map:");
  std::ofstream(in / "wrong_camera.yaml") << body.substr(0, a) << "camera:\n  file: camera_full.yaml\n"
                                          << body.substr(b);
  const fs::path out = armcal::test::scratchDir("wrong_camera");
  const CliRun r = armcal("run " + q(in / "wrong_camera.yaml") + " -o " + q(out));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("image is 1215x992 px but the camera"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("2430x1984"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "stages" / "camera" / "stamp.json"));
}

void mapOfAnotherDictionaryIsRefused() {
  SCOPED_TRACE("MapOfAnotherDictionaryIsRefused");
  const fs::path in = quickDemo() / "inputs";
  std::ofstream(in / "map_4x4.yaml")
      << "format: armcal.marker_map\nformat_version: 1\nname: wrong_dictionary\n"
         "dictionary: DICT_4X4_50\nmarker_size: 0.08\n"
         "grid: {cols: 2, rows: 3, first_id: 14, pitch: [0.1135, 0.0945], order: column}\n";
  const fs::path cfg = variant("wrong_map", "map: paper_a", "map: map_4x4.yaml");
  const CliRun r = armcal("run " + q(cfg) + " -o " + q(armcal::test::scratchDir("wrong_map")));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("DICT_6X6_250"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("does not match"), std::string::npos) << r.output;
}

void foreignFolderAndUnknownStageAreRefused() {
  SCOPED_TRACE("ForeignFolderAndUnknownStageAreRefused");
  const fs::path out = armcal::test::scratchDir("foreign");
  std::ofstream(out / "thesis.tex") << "precious";
  CliRun r = armcal("run " + q(quickDemo() / "inputs" / "run.yaml") + " -o " + q(out));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("holds no armcal run"), std::string::npos) << r.output;
  EXPECT_EQ(readFile(out / "thesis.tex"), "precious");
  r = armcal("run " + q(quickDemo() / "inputs" / "run.yaml") + " -o " + q(out / "new") + " --from calibrate");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown stage"), std::string::npos) << r.output;
}

void killedMidStageResumesWithIntactOutputs() {
  SCOPED_TRACE("KilledMidStageResumesWithIntactOutputs");
  const fs::path cfg = quickDemo() / "inputs" / "run.yaml";
  const fs::path out = armcal::test::scratchDir("killed");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1);
    ::dup2(devnull, 2);
    ::execl(ARMCAL_EXE, ARMCAL_EXE, "run", cfg.c_str(), "-o", out.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait until the poses stage is running (the camera and validate stages are stamped), then kill -9.
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(out / "stages" / "poses") && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it could be killed";
  ASSERT_TRUE(fs::exists(out / "stages" / "camera" / "stamp.json"));
  EXPECT_FALSE(fs::exists(out / "report.html"));

  const CliRun r = armcal("run " + q(cfg) + " -o " + q(out));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("[camera] up to date"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("[validate] up to date"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("[estimate] done"), std::string::npos) << r.output;
  // Every output parses and no temporary file is left behind.
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    EXPECT_EQ(name.find(".tmp-"), std::string::npos) << e.path();
    if (e.path().extension() == ".json") {
      // parse() is warn_unused_result, which a (void) cast does not silence in GCC: keep the value.
      EXPECT_NO_THROW({
        const nlohmann::json parsed = nlohmann::json::parse(readFile(e.path()));
        EXPECT_FALSE(parsed.is_discarded());
      }) << e.path();
    }
  }
  // And the resumed run's results equal an uninterrupted run's (to rounding: OpenCV's and Eigen's
  // vectorised sums may differ in the last bits between processes).
  const auto resumed = armcal::loadRobotModel(out / "stages" / "identify" / "robot_calibrated.yaml").dhParameters();
  const auto whole =
      armcal::loadRobotModel(quickDemo() / "stages" / "identify" / "robot_calibrated.yaml").dhParameters();
  ASSERT_EQ(resumed.size(), whole.size());
  for (std::size_t i = 0; i < whole.size(); ++i) EXPECT_NEAR(resumed[i], whole[i], 1e-6) << "DH parameter " << i;
}

}  // namespace

// One result, one writer: the run's camera stage writes stages/camera/camera.yaml and
// calibration_report.json through the same calibration and writers as `armcal calibrate -o --json`
// (with --truth for the config's camera.truth), so on the same chessboard images the files are byte
// for byte the same.
void cameraStageFilesAreTheCalibrateCommandsFiles() {
  SCOPED_TRACE("CameraStageFilesAreTheCalibrateCommandsFiles");
  const fs::path d = quickDemo();
  const nlohmann::json cfg = nlohmann::json::parse(readFile(d / "run.json")).at("config").at("camera");
  ASSERT_TRUE(cfg.contains("chessboard")) << "the quick demo calibrates from a chessboard";
  const nlohmann::json& cb = cfg.at("chessboard");
  ASSERT_GE(cb.at("images").size(), 3u);
  const fs::path out = armcal::test::scratchDir("calibrate-command");
  std::string args = "calibrate --cols " + std::to_string(cb.at("cols").get<int>()) + " --rows " +
                     std::to_string(cb.at("rows").get<int>());
  char square[64];
  std::snprintf(square, sizeof square, " --square %.17g", cb.at("square").get<double>());
  args += square + std::string(" -o ") + q(out / "camera.yaml") + " --json " + q(out / "calibration_report.json");
  if (cb.contains("model")) args += " --model " + cb.at("model").get<std::string>();
  ASSERT_TRUE(cfg.contains("truth")) << "the quick demo gives the true camera";
  args += " --truth " + q(cfg.at("truth").get<std::string>());
  for (const auto& f : cb.at("images")) args += " " + q(f.get<std::string>());
  const CliRun r = ::armcal::test::runArmcalCli(args);
  ASSERT_EQ(r.code, 0) << r.output;
  const fs::path stage = d / "stages" / "camera";
  EXPECT_EQ(readFile(out / "camera.yaml"), readFile(stage / "camera.yaml"));
  ASSERT_TRUE(fs::exists(stage / "calibration_report.json")) << "the camera stage writes no calibration_report.json";
  EXPECT_EQ(readFile(out / "calibration_report.json"), readFile(stage / "calibration_report.json"));
  EXPECT_FALSE(fs::exists(stage / "result.json"));
}

// The run's poses stage writes detections.json through the writer `armcal detect --json` uses: for
// the camera, map and images the document records, the command's document is byte for byte the stage's.
void posesStageDocumentIsTheDetectCommandsDocument() {
  SCOPED_TRACE("PosesStageDocumentIsTheDetectCommandsDocument");
  const fs::path stage = quickDemo() / "stages" / "poses";
  ASSERT_TRUE(fs::exists(stage / "detections.json")) << "the poses stage writes no detections.json";
  EXPECT_FALSE(fs::exists(stage / "result.json"));
  const nlohmann::json doc = nlohmann::json::parse(readFile(stage / "detections.json"));
  const fs::path out = armcal::test::scratchDir("detect-command") / "detections.json";
  std::string args = "detect --camera " + q(doc.at("camera_file").get<std::string>()) + " --map " +
                     q(doc.at("map").at("source").get<std::string>()) + " --json " + q(out);
  ASSERT_GE(doc.at("images").size(), 3u);
  for (const auto& im : doc.at("images")) args += " " + q(im.at("file").get<std::string>());
  const CliRun r = ::armcal::test::runArmcalCli(args);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(readFile(out), readFile(stage / "detections.json"));
}

// The run's estimate stage writes estimates.csv / estimates.json through the writer `armcal estimate`
// uses: for the inputs the stage records, the command's files are byte for byte the stage's.
void estimateStageFilesAreTheEstimateCommandsFiles() {
  SCOPED_TRACE("EstimateStageFilesAreTheEstimateCommandsFiles");
  const fs::path stage = quickDemo() / "stages" / "estimate";
  const nlohmann::json j = nlohmann::json::parse(readFile(stage / "estimates.json"));
  const nlohmann::json& in = j.at("inputs");
  const fs::path out = armcal::test::scratchDir("estimate-command");
  const CliRun r = ::armcal::test::runArmcalCli(
      "estimate --dataset " + q(in.at("dataset").get<std::string>()) + " --robot " +
      q(in.at("robot").get<std::string>()) + " --camera " + q(in.at("camera").get<std::string>()) + " --map " +
      q(in.at("map").get<std::string>()) + " --hand-eye " + q(in.at("hand_eye").get<std::string>()) + " -o " +
      q(out / "estimates.csv") + " --json " + q(out / "estimates.json"));
  ASSERT_LE(r.code, 5) << r.output;  // per-image failures still write both files
  ASSERT_TRUE(fs::exists(out / "estimates.json")) << r.output;
  EXPECT_EQ(readFile(out / "estimates.csv"), readFile(stage / "estimates.csv"));
  EXPECT_EQ(readFile(out / "estimates.json"), readFile(stage / "estimates.json"));
}

// The difference of two JSON documents, for a failure message (empty when they are equal).
std::string jsonDiff(const nlohmann::json& a, const nlohmann::json& b) {
  const nlohmann::json d = nlohmann::json::diff(a, b);
  return d.empty() ? std::string() : d.dump(1).substr(0, 4000);
}

// The run's validate stage writes validation.json through the writer `armcal validate --json` uses:
// for the camera, map and images the document records, the command's document is the stage's.
void validateStageDocumentIsTheValidateCommandsDocument() {
  SCOPED_TRACE("ValidateStageDocumentIsTheValidateCommandsDocument");
  const fs::path stage = quickDemo() / "stages" / "validate";
  ASSERT_TRUE(fs::exists(stage / "validation.json")) << "the validate stage writes no validation.json";
  const nlohmann::json doc = nlohmann::json::parse(readFile(stage / "validation.json"));
  const fs::path out = armcal::test::scratchDir("validate-command") / "validation.json";
  std::string args = "validate --camera " + q(doc.at("camera_file").get<std::string>()) + " --map " +
                     q(doc.at("map").at("source").get<std::string>()) + " --json " + q(out);
  if (!doc.at("distance").at("true_m").is_null()) {
    char t[64];
    std::snprintf(t, sizeof t, " --true-distance %.17g", doc.at("distance").at("true_m").get<double>());
    args += t;
  }
  ASSERT_GE(doc.at("images").size(), 3u);
  for (const auto& im : doc.at("images")) args += " " + q(im.get<std::string>());
  const CliRun r = ::armcal::test::runArmcalCli(args);
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json cli = nlohmann::json::parse(readFile(out));
  EXPECT_EQ(cli, doc) << jsonDiff(cli, doc);
  EXPECT_GT(doc.at("markers").size(), 6u);
}

// The run's identify stage writes its files through the writer `armcal identify` uses: for the same
// dataset, camera, map and robot the command's identification.json (with every other file) is the
// stage's. The demo names its map and robot by preset; this run uses the dataset's files, which the
// command reads, and the dataset is given the stage's calibrated camera.
void identifyStageFilesAreTheIdentifyCommandsFiles() {
  SCOPED_TRACE("IdentifyStageFilesAreTheIdentifyCommandsFiles");
  const fs::path in = quickDemo() / "inputs";
  std::string cfg_text = readFile(in / "run.yaml");
  for (const auto& [what, by] : {std::pair<std::string, std::string>{"map: paper_a", "map: dataset/map.yaml"},
                                 {"robot: phantomx_reactor", "robot: dataset/robot.yaml"}}) {
    const auto at = cfg_text.find(what);
    ASSERT_NE(at, std::string::npos) << what;
    cfg_text.replace(at, what.size(), by);
  }
  std::ofstream(in / "dataset_files.yaml") << cfg_text;
  // The demo's camera stage is reused (same chessboard images and options); the rest is recomputed.
  const fs::path run = armcal::test::scratchDir("identify-run");
  fs::create_directories(run / "stages");
  fs::copy_file(quickDemo() / "run.json", run / "run.json");
  fs::copy(quickDemo() / "stages" / "camera", run / "stages" / "camera", fs::copy_options::recursive);
  CliRun r = ::armcal::test::runArmcalCli("run " + q(in / "dataset_files.yaml") + " -o " + q(run) + " --force");
  ASSERT_EQ(r.code, 0) << r.output;
  armcal::test::expectConsoleFits(r.output, "armcal run");
  EXPECT_NE(r.output.find("[camera] up to date"), std::string::npos) << r.output;
  const fs::path stage = run / "stages" / "identify";
  ASSERT_TRUE(fs::exists(stage / "identification.json")) << "the identify stage writes no identification.json";

  std::string ds_text = readFile(in / "dataset" / "dataset.yaml");
  const auto at = ds_text.find("camera: camera.yaml");
  ASSERT_NE(at, std::string::npos);
  ds_text.replace(at, std::string("camera: camera.yaml").size(),
                  "camera: " + fs::absolute(run / "stages" / "camera" / "camera.yaml").lexically_normal().string());
  const fs::path ds = in / "dataset" / "dataset_stage_camera.yaml";
  std::ofstream(ds) << ds_text;
  const fs::path out = armcal::test::scratchDir("identify-command");
  r = ::armcal::test::runArmcalCli("identify " + q(fs::absolute(ds).lexically_normal()) + " --folds 0 -o " + q(out));
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json cli = nlohmann::json::parse(readFile(out / "identification.json"));
  const nlohmann::json doc = nlohmann::json::parse(readFile(stage / "identification.json"));
  EXPECT_EQ(cli, doc) << jsonDiff(cli, doc);
  for (const char* f : {"identification.yaml", "parameters.csv", "validation.csv", "robot_calibrated.yaml"}) {
    EXPECT_EQ(readFile(out / f), readFile(stage / f)) << f;
  }
}

// " x1 x2 …" with every number to 17 significant digits (read back bit for bit).
std::string numbers(const nlohmann::json& a) {
  std::string out;
  char b[40];
  for (const auto& v : a) {
    std::snprintf(b, sizeof b, " %.17g", v.get<double>());
    out += b;
  }
  return out;
}

// The run's ik stage writes one armcal.ik document per target through the solver and writer of
// `armcal ik --refine-idealised`: for the robot, target and reading targets.json records, the
// command's document is byte for byte the stage's. A target the stage's document calls unreachable
// (beyond armcal ik's default tolerances) makes the command exit 4 and write nothing; with wider
// tolerances it writes the stage's document except for "reachable".
void ikStageDocumentsAreTheIkCommandsDocuments() {
  SCOPED_TRACE("IkStageDocumentsAreTheIkCommandsDocuments");
  const fs::path stage = quickDemo() / "stages" / "ik";
  EXPECT_FALSE(fs::exists(stage / "result.json"));
  ASSERT_TRUE(fs::exists(stage / "targets.json")) << "the ik stage writes no targets.json";
  const nlohmann::json list = nlohmann::json::parse(readFile(stage / "targets.json"));
  EXPECT_EQ(list.at("format"), "armcal.ik_targets");
  const fs::path out = armcal::test::scratchDir("ik-command");
  int byte_equal = 0, unreachable = 0;
  ASSERT_GE(list.at("targets").size(), 2u);
  for (const auto& t : list.at("targets")) {
    const std::string name = t.at("name").get<std::string>();
    const fs::path doc_file = stage / t.at("document").get<std::string>();
    const nlohmann::json doc = nlohmann::json::parse(readFile(doc_file));
    std::string args = "ik --robot " + q(list.at("robot_file").get<std::string>()) + " --refine-idealised";
    args += t.contains("htm") ? " --htm" + numbers(t.at("htm"))
                              : " --position" + numbers(t.at("position_m")) + " --approach" + numbers(t.at("approach"));
    if (t.contains("q_reading")) args += " --current" + numbers(t.at("q_reading"));
    const fs::path cmd_file = out / (t.at("document").get<std::string>());
    const CliRun r = ::armcal::test::runArmcalCli(args + " --json " + q(cmd_file));
    if (doc.at("reachable").get<bool>()) {
      ASSERT_EQ(r.code, 0) << name << ": " << r.output;
      EXPECT_EQ(readFile(cmd_file), readFile(doc_file)) << name;
      ++byte_equal;
    } else {
      EXPECT_EQ(r.code, 4) << name << ": " << r.output;
      EXPECT_FALSE(fs::exists(cmd_file)) << name;
      const CliRun wide =
          ::armcal::test::runArmcalCli(args + " --tolerance 1 --angle-tolerance-deg 180 --json " + q(cmd_file));
      ASSERT_EQ(wide.code, 0) << name << ": " << wide.output;
      nlohmann::json cli = nlohmann::json::parse(readFile(cmd_file));
      EXPECT_TRUE(cli.at("reachable").get<bool>()) << name;
      cli["reachable"] = false;
      EXPECT_EQ(cli, doc) << name << ": " << jsonDiff(cli, doc);
      ++unreachable;
    }
  }
  EXPECT_GE(byte_equal, 1) << "no target of the quick demo is reachable within armcal ik's default tolerances";
  ::testing::Test::RecordProperty("ik_documents_byte_equal", byte_equal);
  ::testing::Test::RecordProperty("ik_documents_beyond_default_tolerances", unreachable);
}

// ctest runs every TEST in its own process: the quick demo is made once, inside this one TEST, and
// each check is a step of it.
TEST(CliRun, DemoReportBadInputAndResume) {
  quickDemoPrintsTheReportAndEveryStage();
  cameraStageFilesAreTheCalibrateCommandsFiles();
  posesStageDocumentIsTheDetectCommandsDocument();
  estimateStageFilesAreTheEstimateCommandsFiles();
  validateStageDocumentIsTheValidateCommandsDocument();
  identifyStageFilesAreTheIdentifyCommandsFiles();
  ikStageDocumentsAreTheIkCommandsDocuments();
  missingFilesAreNamed();
  cameraOfAnotherSizeIsRefused();
  mapOfAnotherDictionaryIsRefused();
  foreignFolderAndUnknownStageAreRefused();
  killedMidStageResumesWithIntactOutputs();
  reportRendersInHeadlessChromium();  // last: it skips the rest when there is no Chromium
}
