// `armcal detect`: find a marker map in images, estimate per-marker and map poses, write JSON and
// overlay images (docs/markers_detection.md, docs/formats/detections.md).
#include <filesystem>
#include <iostream>
#include <memory>
#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "armcal/camera/camera_io.hpp"
#include "armcal/camera/image_file.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/json_document.hpp"
#include "armcal/markers/free_markers.hpp"
#include "armcal/report/detection_report.hpp"
#include "armcal/report/table.hpp"
#include "armcal/report/table_units.hpp"
#include "command.hpp"
#include "entry_checks.hpp"
#include "json_output.hpp"
#include "marker_run.hpp"
#include "option_checks.hpp"

namespace {

namespace fs = std::filesystem;

struct Options {
  armcal::cli::MarkerRunOptions run;
  std::string json;
  std::string overlay_dir;
  // Without a map:
  std::string dictionary;
  double marker_size = 0;
  std::string marker_sizes;
};

// --marker-size and --marker-sizes ID=SIDE,... (metres).
armcal::MarkerSizes parseSizes(const Options& o) {
  if (o.marker_size == 0 && o.marker_sizes.empty())
    throw armcal::InputError("without --map, give --marker-size SIDE (metres) and/or --marker-sizes ID=SIDE,...");
  const armcal::MarkerSizes sizes =
      armcal::MarkerSizes::parse(o.marker_size, o.marker_sizes, "--marker-size/--marker-sizes");
  armcal::cli::warnMarkerSidesIfMillimetres(sizes.per_id);
  return sizes;
}

fs::path overlayPath(const std::string& overlay_dir, const std::string& image) {
  return fs::path(overlay_dir) / (fs::path(image).stem().string() + "_detect.png");
}

// A frame's axes (x red, y green, z blue, like cv::drawFrameAxes) through the camera's own model:
// OpenCV's drawing knows no fisheye lens.
void drawAxes(cv::Mat& img, const armcal::CameraModel& cam, const armcal::Pose& cam_T_frame, double length,
              int thickness) {
  const Eigen::Vector3d o = cam_T_frame * Eigen::Vector3d::Zero();
  if (o.z() <= 1e-9) return;
  const Eigen::Vector2d q0 = cam.project(o);
  const cv::Scalar colours[3] = {cv::Scalar(0, 0, 255), cv::Scalar(0, 255, 0), cv::Scalar(255, 0, 0)};
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3d e = cam_T_frame * (length * Eigen::Vector3d::Unit(a));
    if (e.z() <= 1e-9) continue;
    const Eigen::Vector2d q = cam.project(e);
    cv::line(img, cv::Point2d(q0.x(), q0.y()), cv::Point2d(q.x(), q.y()), colours[a], thickness);
  }
}

void drawFrame(cv::Mat& img, const armcal::CameraModel& cam, const armcal::Pose& cam_T_frame, double length,
               int thickness) {
  if (cam.lens == armcal::LensModel::kFisheye) return drawAxes(img, cam, cam_T_frame, length, thickness);
  cv::Vec3d rv, tv;
  armcal::toRvecTvec(cam_T_frame, rv, tv);
  cv::drawFrameAxes(img, cam.cameraMatrix(), cam.distCoeffs(), rv, tv, static_cast<float>(length), thickness);
}

// Markers with ids, each marker's axes, and the map's axes (paper Fig. 4).
cv::Mat drawOverlay(const armcal::cli::ImageResult& r, const armcal::cli::MarkerRun& run) {
  using namespace armcal;
  cv::Mat img;
  cv::cvtColor(r.gray, img, cv::COLOR_GRAY2BGR);
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  for (const auto& m : r.detections.markers) {
    std::vector<cv::Point2f> c;
    for (const auto& q : m.corners_px) c.emplace_back(static_cast<float>(q.x()), static_cast<float>(q.y()));
    corners.push_back(c);
    ids.push_back(m.id);
  }
  cv::aruco::drawDetectedMarkers(img, corners, ids, cv::Scalar(0, 255, 0));
  const int thickness = std::max(1, img.cols / 800);
  for (const auto& m : r.detections.markers) {
    drawFrame(img, run.camera, m.pose.cam_T_marker[0], static_cast<float>(run.map.markers[m.map_index].size * 0.5),
              thickness);
  }
  if (r.map_pose) {
    drawFrame(img, run.camera, r.map_pose->cam_T_map, static_cast<float>(run.map.markers[0].size * 1.5), 2 * thickness);
  }
  return img;
}

