// `armcal demo`: the built-in study — a synthetic calibration of the paper's camera with known truth.
#include <iostream>
#include <memory>

#include "armcal/camera/camera_io.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/json_document.hpp"
#include "armcal/report/calibration_report.hpp"
#include "armcal/sim/chessboard_study.hpp"
#include "command.hpp"

namespace {

struct Options {
  std::string output = "demo-out";
  int views = 24;
  bool force = false;
};

int run(const Options& o) {
  using namespace armcal;
  namespace fs = std::filesystem;
  const Overwrite policy = o.force ? Overwrite::kAllow : Overwrite::kRefuse;
  std::error_code ec;
  fs::create_directories(o.output, ec);
  if (!fs::is_directory(o.output)) throw InputError(o.output + ": cannot create output directory");
  const fs::path out(o.output);
  for (const char* f : {"camera.yaml", "camera_truth.yaml", "calibration.json"}) checkWritable(out / f, policy);

  ChessboardStudyOptions study;
  study.views = o.views;
  study.output_dir = out / "views";
  study.overwrite = policy;
  std::cout << "armcal demo: synthetic calibration of the paper's camera (Basler aCA2440-20gc, 12 mm, 2430x1984)\n"
            << "  " << study.views << " views of a 7x9-square chessboard (6x8 inner corners, 20 mm) at "
            << study.poses.min_distance << "-" << study.poses.max_distance << " m, tilted "
            << study.poses.min_tilt * 180 / M_PI << "-" << study.poses.max_tilt * 180 / M_PI
            << " deg, spread over the field;\n  blur sigma " << study.render.blur_sigma_px << " px, noise sigma "
            << study.render.noise_sigma << " grey levels\n";
  const ChessboardStudyResult r = runChessboardStudy(study, [](std::size_t done, std::size_t total, const std::string& what) {
    armcal::cli::printProgress("rendering + detecting", done, total, what);
  });
  std::cout << "\ncorner detector vs exact projection: mean " << r.mean_corner_error_px << " px, max "
            << r.max_corner_error_px << " px\n\n";
  std::cout << calibrationSummaryTable(r.calibration).toText() << "\n"
            << intrinsicsTable(r.calibration, &r.truth).toText() << "\n";
  saveCamera(out / "camera.yaml", r.calibration.camera, r.calibration.fileInfo(), policy);
  CameraFileInfo truth_info;
  truth_info.camera_name = "paper_basler_truth";
  saveCamera(out / "camera_truth.yaml", r.truth, truth_info, policy);
  writeJsonAtomically(out / "calibration.json", calibrationReportJson(r.calibration, &r.truth), policy);
  std::cout << "wrote " << (out / "camera.yaml").string() << ", " << (out / "camera_truth.yaml").string() << ", "
            << (out / "calibration.json").string() << " and " << r.cam_T_target.size() << " views (PNG + truth JSON) in "
            << study.output_dir.string() << "\n";
  return 0;
}

const bool registered = armcal::cli::registerCommand(
    "demo", "Run the built-in study: render, detect and calibrate the paper's camera with known truth",
    [](CLI::App& app) -> armcal::cli::Runner {
      auto o = std::make_shared<Options>();
      app.footer(
          "Example:\n"
          "  armcal demo --output demo-out --force\n"
          "Writes OUTPUT/views/view_NNN.png + .json (ground truth), OUTPUT/camera.yaml (recovered),\n"
          "OUTPUT/camera_truth.yaml and OUTPUT/calibration.json, and prints the recovered intrinsics beside\n"
          "the truth with their standard deviations.");
      app.add_option("-o,--output", o->output, "Output directory")->capture_default_str();
      app.add_option("--views", o->views, "Number of views")->capture_default_str();
      app.add_flag("--force", o->force, "Overwrite existing output files");
      return [o]() { return run(*o); };
    },
    5);

}  // namespace
