// The whole pipeline on a small simulated study (half-size images, few samples) against its
// ground truth, plus stage reuse, --from and changed inputs. The study is generated once.
#include <gtest/gtest.h>

#include <map>

#include <fstream>

#include "armcal/calibration/dataset.hpp"
#include "armcal/calibration/fk_vision_check.hpp"
#include "armcal/calibration/hand_eye.hpp"
#include "armcal/calibration/map_observation.hpp"
#include "armcal/camera/camera_io.hpp"
#include "armcal/core/atomic_file.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/json_document.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/pipeline/demo_study.hpp"
#include "armcal/pipeline/pipeline.hpp"
#include "armcal/pipeline/run_config.hpp"
#include "armcal/pipeline/stage_stamp.hpp"
#include "armcal/report/calibration_report.hpp"
#include "armcal/report/detection_report.hpp"
#include "armcal/report/fk_check_report.hpp"
#include "armcal/report/ik_targets_report.hpp"
#include "armcal/report/kinematics_report.hpp"
#include "support/test_support.hpp"

namespace {
namespace fs = std::filesystem;
using nlohmann::json;

const fs::path& studyDir() {
  static const fs::path dir = [] {
    const fs::path d = fs::path(ARMCAL_BINARY_DIR) / "test-scratch" / "pipeline_study";
    fs::remove_all(d);
    armcal::DemoStudyOptions o;
    o.chessboard_views = 8;
    o.poses = 12;
    o.held_out = 3;
    o.image_scale = 0.5;
    armcal::writeDemoStudy(d / "inputs", o, armcal::Overwrite::kRefuse);
    return d;
  }();
  return dir;
}

armcal::PipelineOptions options(const fs::path& out) {
  armcal::PipelineOptions o;
  o.output_dir = out;
  return o;
}

// The validate and identify stages write the documents of `armcal validate` / `armcal identify`.
json validationDoc(const fs::path& out) {
  return armcal::readJsonDocument(out / "stages" / "validate" / "validation.json", "armcal.validation", 2);
}
json identificationDoc(const fs::path& out) {
  return armcal::readJsonDocument(out / "stages" / "identify" / "identification.json", "armcal.identification", 4);
}

// One full run shared by the checks below.
const fs::path& fullRun() {
  static const fs::path out = [] {
    const fs::path o = studyDir() / "run";
    armcal::runPipeline(armcal::loadRunConfig(studyDir() / "inputs" / "run.yaml"), options(o));
    return o;
  }();
  return out;
}

void cameraCalibrationRecoversTheRenderedCamera() {
  SCOPED_TRACE("CameraCalibrationRecoversTheRenderedCamera");
  const fs::path out = fullRun();
  const armcal::CameraModel truth = armcal::demoCamera(0.5);
  const armcal::CameraModel cam = armcal::loadCamera(out / "stages" / "camera" / "camera.yaml");
  EXPECT_NEAR(cam.fx, truth.fx, 0.01 * truth.fx);
  EXPECT_NEAR(cam.fy, truth.fy, 0.01 * truth.fy);
  EXPECT_NEAR(cam.cx, truth.cx, 25);
  EXPECT_NEAR(cam.cy, truth.cy, 25);
  // The calibration report `armcal calibrate --json` writes, read back through the library's reader.
  const armcal::CalibrationReportFile report =
      armcal::readCalibrationReport(out / "stages" / "camera" / "calibration_report.json");
  EXPECT_LT(report.result.rms_px, 0.5);
  EXPECT_EQ(report.result.camera.fx, cam.fx);
  ASSERT_FALSE(report.result.views.empty());
  EXPECT_EQ(report.result.views.front().corners_px.size(), report.result.views.front().residuals_px.size());
  EXPECT_FALSE(fs::exists(out / "stages" / "camera" / "result.json"));
}

// The poses stage's detections.json reads back as one record per dataset sample; the fk stage has no
// command of its own: its fk_check.json is the library's check (checkFkAgainstVision on the hand-eye
// of the samples the identification fits, every sample with a map pose) on those detections,
// written by fkCheckJson, and reads back through readFkCheck to the same document.
void fkStageDocumentIsTheLibrarysCheck() {
  SCOPED_TRACE("FkStageDocumentIsTheLibrarysCheck");
  const fs::path out = fullRun();
  const armcal::RunConfig cfg = armcal::loadRunConfig(studyDir() / "inputs" / "run.yaml");
  const armcal::Dataset ds = armcal::loadDataset(cfg.dataset_dir);
  const armcal::RobotModel nominal = armcal::robotModelByName(cfg.robot);
  const armcal::DetectionsFile poses = armcal::readDetections(out / "stages" / "poses" / "detections.json");
  ASSERT_EQ(poses.images.size(), ds.samples.size());
  EXPECT_FALSE(fs::exists(out / "stages" / "poses" / "result.json"));
  std::vector<armcal::Pose> base_T_ee, cam_T_map;
  std::vector<armcal::FkVisionInput> inputs;
  for (std::size_t i = 0; i < ds.samples.size(); ++i) {
    const armcal::DetectionRecord& d = poses.images[i];
    EXPECT_EQ(d.file, ds.resolve(ds.samples[i].image).string());
    if (!d.cam_T_map) continue;
    const armcal::DatasetSample& s = ds.samples[i];
    const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(s.q.data(), static_cast<Eigen::Index>(s.q.size()));
    inputs.push_back({s.name, s.held_out, q, *d.cam_T_map});
    if (s.held_out || !armcal::identificationSkipReason(d.markers.size(), d.map_pose_error, d.used_ids.size()).empty())
      continue;
    base_T_ee.push_back(armcal::forwardKinematics(nominal, q));
    cam_T_map.push_back(*d.cam_T_map);
  }
  const armcal::FkVisionCheck check =
      armcal::checkFkAgainstVision(nominal, armcal::solveHandEye(base_T_ee, cam_T_map), inputs);
  const fs::path file = out / "stages" / "fk" / "fk_check.json";
  ASSERT_TRUE(fs::exists(file)) << "the fk stage writes no fk_check.json";
  EXPECT_FALSE(fs::exists(out / "stages" / "fk" / "result.json"));
  const json doc = json::parse(armcal::readTextFile(file));
  EXPECT_EQ(armcal::fkCheckJson(check), doc);
  EXPECT_EQ(armcal::fkCheckJson(armcal::readFkCheck(file)), doc);
  EXPECT_EQ(check.samples.size(), inputs.size());
  // The nominal model is off by millimetres (the paper's premise), not by nothing or by metres.
  EXPECT_GT(check.mean_error_m, 1e-4);
  EXPECT_LT(check.mean_error_m, 0.05);
}

void mapValidationMeasuresThePrintedDistances() {
  SCOPED_TRACE("MapValidationMeasuresThePrintedDistances");
  const json v = validationDoc(fullRun());
  // paper_a: 11.35 cm horizontal, 9.45 cm vertical pitch.
  EXPECT_NEAR(v.at("horizontal").at("mean_true_m").get<double>(), 0.1135, 1e-9);
  EXPECT_NEAR(v.at("vertical").at("mean_true_m").get<double>(), 0.0945, 1e-9);
  EXPECT_LT(v.at("horizontal").at("percent_error").get<double>(), 1.5);
  EXPECT_LT(v.at("vertical").at("percent_error").get<double>(), 1.5);
  EXPECT_GT(v.at("markers").size(), 6u);
}

void identificationBeatsTheNominalModelAgainstTruth() {
  SCOPED_TRACE("IdentificationBeatsTheNominalModelAgainstTruth");
  const json id = identificationDoc(fullRun());
  ASSERT_TRUE(id.at("sample_errors").contains("truth"));
  const double nominal = id.at("sample_errors").at("truth").at("nominal").at("position_mean_m");
  const double calibrated = id.at("sample_errors").at("truth").at("calibrated").at("position_mean_m");
  EXPECT_LT(calibrated, 0.5 * nominal) << "nominal " << nominal << " m, calibrated " << calibrated << " m";
  EXPECT_LT(calibrated, 0.004);
  // Every estimated parameter lies within 4σ + 1 mm / 0.3° of its truth in the identifiable
  // parametrisation (this quick study has 12 half-size samples).
  int checked = 0;
  std::map<std::string, json> by_name;
  for (const auto& p : id.at("parameters")) {
    by_name[p.at("name").get<std::string>()] = p;
    if (!p.at("estimated").get<bool>()) continue;
    ASSERT_TRUE(p.contains("truth_identifiable")) << p.at("name");
    const double tol = 4 * p.at("sigma").get<double>() + (p.at("unit") == "rad" ? 0.3 * M_PI / 180 : 0.001);
    EXPECT_NEAR(p.at("estimate").get<double>(), p.at("truth_identifiable").get<double>(), tol) << p.at("name");
    ++checked;
  }
  EXPECT_GT(checked, 20);
  // The identifiable truth absorbs what the analysis says: q1.b (held at nominal) moves into
  // base_T_map.z with coefficient −1, q5.b into ee_T_cam.z with +1.
  ASSERT_NE(by_name.at("q1.b").at("absorbed_into").get<std::string>().find("base_T_map.z"), std::string::npos);
  const double q1b_shift = by_name.at("q1.b").at("truth").get<double>() - by_name.at("q1.b").at("start").get<double>();
  EXPECT_NEAR(by_name.at("base_T_map.z").at("truth_identifiable").get<double>(),
              by_name.at("base_T_map.z").at("truth").get<double>() - q1b_shift, 5e-5);
  ASSERT_NE(by_name.at("q5.b").at("absorbed_into").get<std::string>().find("ee_T_cam.z"), std::string::npos);
  const double q5b_shift = by_name.at("q5.b").at("truth").get<double>() - by_name.at("q5.b").at("start").get<double>();
  EXPECT_NEAR(by_name.at("ee_T_cam.z").at("truth_identifiable").get<double>(),
              by_name.at("ee_T_cam.z").at("truth").get<double>() + q5b_shift, 5e-5);
}

void ikReachesThePapersTargetWithEverySolution() {
  SCOPED_TRACE("IkReachesThePapersTargetWithEverySolution");
  const fs::path dir = fullRun() / "stages" / "ik";
  EXPECT_FALSE(fs::exists(dir / "result.json"));
  const armcal::IkTargets ik = armcal::readIkTargets(dir / "targets.json");
  bool paper = false;
  for (const armcal::IkTargetEntry& t : ik.targets) {
    const armcal::IkDocument doc = armcal::readIkDocument(dir / t.document);
    EXPECT_EQ(doc.method.rfind("refined closed form", 0), 0u) << t.name << ": " << doc.method;
    EXPECT_EQ(t.distance_to_reading_rad.size(), t.q_reading.size() ? doc.solutions.size() : 0u) << t.name;
    if (t.kind != "paper") continue;
    paper = true;
    // Every listed configuration puts the ee at the target; two of them (shoulder front, elbow up/down,
    // as the paper's rows 3-4) also keep the approach axis, up to what the calibrated arm cannot follow;
    // the other θ1 root reaches the point with another approach (the paper's rows 1-2).
    int keep_approach = 0;
    for (const armcal::IkDocumentSolution& s : doc.solutions) {
      EXPECT_LT(s.solution.position_error, 1e-5);
      keep_approach += s.solution.angle_error < 0.05;
    }
    EXPECT_EQ(keep_approach, 2);
  }
  EXPECT_TRUE(paper);

  // The paper's Table 5 in its own layout, on the nominal model: of the printed columns only the third
  // reaches the printed target (to the rounding of its angles); the corrected columns all reach it,
  // 3-4 with the target's approach, 1-2 (θ1 = 90°) with the approach turned by 90° - 70.14°.
  ASSERT_TRUE(ik.paper_table5.has_value());
  const armcal::PaperTable5Check& t5 = *ik.paper_table5;
  ASSERT_EQ(t5.printed.size(), 4u);
  ASSERT_EQ(t5.closed_form.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    const double err = t5.printed[k].position_error_m;
    if (k == 2) {
      EXPECT_LT(err, 1e-4) << "printed column 3";
    } else {
      EXPECT_GT(err, 0.05) << "printed column " << k + 1 << " is an erratum";
    }
    const armcal::PaperTable5Column& tc = t5.closed_form[k];
    EXPECT_LT(tc.position_error_m, 1e-9) << "corrected column " << k + 1;
    const double approach_deg = tc.approach_error_rad * 180 / M_PI;
    const double theta1_deg = tc.q[0] * 180 / M_PI;
    if (k < 2) {
      EXPECT_NEAR(theta1_deg, 90.0, 0.01);
      EXPECT_NEAR(approach_deg, 90.0 - 70.14, 0.01);
    } else {
      EXPECT_NEAR(theta1_deg, -70.14, 0.01);
      EXPECT_LT(approach_deg, 0.01);
    }
  }
  // Corrected column 3 is the printed column 3; corrected column 4 has θ2 = 90°, not the printed -180.59°.
  EXPECT_NEAR(t5.closed_form[2].q[1] * 180 / M_PI, 0.59, 0.01);
  EXPECT_NEAR(t5.closed_form[3].q[1] * 180 / M_PI, 90.0, 0.01);
}

void jointEstimatesMatchTheTruth() {
  SCOPED_TRACE("JointEstimatesMatchTheTruth");
  const json e = armcal::readJsonDocument(fullRun() / "stages" / "estimate" / "estimates.json", "armcal.estimates", 1);
  int ok = 0, inside = 0;
  double sum2 = 0;
  int n = 0;
  for (const auto& s : e.at("estimates")) {
    if (s.at("status") != "ok") continue;
    ++ok;
    // The identification's covariance reaches the estimate stage (identify -> identification.yaml -> σ).
    ASSERT_EQ(s.at("model_covariance").size(), s.at("q").size()) << s.at("name");
    for (std::size_t j = 0; j < s.at("q").size(); ++j) {
      const double d = std::remainder(s.at("q")[j].get<double>() - s.at("truth")[j].get<double>(), 2 * M_PI);
      const double sigma = s.at("sigma")[j].get<double>();
      const double sigma_model = std::sqrt(std::max(0.0, s.at("model_covariance")[j][j].get<double>()));
      EXPECT_GT(sigma_model, 0) << s.at("name") << " q" << j + 1;
      EXPECT_GE(sigma, sigma_model) << s.at("name") << " q" << j + 1;
      inside += std::abs(d) <= 3 * sigma;
      sum2 += d * d;
      ++n;
    }
  }
  // σ honest on this quick study too (its 15 samples; the 40 + 20 study of tests/estimation asserts 99 %).
  EXPECT_GE(inside, 0.9 * n) << inside << " of " << n << " joints inside 3σ";
  EXPECT_GE(ok, 13);  // of 15
  EXPECT_LT(std::sqrt(sum2 / n) * 180 / M_PI, 0.5);
}

void reportHasEveryTableAndPlot() {
  SCOPED_TRACE("ReportHasEveryTableAndPlot");
  const fs::path out = fullRun();
  for (const char* f : {"report.html", "report.md", "report.xlsx", "run.json"}) EXPECT_TRUE(fs::exists(out / f)) << f;
  for (const char* t :
       {"table1-marker-poses", "table2-neighbour-distances", "table3-summary", "table5-paper-target", "table5-printed",
        "table5-corrected", "camera-intrinsics", "identified-parameters", "joint-estimates", "fk-vs-vision"}) {
    EXPECT_TRUE(fs::exists(out / "tables" / (std::string(t) + ".csv"))) << t;
  }
  for (const char* p : {"reprojection-per-view", "residuals-over-image", "map-distances", "arm-3d",
                        "parameter-estimates", "joints-estimated-vs-read"}) {
    EXPECT_TRUE(fs::exists(out / "plots" / (std::string(p) + ".svg"))) << p;
  }
  std::ifstream in(out / "report.html");
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("data:image/jpeg;base64,"), std::string::npos);  // detection overlays
  // The verdict comes first, each part graded with its number and thresholds; on this clean
  // simulated study every part is good.
  const std::string md = armcal::readTextFile(out / "report.md");
  const auto verdict = md.find("## 1 Verdict"), summary = md.find("## 2 Summary");
  ASSERT_NE(verdict, std::string::npos) << md.substr(0, 2000);
  ASSERT_NE(summary, std::string::npos);
  const std::string box = md.substr(verdict, summary - verdict);
  for (const char* part : {"camera: good", "map: good", "kinematics: good", "joints: good"}) {
    EXPECT_NE(box.find(part), std::string::npos) << part << " in\n" << box;
  }
  EXPECT_NE(box.find("good < 0.5 px, poor ≥ 1 px"), std::string::npos) << box;
  EXPECT_TRUE(fs::exists(out / "tables" / "verdict.csv"));
}

