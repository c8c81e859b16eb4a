#include "armcal/report/identification_report.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "armcal/core/json_document.hpp"
#include "armcal/core/units.hpp"

namespace armcal {

namespace {

constexpr const char* kCovarianceParametrisation =
    "SI units (m, rad, px); DH values; ee_T_cam / base_T_map translations in the ee / base frame; their rotations "
    "as left rotation vectors, R = Exp(w) * R_estimate, about the ee / base axes";

/// "x, y, z" of T's translation in `u`'s length unit (2 decimals in mm).
std::string xyzText(const Pose& T, const DisplayUnits& u) {
  char b[128];
  const int d = u.lengthDecimals(2);
  std::snprintf(b, sizeof(b), "%.*f, %.*f, %.*f", d, u.length(T.translation().x()), d, u.length(T.translation().y()), d,
                u.length(T.translation().z()));
  return std::string(b);
}

/// "V UNIT / V UNIT": a length and an angle in `u` (3 decimals in mm, 4 in deg).
std::string lengthAngleText(double m, double rad, const DisplayUnits& u) {
  char b[96];
  std::snprintf(b, sizeof(b), "%.*f %s / %.*f %s", u.lengthDecimals(3), u.length(m), u.lengthName().c_str(),
                u.angleDecimals(4), u.angle(rad), u.angleName().c_str());
  return std::string(b);
}

/// A number as %g.
std::string shortNumber(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%g", v);
  return std::string(b);
}

std::string parameterStatus(const IdentifiedParameter& p) {
  if (p.estimated) {
    return p.within_target ? std::string("estimated, within target")
                           : "estimated, weak (combination W" + std::to_string(p.weak_direction + 1) + ")";
  }
  return p.reason + (p.absorbed_into.empty() ? "" : " -> absorbed into " + p.absorbed_into);
}

std::vector<double> rowMajor(const Eigen::MatrixXd& M) {
  std::vector<double> flat;
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index k = 0; k < M.cols(); ++k) flat.push_back(M(i, k));
  return flat;
}

nlohmann::json poseErrorsJson(const PoseErrors& e) {
  return nlohmann::json{{"position_mean_m", e.mean_position_m()},
                        {"position_max_m", e.max_position_m()},
                        {"rotation_mean_rad", e.mean_rotation_rad()},
                        {"rotation_max_rad", e.max_rotation_rad()},
                        {"position_m", e.position_m},
                        {"rotation_rad", e.rotation_rad}};
}

nlohmann::json parametersJson(const IdentificationReport& rep) {
  nlohmann::json a = nlohmann::json::array();
  const IdentificationResult& r = rep.result;
  for (std::size_t k = 0; k < r.parameters.size(); ++k) {
    const auto& p = r.parameters[k];
    nlohmann::json j = {{"name", p.name},
                        {"unit", p.unit},
                        {"start", p.start},
                        {"estimate", p.estimate},
                        {"sigma", p.sigma},
                        {"estimated", p.estimated},
                        {"reason", p.reason},
                        {"absorbed_into", p.absorbed_into},
                        {"target", p.target},
                        {"within_target", p.within_target},
                        {"weak_direction", p.weak_direction}};
    if (k < rep.truth_raw.size()) j["truth"] = rep.truth_raw[k];
    if (k < rep.truth_identifiable.size()) j["truth_identifiable"] = rep.truth_identifiable[k];
    a.push_back(j);
  }
  return a;
}

nlohmann::json sampleErrorsJson(const SampleErrors& e) {
  std::vector<bool> held(e.held_out.begin(), e.held_out.end());
  nlohmann::json j = {
      {"samples", e.samples},
      {"held_out", held},
      {"vision",
       {{"nominal", poseErrorsJson(e.nominal_vs_vision)}, {"calibrated", poseErrorsJson(e.calibrated_vs_vision)}}}};
  if (e.nominal_vs_truth && e.calibrated_vs_truth) {
    j["truth"] = {{"nominal", poseErrorsJson(*e.nominal_vs_truth)},
                  {"calibrated", poseErrorsJson(*e.calibrated_vs_truth)},
                  {"floor_mean_m", e.truth_floor_mean_m}};
  }
  return j;
}

// The validation of `armcal identify`: held-out samples (else the calibration ones) against the
// truth when each has a true pose, else against vision.
IdentificationValidation validationOf(const IdentificationProblem& problem, const IdentificationResult& r,
                                      const std::vector<ComparedSample>& samples,
                                      const std::optional<IdentificationTrueSetup>& truth) {
  std::vector<const ComparedSample*> held, cal;
  for (const auto& s : samples) (s.held_out ? held : cal).push_back(&s);
  const bool use_truth = truth && !held.empty() && std::all_of(held.begin(), held.end(), [](const ComparedSample* s) {
                           return s->map_T_cam_true.has_value();
                         });
  std::vector<Eigen::VectorXd> qv;
  std::vector<Pose> ref;
  for (const ComparedSample* s : held.empty() ? cal : held) {
    qv.push_back(s->sample.q);
    ref.push_back(use_truth ? *s->map_T_cam_true : s->map_T_cam);
  }
  IdentificationValidation v;
  v.held_out = !held.empty();
  v.reference = use_truth ? "truth" : "vision (PnP map_T_cam)";
  v.nominal = predictionErrors(problem.nominal, problem.ee_T_cam, problem.base_T_map, qv, ref);
  v.calibrated = predictionErrors(r.model, r.ee_T_cam, r.base_T_map, qv, ref);
  if (use_truth) v.true_model = predictionErrors(truth->robot, truth->truth.ee_T_cam, truth->truth.base_T_map, qv, ref);
  return v;
}

}  // namespace

