// Stages fk, identify, ik and estimate: everything that involves the arm's kinematics.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>

#include "armcal/calibration/camera_on_arm.hpp"
#include "armcal/calibration/fk_vision_check.hpp"
#include "armcal/calibration/hand_eye.hpp"
#include "armcal/calibration/hand_eye_file.hpp"
#include "armcal/calibration/identification.hpp"
#include "armcal/calibration/identification_check.hpp"
#include "armcal/calibration/identification_truth.hpp"
#include "armcal/calibration/map_observation.hpp"
#include "armcal/camera/camera_io.hpp"
#include "armcal/camera/image_file.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/json_document.hpp"
#include "armcal/core/parallel.hpp"
#include "armcal/core/plausibility.hpp"
#include "armcal/core/units.hpp"
#include "armcal/estimation/joint_estimator.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/kinematics/ik_seeds.hpp"
#include "armcal/kinematics/inverse_kinematics.hpp"
#include "armcal/kinematics/paper_table5.hpp"
#include "armcal/kinematics/reactor_ik.hpp"
#include "armcal/markers/marker_detector.hpp"
#include "armcal/report/estimate_report.hpp"
#include "armcal/report/fk_check_report.hpp"
#include "armcal/report/identification_report.hpp"
#include "armcal/report/ik_targets_report.hpp"
#include "armcal/report/kinematics_report.hpp"
#include "stages.hpp"

namespace armcal::pipeline_detail {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using armcal::units::kDegPerRad;

// Samples of the poses stage that have a map pose.
struct PosedSample {
  std::size_t index = 0;  // into the dataset
  std::string name;
  bool held_out = false;
  Eigen::VectorXd q;
  Pose cam_T_map;
  MapObservation observation;
  /// Why the identification leaves it out ("" when it fits it): identificationSkipReason.
  std::string skip_reason;
};

// Why the identification leaves a sample of the poses stage out, "" when it does not.
std::string skipReason(const DetectionRecord& d) {
  return identificationSkipReason(d.markers.size(), d.map_pose_error, d.cam_T_map ? d.used_ids.size() : 0);
}

// The corners of the markers the map pose rests on, with their map points (as `armcal identify`
// takes them: observationOfUsedMarkers).
MapObservation usedObservation(const Context& c, const DetectionRecord& d) {
  std::vector<MarkerDetection> markers(d.markers.size());
  for (std::size_t i = 0; i < d.markers.size(); ++i) {
    markers[i].id = d.markers[i].first;
    markers[i].corners_px = d.markers[i].second;
  }
  return observationOfUsedMarkers(markers, c.map, d.used_ids);
}

// Samples of the poses stage with a map pose; `skipped` (when given) gets every sample the
// identification leaves out, with the reason `armcal identify` gives.
std::vector<PosedSample> posedSamples(const Context& c,
                                      std::vector<std::pair<std::string, std::string>>* skipped = nullptr) {
  const std::vector<DetectionRecord> poses = stageDetections(c);
  std::vector<PosedSample> out;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const DetectionRecord& d = poses[i];
    const DatasetSample& ds = c.dataset.samples[i];
    const std::string skip = skipReason(d);
    if (skipped && !skip.empty()) skipped->emplace_back(ds.name, skip);
    if (!d.cam_T_map) continue;
    PosedSample s;
    s.index = i;
    s.name = ds.name;
    s.held_out = ds.held_out;
    s.q = Eigen::Map<const Eigen::VectorXd>(ds.q.data(), static_cast<Eigen::Index>(ds.q.size()));
    s.cam_T_map = *d.cam_T_map;
    s.observation = usedObservation(c, d);
    s.skip_reason = skip;
    out.push_back(std::move(s));
  }
  return out;
}

std::string mm(double m) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f mm", m * 1000);
  return b;
}

// The armcal.ik document of one target, as `armcal ik --robot ROBOT --refine-idealised [--current
// READING] --json` writes it (solveIk with refine_idealised, the command's default tolerances and
// preference), with the entry's distances of every solution to the reading.
nlohmann::json solveIkTarget(const RobotModel& model, IkTargetEntry& entry) {
  IkOptions o;
  o.refine_idealised = true;
  const IkPoseTarget target = entry.target();
  const Eigen::VectorXd q_current = entry.q_reading.size() ? entry.q_reading : Eigen::VectorXd::Zero(model.dof());
  const IkResult r = solveIk(model, target, q_current, o);
  for (const IkSolution& s : r.solutions) {
    if (entry.q_reading.size())
      entry.distance_to_reading_rad.push_back(wrappedJointDistance(model, s.q, entry.q_reading));
  }
  return ikJson(makeIkReport(model, target, r, q_current, IkPreference::kNearest, kIkDefaultToleranceM,
                             kIkDefaultAngleToleranceDeg));
}

