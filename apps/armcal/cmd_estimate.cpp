// `armcal estimate`: the arm's joint angles from images its camera took of the marker map.
#include <iostream>
#include <memory>
#include <optional>

#include "armcal/calibration/dataset.hpp"
#include "armcal/camera/image_file.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/json_document.hpp"
#include "armcal/core/plausibility.hpp"
#include "armcal/core/units.hpp"
#include "armcal/devices/frame_source.hpp"
#include "armcal/estimation/joint_estimator.hpp"
#include "armcal/report/estimate_report.hpp"
#include "command.hpp"
#include "entry_checks.hpp"
#include "estimation_args.hpp"
#include "json_output.hpp"

namespace {

using armcal::units::kPi;

struct Options {
  armcal::cli::SetupArgs setup;
  std::vector<std::string> images;
  std::string dataset;
  std::vector<double> reading;
  bool deg = false;
  std::string csv;
  std::string json;
  bool force = false;
};

struct Item {
  std::string name;
  std::filesystem::path path;
  std::optional<Eigen::VectorXd> reading;
  std::optional<Eigen::VectorXd> truth;
};

Eigen::VectorXd toVector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

int run(const Options& o) {
  using namespace armcal;
  if (o.dataset.empty() == o.images.empty()) throw InputError("give IMAGES... or --dataset DIR (exactly one of them)");
  const Overwrite policy = o.force ? Overwrite::kAllow : Overwrite::kRefuse;
  cli::requireInputFiles(o.images);
  cli::requireDistinctOutputs({o.csv, o.json});
  if (!o.csv.empty()) checkWritable(o.csv, policy);
  armcal::cli::checkJsonOutput(o.json, policy);

  std::vector<Item> items;
  std::string robot = o.setup.robot, camera = o.setup.camera, map = o.setup.map;
  if (!o.dataset.empty()) {
    const Dataset ds = loadDataset(o.dataset);
    if (robot.empty()) robot = ds.robotPath().string();
    if (camera.empty()) camera = ds.resolve(ds.camera_file).string();
    if (map.empty()) map = ds.mapPath().string();
    for (const DatasetSample& s : ds.samples) {
      Item it{s.name, ds.resolve(s.image), toVector(s.q), std::nullopt};
      if (s.q_true) it.truth = toVector(*s.q_true);
      items.push_back(it);
    }
    if (items.empty()) throw InputError(o.dataset + ": the dataset has no samples");
    std::vector<std::filesystem::path> images;
    for (const Item& it : items) images.push_back(it.path);
    cli::requireInputFiles(images);  // a missing image is found now, not after the others
  } else {
    if (robot.empty() || camera.empty() || map.empty())
      throw InputError("--robot, --camera and --map are required with IMAGES (or use --dataset)");
    for (const std::string& f : o.images) items.push_back({std::filesystem::path(f).filename().string(), f, {}, {}});
  }
  CameraOnArm setup = loadCameraOnArm(robot, camera, map, o.setup.hand_eye, o.setup.base, o.setup.tip,
                                      cli::parseImageSize(o.setup.image_size));
  if (!o.dataset.empty()) validateJointCount(loadDataset(o.dataset), static_cast<std::size_t>(setup.robot.dof()));
  std::optional<Eigen::VectorXd> cli_reading;
  if (!o.reading.empty()) {
    if (static_cast<int>(o.reading.size()) != setup.robot.dof())
      throw InputError("--reading: expected " + std::to_string(setup.robot.dof()) + " joint values, got " +
                       std::to_string(o.reading.size()));
    Eigen::VectorXd q = toVector(o.reading);
    for (int i = 0; i < q.size(); ++i)
      if (o.deg && setup.robot.joints[i].type == JointType::kRevolute) q[i] *= kPi / 180.0;
    cli_reading = q;
  }
  const TrackerOptions opts = cli::trackerOptions(o.setup);

  std::vector<EstimateRecord> records;
  Eigen::VectorXd previous;
  for (std::size_t k = 0; k < items.size(); ++k) {
    if (cli::interrupted()) break;
    Item& it = items[k];
    if (cli_reading) it.reading = cli_reading;
    const cv::Mat gray = readGrayImage(it.path);
    checkFrameSize(gray, setup.camera.width, setup.camera.height, it.path.string(), camera);
    const MarkerDetections det = detectMapMarkers(gray, setup.map, setup.camera, opts.detector);
    // The choice prefers the joint reading; without one, the previous image's estimate.
    const Eigen::VectorXd reference = it.reading ? *it.reading : previous;
    const JointEstimate est = estimateJoints(det.markers, setup, reference, opts.estimator);
    if (est.status == EstimateStatus::kOk) previous = est.q;
    EstimateRecord rec = makeEstimateRecord(it.name, est, det.markers.size());
    rec.reading = it.reading;
    rec.truth = it.truth;
    records.push_back(std::move(rec));
    cli::printProgress("estimate", k + 1, items.size(), it.name);
    if (est.status != EstimateStatus::kOk) std::cerr << "armcal estimate: " << it.name << ": " << est.message << "\n";
  }

  // Console and CSV in the units of --deg (docs/cli.md; the CSV's are in its header).
  const AngleUnit unit = o.deg ? AngleUnit::kDeg : AngleUnit::kRad;
  const Table table = estimatesTable(setup.robot, records, unit);
  std::cout << table.toText();
  bool any_known = false;
  for (const auto& r : records) any_known |= r.reading.has_value() || r.truth.has_value();
  if (any_known) std::cout << "\n" << estimateSummaryTable(setup.robot, records, unit).toText();
  if (!o.csv.empty()) {
    writeTextAtomically(o.csv, table.toCsv(), policy);
    std::cout << "wrote " << o.csv << "\n";
  }
  if (!o.json.empty()) {
    nlohmann::json inputs = {{"robot", robot}, {"camera", camera}, {"map", map}, {"hand_eye", o.setup.hand_eye}};
    if (!o.dataset.empty()) inputs["dataset"] = o.dataset;
    armcal::cli::writeJsonOutput(o.json, estimatesJson(setup.robot, records, inputs), policy);
  }
  if (cli::interrupted()) return static_cast<int>(ExitCode::kInterrupted);
  // Exit code: the worst per-image failure (outputs are written either way).
  int code = 0;
  for (const auto& r : records) {
    switch (r.estimate.status) {
      case EstimateStatus::kOk:
        break;
      case EstimateStatus::kMapNotFound:
        code = std::max(code, static_cast<int>(ExitCode::kNotFound));
        break;
      case EstimateStatus::kUnreachable:
        code = std::max(code, static_cast<int>(ExitCode::kUnreachable));
        break;
      case EstimateStatus::kNotConverged:
        code = std::max(code, static_cast<int>(ExitCode::kNotConverged));
        break;
      case EstimateStatus::kSingular:
        code = std::max(code, kExitImplausible);
        break;
    }
  }
  return code;
}

const bool registered = armcal::cli::registerCommand(
    "estimate", "Estimate the arm's joint angles from images of the map taken by its camera",
    [](CLI::App& app) -> armcal::cli::Runner {
      auto o = std::make_shared<Options>();
      app.footer(
          "Per image: map pose -> camera pose -> end-effector pose base_T_ee = base_T_map * cam_T_map^-1 *\n"
          "ee_T_cam^-1 -> every closed-form IK solution -> each refined on the pixels (joint angles as the\n"
          "only unknowns, all corners) -> the chosen one with its standard deviations (docs/estimation.md).\n"
          "Choice: the solution nearest to the joint reading (--reading, or the dataset's); without one,\n"
          "nearest to the previous image's estimate; for the first image, --prefer.\n"
          "Exit codes: 0 every image estimated; 3 some image without the map; 4 some pose unreachable;\n"
          "5 not converged; 7 some image at a singular arm configuration (a joint the pose does not\n"
          "determine, sigma > 57 deg: named); the worst one, the outputs are written in every case.\n\n"
          "Examples:\n"
          "  armcal estimate --dataset sim --robot calibrated.yaml --hand-eye identified.yaml -o est.csv\n"
          "  armcal estimate --robot calibrated.yaml --camera camera.yaml --map paper_a \\\n"
          "                  --hand-eye identified.yaml img_001.png img_002.png --json est.json\n"
          "  armcal estimate ... --reading 10,45,-30,20,5 --deg img.png   # choose nearest to a reading\n"
          "Units: joint angles in radians, or degrees with --deg, on the console and in the CSV (headers name\n"
          "them: q1 [rad]); the JSON is always radians. Outputs: CSV and JSON (docs/formats/estimates.md).");
      armcal::cli::addSetupOptions(app, o->setup, false);
      app.add_option("images", o->images, "Images of the map taken by the arm's camera");
      app.add_option("--dataset", o->dataset,
                     "Dataset folder (dataset.yaml: robot, camera, map, samples with joint readings); "
                     "--robot/--camera/--map override its files");
      app.add_option("--reading", o->reading, "Joint reading for every image (radians, or degrees with --deg)")
          ->delimiter(',')
          ->expected(-1);
      app.add_flag("--deg", o->deg,
                   "--reading, the printed angles and the CSV's angle columns in degrees (default radians)");
      app.add_option("-o,--csv", o->csv, "Write the per-image table as CSV");
      armcal::cli::addJsonOption(app, o->json, "Write everything (all solutions, covariances) as JSON");
      app.add_flag("--force", o->force, "Overwrite existing output files");
      return [o]() { return run(*o); };
    },
    60);

}  // namespace
