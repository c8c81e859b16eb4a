// Stages camera, validate and poses: everything that looks at images.
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include <atomic>
#include <cmath>
#include <mutex>
#include <optional>

#include "armcal/calibration/dataset_observation.hpp"
#include "armcal/camera/calibration.hpp"
#include "armcal/camera/camera_io.hpp"
#include "armcal/camera/image_file.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/json_document.hpp"
#include "armcal/core/parallel.hpp"
#include "armcal/markers/map_detection.hpp"
#include "armcal/markers/map_pose.hpp"
#include "armcal/markers/map_validation.hpp"
#include "armcal/markers/marker_detector.hpp"
#include "armcal/report/calibration_report.hpp"
#include "armcal/report/detection_report.hpp"
#include "armcal/report/validation_report.hpp"
#include "stages.hpp"

namespace armcal::pipeline_detail {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string sizeText(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

// Throws InputError when an image does not have the camera's size.
void checkImageSize(const cv::Mat& gray, const CameraModel& cam, const fs::path& file, const std::string& camera_what) {
  if (gray.cols != cam.width || gray.rows != cam.height) {
    throw InputError(file.string() + ": image is " + sizeText(gray.cols, gray.rows) + " px but the camera (" +
                     camera_what + ") is " + sizeText(cam.width, cam.height) +
                     " px; the camera must be calibrated at the resolution the arm's images are taken at");
  }
}

std::string idList(const std::vector<int>& ids, std::size_t max = 8) {
  std::string s;
  for (std::size_t i = 0; i < ids.size() && i < max; ++i) s += (i ? "," : "") + std::to_string(ids[i]);
  if (ids.size() > max) s += ",...";
  return s;
}

// Which other predefined dictionary the image's markers decode in (for a helpful error).
std::string guessDictionary(const cv::Mat& gray, const std::string& except) {
  cv::Mat small = gray;
  const int factor = std::max(1, gray.cols / 1000);
  if (factor > 1) cv::resize(gray, small, cv::Size(gray.cols / factor, gray.rows / factor), 0, 0, cv::INTER_AREA);
  for (const char* name :
       {"DICT_6X6_250", "DICT_4X4_50", "DICT_5X5_100", "DICT_7X7_250", "DICT_ARUCO_ORIGINAL", "DICT_APRILTAG_36h11"}) {
    if (except == name) continue;
    const auto dict = loadDictionary(name);
    std::vector<std::vector<cv::Point2f>> corners;
    std::vector<int> ids;
    cv::aruco::detectMarkers(small, dict, corners, ids);
    if (ids.size() >= 2) {
      std::sort(ids.begin(), ids.end());
      return std::string(name) + " (ids " + idList(ids) + ")";
    }
  }
  return {};
}

// Explains why none of `images` shows the map.
[[noreturn]] void throwMapNotSeen(const Context& c, const std::vector<fs::path>& images,
                                  const std::vector<int>& foreign_ids, const std::string& what) {
  std::vector<int> map_ids;
  for (const auto& m : c.map.markers) map_ids.push_back(m.id);
  const std::string map_desc =
      "map '" + c.map.name + "' (" + c.map_source + ": " + c.map.dictionary_name + ", ids " + idList(map_ids) + ")";
  if (!foreign_ids.empty()) {
    throw InputError("none of the " + std::to_string(images.size()) + " " + what + " shows a marker of the " +
                     map_desc + ", but they show ids " + idList(foreign_ids) +
                     " of the same dictionary: is it the map that was printed?");
  }
  const std::string other =
      images.empty() ? std::string() : guessDictionary(readGrayImage(images.front()), c.map.dictionary_name);
  if (!other.empty()) {
    throw InputError("none of the " + std::to_string(images.size()) + " " + what + " shows a marker of the " +
                     map_desc + "; " + images.front().string() + " holds markers of " + other +
                     ": the map file's dictionary does not match the printed markers");
  }
  throw NotFoundError("none of the " + std::to_string(images.size()) + " " + what + " shows a marker of the " +
                      map_desc + " (check focus, exposure and that the map is in view)");
}

// A small BGR overlay: detected outlines and ids, the map's axes under the map pose.
cv::Mat drawOverlay(const cv::Mat& gray, const MarkerDetections& d, const std::optional<MapPose>& mp,
                    const MarkerMap& map, const CameraModel& cam) {
  cv::Mat bgr;
  cv::cvtColor(gray, bgr, cv::COLOR_GRAY2BGR);
  const double s = std::max(1.0, gray.cols / 1200.0);
  const int thick = std::max(2, static_cast<int>(std::lround(2 * s)));
  auto pt = [](const Eigen::Vector2d& p) {
    return cv::Point(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())));
  };
  for (const auto& m : d.markers) {
    std::vector<cv::Point> poly;
    for (const auto& q : m.corners_px) poly.push_back(pt(q));
    cv::polylines(bgr, poly, true, cv::Scalar(0, 200, 0), thick, cv::LINE_AA);
    cv::circle(bgr, poly[0], thick * 3, cv::Scalar(0, 0, 255), cv::FILLED, cv::LINE_AA);
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (const auto& q : m.corners_px) centre += q / 4;
    cv::putText(bgr, std::to_string(m.id), pt(centre) + cv::Point(-20 * s, 10 * s), cv::FONT_HERSHEY_SIMPLEX, 1.2 * s,
                cv::Scalar(255, 80, 0), thick, cv::LINE_AA);
  }
  if (mp) {
    double len = 0.05;
    if (!map.markers.empty()) len = map.markers.front().size;
    const Eigen::Vector3d o = mp->cam_T_map * Eigen::Vector3d::Zero();
    const cv::Scalar colors[3] = {cv::Scalar(0, 0, 255), cv::Scalar(0, 180, 0), cv::Scalar(255, 0, 0)};
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d e = mp->cam_T_map * (len * Eigen::Vector3d::Unit(a));
      if (o.z() > 0 && e.z() > 0)
        cv::line(bgr, pt(cam.project(o)), pt(cam.project(e)), colors[a], thick * 2, cv::LINE_AA);
    }
  }
  return bgr;
}

