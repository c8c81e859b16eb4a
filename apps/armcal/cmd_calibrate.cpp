// `armcal calibrate`: calibrate a camera from chessboard or ChArUco images.
#include <unistd.h>

#include <iostream>
#include <memory>
#include <optional>

#include "armcal/camera/calibration.hpp"
#include "armcal/camera/camera_io.hpp"
#include "armcal/capture/chessboard_capture.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/json_document.hpp"
#include "armcal/core/output_set.hpp"
#include "armcal/devices/frame_source.hpp"
#include "armcal/markers/marker_map.hpp"
#include "armcal/report/calibration_report.hpp"
#include "command.hpp"
#include "entry_checks.hpp"
#include "json_output.hpp"
#include "option_checks.hpp"

namespace {

struct Options {
  std::string pattern = "chessboard";
  int cols = 0, rows = 0;
  int squares_x = 0, squares_y = 0;
  double square = 0, marker = 0;
  std::string dictionary = "DICT_6X6_250";
  std::string output;
  std::string json;
  std::string truth;
  std::vector<std::string> images;
  bool fix_aspect = false, fix_k3 = false, zero_tangent = false;
  std::string model = "brown";
  int search_side = armcal::ChessboardDetectorOptions{}.max_search_side;
  int subpix_window = 0;  // --subpix-window H: cornerSubPix's fixed half window (0: adaptive)
  int threads = 0;
  bool force = false;
  std::string capture, capture_dir;
  double min_coverage = 0.8;
  int min_views = 15;
};

/// The chessboard detector of the options: search level and the corner window.
armcal::ChessboardDetectorOptions detectorOptions(const Options& o) {
  armcal::ChessboardDetectorOptions d;
  d.max_search_side = o.search_side;
  if (o.subpix_window > 0) {
    d.subpix_half_window = o.subpix_window;
    d.adaptive_window = false;
  }
  return d;
}

/// `--capture SPEC`: views of the chessboard from a live source until the image is covered.
std::vector<std::filesystem::path> captureViews(const Options& o, const armcal::CalibrationPattern& pattern) {
  using namespace armcal;
  if (!o.images.empty()) throw InputError("give either images or --capture, not both");
  if (o.capture_dir.empty()) throw InputError("--capture needs --capture-dir: the folder the views are saved in");
  ChessboardCaptureOptions co;
  co.stop_rule = {o.min_coverage, o.min_views};
  co.detector = detectorOptions(o);
  co.validate();
  std::unique_ptr<FrameSource> source = openFrameSource(o.capture);
  std::cerr << "calibrate --capture: move the chessboard through the image and hold it still at each place; "
               "Ctrl-C ends\n  camera: "
            << source->description() << "\n";
  const bool tty = ::isatty(STDERR_FILENO);
  std::string last;
  const auto files = runChessboardCapture(
      *source, pattern, o.capture_dir, co,
      [&](const ChessboardCaptureStatus& st) {
        if (st.last_event.rfind("view", 0) == 0 && st.last_event != last) {
          std::cerr << (tty ? "\r\033[K" : "") << st.last_event << ", coverage " << static_cast<int>(100 * st.coverage)
                    << " %" << (st.uncovered.empty() ? "" : "; not yet covered: " + st.uncovered) << "\n"
                    << (tty ? st.grid : "");
        } else if (tty) {
          std::cerr << "\r\033[K" << (st.found ? "board found" : "no board") << "  views " << st.views << "  coverage "
                    << static_cast<int>(100 * st.coverage) << " %  " << st.last_event << std::flush;
        }
        last = st.last_event;
      },
      [] { return cli::interrupted(); });
  if (tty) std::cerr << "\n";
  std::cerr << "captured " << files.size() << " views into " << o.capture_dir << "\n";
  // The captured views are this calibration's inputs: on disk now, whatever happens next.
  if (OutputSet* set = OutputSet::active()) set->commit();
  return files;
}

int run(const Options& o) {
  using namespace armcal;
  CalibrationPattern pattern;
  if (o.pattern == "chessboard") {
    if (o.cols == 0 || o.rows == 0) throw InputError("--pattern chessboard needs --cols and --rows (inner corners)");
    pattern = CalibrationPattern::chessboard(o.cols, o.rows, o.square);
  } else if (o.pattern == "charuco") {
    if (o.squares_x == 0 || o.squares_y == 0) throw InputError("--pattern charuco needs --squares-x and --squares-y");
    pattern = CalibrationPattern::charuco(o.squares_x, o.squares_y, o.square, o.marker, loadDictionary(o.dictionary),
                                          o.dictionary);
  } else {
    throw InputError("--pattern: expected 'chessboard' or 'charuco', got '" + o.pattern + "'");
  }
  pattern.validate();
  const Overwrite policy = o.force ? Overwrite::kAllow : Overwrite::kRefuse;
  armcal::cli::requireInputFiles(o.images);
  if (!o.truth.empty()) armcal::cli::requireInputFiles(std::vector<std::string>{o.truth});
  armcal::cli::requireDistinctOutputs({o.output, o.json});
  checkWritable(o.output, policy);
  armcal::cli::checkJsonOutput(o.json, policy);

  CameraCalibrationOptions opt;
  const auto model = lensModelFromName(o.model);
  if (!model || o.model == "plumb_bob" || o.model == "rational_polynomial" || o.model == "equidistant") {
    throw InputError("--model: expected brown, rational, rational+prism or fisheye, got '" + o.model + "'");
  }
  opt.model = *model;
  if (opt.model == LensModel::kFisheye && (o.fix_aspect || o.fix_k3 || o.zero_tangent)) {
    throw InputError(
        "--model fisheye: --fix-aspect-ratio, --fix-k3 and --zero-tangent are options of the brown and "
        "rational models");
  }
  if (o.fix_aspect) opt.flags |= cv::CALIB_FIX_ASPECT_RATIO;
  if (o.fix_k3) opt.flags |= cv::CALIB_FIX_K3;
  if (o.zero_tangent) opt.flags |= cv::CALIB_ZERO_TANGENT_DIST;
  opt.detector = detectorOptions(o);
  opt.threads = o.threads;
  std::vector<std::filesystem::path> files(o.images.begin(), o.images.end());
  if (!o.capture.empty()) files = captureViews(o, pattern);
  if (files.empty()) throw InputError("no images: give calibration images, or --capture SPEC --capture-dir DIR");
  const auto views =
      detectPatternInFiles(files, pattern, opt, [](std::size_t done, std::size_t total, const std::string& what) {
        armcal::cli::printProgress("detecting", done, total, what);
      });
  if (armcal::cli::interrupted()) throw Error("interrupted; nothing written", ExitCode::kInterrupted);
  const CameraCalibrationResult r = calibrateCameraFromViews(views, pattern, opt);
  std::optional<CameraModel> truth;
  if (!o.truth.empty()) truth = loadCamera(o.truth);
  const CameraModel* true_camera = truth ? &*truth : nullptr;

  std::cout << calibrationSummaryTable(r).toText() << "\n"
            << intrinsicsTable(r, true_camera).toText() << "\n"
            << calibrationViewsTable(r).toText();
  saveCamera(o.output, r.camera, r.fileInfo(), policy);
  std::cout << "wrote " << o.output << "\n";
  if (!o.json.empty()) {
    armcal::cli::writeJsonOutput(o.json, calibrationReportJson(r, true_camera), policy);
  }
  return 0;
}

const bool registered = armcal::cli::registerCommand(
    "calibrate", "Calibrate a camera from chessboard or ChArUco images",
    [](CLI::App& app) -> armcal::cli::Runner {
      auto o = std::make_shared<Options>();
      app.footer(
          "Examples:\n"
          "  armcal calibrate --pattern chessboard --cols 9 --rows 6 --square 0.025 -o camera.yaml left*.jpg\n"
          "  armcal calibrate --pattern charuco --squares-x 5 --squares-y 7 --square 0.04 --marker 0.02 \\\n"
          "                   --dictionary DICT_6X6_250 -o camera.yaml --json report.json img_*.jpg\n"
          "  armcal calibrate --pattern chessboard --cols 6 --rows 8 --square 0.02 -o camera.yaml \\\n"
          "                   --capture 'aravis:Basler-12345678?exposure_us=8000' --capture-dir board/\n"
          "--capture shows which parts of the image no corner has covered yet and stops when --min-coverage\n"
          "and --min-views are reached (or at Ctrl-C); a view is kept when the board is held still and covers\n"
          "new cells (docs/capture.md).\n"
          "--model chooses the lens: brown (k1 k2 p1 p2 k3, OpenCV's default), rational (k1..k6 p1 p2,\n"
          "CALIB_RATIONAL_MODEL), rational+prism (also s1..s4, CALIB_THIN_PRISM_MODEL) for wide lenses, fisheye\n"
          "(equidistant k1..k4, cv::fisheye::calibrate) for fisheye lenses; the camera file records it\n"
          "(distortion_model) and every command reads it back.\n"
          "--cols/--rows count INNER corners (a board of 10x7 squares has 9x6). Sizes are metres.\n"
          "The corners are refined by cornerSubPix in a window that by default shrinks with the corner spacing\n"
          "(a fixed 11 px half window takes in neighbouring edges on small or tilted boards); --subpix-window 11\n"
          "reproduces OpenCV's calibration sample (on OpenCV's left01-14: fx 536 as published, 533 adaptive).\n"
          "Prints RMS and worst residual, per-view RMS with outliers flagged, the standard deviation of every\n"
          "intrinsic, rejected views with the reason, and how much of the image the corners covered.\n"
          "Images without the pattern are skipped and listed; fewer than 3 usable views is an error (exit 3).\n"
          "A missing, unreadable or truncated image, or one of a different size, is an error (exit 2).\n"
          "Outputs are written only when the calibration succeeded; existing files need --force.\n"
          "See docs/calibration.md and docs/formats/camera.md.");
      app.add_option("images", o->images, "Calibration images (PNG, JPEG, ...); or --capture");
      app.add_option("--capture", o->capture,
                     "Chessboard: capture the views live from this camera source (aravis:..., N, /dev/videoN) until "
                     "--min-coverage of the image and --min-views are reached; then calibrate on them");
      app.add_option("--capture-dir", o->capture_dir, "--capture: folder the captured views are saved in");
      app.add_option("--min-coverage", o->min_coverage,
                     "--capture: share of an 8x6 grid over the image the corners must cover")
          ->capture_default_str();
      app.add_option("--min-views", o->min_views, "--capture: views to capture at least")->capture_default_str();
      app.add_option("--pattern", o->pattern, "chessboard or charuco")->capture_default_str();
      app.add_option("--cols", o->cols, "Chessboard: inner corners per row")
          ->check(armcal::cli::inRange(armcal::NumberRange::count(2, 1000)));
      app.add_option("--rows", o->rows, "Chessboard: inner corners per column")
          ->check(armcal::cli::inRange(armcal::NumberRange::count(2, 1000)));
      app.add_option("--squares-x", o->squares_x, "ChArUco: squares along x")
          ->check(armcal::cli::inRange(armcal::NumberRange::count(2, 1000)));
      app.add_option("--squares-y", o->squares_y, "ChArUco: squares along y")
          ->check(armcal::cli::inRange(armcal::NumberRange::count(2, 1000)));
      app.add_option("--square", o->square, "Square side, metres")
          ->required()
          ->check(armcal::cli::metresInRange("--square", armcal::NumberRange::positive("m").upTo(10), 0.5));
      app.add_option("--marker", o->marker, "ChArUco: marker side, metres")
          ->check(armcal::cli::metresInRange("--marker", armcal::NumberRange::positive("m").upTo(10), 0.5));
      app.add_option("--dictionary", o->dictionary, "ChArUco: ArUco dictionary (OpenCV name or custom file)")
          ->capture_default_str();
      app.add_option("-o,--output", o->output, "Camera file to write (OpenCV YAML)")->required();
      armcal::cli::addJsonOption(app, o->json, "Also write the full report as JSON (armcal.calibration_report v2)");
      app.add_option("--truth", o->truth,
                     "A simulation's true camera file: the intrinsics table and the --json report add its values "
                     "and the errors (as `armcal run` with camera.truth)");
      app.add_option("--model", o->model, "Lens model: brown, rational, rational+prism or fisheye")
          ->capture_default_str();
      app.add_flag("--fix-aspect-ratio", o->fix_aspect, "Keep fx/fy fixed (CALIB_FIX_ASPECT_RATIO)");
      app.add_flag("--fix-k3", o->fix_k3, "Keep k3 = 0 (CALIB_FIX_K3)");
      app.add_flag("--zero-tangent", o->zero_tangent, "Keep p1 = p2 = 0 (CALIB_ZERO_TANGENT_DIST)");
      app.add_option("--search-side", o->search_side,
                     "Chessboard: halve the image until it is at most this many pixels wide/high, find the "
                     "board there (or on each finer level when it is too small there), then refine the corners at "
                     "full resolution (0 = search at full resolution)")
          ->check(armcal::cli::inRange(armcal::NumberRange::count(0, 1e6)))
          ->capture_default_str();
      app.add_option("--subpix-window", o->subpix_window,
                     "Chessboard: cornerSubPix half window H in px (window 2H+1, OpenCV's winSize), fixed for every "
                     "view; 0 = adaptive: at most 11 px and 40 % of the corner spacing")
          ->check(armcal::cli::inRange(armcal::NumberRange::count(0, 100)))
          ->capture_default_str();
      app.add_option("--threads", o->threads, "Detection threads (0 = all cores)")
          ->check(armcal::cli::inRange(armcal::NumberRange::count(0, 1024)))
          ->capture_default_str();
      app.add_flag("--force", o->force, "Overwrite existing output files");
      return [o]() { return run(*o); };
    },
    20);

}  // namespace
