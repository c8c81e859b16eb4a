// The corner-accuracy study across image-formation models (issue 18 item 2; docs/markers_detection.md,
// "Accuracy across image-formation models"). Not a timing benchmark: it renders maps a and c at the
// paper's geometry under every model of tests/markers/corner_study.hpp, runs armcal's detector and
// OpenCV's detectMarkers + CORNER_REFINE_SUBPIX on the same images, and prints the table as markdown;
// with --chessboard also a 24-view chessboard calibration per model (fx, fy error).
//
//   build/bench/bench_image_models                  # 6 views per map and model (~4 min on 2 cores)
//   build/bench/bench_image_models --views 12 --chessboard
//   build/bench/bench_image_models --only gamma     # models whose name contains the text
//   build/bench/bench_image_models --map paper_a    # one map only
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "../tests/markers/corner_study.hpp"
#include "armcal/sim/chessboard_study.hpp"

using namespace armcal;

int main(int argc, char** argv) {
  int views = 6;
  bool chessboard = false;
  std::string only;
  std::vector<std::string> maps{"paper_a", "paper_c"};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--views" && i + 1 < argc) {
      views = std::atoi(argv[++i]);
    } else if (a == "--chessboard") {
      chessboard = true;
    } else if (a == "--only" && i + 1 < argc) {
      only = argv[++i];
    } else if (a == "--map" && i + 1 < argc) {
      maps = {argv[++i]};
    } else {
      std::cerr << "usage: bench_image_models [--views N] [--chessboard] [--only TEXT] [--map paper_a|paper_c]\n";
      return 2;
    }
  }
  if (views < 1) {
    std::cerr << "bench_image_models: --views must be >= 1\n";
    return 2;
  }
  const CameraModel cam = paperBaslerCamera();
  std::cout << "| model | map | armcal corner px | bias px | spread px | OpenCV corner px | bias px | spread px | "
               "neighbour % armcal / OpenCV | position mm armcal / OpenCV | found armcal / OpenCV |"
            << (chessboard ? " chessboard fx, fy error % |" : "") << "\n|---|---|---|---|---|---|---|---|---|---|---|"
            << (chessboard ? "---|" : "") << "\n"
            << std::fixed;
  for (const study::Model& model : study::studyModels()) {
    if (!only.empty() && model.name.find(only) == std::string::npos) continue;
    std::string board_cell;
    if (chessboard) {
      ChessboardStudyOptions o;
      o.render = model.render;
      o.render.blur_sigma_px = 1.2;
      o.render.noise_sigma = model.render.noise_sigma < 0 ? 0.0 : 2.0;
      const ChessboardStudyResult r = runChessboardStudy(o);
      std::ostringstream c;
      c << std::showpos << std::setprecision(4) << (r.calibration.camera.fx / r.truth.fx - 1) * 100 << ", "
        << (r.calibration.camera.fy / r.truth.fy - 1) * 100 << " (" << std::noshowpos << r.calibration.views_used
        << " views, corners " << std::setprecision(3) << r.mean_corner_error_px << " px)";
      board_cell = c.str();
    }
    for (const std::string& name : maps) {
      const MarkerMap map = markerMapPreset(name);
      const auto vs = study::renderViews(map, cam, views, name == "paper_a" ? 21 : 22, model.render);
      study::Errors ours, cv_plain;
      for (const study::View& v : vs) {
        study::runArmcal(map, cam, v, &ours);
        study::runOpenCv(map, cam, v, &cv_plain);
      }
      study::finish(&ours);
      study::finish(&cv_plain);
      std::cout << "| " << model.name << " | " << (name == "paper_a" ? "a" : "c") << " | " << std::setprecision(4)
                << ours.corner_px << " | " << std::showpos << ours.edge_bias_px << std::noshowpos << " | "
                << ours.edge_spread_px << " | " << std::setprecision(3) << cv_plain.corner_px << " | " << std::showpos
                << cv_plain.edge_bias_px << std::noshowpos << " | " << cv_plain.edge_spread_px << " | "
                << std::setprecision(3) << ours.neighbour_pct << " / " << cv_plain.neighbour_pct << " | "
                << ours.position_mm << " / " << cv_plain.position_mm << " | " << ours.markers_found << "/"
                << ours.markers_in_view << " / " << cv_plain.markers_found << "/" << cv_plain.markers_in_view << " |";
      if (chessboard) std::cout << " " << (name == maps.front() ? board_cell : "") << " |";
      std::cout << "\n" << std::flush;
    }
  }
  return 0;
}