void compareIdentification(IdentificationReport& rep, const IdentificationProblem& problem,
                           const std::vector<ComparedSample>& samples,
                           const std::optional<IdentificationTrueSetup>& truth) {
  const IdentificationResult& r = rep.result;
  rep.validation = validationOf(problem, r, samples, truth);
  SampleErrors& e = rep.sample_errors;
  e = SampleErrors();
  std::vector<Eigen::VectorXd> qs, tq;
  std::vector<Pose> vision, truth_poses;
  std::vector<IdentificationSample> held;
  for (const auto& s : samples) {
    e.samples.push_back(s.sample.name);
    e.held_out.push_back(s.held_out);
    qs.push_back(s.sample.q);
    vision.push_back(s.map_T_cam);
    if (s.held_out) held.push_back(s.sample);
    if (s.map_T_cam_true) tq.push_back(s.sample.q), truth_poses.push_back(*s.map_T_cam_true);
  }
  e.nominal_vs_vision = predictionErrors(problem.nominal, problem.ee_T_cam, problem.base_T_map, qs, vision);
  e.calibrated_vs_vision = predictionErrors(r.model, r.ee_T_cam, r.base_T_map, qs, vision);
  if (truth && !tq.empty()) {
    e.nominal_vs_truth = predictionErrors(problem.nominal, problem.ee_T_cam, problem.base_T_map, tq, truth_poses);
    e.calibrated_vs_truth = predictionErrors(r.model, r.ee_T_cam, r.base_T_map, tq, truth_poses);
    e.truth_floor_mean_m = truth->truth.floor_mean_m;
  }
  rep.samples_held_out = held.size();
  rep.held_out_reprojection.reset();
  if (!held.empty()) {
    rep.held_out_reprojection = HeldOutReprojection{
        reprojectionRms(problem.nominal, problem.camera, problem.ee_T_cam, problem.base_T_map, held),
        reprojectionRms(r.model, r.camera, r.ee_T_cam, r.base_T_map, held)};
  }
}

nlohmann::json handEyeMethodsJson(const HandEyeResult& he) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& s : he.solutions) {
    a.push_back({{"method", s.method},
                 {"valid", s.valid},
                 {"rms_position_m", s.rms_position},
                 {"rms_rotation_rad", s.rms_rotation},
                 {"consistent", s.consistent},
                 {"ee_T_cam", poseToRowMajor(s.ee_T_cam)},
                 {"base_T_map", poseToRowMajor(s.base_T_map)}});
  }
  return a;
}