void writeOverlay(const fs::path& path, const cv::Mat& bgr) {
  cv::Mat small = bgr;
  if (bgr.cols > 960) {
    const double f = 960.0 / bgr.cols;
    cv::resize(bgr, small, cv::Size(), f, f, cv::INTER_AREA);
  }
  writeImage(path, small, Overwrite::kAllow);
}

std::vector<std::size_t> evenlySpread(std::size_t n, std::size_t k) {
  std::vector<std::size_t> idx;
  if (k >= n) {
    for (std::size_t i = 0; i < n; ++i) idx.push_back(i);
    return idx;
  }
  for (std::size_t i = 0; i < k; ++i) idx.push_back(i * n / k);
  return idx;
}

}  // namespace

std::string validationOverlayName(const std::string& image) {
  return "overlays/" + fs::path(image).stem().string() + ".jpg";
}

CameraModel stageCamera(const Context& c) { return loadCamera(c.stageDir("camera") / "camera.yaml"); }

StageRun runCameraStage(const Context& c, const fs::path& dir) {
  const RunCameraConfig& cc = c.cfg.camera;
  CameraModel cam;
  CameraFileInfo info;
  std::string summary, what;
  std::optional<CameraCalibrationResult> calibration;
  std::optional<CameraModel> truth;
  if (cc.calibrate()) {
    const CalibrationPattern pattern = CalibrationPattern::chessboard(cc.cols, cc.rows, cc.square);
    pattern.validate();
    CameraCalibrationOptions o;
    o.model = cc.model;
    const std::vector<ViewObservation> views =
        detectPatternInFiles(cc.chessboard_images, pattern, o, [&](std::size_t d, std::size_t t, const std::string& w) {
          c.checkCancelled();
          c.progress(d, t, "chessboard " + w);
        });
    c.checkCancelled();
    calibration = calibrateCameraFromViews(views, pattern, o);
    const CameraCalibrationResult& r = *calibration;
    cam = r.camera;
    info = r.fileInfo();
    if (!cc.truth_file.empty()) truth = loadCamera(cc.truth_file);
    char buf[200];
    std::snprintf(buf, sizeof buf, "%d of %zu views, RMS %.3f px (worst %.2f px), fx %.1f px, fy %.1f px", r.views_used,
                  views.size(), r.rms_px, r.worst_px, cam.fx, cam.fy);
    summary = buf;
    what = "calibrated from " + std::to_string(views.size()) + " chessboard images";
  } else {
    cam = loadCamera(cc.file, &info, cc.image_size);
    summary = "camera from " + cc.file.filename().string() + " (" + sizeText(cam.width, cam.height) + ")";
    what = cc.file.string();
  }
  // The arm's images must come from this camera at this resolution.
  const fs::path first = c.dataset.resolve(c.dataset.samples.front().image);
  checkImageSize(readGrayImage(first), cam, first, what);
  // camera.yaml and calibration_report.json: the files of `armcal calibrate -o camera.yaml --json
  // calibration_report.json [--truth T]` on the same images (one writer, calibration_report.hpp). A
  // camera given as a file is written as the camera file alone.
  saveCamera(dir / "camera.yaml", cam, info, Overwrite::kAllow);
  if (!calibration) return {{"camera.yaml"}, summary};
  writeJsonAtomically(dir / kCalibrationReportFile, calibrationReportJson(*calibration, truth ? &*truth : nullptr),
                      Overwrite::kAllow);
  return {{"camera.yaml", kCalibrationReportFile}, summary};
}