void rerunReusesEveryStageAndFromRecomputesTheTail() {
  SCOPED_TRACE("RerunReusesEveryStageAndFromRecomputesTheTail");
  const fs::path out = studyDir() / "rerun";
  const armcal::RunConfig cfg = armcal::loadRunConfig(studyDir() / "inputs" / "run.yaml");
  armcal::runPipeline(cfg, options(out));
  const std::string html_hash = armcal::hashFile(out / "report.html");
  armcal::PipelineResult r = armcal::runPipeline(cfg, options(out));
  for (const auto& s : r.stages) EXPECT_TRUE(s.skipped) << s.name;
  EXPECT_EQ(armcal::hashFile(out / "report.html"), html_hash);

  armcal::PipelineOptions from = options(out);
  from.from = "ik";
  r = armcal::runPipeline(cfg, from);
  for (const auto& s : r.stages) {
    const bool tail = s.name == "ik" || s.name == "estimate" || s.name == "report";
    EXPECT_EQ(s.skipped, !tail) << s.name;
  }

  // Changed identification options: refused without force, recomputed from identify with it.
  fs::path changed = studyDir() / "inputs" / "run_cauchy.yaml";
  {
    std::ifstream in(studyDir() / "inputs" / "run.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(changed) << text << "identification:\n  loss: cauchy\n";
  }
  const armcal::RunConfig cfg2 = armcal::loadRunConfig(changed);
  try {
    armcal::runPipeline(cfg2, options(out));
    ADD_FAILURE() << "a stage with changed inputs was replaced without force";
  } catch (const armcal::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("stage 'identify'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--force"), std::string::npos) << e.what();
  }
  armcal::PipelineOptions force = options(out);
  force.force = true;
  r = armcal::runPipeline(cfg2, force);
  for (const auto& s : r.stages) {
    const bool reused = s.name == "camera" || s.name == "validate" || s.name == "poses" || s.name == "fk";
    EXPECT_EQ(s.skipped, reused) << s.name;
  }
}