// Without a map: every marker of the dictionary, both IPPE poses, the camera in each marker's frame.
int runWithoutMap(const Options& o) {
  using namespace armcal;
  const Overwrite policy = o.run.force ? Overwrite::kAllow : Overwrite::kRefuse;
  if (!o.overlay_dir.empty()) throw InputError("--overlay needs --map (without a map there is no map pose to draw)");
  cli::requireInputFiles(o.run.images);
  armcal::cli::checkJsonOutput(o.json, policy);
  const MarkerSizes sizes = parseSizes(o);
  const CameraModel camera = loadCamera(o.run.camera_file, nullptr, cli::parseImageSize(o.run.image_size));
  const cv::Ptr<cv::aruco::Dictionary> dictionary = loadDictionary(o.dictionary);
  MarkerDetectorOptions dopt;
  dopt.refinement = parseCornerRefinement(o.run.refinement, "--refine");
  nlohmann::json images = nlohmann::json::array();
  std::vector<std::string> without;
  for (std::size_t i = 0; i < o.run.images.size(); ++i) {
    if (cli::interrupted()) break;
    const std::string& file = o.run.images[i];
    const cv::Mat gray = readGrayImage(file);
    if (gray.cols != camera.width || gray.rows != camera.height) {
      std::ostringstream m;
      m << file << ": image is " << gray.cols << "x" << gray.rows << " px but camera " << o.run.camera_file
        << " is calibrated for " << camera.width << "x" << camera.height
        << " px; refusing to use a calibration made at another resolution";
      throw InputError(m.str());
    }
    const FreeMarkerDetections d = detectFreeMarkers(gray, *dictionary, sizes, camera, dopt);
    Table t(file + ": " + std::to_string(d.markers.size()) + " markers of " + o.dictionary +
            " (camera position in each marker's frame, both IPPE candidates)");
    t.addColumn("id")
        .addColumn("side", "cm", 2)
        .addColumn("candidate")
        .addColumn("rms", "px", 3)
        .addColumn("x", "cm", 2)
        .addColumn("y", "cm", 2)
        .addColumn("z", "cm", 2)
        .addColumn("distance", "cm", 2)
        .addColumn("ambiguous");
    for (const FreeMarker& m : d.markers) {
      if (!m.has_pose) {
        t.addRow({std::to_string(m.id), "?", "-", "-", "-", "-", "-", "-", "side unknown"});
        continue;
      }
      for (int k = 0; k < 2; ++k) {
        const Eigen::Vector3d p = m.marker_p_cam[static_cast<std::size_t>(k)] * 100;
        t.addRow({std::to_string(m.id), m.side * 100, k == 0 ? "best" : "second",
                  m.pose.reprojection_rms_px[static_cast<std::size_t>(k)], p.x(), p.y(), p.z(), p.norm(),
                  k == 0 ? (m.pose.ambiguous ? "yes" : "no") : ""});
      }
    }
    for (const auto& r : d.rejected) t.addNote("dropped: " + r.reason);
    std::cout << tableInUnits(t, o.run.console.units()).toText() << "\n";
    if (d.markers.empty()) without.push_back(file);
    nlohmann::json j = freeMarkerDetectionsJson(d);
    j["file"] = file;
    images.push_back(j);
    cli::printProgress("detect", i + 1, o.run.images.size(), file);
  }
  if (!o.json.empty()) {
    nlohmann::json doc = jsonDocument("armcal.markers", 1);
    doc["camera_file"] = o.run.camera_file;
    doc["dictionary"] = o.dictionary;
    nlohmann::json per_id = nlohmann::json::object();
    for (const auto& [id, side] : sizes.per_id) per_id[std::to_string(id)] = side;
    doc["marker_size"] = sizes.default_side;
    doc["marker_sizes"] = per_id;
    doc["refinement"] = o.run.refinement;
    doc["images"] = images;
    doc["images_without_markers"] = without;
    armcal::cli::writeJsonOutput(o.json, doc, policy);
  }
  for (const auto& f : without)
    std::cerr << "armcal detect: warning: no marker of " << o.dictionary << " found in " << f << "\n";
  if (!o.run.images.empty() && without.size() == o.run.images.size()) {
    throw NotFoundError(
        "no marker of " + o.dictionary + " found in " +
        (without.size() == 1 ? without[0] : "any of the " + std::to_string(without.size()) + " images"));
  }
  return 0;
}