// The hand-eye initialisation on the nominal model from the calibration samples the identification
// fits (as `armcal identify` makes it); the fk and identify stages both start from it.
HandEyeResult initialHandEye(const Context& c, const std::vector<PosedSample>& samples) {
  std::vector<Pose> base_T_ee, cam_T_map;
  for (const auto& s : samples) {
    if (s.held_out || !s.skip_reason.empty()) continue;
    base_T_ee.push_back(forwardKinematics(c.nominal, s.q));
    cam_T_map.push_back(s.cam_T_map);
  }
  if (base_T_ee.size() < 3) {
    throw NotFoundError("only " + std::to_string(base_T_ee.size()) +
                        " calibration samples have a map pose on at least 2 markers; the hand-eye initialisation needs "
                        "at least 3");
  }
  return solveHandEye(base_T_ee, cam_T_map);
}

// The truth of a simulated dataset, when it has one.
std::optional<IdentificationTrueSetup> trueSetup(const Context& c) {
  if (c.dataset.truth_file.empty()) return std::nullopt;
  IdentificationTrueSetup t;
  t.truth = loadSimulationTruth(c.dataset.resolve(c.dataset.truth_file));
  t.robot = loadRobotModel(c.dataset.resolve(t.truth.robot_file));
  return t;
}

}  // namespace

StageRun runFkStage(const Context& c, const fs::path& dir) {
  const std::vector<PosedSample> samples = posedSamples(c);
  // The paper's check: P (FK at the readings, with the camera mount) against P_c (vision), base frame,
  // under the hand-eye initialisation (calibration/fk_vision_check.hpp); every sample with a map pose.
  std::vector<FkVisionInput> inputs;
  for (const auto& s : samples) inputs.push_back({s.name, s.held_out, s.q, s.cam_T_map});
  const FkVisionCheck check = checkFkAgainstVision(c.nominal, initialHandEye(c, samples), inputs);
  const HandEyeSolution& best = check.hand_eye.best();
  HandEye h;
  h.ee_T_cam = best.ee_T_cam;
  h.base_T_map = best.base_T_map;
  saveHandEye(dir / "hand_eye_initial.yaml", h, Overwrite::kAllow);
  // fk_check.json (armcal.fk_check, one writer: report/fk_check_report.hpp), which the report reads.
  writeJsonAtomically(dir / kFkCheckFile, fkCheckJson(check), Overwrite::kAllow);
  return {{"hand_eye_initial.yaml", kFkCheckFile},
          "hand-eye " + best.method + "; nominal FK vs vision |P - P_c| mean " + mm(check.mean_error_m) + ", max " +
              mm(check.max_error_m)};
}