void cancelStopsBetweenStagesAndKeepsFinishedOnes() {
  SCOPED_TRACE("CancelStopsBetweenStagesAndKeepsFinishedOnes");
  const fs::path out = studyDir() / "cancel";
  const armcal::RunConfig cfg = armcal::loadRunConfig(studyDir() / "inputs" / "run.yaml");
  armcal::PipelineOptions o = options(out);
  bool stop = false;
  o.log = [&](const std::string& line) {
    if (line.find("[validate] done") != std::string::npos) stop = true;
  };
  o.cancelled = [&] { return stop; };
  try {
    armcal::runPipeline(cfg, o);
    ADD_FAILURE() << "not interrupted";
  } catch (const armcal::Error& e) {
    EXPECT_EQ(e.code(), armcal::ExitCode::kInterrupted);
  }
  EXPECT_TRUE(fs::exists(out / "stages" / "validate" / "stamp.json"));
  EXPECT_FALSE(fs::exists(out / "stages" / "fk" / "stamp.json"));
  const armcal::PipelineResult r = armcal::runPipeline(cfg, options(out));
  EXPECT_TRUE(r.stages[0].skipped);
  EXPECT_TRUE(r.stages[1].skipped);
  EXPECT_FALSE(r.stages[3].skipped);
  EXPECT_TRUE(fs::exists(out / "report.html"));
}

