#include "marker_run.hpp"

#include <filesystem>
#include <iostream>
#include <sstream>

#include "armcal/camera/camera_io.hpp"
#include "armcal/camera/image_file.hpp"
#include "armcal/core/error.hpp"
#include "armcal/report/detection_report.hpp"
#include "command.hpp"
#include "option_checks.hpp"

namespace armcal::cli {

void addMarkerRunOptions(CLI::App& app, MarkerRunOptions& o, bool map_required) {
  app.add_option("--camera", o.camera_file, "Camera calibration file (OpenCV YAML or ROS camera_info)")->required();
  imageSizeOption(app, o.image_size);
  CLI::Option* map = app.add_option(
      "--map", o.map_file, "Marker map file (docs/formats/marker_map.md) or a preset: paper_a, paper_b, paper_c");
  if (map_required) map->required();
  app.add_option("images", o.images, "Images to process")->required();
  app.add_option("--refine", o.refinement, "Corner refinement: edges (default), subpix (OpenCV cornerSubPix), none")
      ->capture_default_str();
  app.add_option("--outlier-px", o.outlier_px,
                 "Reject a marker from the map pose when its corner RMS exceeds this many pixels")
      ->check(armcal::cli::inRange(armcal::NumberRange::positive("px").upTo(1e4)))
      ->capture_default_str();
  app.add_flag("--force", o.force, "Overwrite existing output files");
  addConsoleUnitFlags(app, o.console);
}

MarkerRun runMarkerPipeline(const MarkerRunOptions& o, bool keep_images) {
  MarkerRun run;
  run.camera = loadCamera(o.camera_file, nullptr, parseImageSize(o.image_size));
  run.map = markerMapFileOrPreset(o.map_file);
  MarkerDetectorOptions dopt;
  dopt.refinement = parseCornerRefinement(o.refinement, "--refine");
  MapPoseOptions popt;
  popt.outlier_threshold_px = o.outlier_px;
  std::string why;
  if (!popt.IsValid(&why)) throw InputError("--outlier-px: " + why);
  for (std::size_t i = 0; i < o.images.size(); ++i) {
    if (interrupted()) break;
    ImageResult r;
    r.file = o.images[i];
    cv::Mat gray = readGrayImage(r.file);
    if (gray.cols != run.camera.width || gray.rows != run.camera.height) {
      std::ostringstream m;
      m << r.file << ": image is " << gray.cols << "x" << gray.rows << " px but camera " << o.camera_file
        << " is calibrated for " << run.camera.width << "x" << run.camera.height
        << " px; refusing to use a calibration made at another resolution";
      throw InputError(m.str());
    }
    static_cast<MapDetection&>(r) = detectMapWithPose(gray, run.map, run.camera, dopt, popt);
    if (r.detections.markers.empty()) run.without_map.push_back(r.file);
    std::cout << mapDetectionText(r.file, r, run.map, o.console.units()) << "\n";
    if (keep_images) r.gray = gray;
    run.results.push_back(std::move(r));
    printProgress("detect", i + 1, o.images.size(), o.images[i]);
  }
  return run;
}

void reportImagesWithoutMap(const MarkerRun& run, const std::string& command) {
  for (const auto& f : run.without_map) {
    std::cerr << "armcal " << command << ": warning: no marker of map " << run.map.name << " found in " << f << "\n";
  }
  if (!run.results.empty() && run.without_map.size() == run.results.size()) {
    if (run.results.size() == 1) {
      throw NotFoundError("no marker of map " + run.map.name + " found in " + run.results[0].file);
    }
    throw NotFoundError("no marker of map " + run.map.name + " found in any of the " +
                        std::to_string(run.results.size()) + " images");
  }
}

}  // namespace armcal::cli
