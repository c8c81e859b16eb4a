// `armcal identify`: kinematic identification from a camera-on-arm dataset (docs/identification.md).
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "arm_options.hpp"
#include "armcal/calibration/dataset.hpp"
#include "armcal/calibration/hand_eye.hpp"
#include "armcal/calibration/identification.hpp"
#include "armcal/calibration/identification_truth.hpp"
#include "armcal/camera/image_file.hpp"
#include "armcal/core/json_document.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/report/table.hpp"
#include "command.hpp"

namespace {

namespace fs = std::filesystem;

struct Options {
  std::string dataset, output, joints_csv, loss = "huber";
  double loss_scale = 1.0, pixel_sigma = 0.2, joint_sigma_deg = -1;
  bool refine_intrinsics = false, force = false;
  std::vector<std::string> fix;
  int folds = 5, max_iterations = 100;
};

constexpr double kDeg = M_PI / 180;
constexpr int kIdentificationFormatVersion = 2;  // 2: model_covariance, weak directions, targets
constexpr const char* kCovarianceParametrisation =
    "SI units (m, rad, px); DH values; ee_T_cam / base_T_map translations in the ee / base frame; their rotations "
    "as left rotation vectors, R = Exp(w) * R_estimate, about the ee / base axes";

struct Truth {
  bool have = false;
  armcal::RobotModel robot;
  armcal::SimulationTruth file;
};

/// Display value: m → mm, rad → deg, px → px.
double shown(double v, const std::string& unit) { return unit == "m" ? v * 1e3 : unit == "rad" ? v / kDeg : v; }
std::string shownUnit(const std::string& unit) { return unit == "m" ? "mm" : unit == "rad" ? "deg" : unit; }

int run(const Options& o) {
  using namespace armcal;
  Dataset ds = loadDataset(o.dataset);
  if (!o.joints_csv.empty()) {
    const auto from_csv = loadJointCsv(o.joints_csv, ds.joint_units);
    ds.samples = from_csv;
    ds.joints_csv = fs::absolute(o.joints_csv);
  }
  const RobotModel nominal = loadRobotModel(ds.resolve(ds.robot_file));
  const CameraModel camera = loadCamera(ds.resolve(ds.camera_file));
  const MarkerMap map = loadMarkerMap(ds.resolve(ds.map_file));
  validateJointCount(ds, static_cast<std::size_t>(nominal.dof()));

  IdentificationOptions opt;
  opt.loss = parseRobustLoss(o.loss, "--loss");
  opt.loss_scale_px = o.loss_scale;
  opt.pixel_sigma = o.pixel_sigma;
  opt.joint_sigma = o.joint_sigma_deg >= 0 ? o.joint_sigma_deg * kDeg : ds.joint_resolution / std::sqrt(12.0);
  opt.refine_intrinsics = o.refine_intrinsics;
  opt.fixed = o.fix;
  opt.max_iterations = o.max_iterations;
  std::string why;
  if (!opt.IsValid(&why)) throw InputError(why);

  const Overwrite policy = o.force ? Overwrite::kAllow : Overwrite::kRefuse;
  const fs::path out(o.output);
  std::error_code ec;
  fs::create_directories(out, ec);
  const fs::path robot_out = out / ("robot_calibrated" + ds.robot_file.extension().string());
  const fs::path files[] = {robot_out, out / "identification.yaml", out / "identification.json", out / "parameters.csv",
                            out / "validation.csv"};
  for (const auto& f : files) checkWritable(f, policy);
  // With --refine-intrinsics the model was fitted with the refined camera: it is written beside the
  // model, and `armcal estimate` must use it (a model with the other intrinsics would be inconsistent).
  const fs::path camera_out = out / "camera_refined.yaml";
  if (o.refine_intrinsics) checkWritable(camera_out, policy);

  Truth truth;
  if (!ds.truth_file.empty()) {
    truth.file = loadSimulationTruth(ds.resolve(ds.truth_file));
    truth.robot = loadRobotModel(ds.resolve(truth.file.robot_file));
    truth.have = true;
  }

  // 1. Detect the map in every image.
  struct Seen {
    std::size_t index;
    IdentificationSample sample;
    Pose cam_T_map;
  };
  std::vector<Seen> cal, held;
  std::vector<std::pair<std::string, std::string>> skipped;
  for (std::size_t i = 0; i < ds.samples.size(); ++i) {
    const auto& s = ds.samples[i];
    if (cli::interrupted()) throw Error("interrupted", ExitCode::kInterrupted);
    const cv::Mat img = readGrayImage(ds.resolve(s.image));
    MapObservation obs = observeMap(img, map, camera);
    cli::printProgress("detect", i + 1, ds.samples.size(), s.image.string());
    if (obs.markers() < 2) {
      skipped.emplace_back(s.name, obs.markers() == 0 ? "no map marker in view" : "only 1 marker in view (need 2)");
      continue;
    }
    Seen seen{i, {s.name, Eigen::Map<const Eigen::VectorXd>(s.q.data(), static_cast<Eigen::Index>(s.q.size())), obs},
              estimateCamTMap(obs, camera)};
    (s.held_out ? held : cal).push_back(std::move(seen));
  }
  if (!skipped.empty()) {
    Table t("Skipped samples");
    t.addColumn("sample").addColumn("reason");
    for (const auto& [n, r] : skipped) t.addRow({n, r});
    std::cout << t.toText() << "\n";
  }
  std::cout << cal.size() << " calibration samples, " << held.size() << " held-out samples, " << skipped.size()
            << " skipped\n";
  if (cal.size() < 3) {
    throw InputError(o.dataset + ": only " + std::to_string(cal.size()) +
                     " calibration samples show the map; at least " +
                     std::to_string(minimumSamples(static_cast<std::size_t>(4 * nominal.dof() + 12))) + " are needed");
  }

  // 2. Hand-eye initialisation with the nominal model.
  std::vector<Pose> base_T_ee, cam_T_map;
  for (const auto& s : cal) {
    base_T_ee.push_back(forwardKinematics(nominal, s.sample.q));
    cam_T_map.push_back(s.cam_T_map);
  }
  const HandEyeResult he = solveHandEye(base_T_ee, cam_T_map);
  Table het("Hand-eye initialisation (AX = ZB, nominal model)");
  het.addColumn("method").addColumn("consistency_rms", "mm", 3).addColumn("consistency_rms", "deg", 4)
      .addColumn("ee_T_cam x,y,z", "mm").addColumn("base_T_map x,y,z", "mm");
  auto xyz = [](const Pose& T) {
    char b[96];
    std::snprintf(b, sizeof(b), "%.2f, %.2f, %.2f", T.translation().x() * 1e3, T.translation().y() * 1e3,
                  T.translation().z() * 1e3);
    return std::string(b);
  };
  for (const auto& s : he.solutions) {
    if (!s.valid) {
      het.addRow({s.method, std::monostate{}, std::monostate{}, std::string("failed"), std::string("failed")});
      continue;
    }
    het.addRow({s.method + (&s == &he.best() ? " (start)" : ""), s.rms_position * 1e3, s.rms_rotation / kDeg,
                xyz(s.ee_T_cam), xyz(s.base_T_map)});
  }
  char spread[256];
  std::snprintf(spread, sizeof(spread),
                "methods agree within: ee_T_cam %.3f mm / %.4f deg, base_T_map %.3f mm / %.4f deg",
                he.ee_T_cam_spread_m * 1e3, he.ee_T_cam_spread_rad / kDeg, he.base_T_map_spread_m * 1e3,
                he.base_T_map_spread_rad / kDeg);
  het.addNote(spread);
  std::cout << het.toText() << "\n";

  // 3. Identification.
  IdentificationProblem problem;
  problem.nominal = nominal;
  problem.camera = camera;
  for (const auto& s : cal) problem.samples.push_back(s.sample);
  problem.ee_T_cam = he.best().ee_T_cam;
  problem.base_T_map = he.best().base_T_map;
  const IdentificationResult r = identifyKinematics(problem, opt);
  if (!r.converged) {
    throw NotConvergedError("the identification did not converge after " + std::to_string(r.iterations) +
                            " iterations (" + r.message + "); nothing was written");
  }

  // Truth as raw values and in the identifiable parametrisation.
  std::vector<double> raw_truth, eq_truth;
  if (truth.have) {
    std::vector<std::size_t> used;
    for (const auto& s : cal) used.push_back(s.index);
    const IdentificationTruth t = identificationTruth(problem, opt, r, ds, truth.file, truth.robot, map, used);
    raw_truth = t.raw;
    eq_truth = t.identifiable;
  }

  Table pt("Identified parameters");
  pt.addColumn("parameter").addColumn("unit").addColumn("start", "", 4).addColumn("estimate", "", 4)
      .addColumn("sigma", "", 4);
  if (truth.have) pt.addColumn("truth", "", 4).addColumn("truth_identifiable", "", 4).addColumn("error", "", 4);
  pt.addColumn("status");
  for (std::size_t k = 0; k < r.parameters.size(); ++k) {
    const auto& p = r.parameters[k];
    std::vector<Cell> row = {p.name, shownUnit(p.unit), shown(p.start, p.unit), shown(p.estimate, p.unit)};
    row.push_back(p.estimated ? Cell(shown(p.sigma, p.unit)) : Cell());
    if (truth.have) {
      row.push_back(k < raw_truth.size() ? Cell(shown(raw_truth[k], p.unit)) : Cell());
      const bool eq = k < eq_truth.size() && p.estimated;
      row.push_back(eq ? Cell(shown(eq_truth[k], p.unit)) : Cell());
      row.push_back(eq ? Cell(shown(p.estimate - eq_truth[k], p.unit)) : Cell());
    }
    row.push_back(p.estimated ? (p.within_target ? std::string("estimated, within target")
                                                 : "estimated, weak (combination W" + std::to_string(p.weak_direction + 1) + ")")
                              : p.reason + (p.absorbed_into.empty() ? "" : " -> absorbed into " + p.absorbed_into));
    pt.addRow(row);
  }
  pt.addNote("Pose rotations rx, ry, rz are increments about the frame axes from the hand-eye start: "
             "R = Rz(rz)·Ry(ry)·Rx(rx)·R_start.");
  if (truth.have) {
    pt.addNote("truth_identifiable: the truth expressed with the unidentifiable parameters held at their nominal "
               "values (the same solver on exact corners at the true joint angles).");
  }
  pt.addNote("within target: 3 sigma <= target (0.2 mm, 0.05 deg, 1 px); weak: structurally identifiable but the data fix "
             "it less well, along the combinations W listed below.");
  std::cout << pt.toText() << "\n";
  Table wt("Weakly identifiable combinations (3 sigma > target; unit vectors in target units)");
  wt.addColumn("combination").addColumn("3 sigma", "targets", 2).addColumn("direction");
  for (std::size_t k = 0; k < r.weak_directions.size(); ++k) {
    wt.addRow({"W" + std::to_string(k + 1), 3 * r.weak_directions[k].sigma_target, r.weak_directions[k].description});
  }
  wt.addNote("Every combination orthogonal to these is fixed within its target at 3 sigma.");
  if (!r.weak_directions.empty()) std::cout << wt.toText() << "\n";

  char obs_line[512];
  std::snprintf(obs_line, sizeof(obs_line),
                "fit: %zu samples, %zu residuals, %zu unknowns estimated; RMS %.3f px, max %.3f px, %zu outlier markers, "
                "%d iterations, %.2f s\nobservability: condition number %.4g, O1 %.4g; weakest direction %s\n",
                problem.samples.size(), r.residual_count, r.estimated_count, r.rms_px, r.max_px, r.outlier_markers,
                r.iterations, r.seconds, r.observability.condition_number, r.observability.o1,
                r.observability.weakest_direction.c_str());
  std::cout << obs_line;
  std::cout << "corner noise sigma: " << r.pixel_sigma_used << " px"
            << (r.pixel_sigma_used != opt.pixel_sigma ? " (estimated from the residuals; --pixel-sigma " +
                                                            std::to_string(opt.pixel_sigma) + " was the guess)"
                                                      : std::string())
            << "\n";
  std::cout << "joint readings: " << (opt.joint_sigma > 0 ? "noisy, sigma " + std::to_string(opt.joint_sigma / kDeg) + " deg (errors in variables)"
                                                           : std::string("taken as exact"))
            << "\n\n";

  // 4. Cross-validation on the calibration samples.
  CrossValidation cv;
  if (o.folds >= 2 && problem.samples.size() >= static_cast<std::size_t>(o.folds) &&
      problem.samples.size() * (o.folds - 1) / o.folds >= minimumSamples(r.parameters.size())) {
    cv = crossValidate(problem, opt, o.folds);
    std::printf("%d-fold cross-validation: left-out RMS %.3f px, camera position vs vision %.3f mm mean, %d failed folds\n\n",
                cv.folds, cv.rms_px, cv.mean_position_m * 1e3, cv.failed_folds);
  }

  // 5. Validation: camera pose of the nominal vs calibrated model at the readings.
  const bool use_truth = truth.have && !held.empty() &&
                         std::all_of(held.begin(), held.end(), [&](const Seen& s) { return ds.samples[s.index].base_T_cam_true.has_value(); });
  const std::vector<Seen>& val = held.empty() ? cal : held;
  std::vector<Eigen::VectorXd> qv;
  std::vector<Pose> ref;
  for (const auto& s : val) {
    qv.push_back(s.sample.q);
    ref.push_back(use_truth ? truth.file.base_T_map.inverse() * *ds.samples[s.index].base_T_cam_true : s.cam_T_map.inverse());
  }
  const std::string ref_name = use_truth ? "truth" : "vision (PnP map_T_cam)";
  const PoseErrors e_nom = predictionErrors(nominal, problem.ee_T_cam, problem.base_T_map, qv, ref);
  const PoseErrors e_cal = predictionErrors(r.model, r.ee_T_cam, r.base_T_map, qv, ref);
  Table vt(std::string("Camera pose error on ") + (held.empty() ? "the calibration samples" : "held-out samples") +
           " (map frame, vs " + ref_name + ")");
  vt.addColumn("model").addColumn("samples").addColumn("position_mean", "mm", 3).addColumn("position_max", "mm", 3)
      .addColumn("rotation_mean", "deg", 4).addColumn("rotation_max", "deg", 4);
  auto addErr = [&](const std::string& name, const PoseErrors& e) {
    vt.addRow({name, static_cast<double>(e.position_m.size()), e.mean_position_m() * 1e3, e.max_position_m() * 1e3,
               e.mean_rotation_rad() / kDeg, e.max_rotation_rad() / kDeg});
  };
  addErr("nominal + hand-eye", e_nom);
  addErr("calibrated", e_cal);
  PoseErrors e_true;
  if (use_truth) {
    e_true = predictionErrors(truth.robot, truth.file.ee_T_cam, truth.file.base_T_map, qv, ref);
    addErr("true model (quantisation floor)", e_true);
    char n[160];
    std::snprintf(n, sizeof(n), "calibrated / floor = %.2f; nominal / calibrated = %.1f",
                  e_cal.mean_position_m() / std::max(1e-12, e_true.mean_position_m()),
                  e_nom.mean_position_m() / std::max(1e-12, e_cal.mean_position_m()));
    vt.addNote(n);
  }
  vt.addNote("All models are evaluated at the joint readings.");
  std::cout << vt.toText() << "\n";

  // 6. Outputs.
  saveRobotModel(robot_out, r.model, policy);
  {
    YAML::Emitter y;
    y.SetDoublePrecision(15);
    y << YAML::BeginMap << YAML::Key << "format" << YAML::Value << "armcal.identification" << YAML::Key
      << "format_version" << YAML::Value << kIdentificationFormatVersion << YAML::Key << "robot" << YAML::Value
      << robot_out.filename().string();
    for (const auto& [key, T] : {std::pair<const char*, const Pose*>{"ee_T_cam", &r.ee_T_cam}, {"base_T_map", &r.base_T_map}}) {
      y << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
      for (double v : poseToRowMajor(*T)) y << v;
      y << YAML::EndSeq;
    }
    y << YAML::Key << "model_covariance" << YAML::Value << YAML::BeginMap;
    y << YAML::Key << "parametrisation" << YAML::Value << kCovarianceParametrisation;
    y << YAML::Key << "parameters" << YAML::Value << YAML::Flow << r.covariance_names;
    y << YAML::Key << "matrix" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (Eigen::Index i = 0; i < r.covariance.rows(); ++i)
      for (Eigen::Index k = 0; k < r.covariance.cols(); ++k) y << r.covariance(i, k);
    y << YAML::EndSeq << YAML::EndMap;
    y << YAML::EndMap;
    writeTextAtomically(out / "identification.yaml", std::string(y.c_str()) + "\n", policy);
  }
  nlohmann::json doc = jsonDocument("armcal.identification", kIdentificationFormatVersion);
  doc["dataset"] = fs::absolute(ds.folder).string();
  doc["robot_calibrated"] = robot_out.filename().string();
  doc["ee_T_cam"] = poseToRowMajor(r.ee_T_cam);
  doc["base_T_map"] = poseToRowMajor(r.base_T_map);
  doc["converged"] = r.converged;
  doc["solver_message"] = r.message;
  doc["iterations"] = r.iterations;
  doc["seconds"] = r.seconds;
  doc["rms_px"] = r.rms_px;
  doc["max_px"] = r.max_px;
  doc["outlier_markers"] = r.outlier_markers;
  doc["joint_sigma_rad"] = opt.joint_sigma;
  doc["pixel_sigma_px"] = r.pixel_sigma_used;
  doc["pixel_sigma_guess_px"] = opt.pixel_sigma;
  doc["observability"] = {{"condition_number", r.observability.condition_number},
                          {"o1", r.observability.o1},
                          {"weakest_direction", r.observability.weakest_direction},
                          {"singular_values", std::vector<double>(r.observability.singular_values.data(),
                                                                  r.observability.singular_values.data() +
                                                                      r.observability.singular_values.size())}};
  doc["hand_eye"] = nlohmann::json::array();
  for (const auto& s : he.solutions) {
    doc["hand_eye"].push_back({{"method", s.method}, {"valid", s.valid}, {"rms_position_m", s.rms_position},
                               {"rms_rotation_rad", s.rms_rotation}, {"ee_T_cam", poseToRowMajor(s.ee_T_cam)},
                               {"base_T_map", poseToRowMajor(s.base_T_map)}});
  }
  doc["hand_eye_spread"] = {{"ee_T_cam_m", he.ee_T_cam_spread_m}, {"ee_T_cam_rad", he.ee_T_cam_spread_rad},
                            {"base_T_map_m", he.base_T_map_spread_m}, {"base_T_map_rad", he.base_T_map_spread_rad}};
  doc["parameters"] = nlohmann::json::array();
  for (std::size_t k = 0; k < r.parameters.size(); ++k) {
    const auto& p = r.parameters[k];
    nlohmann::json j = {{"name", p.name}, {"unit", p.unit}, {"start", p.start}, {"estimate", p.estimate},
                        {"sigma", p.sigma}, {"estimated", p.estimated}, {"reason", p.reason},
                        {"absorbed_into", p.absorbed_into}, {"target", p.target},
                        {"within_target", p.within_target}, {"weak_direction", p.weak_direction}};
    if (k < raw_truth.size()) j["truth"] = raw_truth[k];
    if (k < eq_truth.size()) j["truth_identifiable"] = eq_truth[k];
    doc["parameters"].push_back(j);
  }
  doc["weak_directions"] = nlohmann::json::array();
  for (const auto& w : r.weak_directions) {
    doc["weak_directions"].push_back({{"sigma_target", w.sigma_target}, {"description", w.description},
                                      {"direction", std::vector<double>(w.direction.data(), w.direction.data() + w.direction.size())}});
  }
  {
    std::vector<double> flat;
    for (Eigen::Index i = 0; i < r.covariance.rows(); ++i)
      for (Eigen::Index k = 0; k < r.covariance.cols(); ++k) flat.push_back(r.covariance(i, k));
    doc["model_covariance"] = {{"parametrisation", kCovarianceParametrisation}, {"parameters", r.covariance_names},
                               {"matrix", flat}};
  }
  doc["skipped"] = nlohmann::json::array();
  for (const auto& [n, why_s] : skipped) doc["skipped"].push_back({{"sample", n}, {"reason", why_s}});
  doc["cross_validation"] = {{"folds", cv.folds}, {"rms_px", cv.rms_px}, {"mean_position_m", cv.mean_position_m},
                             {"failed_folds", cv.failed_folds}, {"fold_rms_px", cv.fold_rms_px}};
  auto errJson = [](const PoseErrors& e) {
    return nlohmann::json{{"position_mean_m", e.mean_position_m()}, {"position_max_m", e.max_position_m()},
                          {"rotation_mean_rad", e.mean_rotation_rad()}, {"rotation_max_rad", e.max_rotation_rad()},
                          {"position_m", e.position_m}, {"rotation_rad", e.rotation_rad}};
  };
  doc["validation"] = {{"samples", held.empty() ? "calibration" : "held_out"}, {"reference", ref_name},
                       {"nominal", errJson(e_nom)}, {"calibrated", errJson(e_cal)}};
  if (use_truth) doc["validation"]["true_model"] = errJson(e_true);
  doc["tables"] = {pt.toJson(), vt.toJson(), het.toJson(), wt.toJson()};
  writeJsonAtomically(out / "identification.json", doc, policy);
  writeTextAtomically(out / "parameters.csv", pt.toCsv(), policy);
  writeTextAtomically(out / "validation.csv", vt.toCsv(), policy);
  if (o.refine_intrinsics) {
    CameraFileInfo info;
    info.avg_reprojection_error = r.rms_px;
    saveCamera(camera_out, r.camera, info, policy);
  }
  std::cout << "wrote " << robot_out.string() << ", identification.yaml, identification.json, parameters.csv, "
            << "validation.csv" << (o.refine_intrinsics ? ", camera_refined.yaml (use it with this model)" : "")
            << " in " << out.string() << "\n";
  return 0;
}

const bool registered = armcal::cli::registerCommand(
    "identify", "Identify the arm's DH parameters, ee_T_cam and base_T_map from a camera-on-arm dataset",
    [](CLI::App& app) -> armcal::cli::Runner {
      auto o = std::make_shared<Options>();
      app.footer(
          "Detects the map in every image (samples without it are skipped and listed), initialises\n"
          "ee_T_cam and base_T_map by robot-world/hand-eye calibration (OpenCV SHAH, LI, TSAI, PARK,\n"
          "HORAUD, ANDREFF, DANIILIDIS; their agreement is printed), then fits every map corner's pixel\n"
          "with Ceres: DH corrections, ee_T_cam, base_T_map (and intrinsics with --refine-intrinsics, written as\n"
          "OUT/camera_refined.yaml: estimate with that camera, since the model was fitted with it).\n"
          "Unidentifiable parameters are found from the Jacobian, held at nominal and named with what\n"
          "absorbs them. Joint readings are treated as noisy (sigma = dataset joint_resolution/sqrt(12),\n"
          "or --joint-sigma-deg). Prints estimates +- sigma (and the truth for simulated datasets), the\n"
          "condition number and O1, k-fold cross-validation, and the camera pose error of the nominal vs\n"
          "calibrated model on held-out samples.\n"
          "Each estimate is marked 'within target' when 3 sigma <= 0.2 mm / 0.05 deg / 1 px; the weakly\n"
          "identifiable combinations (covariance eigenvectors in target units with 3 sigma > 1) are listed.\n"
          "Writes OUT/robot_calibrated.yaml (the input robot's format and units), identification.yaml\n"
          "(ee_T_cam, base_T_map and the parameter covariance, which `armcal estimate --hand-eye` reads to\n"
          "propagate the model's uncertainty into the joint sigmas), identification.json, parameters.csv,\n"
          "validation.csv.\n"
          "Exit 5 when the solver does not converge (nothing is written).\n\n"
          "Examples:\n"
          "  armcal identify sim_reactor -o sim_reactor/calibrated\n"
          "  armcal identify capture/ --joints readings.csv --loss cauchy --loss-scale 2 -o calib\n");
      app.add_option("dataset", o->dataset, "Dataset folder (or its dataset.yaml)")->required();
      app.add_option("-o,--output", o->output, "Output folder")->required();
      app.add_option("--joints", o->joints_csv, "Joint readings CSV 'sample,image,q1..qn' (dataset joint units)");
      app.add_option("--loss", o->loss, "Robust loss: none, huber, cauchy")->capture_default_str();
      app.add_option("--loss-scale", o->loss_scale, "Robust loss scale, px")->capture_default_str();
      app.add_option("--pixel-sigma", o->pixel_sigma,
                     "Corner noise sigma, px (with noisy readings a first guess: re-estimated from the residuals)")
          ->capture_default_str();
      app.add_option("--joint-sigma-deg", o->joint_sigma_deg,
                     "Joint reading noise sigma, deg (default: joint_resolution/sqrt(12); 0 = exact readings)");
      app.add_flag("--refine-intrinsics", o->refine_intrinsics, "Also estimate fx, fy, cx, cy");
      app.add_option("--fix", o->fix, "Hold a parameter at its start value (repeatable), e.g. q2.alpha");
      app.add_option("--folds", o->folds, "k of k-fold cross-validation (0 = none)")->capture_default_str();
      app.add_option("--max-iterations", o->max_iterations, "Solver iterations")->capture_default_str();
      app.add_flag("--force", o->force, "Overwrite existing outputs");
      return [o]() { return run(*o); };
    },
    70);

}  // namespace