// A run folder whose stage records are of another layout version (v1: every stage wrote a private
// result.json) is refused with a message naming the record, not misread; --force recomputes it.
void refusesStagesOfAnOlderLayout() {
  SCOPED_TRACE("RefusesStagesOfAnOlderLayout");
  const fs::path out = studyDir() / "old_layout";
  fs::remove_all(out);
  fs::create_directories(out / "stages");
  fs::copy_file(fullRun() / "run.json", out / "run.json");
  fs::copy(fullRun() / "stages" / "camera", out / "stages" / "camera", fs::copy_options::recursive);
  json stamp = json::parse(armcal::readTextFile(out / "stages" / "camera" / "stamp.json"));
  ASSERT_EQ(stamp.at("format_version").get<int>(), armcal::kStageStampVersion);
  stamp["format_version"] = armcal::kStageStampVersion - 1;  // the layout before this one
  std::ofstream(out / "stages" / "camera" / "stamp.json") << stamp.dump();
  const armcal::RunConfig cfg = armcal::loadRunConfig(studyDir() / "inputs" / "run.yaml");
  try {
    armcal::runPipeline(cfg, options(out));
    ADD_FAILURE() << "an old stage record was read";
  } catch (const armcal::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("stage 'camera'"), std::string::npos) << m;
    EXPECT_NE(m.find("stage record of version " + std::to_string(armcal::kStageStampVersion - 1)), std::string::npos)
        << m;
    EXPECT_NE(m.find("--force"), std::string::npos) << m;
  }
  EXPECT_FALSE(fs::exists(out / "stages" / "validate"));
}