int run(const Options& o) {
  using namespace armcal;
  if (o.run.map_file.empty()) {
    if (o.dictionary.empty()) {
      throw InputError(
          "give --map FILE (a marker map), or --dictionary D with --marker-size S to detect markers without a map");
    }
    return runWithoutMap(o);
  }
  if (!o.dictionary.empty() || o.marker_size != 0 || !o.marker_sizes.empty()) {
    throw InputError(
        "--dictionary/--marker-size/--marker-sizes are for detection without a map; the map file gives them");
  }
  const Overwrite policy = o.run.force ? Overwrite::kAllow : Overwrite::kRefuse;
  cli::requireInputFiles(o.run.images);
  armcal::cli::checkJsonOutput(o.json, policy);
  if (!o.overlay_dir.empty()) {
    std::vector<std::pair<std::string, fs::path>> derived;
    for (const auto& img : o.run.images) derived.emplace_back(img, overlayPath(o.overlay_dir, img));
    if (!o.json.empty() && o.json != cli::kJsonStdout) derived.emplace_back("--json", fs::path(o.json));
    cli::requireDistinctDerivedOutputs(derived);
    std::error_code ec;
    fs::create_directories(o.overlay_dir, ec);
    if (!fs::is_directory(o.overlay_dir))
      throw InputError("--overlay " + o.overlay_dir + ": cannot create the directory");
    for (const auto& img : o.run.images) checkWritable(overlayPath(o.overlay_dir, img), policy);
  }
  cli::MarkerRun run = cli::runMarkerPipeline(o.run, !o.overlay_dir.empty());
  if (!o.overlay_dir.empty()) {
    for (const auto& r : run.results) {
      const fs::path out = overlayPath(o.overlay_dir, r.file);
      writeImage(out, drawOverlay(r, run), policy);
      std::cout << "wrote " << out.string() << "\n";
    }
  }
  if (!o.json.empty()) {
    DetectionsDocument doc{o.run.camera_file, o.run.map_file, &run.map, o.run.refinement, o.run.outlier_px, {},
                           run.without_map};
    for (const auto& r : run.results) doc.images.emplace_back(r.file, r);
    armcal::cli::writeJsonOutput(o.json, detectionsJson(doc), policy);
  }
  cli::reportImagesWithoutMap(run, "detect");
  return 0;
}

const bool registered = armcal::cli::registerCommand(
    "detect", "Detect a marker map in images: markers, sub-pixel corners, marker and map poses",
    [](CLI::App& app) -> armcal::cli::Runner {
      auto o = std::make_shared<Options>();
      app.footer(
          "Examples:\n"
          "  armcal detect --camera cam.yaml --map a.yaml --json det.json img_*.png\n"
          "  armcal detect --camera cam.yaml --map paper_a --overlay overlays/ frame.png\n"
          "  armcal detect --camera cam.yaml --dictionary DICT_6X6_250 --marker-size 0.08 --json m.json img.png\n"
          "Per image: every marker of the map (id, 4 corners in OpenCV's order, both IPPE poses\n"
          "cam_T_marker with their reprojection errors, an ambiguity flag) and the map pose cam_T_map\n"
          "from all corners (robust to a mis-detected marker, with covariance, the camera position and\n"
          "roll/pitch/yaw in the map frame, per-corner residuals). Ids not in the map are ignored; a\n"
          "duplicated id keeps the copy consistent with the other markers (or neither).\n"
          "Images without any marker of the map are listed as warnings and the run goes on; the exit\n"
          "code is 3 only when no image had the map. An image whose size differs from the camera\n"
          "calibration's is refused (exit 2). JSON format: docs/formats/detections.md.\n"
          "Without a map (--dictionary, --marker-size and/or --marker-sizes instead of --map): every marker\n"
          "of the dictionary with its corners, both IPPE poses and the camera position in each marker's\n"
          "frame (the paper's Table 1), as a table per image and as JSON (docs/formats/markers.md). An id\n"
          "seen twice in one image is dropped (nothing tells the copies apart).\n"
          "The console is in metres and radians (--mm, --deg), its units named; the JSON keeps its\n"
          "documented units whatever the flags.");
      armcal::cli::addMarkerRunOptions(app, o->run, false);
      app.add_option("--dictionary", o->dictionary,
                     "Without --map: the markers' dictionary (DICT_6X6_250, ... or a dictionary file)");
      app.add_option("--marker-size", o->marker_size, "Without --map: the printed marker side, metres")
          ->check(armcal::cli::metresInRange("--marker-size", armcal::NumberRange::positive("m").upTo(10), 0.5));
      app.add_option("--marker-sizes", o->marker_sizes, "Without --map: sides of particular ids, ID=SIDE,... (metres)");
      armcal::cli::addJsonOption(app, o->json, "Write the detections as JSON (armcal.detections v1)");
      app.add_option("--overlay", o->overlay_dir, "Write <image>_detect.png overlays (markers, ids, axes) into DIR");
      return [o]() { return run(*o); };
    },
    40);

}  // namespace