StageRun runIdentifyStage(const Context& c, const fs::path& dir) {
  const CameraModel cam = stageCamera(c);
  IdentificationReport rep;
  const std::vector<PosedSample> posed = posedSamples(c, &rep.skipped);
  rep.dataset = fs::absolute(c.dataset.folder).string();
  rep.robot_calibrated = "robot_calibrated.yaml";
  rep.hand_eye = initialHandEye(c, posed);
  IdentificationProblem p;
  p.nominal = c.nominal;
  p.camera = cam;
  p.ee_T_cam = rep.hand_eye.best().ee_T_cam;
  p.base_T_map = rep.hand_eye.best().base_T_map;
  std::vector<PosedSample> samples;  // the ones the identification uses
  for (const auto& s : posed) {
    if (!s.skip_reason.empty()) continue;
    samples.push_back(s);
    if (!s.held_out) p.samples.push_back({s.name, s.q, s.observation});
  }
  const RunIdentificationConfig& ic = c.cfg.identification;
  IdentificationOptions& o = rep.options;
  o.loss = parseRobustLoss(ic.loss, c.cfg.file.string() + ": identification: loss");
  o.loss_scale_px = ic.loss_scale_px;
  o.pixel_sigma = ic.pixel_sigma;
  o.joint_sigma = ic.joint_sigma >= 0 ? ic.joint_sigma : c.dataset.joint_resolution / std::sqrt(12.0);
  o.refine_intrinsics = ic.refine_intrinsics;
  o.fixed = ic.fixed;
  o.max_iterations = ic.max_iterations;
  c.checkCancelled();
  rep.samples_fitted = p.samples.size();
  rep.result = identifyKinematics(p, o);
  const IdentificationResult& r = rep.result;
  if (!r.converged) {
    throw NotConvergedError("identification did not converge: " + r.message + " (nothing written to " + dir.string() +
                            ")");
  }
  if (const IdentificationCheck check = checkIdentification(p, r); !check.plausible) {
    throw ImplausibleError(check.message + " (to " + dir.string() + ")");
  }
  c.checkCancelled();

  // Truth of a simulated dataset, for the report.
  const std::optional<IdentificationTrueSetup> truth = trueSetup(c);
  if (truth) {
    std::vector<std::size_t> used;
    for (const auto& s : samples) {
      if (!s.held_out) used.push_back(s.index);
    }
    const IdentificationTruth t = identificationTruth(p, o, r, c.dataset, truth->truth, truth->robot, c.map, used);
    rep.truth_raw = t.raw;
    rep.truth_identifiable = t.identifiable;
  }
  std::vector<ComparedSample> compared;
  for (const auto& s : samples) {
    ComparedSample cs{{s.name, s.q, s.observation}, s.held_out, s.cam_T_map.inverse(), std::nullopt};
    const auto& true_pose = c.dataset.samples[s.index].base_T_cam_true;
    if (truth && true_pose) cs.map_T_cam_true = truth->truth.base_T_map.inverse() * *true_pose;
    compared.push_back(std::move(cs));
  }
  compareIdentification(rep, p, compared, truth);
  // The files `armcal identify` writes (one writer, identification_report.hpp): identification.yaml
  // (ee_T_cam, base_T_map and the covariance the estimate stage propagates into the joint σ),
  // identification.json, parameters.csv, validation.csv.
  saveRobotModel(dir / rep.robot_calibrated, r.model, Overwrite::kAllow);
  writeIdentificationFiles(dir, rep, Overwrite::kAllow);
  std::vector<std::string> outputs = {rep.robot_calibrated};
  for (const auto& f : identificationFileNames()) outputs.push_back(f);
  if (o.refine_intrinsics) {
    // The model was fitted with these intrinsics; the estimate stage uses them with it.
    CameraFileInfo info;
    info.avg_reprojection_error = r.rms_px;
    saveCamera(dir / "camera_refined.yaml", r.camera, info, Overwrite::kAllow);
    outputs.push_back("camera_refined.yaml");
  }
  char buf[240];
  std::snprintf(
      buf, sizeof buf,
      "%zu parameters from %zu samples, RMS %.3f px (start %.2f px); camera position vs vision mean %s (nominal %s)",
      r.estimated_count, p.samples.size(), r.rms_px, r.initial_rms_px,
      mm(rep.sample_errors.calibrated_vs_vision.mean_position_m()).c_str(),
      mm(rep.sample_errors.nominal_vs_vision.mean_position_m()).c_str());
  return {outputs, buf};
}

StageRun runIkStage(const Context& c, const fs::path& dir) {
  IkTargets t;
  t.robot_file = (c.stageDir("identify") / "robot_calibrated.yaml").string();
  const RobotModel model = loadRobotModel(t.robot_file);
  const HandEye he = loadHandEye(c.stageDir("identify") / "identification.yaml");
  if (c.cfg.paper_ik_target && c.nominal.dof() == 5 &&
      reactorIkInapplicableReason(reactorIdealisation(c.nominal)).empty()) {
    // The paper's Table 5: the printed position (0.0334, −0.1908, 0.1834) m with the approach of its
    // solution 3 under the nominal model (a 5-D target), and the table checked on the nominal model.
    const Pose target = paperTable5TargetPose(c.nominal);
    IkTargetEntry e;
    e.name = "paper Table 5 target";
    e.kind = "paper";
    e.position_m = target.translation();
    e.approach = target.linear().col(2);
    t.targets.push_back(e);
    t.paper_table5 = checkPaperTable5(c.nominal, target);
  }
  // Held-out samples (or, without any, up to 5 calibration samples): the ee pose measured by vision.
  std::vector<PosedSample> samples = posedSamples(c);
  std::vector<PosedSample> chosen;
  for (const auto& s : samples) {
    if (s.held_out) chosen.push_back(s);
  }
  const bool have_held = !chosen.empty();
  if (!have_held) {
    for (std::size_t i = 0; i < samples.size() && chosen.size() < 5;
         i += std::max<std::size_t>(1, samples.size() / 5)) {
      chosen.push_back(samples[i]);
    }
  }
  for (const auto& s : chosen) {
    IkTargetEntry e;
    e.name = s.name;
    e.kind = have_held ? "held_out" : "sample";
    e.htm = poseToRowMajor(he.base_T_map * s.cam_T_map.inverse() * he.ee_T_cam.inverse());
    e.q_reading = s.q;
    t.targets.push_back(e);
  }
  // One armcal.ik document per target (target_1.json, …), then the list that names them.
  std::vector<std::string> outputs;
  int ok = 0;
  for (std::size_t k = 0; k < t.targets.size(); ++k) {
    c.checkCancelled();
    IkTargetEntry& e = t.targets[k];
    e.document = "target_" + std::to_string(k + 1) + ".json";
    writeJsonAtomically(dir / e.document, solveIkTarget(model, e), Overwrite::kAllow);
    outputs.push_back(e.document);
    if (e.q_reading.size()) {
      double best = 1e300;
      for (double d : e.distance_to_reading_rad) best = std::min(best, d);
      ok += best < 2.0 / kDegPerRad;
    }
  }
  writeJsonAtomically(dir / kIkTargetsFile, ikTargetsJson(t), Overwrite::kAllow);
  outputs.push_back(kIkTargetsFile);
  std::string summary = std::to_string(t.targets.size()) + " targets; for " + std::to_string(ok) + " of " +
                        std::to_string(chosen.size()) + (have_held ? " held-out" : "") +
                        " measured poses one solution is within 2 deg of the reading";
  return {outputs, summary};
}