Table handEyeMethodsTable(const HandEyeResult& he, const std::string& title, const std::string& x_name,
                          const std::string& z_name, const DisplayUnits& u) {
  Table het(title);
  het.addColumn("method")
      .addColumn("consistency_rms", u.lengthName(), u.lengthDecimals(3))
      .addColumn("consistency_rms", u.angleName(), u.angleDecimals(4))
      .addColumn(x_name + " x,y,z", u.lengthName())
      .addColumn(z_name + " x,y,z", u.lengthName());
  for (const auto& s : he.solutions) {
    if (!s.valid) {
      het.addRow({s.method, std::monostate{}, std::monostate{}, std::string("failed"), std::string("failed")});
      continue;
    }
    het.addRow({s.method + (&s == &he.best() ? " (start)"
                            : s.consistent   ? ""
                                             : " (degenerate)"),
                u.length(s.rms_position), u.angle(s.rms_rotation), xyzText(s.ee_T_cam, u), xyzText(s.base_T_map, u)});
  }
  het.addNote("consistent methods agree within: " + x_name + " " +
              lengthAngleText(he.ee_T_cam_spread_m, he.ee_T_cam_spread_rad, u) + ", " + z_name + " " +
              lengthAngleText(he.base_T_map_spread_m, he.base_T_map_spread_rad, u));
  const std::string left_out = he.inconsistentMethods();
  if (!left_out.empty()) {
    char factor[16];
    std::snprintf(factor, sizeof(factor), "%.2f", kHandEyeConsistencyFactor);
    het.addNote("degenerate for these motions (consistency RMS > " + std::string(factor) +
                " x the best's), left out: " + left_out);
  }
  return het;
}

Table handEyeTable(const HandEyeResult& he, const DisplayUnits& u) {
  Table het = handEyeMethodsTable(he, "Hand-eye initialisation (AX = ZB, nominal model)", "ee_T_cam", "base_T_map", u);
  het.addNote("consistent methods differ by about the nominal model's error (mm); cm means a wrong reading or image");
  return het;
}

Table skippedSamplesTable(const std::vector<std::pair<std::string, std::string>>& skipped) {
  Table t("Skipped samples");
  t.addColumn("sample").addColumn("reason");
  for (const auto& [n, r] : skipped) t.addRow({n, r});
  return t;
}

Table identifiedParametersTable(const IdentificationReport& rep, const DisplayUnits& u) {
  const IdentificationResult& r = rep.result;
  const bool truth = !rep.truth_raw.empty();
  // 4 decimals in mm and deg; in m (7) and rad (6) the same resolution.
  const int prec = std::max(u.lengthDecimals(4), u.angleDecimals(4));
  Table pt("Identified parameters");
  pt.addColumn("parameter")
      .addColumn("unit")
      .addColumn("start", "", prec)
      .addColumn("estimate", "", prec)
      .addColumn("sigma", "", prec);
  if (truth) pt.addColumn("truth", "", prec).addColumn("truth_identifiable", "", prec).addColumn("error", "", prec);
  pt.addColumn("status");
  for (std::size_t k = 0; k < r.parameters.size(); ++k) {
    const auto& p = r.parameters[k];
    std::vector<Cell> row = {p.name, u.shownName(p.unit), u.shown(p.start, p.unit), u.shown(p.estimate, p.unit)};
    row.push_back(p.estimated ? Cell(u.shown(p.sigma, p.unit)) : Cell());
    if (truth) {
      row.push_back(k < rep.truth_raw.size() ? Cell(u.shown(rep.truth_raw[k], p.unit)) : Cell());
      const bool eq = k < rep.truth_identifiable.size() && p.estimated;
      row.push_back(eq ? Cell(u.shown(rep.truth_identifiable[k], p.unit)) : Cell());
      row.push_back(eq ? Cell(u.shown(p.estimate - rep.truth_identifiable[k], p.unit)) : Cell());
    }
    row.push_back(parameterStatus(p));
    pt.addRow(row);
  }
  pt.addNote(
      "Pose rotations rx, ry, rz are increments about the frame axes from the hand-eye start: "
      "R = Rz(rz)·Ry(ry)·Rx(rx)·R_start.");
  if (truth) {
    pt.addNote(
        "truth_identifiable: the truth expressed with the unidentifiable parameters held at their nominal "
        "values (the same solver on exact corners at the true joint angles).");
  }
  const IdentificationOptions& opt = rep.options;
  pt.addNote("within target: 3 sigma <= target (" + shortNumber(u.length(opt.target_length_m)) + " " + u.lengthName() +
             ", " + shortNumber(u.angle(opt.target_angle_rad)) + " " + u.angleName() + ", " +
             shortNumber(opt.target_px) +
             " px); weak: structurally identifiable but the data fix it less well, along the combinations W listed "
             "below.");
  return pt;
}

