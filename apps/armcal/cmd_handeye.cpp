// `armcal handeye`: hand-eye calibration from robot-reported tool poses (docs/handeye.md).
#include <filesystem>
#include <iostream>
#include <memory>

#include "armcal/calibration/dataset.hpp"
#include "armcal/calibration/dataset_observation.hpp"
#include "armcal/calibration/pose_hand_eye.hpp"
#include "armcal/camera/camera_io.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "armcal/markers/marker_map.hpp"
#include "armcal/report/hand_eye_report.hpp"
#include "armcal/report/table_units.hpp"
#include "command.hpp"
#include "console_units.hpp"
#include "entry_checks.hpp"
#include "option_checks.hpp"

namespace {

namespace fs = std::filesystem;
using armcal::units::kRadPerDeg;

struct Options {
  std::string dataset, output, setup, image_size;
  double pixel_sigma = 0.2, position_sigma_mm = -1, rotation_sigma_deg = -1;
  int max_iterations = 200;
  bool force = false;
  armcal::cli::ConsoleUnitFlags console;  // --deg / --mm: the printed units (the files keep theirs)
};

struct Inputs {
  armcal::Dataset ds;
  armcal::CameraModel camera;
  armcal::MarkerMap map;  // when the dataset's target is a map (else ds.target is the board)
};

Inputs loadInputs(const Options& o) {
  using namespace armcal;
  Inputs in;
  in.ds = loadDataset(o.dataset);
  std::string missing;
  for (const auto& s : in.ds.samples) {
    if (!s.base_T_tool) missing += (missing.empty() ? "" : ", ") + s.name;
  }
  if (!missing.empty()) {
    throw InputError((in.ds.folder / "dataset.yaml").string() +
                     ": samples without a robot-reported tool pose "
                     "(field 'base_T_tool', or 'tool_position' with a rotation): " +
                     missing);
  }
  std::vector<fs::path> images;
  for (const auto& s : in.ds.samples) images.push_back(in.ds.resolve(s.image));
  cli::requireInputFiles(images);
  in.camera = loadCamera(in.ds.resolve(in.ds.camera_file), nullptr, cli::parseImageSize(o.image_size));
  if (!in.ds.target) in.map = loadMarkerMap(in.ds.mapPath());
  return in;
}

armcal::PoseHandEyeOptions solverOptions(const Options& o, const armcal::Dataset& ds) {
  armcal::PoseHandEyeOptions opt;
  opt.setup = ds.setup;
  if (!o.setup.empty())
    opt.setup = o.setup == "eye-to-hand" ? armcal::HandEyeSetup::kEyeToHand : armcal::HandEyeSetup::kEyeInHand;
  opt.pixel_sigma = o.pixel_sigma;
  if (o.position_sigma_mm > 0)
    opt.position_sigma = o.position_sigma_mm * 1e-3;
  else if (ds.pose_sigma_position > 0)
    opt.position_sigma = ds.pose_sigma_position;
  if (o.rotation_sigma_deg > 0)
    opt.rotation_sigma = o.rotation_sigma_deg * kRadPerDeg;
  else if (ds.pose_sigma_rotation > 0)
    opt.rotation_sigma = ds.pose_sigma_rotation;
  opt.max_iterations = o.max_iterations;
  return opt;
}

/// Detects the target in every image (calibration/dataset_observation.hpp); samples without a
/// robust map pose on >= 2 markers, or with too few board corners, are skipped.
std::vector<armcal::PoseHandEyeSample> observeSamples(const Inputs& in, armcal::HandEyeReport& rep) {
  using namespace armcal;
  const auto progress = [](std::size_t done, std::size_t n, const std::string& image) {
    cli::printProgress("detect", done, n, image);
    if (cli::interrupted()) throw Error("interrupted", ExitCode::kInterrupted);
  };
  std::vector<PoseHandEyeSample> out;
  std::vector<DatasetSampleView> views = in.ds.target ? observeDataset(in.ds, *in.ds.target, in.camera, progress)
                                                      : observeDataset(in.ds, in.map, in.camera, progress);
  for (DatasetSampleView& v : views) {
    const DatasetSample& s = in.ds.samples[v.index];
    if (!v.usable()) {
      rep.skipped.emplace_back(s.name, v.skip_reason);
      continue;
    }
    out.push_back({s.name, *s.base_T_tool, std::move(v.observation), s.held_out});
  }
  return out;
}

/// The truth of a simulated eye-in-hand study (truth.yaml's ee_T_cam and base_T_map).
std::optional<armcal::HandEyeTruth> truthOf(const armcal::Dataset& ds, armcal::HandEyeSetup setup) {
  if (ds.truth_file.empty() || setup != armcal::HandEyeSetup::kEyeInHand) return std::nullopt;
  const armcal::SimulationTruth t = armcal::loadSimulationTruth(ds.resolve(ds.truth_file));
  return armcal::HandEyeTruth{t.ee_T_cam, t.base_T_map};
}

int run(const Options& o) {
  using namespace armcal;
  const Inputs in = loadInputs(o);
  HandEyeReport rep;
  rep.dataset = fs::absolute(in.ds.folder).lexically_normal().string();
  rep.options = solverOptions(o, in.ds);
  rep.target = in.ds.target ? in.ds.target->describe() : "map '" + in.map.name + "'";
  const Overwrite policy = o.force ? Overwrite::kAllow : Overwrite::kRefuse;
  const fs::path out(o.output);
  std::error_code ec;
  fs::create_directories(out, ec);
  for (const auto& f : handEyeFileNames()) checkWritable(out / f, policy);
  rep.truth = truthOf(in.ds, rep.options.setup);

  const std::vector<PoseHandEyeSample> samples = observeSamples(in, rep);
  if (!rep.skipped.empty()) {
    Table t("Skipped samples");
    t.addColumn("sample").addColumn("reason");
    for (const auto& [n, why] : rep.skipped) t.addRow({n, why});
    std::cout << t.toText() << "\n";
  }
  rep.result = solvePoseHandEye(samples, in.camera, rep.options);
  if (!rep.result.converged) {
    throw NotConvergedError("the hand-eye refinement did not converge after " + std::to_string(rep.result.iterations) +
                            " iterations; nothing was written");
  }
  const DisplayUnits shown = o.console.units();
  std::cout << handEyeStartTable(rep, shown).toText() << "\n"
            << handEyeResultTable(rep, shown).toText() << "\n"
            << tableInUnits(handEyeSamplesTable(rep), shown).toText() << "\n"
            << handEyeSummaryText(rep, shown);
  writeHandEyeFiles(out, rep, policy);
  std::cout << "wrote hand_eye.yaml, hand_eye.json, samples.csv in " << out.string() << "\n";
  return 0;
}

const bool registered = armcal::cli::registerCommand(
    "handeye", "Hand-eye calibration from robot-reported tool poses (eye-in-hand or eye-to-hand)",
    [](CLI::App& app) -> armcal::cli::Runner {
      auto o = std::make_shared<Options>();
      app.footer(
          "For arms whose controller reports the tool pose (base_T_tool) instead of a DH table: a dataset\n"
          "(docs/formats/dataset.md) whose samples give `base_T_tool` (or `tool_position` with\n"
          "`tool_quaternion`, `tool_rpy` or `tool_rotation_vector`) and an image of a rigid target: a marker\n"
          "map (`map:`) or a chessboard / ChArUco board (`target:`, e.g. simulate --target charuco:...).\n"
          "eye-in-hand (camera on the tool, target fixed) solves ee_T_cam and base_T_map; eye-to-hand\n"
          "(camera fixed, target on the tool) solves base_T_cam and ee_T_map; 'ee' is the reported tool\n"
          "frame, 'map' the target's frame (a board's: docs/conventions.md).\n"
          "Starts from every OpenCV hand-eye method (calibrateRobotWorldHandEye SHAH/LI, calibrateHandEye\n"
          "TSAI/PARK/HORAUD/ANDREFF/DANIILIDIS) on the per-image target poses, then fits every corner's\n"
          "pixel and every robot pose as noisy measurements (Ceres; sigma per axis from the options, else the\n"
          "dataset's pose_sigma, else 0.2 mm / 0.02 deg). Held-out samples are predicted from their robot\n"
          "poses alone and compared with their images. Samples whose pose the fit moves by more than 4 sigma\n"
          "are named. Writes OUT/hand_eye.yaml (for eye-in-hand readable by `armcal estimate --hand-eye`),\n"
          "hand_eye.json and samples.csv (docs/formats/hand_eye.md). The console is in metres and radians\n"
          "(--mm, --deg), each header naming its unit; the files keep theirs (samples.csv mm and deg).\n"
          "Exit 5 when the refinement does not converge (nothing is written).\n\n"
          "Examples:\n"
          "  armcal simulate --tool-poses 0.2,0.02 -o sim_poses && armcal handeye sim_poses -o sim_poses/he\n"
          "  armcal simulate --target charuco:squares_x=5,squares_y=7,square=0.03,marker=0.022,dictionary=DICT_5X5_100 "
          "\\\n"
          "      --tool-poses 0.2,0.02 -o sim_board && armcal handeye sim_board -o sim_board/he\n"
          "  armcal handeye ur5e_capture/ --setup eye-to-hand --position-sigma-mm 0.1 -o he\n");
      app.add_option("dataset", o->dataset, "Dataset folder (or its dataset.yaml) with tool poses")->required();
      app.add_option("-o,--output", o->output, "Output folder")->required();
      app.add_option("--setup", o->setup, "eye-in-hand or eye-to-hand (default: the dataset's setup, else eye-in-hand)")
          ->check(CLI::IsMember({"eye-in-hand", "eye-to-hand"}));
      app.add_option("--pixel-sigma", o->pixel_sigma, "Corner noise sigma, px")
          ->check(armcal::cli::inRange(armcal::NumberRange::between(1e-3, 100, "px")))
          ->capture_default_str();
      app.add_option("--position-sigma-mm", o->position_sigma_mm,
                     "Robot pose position noise sigma per axis, mm (default: dataset pose_sigma, else 0.2)")
          ->check(armcal::cli::inRange(armcal::NumberRange::between(1e-4, 1000, "mm")));
      app.add_option("--rotation-sigma-deg", o->rotation_sigma_deg,
                     "Robot pose rotation noise sigma per axis, deg (default: dataset pose_sigma, else 0.02)")
          ->check(armcal::cli::inRange(armcal::NumberRange::between(1e-5, 90, "deg")));
      armcal::cli::imageSizeOption(app, o->image_size);
      app.add_option("--max-iterations", o->max_iterations, "Solver iterations")
          ->check(armcal::cli::inRange(armcal::NumberRange::count(1, 100000)))
          ->capture_default_str();
      app.add_flag("--force", o->force, "Overwrite existing outputs");
      armcal::cli::addConsoleUnitFlags(app, o->console);
      return [o]() { return run(*o); };
    },
    72);

}  // namespace