void refusesAFolderThatIsNotARun() {
  SCOPED_TRACE("RefusesAFolderThatIsNotARun");
  const fs::path out = armcal::test::scratchDir("not_a_run");
  std::ofstream(out / "precious.txt") << "keep me";
  try {
    armcal::runPipeline(armcal::loadRunConfig(studyDir() / "inputs" / "run.yaml"), options(out));
    ADD_FAILURE() << "wrote into a foreign folder";
  } catch (const armcal::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("holds no armcal run"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out / "stages"));
}

}  // namespace

// ctest runs every TEST in its own process: the study is generated once, inside this one TEST, and
// each check is a step of it.
TEST(Pipeline, SimulatedStudyEndToEnd) {
  cameraCalibrationRecoversTheRenderedCamera();
  fkStageDocumentIsTheLibrarysCheck();
  mapValidationMeasuresThePrintedDistances();
  identificationBeatsTheNominalModelAgainstTruth();
  ikReachesThePapersTargetWithEverySolution();
  jointEstimatesMatchTheTruth();
  reportHasEveryTableAndPlot();
  rerunReusesEveryStageAndFromRecomputesTheTail();
  cancelStopsBetweenStagesAndKeepsFinishedOnes();
  refusesStagesOfAnOlderLayout();
  refusesAFolderThatIsNotARun();
}
