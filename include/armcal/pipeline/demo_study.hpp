// armcal/pipeline/demo_study.hpp — the built-in study behind `make demo`: a simulated arm calibration.
//
// writeDemoStudy generates, on the fly and from fixed seeds, everything a real capture would
// provide, at the paper's geometry:
//   inputs/chessboard/view_NNN.png   chessboard views rendered through the paper's Basler camera
//                                    (2430 × 1984 px, fx ≈ 7567 px; eqs. 9–10), 6 × 8 inner corners
//                                    of 20 mm, 1.0–1.5 m away — with the chessboard study (render,
//                                    detect, calibrate, compare with the truth) run on them
//   inputs/camera_truth.yaml         the camera they were rendered with
//   inputs/dataset/                  the simulator's camera-on-arm dataset (armcal/calibration/
//                                    simulation.hpp): a PhantomX Reactor whose true DH deviates from
//                                    Table 4, the paper's map a on the floor, AX-12-quantised joint
//                                    readings, rendered images, ground truth
//   inputs/run.yaml                  the run config (armcal.run_config) naming all of the above
// and returns the config's path; runPipeline on it is the demo. Nothing binary is committed: the
// images are rendered each time (deterministically; a rerun with the same options reuses them).
//
//   armcal::DemoStudyResult d = armcal::writeDemoStudy("demo-out/inputs", {}, progress);
//   armcal::runPipeline(armcal::loadRunConfig(d.config), opt);
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "armcal/core/progress.hpp"
#include "armcal/sim/chessboard_study.hpp"

namespace armcal {

/// Size of the built-in study (the defaults finish `make demo` in a few minutes on 2 cores).
struct DemoStudyOptions {
  int chessboard_views = 16;  ///< Chessboard views for the camera calibration. Default 16.
  int poses = 30;             ///< Calibration samples of the arm. Default 30.
  int held_out = 6;           ///< Held-out samples (validation). Default 6.
  std::uint64_t seed = 1;     ///< Seed of the simulated arm, poses and noise. Default 1.
  /// Image scale: 1 = the paper's 2430 × 1984 camera; 0.5 renders 1215 × 992 with the focal
  /// length and principal point halved (same field of view; for fast tests). Default 1.
  double image_scale = 1.0;
};

/// What writeDemoStudy produced.
struct DemoStudyResult {
  std::filesystem::path config;      ///< inputs/run.yaml.
  bool reused = false;               ///< The inputs were up to date and not regenerated.
  ChessboardStudyResult chessboard;  ///< The chessboard study (empty views when reused).
  double seconds = 0;                ///< Wall time of the generation.
};

/// The paper's Basler camera at `image_scale` (see DemoStudyOptions::image_scale).
CameraModel demoCamera(double image_scale);

/// Generates the study into `folder` (see the header comment). Reuses it when `folder` holds a
/// complete study made with the same options (its stamp matches); otherwise regenerates it, which
/// requires `policy` kAllow when files exist. Throws InputError for invalid options.
DemoStudyResult writeDemoStudy(const std::filesystem::path& folder, const DemoStudyOptions& options, Overwrite policy,
                               const ProgressCallback& progress = {});

}  // namespace armcal