StageRun runValidateStage(const Context& c, const fs::path& dir) {
  const CameraModel cam = stageCamera(c);
  std::vector<fs::path> files = c.cfg.validation.images;
  const bool from_dataset = files.empty();
  if (from_dataset) {
    for (std::size_t i :
         evenlySpread(c.dataset.samples.size(), static_cast<std::size_t>(c.cfg.validation.max_dataset_images))) {
      files.push_back(c.dataset.resolve(c.dataset.samples[i].image));
    }
  }
  std::vector<ValidationImage> imgs(files.size());
  std::vector<cv::Mat> grays(files.size());
  parallelFor(files.size(), [&](std::size_t i) {
    c.checkCancelled();
    cv::Mat gray = readGrayImage(files[i]);
    checkImageSize(gray, cam, files[i], "stages/camera/camera.yaml");
    imgs[i].name = files[i].string();  // as `armcal validate` names the images it is given
    MapDetection d = detectMapInDatasetImage(gray, c.map, cam);
    imgs[i].detections = std::move(d.detections);
    imgs[i].map_pose = std::move(d.map_pose);
    if (static_cast<int>(i) < c.cfg.report_thumbnails) grays[i] = gray;
  });
  for (std::size_t i = 0; i < files.size(); ++i) c.progress(i + 1, files.size(), files[i].filename().string());
  std::vector<int> foreign;
  bool any = false;
  for (const auto& im : imgs) {
    any = any || !im.detections.markers.empty();
    foreign.insert(foreign.end(), im.detections.foreign_ids.begin(), im.detections.foreign_ids.end());
  }
  std::sort(foreign.begin(), foreign.end());
  foreign.erase(std::unique(foreign.begin(), foreign.end()), foreign.end());
  if (!any) throwMapNotSeen(c, files, foreign, from_dataset ? "dataset images" : "validation images");
  const MapValidation v = validateMap(imgs, c.map, c.cfg.validation.true_distance);

  // validation.json as `armcal validate --camera stages/camera/camera.yaml --map M IMAGES --json` writes
  // it (one writer, validation_report.hpp); the overlays are the stage's own.
  writeJsonAtomically(
      dir / "validation.json",
      validationJson(v, imgs, c.map.name, {(c.stageDir("camera") / "camera.yaml").string(), c.map_source}),
      Overwrite::kAllow);
  std::vector<std::string> outputs = {"validation.json"};
  std::error_code ec;
  fs::create_directories(dir / "overlays", ec);
  for (std::size_t i = 0; i < imgs.size(); ++i) {
    if (grays[i].empty() || imgs[i].detections.markers.empty()) continue;
    const std::string name = validationOverlayName(imgs[i].name);
    writeOverlay(dir / name, drawOverlay(grays[i], imgs[i].detections, imgs[i].map_pose, c.map, cam));
    outputs.push_back(name);
  }
  char buf[200];
  std::snprintf(
      buf, sizeof buf, "%zu images; horizontal %.2f cm (true %.2f, %.2f %%), vertical %.2f cm (true %.2f, %.2f %%)",
      imgs.size(), v.horizontal.mean_measured_m * 100, v.horizontal.mean_true_m * 100, v.horizontal.percent_error,
      v.vertical.mean_measured_m * 100, v.vertical.mean_true_m * 100, v.vertical.percent_error);
  return {outputs, buf};
}