Table weakCombinationsTable(const IdentificationResult& r) {
  Table wt("Weakly identifiable combinations (3 sigma > target; unit vectors in target units)");
  wt.addColumn("combination").addColumn("3 sigma", "targets", 2).addColumn("direction");
  for (std::size_t k = 0; k < r.weak_directions.size(); ++k) {
    wt.addRow({"W" + std::to_string(k + 1), 3 * r.weak_directions[k].sigma_target, r.weak_directions[k].description});
  }
  wt.addNote("Every combination orthogonal to these is fixed within its target at 3 sigma.");
  return wt;
}

Table identificationValidationTable(const IdentificationValidation& v, const DisplayUnits& u) {
  Table vt(std::string("Camera pose error on ") + (v.held_out ? "held-out samples" : "the calibration samples") +
           " (map frame, vs " + v.reference + ")");
  vt.addColumn("model")
      .addColumn("samples")
      .addColumn("position_mean", u.lengthName(), u.lengthDecimals(3))
      .addColumn("position_max", u.lengthName(), u.lengthDecimals(3))
      .addColumn("rotation_mean", u.angleName(), u.angleDecimals(4))
      .addColumn("rotation_max", u.angleName(), u.angleDecimals(4));
  auto addErr = [&](const std::string& name, const PoseErrors& e) {
    vt.addRow({name, static_cast<double>(e.position_m.size()), u.length(e.mean_position_m()),
               u.length(e.max_position_m()), u.angle(e.mean_rotation_rad()), u.angle(e.max_rotation_rad())});
  };
  addErr("nominal + hand-eye", v.nominal);
  addErr("calibrated", v.calibrated);
  if (v.true_model) {
    addErr("true model (quantisation floor)", *v.true_model);
    char n[160];
    std::snprintf(n, sizeof(n), "calibrated / floor = %.2f; nominal / calibrated = %.1f",
                  v.calibrated.mean_position_m() / std::max(1e-12, v.true_model->mean_position_m()),
                  v.nominal.mean_position_m() / std::max(1e-12, v.calibrated.mean_position_m()));
    vt.addNote(n);
  }
  vt.addNote("All models are evaluated at the joint readings.");
  return vt;
}

std::string identificationSummaryText(const IdentificationReport& rep, const DisplayUnits& u) {
  const IdentificationResult& r = rep.result;
  const IdentificationOptions& opt = rep.options;
  char obs_line[512];
  std::snprintf(
      obs_line, sizeof(obs_line),
      "fit: %zu samples, %zu residuals, %zu unknowns estimated; RMS %.3f px, max %.3f px, %zu outlier markers, "
      "%d iterations, %.2f s\nobservability: condition number %.4g, O1 %.4g; weakest direction %s\n",
      rep.samples_fitted, r.residual_count, r.estimated_count, r.rms_px, r.max_px, r.outlier_markers, r.iterations,
      r.seconds, r.observability.condition_number, r.observability.o1, r.observability.weakest_direction.c_str());
  std::ostringstream s;
  s << obs_line;
  s << "corner noise sigma: " << r.pixel_sigma_used << " px"
    << (r.pixel_sigma_used != opt.pixel_sigma
            ? " (estimated from the residuals; --pixel-sigma " + std::to_string(opt.pixel_sigma) + " was the guess)"
            : std::string())
    << "\n";
  s << "joint readings: "
    << (opt.joint_sigma > 0 ? "noisy, sigma " + std::to_string(u.angle(opt.joint_sigma)) + " " + u.angleName() +
                                  " (errors in variables)"
                            : std::string("taken as exact"))
    << "\n\n";
  return wrapText(s.str(), kConsoleColumns, "  ");
}

