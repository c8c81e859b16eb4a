// Shared by `armcal detect` and `armcal validate`: load the camera and the map, detect the map in
// each image, estimate its pose, and report images without the map (docs/markers_detection.md).
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "armcal/camera/camera_model.hpp"
#include "armcal/markers/map_detection.hpp"
#include "armcal/markers/marker_map.hpp"
#include "console_units.hpp"

namespace armcal::cli {

/// Options common to both commands.
struct MarkerRunOptions {
  std::string camera_file;
  std::string image_size;  ///< --image-size WxH for a camera file without one.
  std::string map_file;
  std::vector<std::string> images;
  std::string refinement = "edges";
  double outlier_px = 2.0;
  bool force = false;
  ConsoleUnitFlags console;  ///< --deg / --mm: the printed units (the files keep theirs).
};

/// Adds --camera, --image-size, --map (required unless `map_required` is false), IMAGES...,
/// --refine, --outlier-px, --force, --deg and --mm to `app`.
void addMarkerRunOptions(CLI::App& app, MarkerRunOptions& o, bool map_required = true);

/// One processed image: its markers and map pose (markers/map_detection.hpp), its file and pixels.
struct ImageResult : MapDetection {
  std::string file;
  cv::Mat gray;  ///< Kept only when the caller asks for it (overlays).
};

/// Loaded inputs and per-image results.
struct MarkerRun {
  CameraModel camera;
  MarkerMap map;
  std::vector<ImageResult> results;
  std::vector<std::string> without_map;  ///< Images where no marker of the map was found.
};

/// Loads the camera and the map (a map file, or a preset name such as paper_a when no such file
/// exists), then processes every image in order, printing one line per image on stdout. Throws
/// InputError for unreadable inputs and for an image whose size differs from the camera's.
/// Images without the map are kept (listed in without_map); the caller decides the exit code.
MarkerRun runMarkerPipeline(const MarkerRunOptions& o, bool keep_images);

/// Throws NotFoundError when no image had the map; otherwise prints a warning line per image
/// without it on stderr.
void reportImagesWithoutMap(const MarkerRun& run, const std::string& command);

}  // namespace armcal::cli