StageRun runEstimateStage(const Context& c, const fs::path& dir) {
  CameraOnArm setup;
  setup.robot = loadRobotModel(c.stageDir("identify") / "robot_calibrated.yaml");
  // The camera the model was fitted with: the identification's refined one when it refined intrinsics.
  const fs::path refined = c.stageDir("identify") / "camera_refined.yaml";
  const fs::path camera_file = fs::exists(refined) ? refined : c.stageDir("camera") / "camera.yaml";
  setup.camera = fs::exists(refined) ? loadCamera(refined) : stageCamera(c);
  setup.map = c.map;
  const fs::path hand_eye_file = c.stageDir("identify") / "identification.yaml";
  const HandEye he = loadHandEye(hand_eye_file);
  setup.ee_T_cam = he.ee_T_cam;
  setup.base_T_map = he.base_T_map;
  setup.model_covariance = he.model_covariance;
  setup.validate("run");
  const auto& samples = c.dataset.samples;
  std::vector<EstimateRecord> records(samples.size());
  std::atomic<std::size_t> done{0};
  std::mutex mu;
  parallelFor(samples.size(), [&](std::size_t i) {
    c.checkCancelled();
    const DatasetSample& s = samples[i];
    const cv::Mat gray = readGrayImage(c.dataset.resolve(s.image));
    const MarkerDetections d = detectMapMarkers(gray, setup.map, setup.camera);
    const Eigen::VectorXd q_read = Eigen::Map<const Eigen::VectorXd>(s.q.data(), static_cast<Eigen::Index>(s.q.size()));
    const JointEstimate e = estimateJoints(d.markers, setup, q_read);
    // The record `armcal estimate --dataset` makes of the same image (one writer, estimate_report.hpp).
    records[i] = makeEstimateRecord(s.name, e, d.markers.size());
    records[i].reading = q_read;
    if (s.q_true) {
      records[i].truth =
          Eigen::Map<const Eigen::VectorXd>(s.q_true->data(), static_cast<Eigen::Index>(s.q_true->size()));
    }
    const std::size_t n = ++done;
    std::lock_guard<std::mutex> lock(mu);
    c.progress(n, samples.size(), s.name);
  });
  const EstimateAccuracy acc = estimateAccuracy(setup.robot, records);
  const std::size_t ok = acc.ok;
  std::string vs_truth;
  if (acc.truth_values > 0) {
    char t[160];
    std::snprintf(t, sizeof t, "; vs truth %.3f deg (readings %.3f deg), %.0f %% inside 3 sigma",
                  acc.rms_vs_truth * kDegPerRad, acc.rms_reading_vs_truth * kDegPerRad, acc.percent_within_3sigma);
    vs_truth = t;
  }
  // estimates.json / estimates.csv: the files `armcal estimate --dataset D --robot R --camera C --map M
  // --hand-eye H --json … -o …` writes for these inputs (tests/cli/test_cli_run.cpp compares them);
  // the report reads estimates.json.
  const json inputs = {{"robot", (c.stageDir("identify") / "robot_calibrated.yaml").string()},
                       {"camera", camera_file.string()},
                       {"map", c.map_source},
                       {"hand_eye", hand_eye_file.string()},
                       {"dataset", c.dataset.folder.string()}};
  writeJsonAtomically(dir / "estimates.json", estimatesJson(setup.robot, records, inputs), Overwrite::kAllow);
  writeTextAtomically(dir / "estimates.csv", estimatesTable(setup.robot, records, AngleUnit::kRad).toCsv(),
                      Overwrite::kAllow);
  char buf[200];
  std::snprintf(buf, sizeof buf, "%zu of %zu images estimated; RMS (estimate - reading) %.3f deg over all joints", ok,
                samples.size(), acc.rms_vs_reading * kDegPerRad);
  return {{"estimates.json", "estimates.csv"}, buf + vs_truth};
}

}  // namespace armcal::pipeline_detail
