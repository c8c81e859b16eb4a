// `armcal identify`: kinematic identification from a camera-on-arm dataset (docs/identification.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "arm_options.hpp"
#include "armcal/calibration/dataset.hpp"
#include "armcal/calibration/dataset_observation.hpp"
#include "armcal/calibration/hand_eye.hpp"
#include "armcal/calibration/identification.hpp"
#include "armcal/calibration/identification_check.hpp"
#include "armcal/calibration/identification_truth.hpp"
#include "armcal/core/plausibility.hpp"
#include "armcal/core/units.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/report/identification_report.hpp"
#include "command.hpp"
#include "console_units.hpp"
#include "entry_checks.hpp"
#include "option_checks.hpp"

namespace {

namespace fs = std::filesystem;

struct Options {
  std::string dataset, output, joints_csv, loss = "huber";
  std::string image_size;  // --image-size WxH of a dataset camera file without one
  double loss_scale = 1.0, pixel_sigma = 0.2, joint_sigma_deg = -1;
  bool refine_intrinsics = false, force = false;
  armcal::cli::ConsoleUnitFlags console;  // --deg / --mm (docs/cli.md); the files keep their units
  std::vector<std::string> fix;
  int folds = 5, max_iterations = 100;
};

using armcal::units::kRadPerDeg;

/// The dataset and the models it names (with the truth of a simulated dataset).
struct Inputs {
  armcal::Dataset ds;
  armcal::RobotModel nominal;
  armcal::CameraModel camera;
  armcal::MarkerMap map;
  bool have_truth = false;
  armcal::RobotModel truth_robot;
  armcal::SimulationTruth truth;
};

/// One sample whose image shows the target (map or board).
struct Seen {
  std::size_t index;
  armcal::IdentificationSample sample;
  armcal::Pose cam_T_map;
};

/// The samples that show the target, split into calibration and held-out, and those skipped.
struct SeenSamples {
  std::vector<Seen> cal, held;
  std::vector<std::pair<std::string, std::string>> skipped;
};

Inputs loadInputs(const Options& o) {
  using namespace armcal;
  Inputs in;
  in.ds = loadDataset(o.dataset);
  if (!o.joints_csv.empty()) {
    in.ds.samples = loadJointCsv(o.joints_csv, in.ds.joint_units);
    in.ds.joints_csv = fs::absolute(o.joints_csv);
  }
  {
    std::vector<fs::path> images;
    for (const auto& s : in.ds.samples) images.push_back(in.ds.resolve(s.image));
    armcal::cli::requireInputFiles(images);  // a missing image is found now, not after the others
  }
  in.nominal = loadRobotModel(in.ds.robotPath());
  in.camera = loadCamera(in.ds.resolve(in.ds.camera_file), nullptr, armcal::cli::parseImageSize(o.image_size));
  if (!in.ds.target) in.map = loadMarkerMap(in.ds.mapPath());  // else the board, in.ds.target
  validateJointCount(in.ds, static_cast<std::size_t>(in.nominal.dof()));
  return in;
}

void loadTruth(Inputs& in) {
  if (in.ds.truth_file.empty()) return;
  in.truth = armcal::loadSimulationTruth(in.ds.resolve(in.ds.truth_file));
  in.truth_robot = armcal::loadRobotModel(in.ds.resolve(in.truth.robot_file));
  in.have_truth = true;
}

armcal::IdentificationOptions identificationOptions(const Options& o, const armcal::Dataset& ds) {
  using namespace armcal;
  IdentificationOptions opt;
  opt.loss = parseRobustLoss(o.loss, "--loss");
  opt.loss_scale_px = o.loss_scale;
  opt.pixel_sigma = o.pixel_sigma;
  opt.joint_sigma = o.joint_sigma_deg >= 0 ? o.joint_sigma_deg * kRadPerDeg : ds.joint_resolution / std::sqrt(12.0);
  opt.refine_intrinsics = o.refine_intrinsics;
  opt.fixed = o.fix;
  opt.max_iterations = o.max_iterations;
  std::string why;
  if (!opt.IsValid(&why)) throw InputError(why);
  return opt;
}

// 1. Detect the target in every image: a map's markers its robust map pose rests on, or the board's corners, as the
// run's poses and identify stages take them (calibration/dataset_observation.hpp).
SeenSamples detectSamples(const Inputs& in) {
  using namespace armcal;
  SeenSamples out;
  const auto progress = [](std::size_t done, std::size_t n, const std::string& image) {
    cli::printProgress("detect", done, n, image);
    if (cli::interrupted()) throw Error("interrupted", ExitCode::kInterrupted);
  };
  std::vector<DatasetSampleView> views = in.ds.target ? observeDataset(in.ds, *in.ds.target, in.camera, progress)
                                                      : observeDataset(in.ds, in.map, in.camera, progress);
  for (DatasetSampleView& v : views) {
    const auto& s = in.ds.samples[v.index];
    if (!v.usable()) {
      out.skipped.emplace_back(s.name, v.skip_reason);
      continue;
    }
    Seen seen{v.index,
              {s.name, Eigen::Map<const Eigen::VectorXd>(s.q.data(), static_cast<Eigen::Index>(s.q.size())),
               std::move(v.observation)},
              v.cam_T_map};
    (s.held_out ? out.held : out.cal).push_back(std::move(seen));
  }
  return out;
}

// 2. Hand-eye initialisation with the nominal model.
armcal::HandEyeResult initialHandEye(const armcal::RobotModel& nominal, const std::vector<Seen>& cal) {
  std::vector<armcal::Pose> base_T_ee, cam_T_map;
  for (const auto& s : cal) {
    base_T_ee.push_back(armcal::forwardKinematics(nominal, s.sample.q));
    cam_T_map.push_back(s.cam_T_map);
  }
  return armcal::solveHandEye(base_T_ee, cam_T_map);
}

// 5. Every sample that shows the target, in dataset order, for the validation (identification_report.hpp).
std::vector<armcal::ComparedSample> comparedSamples(const Inputs& in, const SeenSamples& seen) {
  std::vector<const Seen*> all;
  for (const auto* list : {&seen.cal, &seen.held}) {
    for (const Seen& s : *list) all.push_back(&s);
  }
  std::sort(all.begin(), all.end(), [](const Seen* a, const Seen* b) { return a->index < b->index; });
  std::vector<armcal::ComparedSample> out;
  for (const Seen* s : all) {
    armcal::ComparedSample c{s->sample, in.ds.samples[s->index].held_out, s->cam_T_map.inverse(), std::nullopt};
    const auto& truth_pose = in.ds.samples[s->index].base_T_cam_true;
    if (in.have_truth && truth_pose) c.map_T_cam_true = in.truth.base_T_map.inverse() * *truth_pose;
    out.push_back(std::move(c));
  }
  return out;
}

int run(const Options& o) {
  using namespace armcal;
  Inputs in = loadInputs(o);
  const IdentificationOptions opt = identificationOptions(o, in.ds);

  const Overwrite policy = o.force ? Overwrite::kAllow : Overwrite::kRefuse;
  const fs::path out(o.output);
  std::error_code ec;
  fs::create_directories(out, ec);
  const fs::path robot_out = out / ("robot_calibrated" + in.ds.robot_file.extension().string());
  checkWritable(robot_out, policy);
  for (const auto& f : identificationFileNames()) checkWritable(out / f, policy);
  // With --refine-intrinsics the model was fitted with the refined camera: it is written beside the
  // model, and `armcal estimate` must use it (a model with the other intrinsics would be inconsistent).
  const fs::path camera_out = out / "camera_refined.yaml";
  if (o.refine_intrinsics) checkWritable(camera_out, policy);
  loadTruth(in);

  const DisplayUnits units = o.console.units();
  const SeenSamples seen = detectSamples(in);
  if (!seen.skipped.empty()) std::cout << skippedSamplesTable(seen.skipped).toText() << "\n";
  std::cout << seen.cal.size() << " calibration samples, " << seen.held.size() << " held-out samples, "
            << seen.skipped.size() << " skipped\n";
  if (seen.cal.size() < 3) {
    throw InputError(
        o.dataset + ": only " + std::to_string(seen.cal.size()) + " calibration samples show the target; at least " +
        std::to_string(minimumSamples(static_cast<std::size_t>(4 * in.nominal.dof() + 12))) + " are needed");
  }

  IdentificationReport rep;
  rep.dataset = fs::absolute(in.ds.folder).string();
  rep.robot_calibrated = robot_out.filename().string();
  rep.options = opt;
  rep.skipped = seen.skipped;
  rep.hand_eye = initialHandEye(in.nominal, seen.cal);
  std::cout << handEyeTable(rep.hand_eye, units).toText() << "\n";

  // 3. Identification.
  IdentificationProblem problem;
  problem.nominal = in.nominal;
  problem.camera = in.camera;
  for (const auto& s : seen.cal) problem.samples.push_back(s.sample);
  problem.ee_T_cam = rep.hand_eye.best().ee_T_cam;
  problem.base_T_map = rep.hand_eye.best().base_T_map;
  rep.samples_fitted = problem.samples.size();
  rep.result = identifyKinematics(problem, opt);
  const IdentificationResult& r = rep.result;
  if (!r.converged) {
    throw NotConvergedError("the identification did not converge after " + std::to_string(r.iterations) +
                            " iterations (" + r.message + "); nothing was written");
  }
  // Plausibility gate: a converged fit can still be garbage (swapped images, wrong readings).
  if (const IdentificationCheck check = checkIdentification(problem, r); !check.plausible) {
    throw ImplausibleError(check.message);
  }

  // Truth as raw values and in the identifiable parametrisation.
  if (in.have_truth) {
    std::vector<std::size_t> used;
    for (const auto& s : seen.cal) used.push_back(s.index);
    const IdentificationTruth t =
        in.ds.target ? identificationTruth(problem, opt, r, in.ds, in.truth, in.truth_robot, *in.ds.target, used)
                     : identificationTruth(problem, opt, r, in.ds, in.truth, in.truth_robot, in.map, used);
    rep.truth_raw = t.raw;
    rep.truth_identifiable = t.identifiable;
  }
  std::cout << identifiedParametersTable(rep, units).toText() << "\n";
  if (!r.weak_directions.empty()) std::cout << weakCombinationsTable(r).toText() << "\n";
  std::cout << identificationSummaryText(rep, units);

  // 4. Cross-validation on the calibration samples.
  if (o.folds >= 2 && problem.samples.size() >= static_cast<std::size_t>(o.folds) &&
      problem.samples.size() * (o.folds - 1) / o.folds >= minimumSamples(r.parameters.size())) {
    rep.cross_validation = crossValidate(problem, opt, o.folds);
    std::cout << crossValidationText(rep.cross_validation, units);
  }

  std::optional<IdentificationTrueSetup> true_setup;
  if (in.have_truth) true_setup = IdentificationTrueSetup{in.truth, in.truth_robot};
  compareIdentification(rep, problem, comparedSamples(in, seen), true_setup);
  std::cout << identificationValidationTable(rep.validation, units).toText() << "\n";

  // 6. Outputs.
  saveRobotModel(robot_out, r.model, policy);
  writeIdentificationFiles(out, rep, policy);
  if (o.refine_intrinsics) {
    CameraFileInfo info;
    info.avg_reprojection_error = r.rms_px;
    saveCamera(camera_out, r.camera, info, policy);
  }
  const std::string wrote = "wrote " + robot_out.string() + ", identification.yaml, identification.json, " +
                            "parameters.csv, validation.csv" +
                            (o.refine_intrinsics ? ", camera_refined.yaml (use it with this model)" : "") + " in " +
                            out.string();
  std::cout << wrapText(wrote, kConsoleColumns, "  ") << "\n";
  return 0;
}

const bool registered = armcal::cli::registerCommand(
    "identify", "Identify the arm's DH parameters, ee_T_cam and base_T_map from a camera-on-arm dataset",
    [](CLI::App& app) -> armcal::cli::Runner {
      auto o = std::make_shared<Options>();
      app.footer(
          "Detects the target in every image (samples without it are skipped and listed): the dataset's\n"
          "marker map, or its chessboard / ChArUco board (`target:`, e.g. from simulate --target; 'map'\n"
          "in base_T_map is then the board's frame, docs/conventions.md). Initialises ee_T_cam and\n"
          "base_T_map by robot-world/hand-eye calibration (OpenCV SHAH, LI, TSAI, PARK, HORAUD, ANDREFF,\n"
          "DANIILIDIS; their agreement is printed), then fits every target corner's pixel\n"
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
          "Units: the console prints lengths in metres (millimetres with --mm) and angles in radians\n"
          "(degrees with --deg), each table naming them in its headers; the files keep their documented\n"
          "units (docs/formats/identification.md: identification.json SI, parameters.csv and\n"
          "validation.csv mm / deg / px, robot_calibrated.yaml those of the input robot file).\n"
          "Exit 5 when the solver does not converge (nothing is written).\n\n"
          "Examples:\n"
          "  armcal identify sim_reactor -o sim_reactor/calibrated\n"
          "  armcal identify sim_reactor -o sim_reactor/calibrated --mm --deg   # console in mm and degrees\n"
          "  armcal identify capture/ --joints readings.csv --loss cauchy --loss-scale 2 -o calib\n");
      app.add_option("dataset", o->dataset, "Dataset folder (or its dataset.yaml)")->required();
      app.add_option("-o,--output", o->output, "Output folder")->required();
      app.add_option("--joints", o->joints_csv, "Joint readings CSV 'sample,image,q1..qn' (dataset joint units)");
      app.add_option("--loss", o->loss, "Robust loss: none, huber, cauchy")->capture_default_str();
      app.add_option("--loss-scale", o->loss_scale, "Robust loss scale, px")
          ->check(armcal::cli::inRange(armcal::NumberRange::positive("px").upTo(1000)))
          ->capture_default_str();
      app.add_option("--pixel-sigma", o->pixel_sigma,
                     "Corner noise sigma, px (with noisy readings a first guess: re-estimated from the residuals)")
          ->check(armcal::cli::inRange(armcal::NumberRange::between(1e-3, 100, "px")))
          ->capture_default_str();
      app.add_option("--joint-sigma-deg", o->joint_sigma_deg,
                     "Joint reading noise sigma, deg (default: joint_resolution/sqrt(12); 0 = exact readings)")
          ->check(armcal::cli::inRange(armcal::NumberRange::between(0, 90, "deg")));
      app.add_flag("--refine-intrinsics", o->refine_intrinsics, "Also estimate fx, fy, cx, cy");
      armcal::cli::addConsoleUnitFlags(app, o->console);
      armcal::cli::imageSizeOption(app, o->image_size);
      app.add_option("--fix", o->fix, "Hold a parameter at its start value (repeatable), e.g. q2.alpha");
      app.add_option("--folds", o->folds, "k of k-fold cross-validation (0 = none)")
          ->check(armcal::cli::inRange(armcal::NumberRange::count(0, 1000)))
          ->capture_default_str();
      app.add_option("--max-iterations", o->max_iterations, "Solver iterations")
          ->check(armcal::cli::inRange(armcal::NumberRange::count(1, 100000)))
          ->capture_default_str();
      app.add_flag("--force", o->force, "Overwrite existing outputs");
      return [o]() { return run(*o); };
    },
    70);

}  // namespace