std::string crossValidationText(const CrossValidation& cv, const DisplayUnits& u) {
  if (cv.folds == 0) return {};
  char b[640];
  int n = std::snprintf(
      b, sizeof(b),
      "%d-fold cross-validation: left-out RMS %.3f px, camera position vs vision %.*f %s mean, %d failed folds\n",
      cv.folds, cv.rms_px, u.lengthDecimals(3), u.length(cv.mean_position_m), u.lengthName().c_str(), cv.failed_folds);
  if (cv.expected_rms_px > 0) {
    const double ratio = cv.rms_px / cv.expected_rms_px;
    std::snprintf(
        b + n, sizeof(b) - static_cast<std::size_t>(n),
        "  left-out samples are predicted at their joint readings, whose noise alone gives %.3f px (the fit RMS is\n"
        "  lower: it re-estimates each fitted sample's joints); ratio %.2f: %s\n\n",
        cv.expected_rms_px, ratio,
        ratio <= 1.5 ? "as the readings explain"
                     : "check: the left-out samples fit worse than their reading noise explains (a wrong reading, a "
                       "loose mount, a model that does not generalise)");
  } else {
    std::snprintf(b + n, sizeof(b) - static_cast<std::size_t>(n),
                  "  (joint readings taken as exact: the left-out RMS should be near the fit RMS)\n\n");
  }
  return wrapText(b, kConsoleColumns, "  ");
}

std::string identificationYaml(const IdentificationReport& rep) {
  const IdentificationResult& r = rep.result;
  YAML::Emitter y;
  y.SetDoublePrecision(17);  // round-trip exact: the estimate uses the very model that was fitted
  y << YAML::BeginMap << YAML::Key << "format" << YAML::Value << "armcal.identification" << YAML::Key
    << "format_version" << YAML::Value << kIdentificationFormatVersion << YAML::Key << "robot" << YAML::Value
    << rep.robot_calibrated;
  for (const auto& [key, T] :
       {std::pair<const char*, const Pose*>{"ee_T_cam", &r.ee_T_cam}, {"base_T_map", &r.base_T_map}}) {
    y << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (double v : poseToRowMajor(*T)) y << v;
    y << YAML::EndSeq;
  }
  y << YAML::Key << "model_covariance" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "parametrisation" << YAML::Value << kCovarianceParametrisation;
  y << YAML::Key << "parameters" << YAML::Value << YAML::Flow << r.covariance_names;
  y << YAML::Key << "matrix" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (double v : rowMajor(r.covariance)) y << v;
  y << YAML::EndSeq << YAML::EndMap;
  y << YAML::EndMap;
  return std::string(y.c_str()) + "\n";
}

