// `armcal demo`: the built-in study — a simulated PhantomX Reactor at the paper's geometry, generated
// on the fly (chessboard views, the camera-on-arm dataset), then the whole pipeline of `armcal run`.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include "armcal/core/error.hpp"
#include "armcal/pipeline/demo_study.hpp"
#include "armcal/pipeline/pipeline.hpp"
#include "armcal/pipeline/run_config.hpp"
#include "armcal/report/calibration_report.hpp"
#include "command.hpp"
#include "option_checks.hpp"
#include "pipeline_cli.hpp"

namespace {

namespace fs = std::filesystem;

struct Options {
  std::string output = "demo-out";
  armcal::DemoStudyOptions study;
  bool force = false;
  bool quick = false;
  std::string from;
};

int run(Options o) {
  using namespace armcal;
  if (o.quick) {
    o.study.image_scale = 0.5;
    o.study.chessboard_views = std::min(o.study.chessboard_views, 8);
    o.study.poses = std::min(o.study.poses, 12);
    o.study.held_out = std::min(o.study.held_out, 3);
  }
  const fs::path out(o.output);
  // A run of an earlier demo has stages in its record; a folder just claimed has none.
  const bool fresh = !fs::is_directory(out / "stages");
  claimRunFolder(out);  // refuses a folder that is not armcal's own, before anything is written
  // Inputs of an earlier complete demo are only replaced with --force.
  const Overwrite policy = o.force || fresh ? Overwrite::kAllow : Overwrite::kRefuse;
  const CameraModel cam = demoCamera(o.study.image_scale);
  std::cout << "armcal demo: a simulated PhantomX Reactor calibrated with the paper's camera and map\n"
            << "  camera  Basler aCA2440-20gc + 12 mm lens (the paper's eqs. 9-10), " << cam.width << "x" << cam.height
            << " px, fx " << cam.fx << " px\n"
            << "  camera calibration: " << o.study.chessboard_views
            << " views of a 7x9-square chessboard (6x8 inner corners, 20 mm) at 1.0-1.5 m\n"
            << "  arm     PhantomX Reactor (Table 4 nominal; the simulated arm deviates by up to 2 mm / 1 deg per DH\n"
               "          parameter), AX-12 joint readings (0.29 deg steps)\n"
            << "  map     paper_a (2x3 markers of 8 cm, DICT_6X6_250, ids 14-19) on the floor 0.75 m below the base\n"
            << "  samples " << o.study.poses << " calibration + " << o.study.held_out << " held-out arm poses\n\n";
  std::cerr << "[inputs] generating the study in " << (out / "inputs").string() << "\n";
  const DemoStudyResult d =
      writeDemoStudy(out / "inputs", o.study, policy, [](std::size_t done, std::size_t total, const std::string& what) {
        armcal::cli::printProgress("  ", done, total, what);
      });
  if (d.reused) {
    std::cerr << "[inputs] up to date, reused\n";
  } else {
    char t[32];
    std::snprintf(t, sizeof t, "%.1f s", d.seconds);
    std::cerr << "[inputs] done in " << t << "\n";
    std::cout << "chessboard study (render -> detect -> calibrate, against the known camera):\n"
              << "  corner detector vs exact projection: mean " << d.chessboard.mean_corner_error_px << " px, max "
              << d.chessboard.max_corner_error_px << " px\n"
              << intrinsicsTable(d.chessboard.calibration, &d.chessboard.truth).toText() << "\n";
  }
  const RunConfig cfg = loadRunConfig(d.config);
  const std::string cmd = "armcal demo --output " + o.output + (o.force ? " --force" : "");
  const PipelineResult r =
      runPipeline(cfg, armcal::cli::terminalPipelineOptions(o.output, o.force || fresh, o.from, cmd));
  armcal::cli::printPipelineResult(r);
  std::cout << "\nThe same run on your own arm: armcal run CONFIG.yaml (docs/user_guide.md); this demo's config:\n  "
            << d.config.string() << "\n";
  return 0;
}

const bool registered = armcal::cli::registerCommand(
    "demo", "The built-in study, end to end: the paper's PhantomX Reactor simulated, with a report",
    [](CLI::App& app) -> armcal::cli::Runner {
      auto o = std::make_shared<Options>();
      app.footer(
          "Generates (deterministically, nothing is downloaded) OUTPUT/inputs/: chessboard views rendered\n"
          "through the paper's Basler camera, the camera truth, a simulated camera-on-arm dataset of a\n"
          "PhantomX Reactor whose true DH parameters deviate from Table 4 (docs/formats/dataset.md), and\n"
          "the run config inputs/run.yaml; then runs `armcal run inputs/run.yaml -o OUTPUT`.\n"
          "The report is OUTPUT/report.html. A rerun with the same options reuses everything.\n\n"
          "Examples:\n"
          "  armcal demo --output demo-out --force      # what `make demo` runs\n"
          "  armcal demo --output /tmp/d --quick        # half-size images, fewer samples (~1 min)");
      app.add_option("-o,--output", o->output, "Output folder")->capture_default_str();
      app.add_option("--views", o->study.chessboard_views, "Chessboard views for the camera calibration")
          ->check(armcal::cli::inRange(armcal::NumberRange::count(3, 1000)))
          ->capture_default_str();
      app.add_option("--poses", o->study.poses, "Calibration samples of the arm")
          ->check(armcal::cli::inRange(armcal::NumberRange::count(3, 10000)))
          ->capture_default_str();
      app.add_option("--held-out", o->study.held_out, "Held-out samples")
          ->check(armcal::cli::inRange(armcal::NumberRange::count(0, 10000)))
          ->capture_default_str();
      app.add_option("--seed", o->study.seed, "Seed of the simulated arm, poses and noise")->capture_default_str();
      app.add_flag("--quick", o->quick, "Half-size images (1215x992, same field of view), 8 views, 12+3 samples");
      app.add_option("--from", o->from, "Recompute the pipeline from this stage on");
      app.add_flag("--force", o->force, "Overwrite an earlier demo whose inputs or stages differ");
      return [o]() { return run(*o); };
    },
    5);

}  // namespace
