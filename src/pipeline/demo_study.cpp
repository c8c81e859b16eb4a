#include "armcal/pipeline/demo_study.hpp"

#include <chrono>
#include <cmath>

#include "armcal/calibration/simulation.hpp"
#include "armcal/camera/camera_io.hpp"
#include "armcal/core/error.hpp"
#include "armcal/kinematics/robot_model.hpp"
#include "armcal/markers/marker_map.hpp"
#include "armcal/pipeline/run_config.hpp"
#include "armcal/pipeline/stage_stamp.hpp"

namespace armcal {
namespace fs = std::filesystem;

CameraModel demoCamera(double s) {
  CameraModel cam = paperBaslerCamera();
  if (s == 1.0) return cam;
  cam.width = static_cast<int>(std::lround(cam.width * s));
  cam.height = static_cast<int>(std::lround(cam.height * s));
  cam.fx *= s, cam.fy *= s;
  // Pixel centres: u' + 0.5 = s·(u + 0.5).
  cam.cx = s * (cam.cx + 0.5) - 0.5;
  cam.cy = s * (cam.cy + 0.5) - 0.5;
  return cam;
}

DemoStudyResult writeDemoStudy(const fs::path& folder, const DemoStudyOptions& o, Overwrite policy,
                               const ProgressCallback& progress) {
  if (o.chessboard_views < 3) throw InputError("demo: --views must be >= 3, got " + std::to_string(o.chessboard_views));
  if (o.poses < 6) throw InputError("demo: --poses must be >= 6, got " + std::to_string(o.poses));
  if (o.held_out < 0) throw InputError("demo: --held-out must be >= 0");
  if (!(o.image_scale > 0.2 && o.image_scale <= 1.0)) throw InputError("demo: image scale must be in (0.2, 1]");
  const auto t0 = std::chrono::steady_clock::now();
  DemoStudyResult result;
  result.config = folder / "run.yaml";

  StampHasher h;
  h.add("armcal.demo_study", "1")
      .add("views", std::to_string(o.chessboard_views))
      .add("poses", std::to_string(o.poses))
      .add("held_out", std::to_string(o.held_out))
      .add("seed", std::to_string(o.seed))
      .add("scale", std::to_string(o.image_scale));
  if (stampIsFresh(folder, h.hex())) {
    result.reused = true;
    return result;
  }
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (!fs::is_directory(folder)) throw InputError(folder.string() + ": cannot create the folder");
  for (const char* f : {"run.yaml", "camera_truth.yaml"}) checkWritable(folder / f, policy);
  fs::remove(folder / "stamp.json", ec);

  const CameraModel cam = demoCamera(o.image_scale);
  // 1. The chessboard study: views rendered through the known camera, detected, calibrated.
  ChessboardStudyOptions study;
  study.camera = cam;
  study.views = o.chessboard_views;
  study.output_dir = folder / "chessboard";
  study.overwrite = policy;
  result.chessboard = runChessboardStudy(study, [&](std::size_t d, std::size_t t, const std::string& w) {
    if (progress) progress(d, t, "chessboard " + w);
  });
  CameraFileInfo truth_info;
  truth_info.camera_name = "paper_basler_truth";
  saveCamera(folder / "camera_truth.yaml", cam, truth_info, policy);

  // 2. The camera-on-arm dataset.
  SimulationOptions sim;
  sim.nominal = phantomxReactor();
  sim.camera = cam;
  sim.map = markerMapPreset("paper_a");
  sim.poses = o.poses;
  sim.held_out = o.held_out;
  sim.seed = o.seed;
  const SimulationPlan plan = planSimulation(sim);
  writeSimulatedDataset(folder / "dataset", sim, plan, policy, [&](std::size_t d, std::size_t t, const std::string& w) {
    if (progress) progress(d, t, "arm image " + w);
  });

  // 3. The run config.
  char square[32];
  std::snprintf(square, sizeof square, "%.3f", study.square);
  const std::string config =
      std::string("# The built-in study of `armcal demo` (generated; see docs/user_guide.md).\n") +
      "format: " + kRunConfigFormat + "\n" + "format_version: " + std::to_string(kRunConfigFormatVersion) + "\n" +
      "name: demo - simulated PhantomX Reactor at the paper's geometry\n"
      "camera:\n"
      "  chessboard:\n"
      "    images: [chessboard/]\n"
      "    cols: " +
      std::to_string(study.cols) + "\n" + "    rows: " + std::to_string(study.rows) + "\n" + "    square: " + square +
      "\n" +
      "  truth: camera_truth.yaml\n"
      "map: paper_a\n"
      "robot: phantomx_reactor\n"
      "dataset: dataset\n";
  writeTextAtomically(result.config, config, policy);
  StageStamp stamp;
  stamp.stage = "demo_study";
  stamp.input_hash = h.hex();
  stamp.outputs["run.yaml"] = hashFile(result.config);
  stamp.outputs["dataset/dataset.yaml"] = hashFile(folder / "dataset" / "dataset.yaml");
  stamp.summary = "generated";
  writeStageStamp(folder, stamp);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace armcal