nlohmann::json identificationJson(const IdentificationReport& rep) {
  const IdentificationResult& r = rep.result;
  const HandEyeResult& he = rep.hand_eye;
  const CrossValidation& cv = rep.cross_validation;
  nlohmann::json doc = jsonDocument("armcal.identification", kIdentificationFormatVersion);
  doc["dataset"] = rep.dataset;
  doc["robot_calibrated"] = rep.robot_calibrated;
  doc["ee_T_cam"] = poseToRowMajor(r.ee_T_cam);
  doc["base_T_map"] = poseToRowMajor(r.base_T_map);
  doc["converged"] = r.converged;
  doc["solver_message"] = r.message;
  doc["iterations"] = r.iterations;
  doc["rms_px"] = r.rms_px;
  doc["max_px"] = r.max_px;
  doc["outlier_markers"] = r.outlier_markers;
  doc["joint_sigma_rad"] = rep.options.joint_sigma;
  doc["pixel_sigma_px"] = r.pixel_sigma_used;
  doc["pixel_sigma_guess_px"] = rep.options.pixel_sigma;
  const Eigen::VectorXd& sv = r.observability.singular_values;
  doc["observability"] = {{"condition_number", r.observability.condition_number},
                          {"o1", r.observability.o1},
                          {"weakest_direction", r.observability.weakest_direction},
                          {"singular_values", std::vector<double>(sv.data(), sv.data() + sv.size())}};
  doc["hand_eye"] = handEyeMethodsJson(he);
  doc["hand_eye_spread"] = {{"ee_T_cam_m", he.ee_T_cam_spread_m},
                            {"ee_T_cam_rad", he.ee_T_cam_spread_rad},
                            {"base_T_map_m", he.base_T_map_spread_m},
                            {"base_T_map_rad", he.base_T_map_spread_rad}};
  doc["parameters"] = parametersJson(rep);
  doc["weak_directions"] = nlohmann::json::array();
  for (const auto& w : r.weak_directions) {
    doc["weak_directions"].push_back(
        {{"sigma_target", w.sigma_target},
         {"description", w.description},
         {"direction", std::vector<double>(w.direction.data(), w.direction.data() + w.direction.size())}});
  }
  doc["model_covariance"] = {{"parametrisation", kCovarianceParametrisation},
                             {"parameters", r.covariance_names},
                             {"matrix", rowMajor(r.covariance)}};
  doc["skipped"] = nlohmann::json::array();
  for (const auto& [n, why] : rep.skipped) doc["skipped"].push_back({{"sample", n}, {"reason", why}});
  doc["cross_validation"] = {{"folds", cv.folds},
                             {"rms_px", cv.rms_px},
                             {"mean_position_m", cv.mean_position_m},
                             {"failed_folds", cv.failed_folds},
                             {"fold_rms_px", cv.fold_rms_px},
                             {"expected_rms_px", cv.expected_rms_px}};
  doc["initial_rms_px"] = r.initial_rms_px;
  doc["estimated_count"] = r.estimated_count;
  doc["residual_count"] = r.residual_count;
  doc["samples_fitted"] = rep.samples_fitted;
  doc["samples_held_out"] = rep.samples_held_out;
  if (rep.held_out_reprojection) {
    doc["held_out_reprojection"] = {{"nominal_px", rep.held_out_reprojection->nominal_px},
                                    {"calibrated_px", rep.held_out_reprojection->calibrated_px}};
  }
  doc["sample_errors"] = sampleErrorsJson(rep.sample_errors);
  const IdentificationValidation& v = rep.validation;
  doc["validation"] = {{"samples", v.held_out ? "held_out" : "calibration"},
                       {"reference", v.reference},
                       {"nominal", poseErrorsJson(v.nominal)},
                       {"calibrated", poseErrorsJson(v.calibrated)}};
  if (v.true_model) doc["validation"]["true_model"] = poseErrorsJson(*v.true_model);
  const DisplayUnits& u = kIdentificationFileUnits;
  doc["tables"] = {identifiedParametersTable(rep, u).toJson(), identificationValidationTable(v, u).toJson(),
                   handEyeTable(he, u).toJson(), weakCombinationsTable(r).toJson()};
  return doc;
}

std::vector<std::string> identificationFileNames() {
  return {"identification.yaml", "identification.json", "parameters.csv", "validation.csv"};
}

void writeIdentificationFiles(const std::filesystem::path& dir, const IdentificationReport& rep, Overwrite policy) {
  writeTextAtomically(dir / "identification.yaml", identificationYaml(rep), policy);
  writeJsonAtomically(dir / "identification.json", identificationJson(rep), policy);
  writeTextAtomically(dir / "parameters.csv", identifiedParametersTable(rep, kIdentificationFileUnits).toCsv(), policy);
  writeTextAtomically(dir / "validation.csv",
                      identificationValidationTable(rep.validation, kIdentificationFileUnits).toCsv(), policy);
}

}  // namespace armcal