StageRun runPosesStage(const Context& c, const fs::path& dir) {
  const CameraModel cam = stageCamera(c);
  const auto& samples = c.dataset.samples;
  std::vector<MapDetection> found(samples.size());
  std::atomic<std::size_t> done{0};
  std::mutex mu;
  parallelFor(samples.size(), [&](std::size_t i) {
    c.checkCancelled();
    const fs::path file = c.dataset.resolve(samples[i].image);
    const cv::Mat gray = readGrayImage(file);
    checkImageSize(gray, cam, file, "stages/camera/camera.yaml");
    // Any failure of the pose leaves the sample without one, as `armcal identify` takes it.
    found[i] = detectMapInDatasetImage(gray, c.map, cam);
    const std::size_t n = ++done;
    std::lock_guard<std::mutex> lock(mu);
    c.progress(n, samples.size(), samples[i].name);
  });
  // detections.json: the document `armcal detect --camera stages/camera/camera.yaml --map M --json
  // detections.json IMAGES` writes for the dataset's images in the dataset's order (one writer,
  // detection_report.hpp); the later stages and the report read it back with readDetections.
  DetectionsDocument doc{(c.stageDir("camera") / "camera.yaml").string(),
                         c.map_source,
                         &c.map,
                         toString(MarkerDetectorOptions{}.refinement),
                         MapPoseOptions{}.outlier_threshold_px,
                         {},
                         {}};
  std::size_t ok = 0;
  std::vector<int> all_foreign;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const std::string file = c.dataset.resolve(samples[i].image).string();
    ok += found[i].map_pose.has_value();
    if (found[i].detections.markers.empty()) doc.images_without_map.push_back(file);
    all_foreign.insert(all_foreign.end(), found[i].detections.foreign_ids.begin(),
                       found[i].detections.foreign_ids.end());
    doc.images.emplace_back(file, std::move(found[i]));
  }
  if (ok == 0) {
    std::vector<fs::path> files;
    for (const auto& s : samples) files.push_back(c.dataset.resolve(s.image));
    std::sort(all_foreign.begin(), all_foreign.end());
    all_foreign.erase(std::unique(all_foreign.begin(), all_foreign.end()), all_foreign.end());
    throwMapNotSeen(c, files, all_foreign, "dataset images");
  }
  if (ok < 3) {
    throw NotFoundError("the map was found in only " + std::to_string(ok) + " of " + std::to_string(samples.size()) +
                        " dataset images; the hand-eye initialisation needs at least 3");
  }
  writeJsonAtomically(dir / kDetectionsFile, detectionsJson(doc), Overwrite::kAllow);
  return {{kDetectionsFile}, std::to_string(ok) + " of " + std::to_string(samples.size()) + " samples with a map pose"};
}

std::vector<DetectionRecord> stageDetections(const Context& c) {
  const fs::path file = c.stageDir("poses") / kDetectionsFile;
  DetectionsFile d = readDetections(file);
  const auto& samples = c.dataset.samples;
  bool same = d.images.size() == samples.size();
  for (std::size_t i = 0; same && i < samples.size(); ++i) {
    same = d.images[i].file == c.dataset.resolve(samples[i].image).string();
  }
  if (!same) {
    throw InputError(file.string() + ": its images are not the dataset's samples in order; rerun the poses stage (" +
                     "--from poses)");
  }
  return std::move(d.images);
}

}  // namespace armcal::pipeline_detail
