// `armcal track`: joint angles over a sequence — an image folder, a video file or a live camera.
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "armcal/core/error.hpp"
#include "armcal/core/json_document.hpp"
#include "armcal/core/output_set.hpp"
#include "armcal/core/units.hpp"
#include "armcal/devices/frame_source.hpp"
#include "armcal/devices/joint_map.hpp"
#include "armcal/devices/joint_source.hpp"
#include "armcal/estimation/arm_overlay.hpp"
#include "armcal/estimation/arm_tracker.hpp"
#include "armcal/estimation/line_log.hpp"
#include "armcal/estimation/tracking_run.hpp"
#include "armcal/report/estimate_report.hpp"
#include "command.hpp"
#include "entry_checks.hpp"
#include "estimation_args.hpp"
#include "json_output.hpp"
#include "option_checks.hpp"

namespace {

namespace fs = std::filesystem;

struct Options {
  armcal::cli::SetupArgs setup;
  std::string source;
  std::string joints;
  std::string joint_map;
  std::string csv;
  std::string overlay;
  double overlay_scale = 0.5;
  std::string json;
  double fps = 23.0;
  long max_frames = 0;
  bool no_hints = false;
  bool deg = false;
  bool force = false;
  bool quiet = false;
};

// The overlay video is written to a hidden partial file and renamed when the run ends (normally,
// by Ctrl-C, or on a disconnect), so a finished name always holds a complete, playable file.
class OverlayVideo {
 public:
  OverlayVideo(const fs::path& path, double fps, double scale, armcal::Overwrite policy)
      : path_(path), fps_(fps), scale_(scale) {
    armcal::checkWritable(path, policy);
    tmp_ = armcal::temporaryFor(path);
  }
  ~OverlayVideo() {
    if (!finished_) {
      writer_.release();
      std::error_code ec;
      fs::remove(tmp_, ec);
    }
  }
  void write(const cv::Mat& bgr) {
    cv::Mat out;
    if (scale_ != 1.0) {
      cv::resize(bgr, out, cv::Size(), scale_, scale_, cv::INTER_AREA);
    } else {
      out = bgr;
    }
    if (!writer_.isOpened()) {
      if (!writer_.open(tmp_.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps_, out.size(), true))
        throw armcal::InputError(path_.string() + ": cannot write an MJPG video (use an .avi file name)");
    }
    writer_.write(out);
    ++frames_;
  }
  /// Closes the video and renames it into place; returns false when no frame was written.
  bool finish() {
    writer_.release();
    finished_ = true;
    if (frames_ == 0) {
      std::error_code ec;
      fs::remove(tmp_, ec);
      return false;
    }
    armcal::finishTemporary(tmp_, path_);  // renamed with the CSV and JSON (output set)
    return true;
  }

 private:
  fs::path path_, tmp_;
  double fps_, scale_;
  cv::VideoWriter writer_;
  std::size_t frames_ = 0;
  bool finished_ = false;
};

// First line of a Table's CSV is the header, the rest are rows.
std::pair<std::string, std::string> splitCsv(const std::string& csv) {
  const auto nl = csv.find('\n');
  std::string header = csv.substr(0, nl);
  std::string rows = nl == std::string::npos ? std::string() : csv.substr(nl + 1);
  while (!rows.empty() && rows.back() == '\n') rows.pop_back();
  return {header, rows};
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / v.size();
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5))];
}

// Reads the joint source right after each frame arrives (before it is processed), so a row pairs
// the frame with the reading nearest to it in time.
class JointSampledSource : public armcal::FrameSource {
 public:
  JointSampledSource(armcal::FrameSource& frames, armcal::JointSource& joints) : frames_(frames), joints_(joints) {}
  armcal::FrameRead next(armcal::Frame& f) override {
    const armcal::FrameRead r = frames_.next(f);
    if (r == armcal::FrameRead::kFrame) latest_ = joints_.read();
    return r;
  }
  armcal::FrameSourceKind kind() const override { return frames_.kind(); }
  std::string description() const override { return frames_.description(); }
  cv::Size frameSize() const override { return frames_.frameSize(); }
  std::size_t frameCount() const override { return frames_.frameCount(); }
  std::string endMessage() const override { return frames_.endMessage(); }
  std::size_t droppedFrames() const override { return frames_.droppedFrames(); }
  std::size_t incompleteFrames() const override { return frames_.incompleteFrames(); }
  const armcal::JointReading& latest() const { return latest_; }

 private:
  armcal::FrameSource& frames_;
  armcal::JointSource& joints_;
  armcal::JointReading latest_;
};

std::unique_ptr<armcal::JointSource> openJoints(const Options& o, const armcal::RobotModel& robot) {
  using namespace armcal;
  if (o.joints.empty()) {
    if (!o.joint_map.empty()) throw InputError("--joint-map: give --joints SPEC too");
    return nullptr;
  }
  JointMap map;
  if (!o.joint_map.empty()) {
    map = loadJointMap(o.joint_map);
  } else if (o.joints.rfind("lines:", 0) == 0) {
    map = plainJointMap(static_cast<std::size_t>(robot.dof()));
  } else {
    throw InputError("--joints " + o.joints + ": give --joint-map FILE (only a line feed can do without one)");
  }
  if (static_cast<int>(map.size()) != robot.dof())
    throw InputError("--joint-map " + o.joint_map + " has " + std::to_string(map.size()) + " joints but --robot has " +
                     std::to_string(robot.dof()));
  JointSourceOptions jo;
  jo.faults = FaultPolicy::kReport;
  jo.cancelled = [] { return cli::interrupted(); };
  return openJointSource(o.joints, map, jo);
}

// "q1 +0.012 q2 -0.030 ... deg" (estimate − reading), or why there is none.
std::string differenceLine(const armcal::RobotModel& robot, const armcal::TrackedFrame& t,
                           const armcal::JointReading& r, bool deg) {
  if (t.estimate.status != armcal::EstimateStatus::kOk) return armcal::toString(t.estimate.status);
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(deg ? 3 : 5);
  for (int i = 0; i < robot.dof(); ++i) {
    double d = t.estimate.q[i] - r.q[i];
    if (robot.joints[i].type == armcal::JointType::kRevolute) d = std::remainder(d, 2 * M_PI);
    s << (i ? " " : "") << robot.joints[i].name << (d >= 0 ? " +" : " ")
      << (deg ? armcal::units::degreesFromRadians(d) : d);
  }
  s << (deg ? " deg" : " rad");
  return s.str();
}

int run(const Options& o) {
  using namespace armcal;
  const Overwrite policy = o.force ? Overwrite::kAllow : Overwrite::kRefuse;
  CameraOnArm setup = loadCameraOnArm(o.setup.robot, o.setup.camera, o.setup.map, o.setup.hand_eye, o.setup.base,
                                      o.setup.tip, armcal::cli::parseImageSize(o.setup.image_size));
  if (fs::is_regular_file(o.source)) cli::requireInputFiles(std::vector<std::string>{o.source});  // a video
  cli::requireDistinctOutputs({o.csv, o.overlay, o.json});
  armcal::cli::checkJsonOutput(o.json, policy);
  if (setup.camera.width * o.overlay_scale < 16 || setup.camera.height * o.overlay_scale < 16)
    throw InputError("--overlay-scale: " + std::to_string(o.overlay_scale) +
                     " makes the overlay smaller than 16x16 px");

  FrameSourceOptions so;
  so.folder_fps = o.fps;
  so.camera_width = setup.camera.width;
  so.camera_height = setup.camera.height;
  std::unique_ptr<JointSource> joints = openJoints(o, setup.robot);  // checked before the camera starts
  std::unique_ptr<FrameSource> camera = openFrameSource(o.source, so);
  camera->requireSize(setup.camera.width, setup.camera.height, o.setup.camera);  // before any output exists
  std::unique_ptr<JointSampledSource> sampled;
  if (joints) sampled = std::make_unique<JointSampledSource>(*camera, *joints);
  FrameSource* source = sampled ? static_cast<FrameSource*>(sampled.get()) : camera.get();
  std::cerr << "armcal track: reading " << source->description() << "\n";
  if (joints) std::cerr << "armcal track: joint readings from " << joints->description() << "\n";
  const bool live_line = joints && ::isatty(2);
  std::string last_fault;

  TrackerOptions topt = cli::trackerOptions(o.setup);
  topt.use_hints = !o.no_hints;
  ArmTracker tracker(setup, topt);

  LineLog csv(o.csv, policy);
  std::unique_ptr<OverlayVideo> video;
  if (!o.overlay.empty()) video = std::make_unique<OverlayVideo>(o.overlay, o.fps, o.overlay_scale, policy);

  EstimateColumns columns;
  columns.time = true;
  columns.timing = true;
  columns.reading = columns.reading_values = static_cast<bool>(joints);
  const AngleUnit unit = o.deg ? AngleUnit::kDeg : AngleUnit::kRad;
  csv.writeLine(splitCsv(estimatesTable(setup.robot, {}, unit, columns).toCsv()).first);

  std::vector<EstimateRecord> kept;  // for --json only
  std::vector<double> t_detect, t_pose, t_ik, t_total, t_cpu;
  const auto run_start = std::chrono::steady_clock::now();
  bool progress_open = false;  // a progress line of a folder or video is not finished
  const TrackingOutcome outcome = runTracking(
      *source, tracker,
      [&](const Frame& frame, const TrackedFrame& t) {
        EstimateRecord rec = makeEstimateRecord(frame.name, t.estimate, t.detections.markers.size());
        rec.timestamp_s = t.timestamp_s;
        rec.detect_seconds = std::max(t.detect_seconds, 1e-9);
        rec.pose_seconds = t.pose_seconds;
        rec.ik_seconds = t.ik_seconds;
        if (sampled) {
          const JointReading& reading = sampled->latest();
          rec.reading = reading.q;
          const std::string faults = reading.faults.empty() ? "" : reading.faults.front();
          if (faults != last_fault && !faults.empty()) std::cerr << "\narmcal track: joint fault: " << faults << "\n";
          last_fault = faults;
          const std::string diff = differenceLine(setup.robot, t, reading, o.deg);
          if (live_line) {
            std::cerr << "\r" << frame.name << ": estimate - reading: " << diff << "\033[K" << std::flush;
          } else if (frame.index % 23 == 0 && !o.quiet) {
            std::cerr << "armcal track: " << frame.name << ": estimate - reading: " << diff << "\n";
          }
        }
        csv.writeLine(splitCsv(estimatesTable(setup.robot, {rec}, unit, columns).toCsv()).second);
        t_detect.push_back(t.detect_seconds);
        t_pose.push_back(t.pose_seconds);
        t_ik.push_back(t.ik_seconds);
        t_total.push_back(t.total_seconds);
        t_cpu.push_back(t.cpu_seconds);
        if (video) video->write(drawTrackingOverlay(frame.colour.empty() ? frame.image : frame.colour, setup, t));
        if (t.estimate.status != EstimateStatus::kOk && !o.quiet)
          std::cerr << "armcal track: " << frame.name << ": " << toString(t.estimate.status) << ": "
                    << t.estimate.message << "\n";
        if (!o.json.empty()) {
          rec.estimate.map_pose.residuals.clear();
          kept.push_back(std::move(rec));
        }
      },
      [] { return cli::interrupted(); },
      [&](const Frame& frame, const std::string& why) {
        std::cerr << "armcal track: frame " << frame.index << " (" << frame.name << "): " << why << "; skipped\n";
      },
      o.max_frames, o.setup.camera, [&](const Frame&) { return sampled ? sampled->latest().q : Eigen::VectorXd(); },
      [&](std::size_t done, std::size_t total, const std::string& what) {
        if (live_line) return;  // the live line has the terminal
        cli::printProgress("track", done, total, what);
        progress_open = done < total;
      });
  if (live_line || (progress_open && ::isatty(2))) std::cerr << "\n";  // a run stopped early ends the line
  int code = 0;
  std::string stop_reason = toString(outcome.stop);
  if (outcome.stop == TrackingStop::kEndOfStream && !outcome.message.empty())
    std::cerr << "armcal track: warning: " << outcome.message << "\n";
  if (outcome.stop == TrackingStop::kDisconnected) {
    stop_reason = outcome.message;
    std::cerr << "armcal track: error: " << outcome.message << "; " << o.csv << " keeps the " << outcome.processed
              << " frames measured\n";
    code = static_cast<int>(ExitCode::kFailure);
  }
  if (outcome.stop == TrackingStop::kRequested) {
    stop_reason = "interrupted (Ctrl-C)";
    code = static_cast<int>(ExitCode::kInterrupted);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count();
  if (video && video->finish()) std::cout << "wrote " << o.overlay << "\n";

  const TrackerCounters& c = tracker.counters();
  Table summary("Tracking summary");
  summary.addColumn("quantity").addColumn("value");
  auto add = [&](const std::string& k, const Cell& v) { summary.addRow({k, v}); };
  add("source", source->description());
  add("stopped by", stop_reason);
  add("frames processed", static_cast<double>(c.frames));
  add("estimated", static_cast<double>(c.estimated));
  add("map not found", static_cast<double>(c.map_missing));
  add("unreachable", static_cast<double>(c.unreachable));
  add("not converged", static_cast<double>(c.failed));
  add("singular", static_cast<double>(c.singular));
  add("dropped (unreadable)", static_cast<double>(c.dropped));
  add("lost by the camera link (never received)", static_cast<double>(source->droppedFrames()));
  add("incomplete (missing packets)", static_cast<double>(source->incompleteFrames()));
  add("detection seeded by previous frame", static_cast<double>(c.hinted));
  const double busy = mean(t_total) * t_total.size();
  add("processing rate [frames/s]", busy > 0 ? Cell(t_total.size() / busy) : Cell());
  add("CPU per frame (one core) [ms]", t_cpu.empty() ? Cell() : Cell(1e3 * mean(t_cpu)));
  add("throughput incl. decoding/output [frames/s]", wall > 0 ? Cell(t_total.size() / wall) : Cell());
  add("mean latency detect / pose / IK [ms]", t_total.empty() ? Cell() : Cell([&] {
        char b[96];
        std::snprintf(b, sizeof b, "%.1f / %.1f / %.1f", 1e3 * mean(t_detect), 1e3 * mean(t_pose), 1e3 * mean(t_ik));
        return std::string(b);
      }()));
  add("latency p50 / p95 [ms]", t_total.empty() ? Cell() : Cell([&] {
        char b[64];
        std::snprintf(b, sizeof b, "%.1f / %.1f", 1e3 * percentile(t_total, 0.5), 1e3 * percentile(t_total, 0.95));
        return std::string(b);
      }()));
  add("joint CSV", o.csv + " (" + std::to_string(csv.lines() - 1) + " rows)");
  std::cout << summary.toText();
  if (!o.json.empty()) {
    nlohmann::json inputs = {{"robot", o.setup.robot},
                             {"camera", o.setup.camera},
                             {"map", o.setup.map},
                             {"hand_eye", o.setup.hand_eye},
                             {"source", o.source}};
    nlohmann::json doc = estimatesJson(setup.robot, kept, inputs);
    doc["summary"] = summary.toJson();
    armcal::cli::writeJsonOutput(o.json, doc, policy);
  }
  if (code == 0 && c.estimated == 0) {  // the outputs are complete (they list the failures): kept
    std::cerr << "armcal track: error: no frame of " << source->description() << " could be estimated ("
              << c.map_missing << " without the map, " << c.unreachable << " unreachable); " << o.csv
              << " lists them\n";
    return static_cast<int>(ExitCode::kNotFound);
  }
  return code;
}

const bool registered = armcal::cli::registerCommand(
    "track", "Track the arm's joint angles in an image folder, a video file or a live camera",
    [](CLI::App& app) -> armcal::cli::Runner {
      auto o = std::make_shared<Options>();
      app.footer(
          "SOURCE is a folder of images (sorted by name; timestamps = index / --fps), a video file, a V4L2\n"
          "camera index (0, 1, ...) or a device path (/dev/video0), or a GenICam camera through Aravis:\n"
          "aravis:<name|serial|ip>?fps=23&pixel_format=Mono8&exposure_us=5000&trigger=none (all options:\n"
          "docs/devices.md; `armcal sources` lists the cameras). Each frame: detection seeded by the\n"
          "previous frame's map pose, the estimate of `armcal estimate`, the solution nearest to the\n"
          "previous frame's. Frames without the map, unreachable poses and unreadable frames are counted\n"
          "and reported; tracking goes on. The CSV gets one complete line per frame as it is processed,\n"
          "so Ctrl-C, a disconnect or a crash leaves a complete CSV up to the last frame. Frames of\n"
          "another size than the camera calibration are refused (both sizes named).\n"
          "With --joints, the joint source is read right after each frame arrives: the CSV row gets the\n"
          "reading (reading_<joint>) and estimate - reading (<joint>-reading), and the terminal shows\n"
          "estimate - reading live (a status line on a terminal, a line per 23 frames otherwise). Joint\n"
          "faults (overload, overheat, voltage) are reported and tracking goes on. A GenICam camera's\n"
          "frames lost on the link and incomplete frames are counted in the summary.\n"
          "Exit codes: 0 end of stream; 1 camera disconnected (CSV kept); 2 bad input; 3 no frame could\n"
          "be estimated; 6 a device failed; 130 Ctrl-C (CSV and overlay kept).\n\n"
          "Examples:\n"
          "  armcal track --robot calibrated.yaml --camera camera.yaml --map paper_a --hand-eye identified.yaml \\\n"
          "               run.avi -o joints.csv --overlay overlay.avi\n"
          "  armcal track ... 0 -o live.csv            # live camera /dev/video0, Ctrl-C to stop\n"
          "  armcal track ... 'aravis:Basler-22345678?pixel_format=BayerRG8&fps=23' -o live.csv \\\n"
          "               --joints 'dynamixel:/dev/ttyUSB0?baud=1000000&protocol=1' --joint-map reactor.yaml\n"
          "CSV columns: docs/formats/estimates.md.");
      armcal::cli::addSetupOptions(app, o->setup, true);
      app.add_option("source", o->source,
                     "Image folder, video file, camera index, /dev/videoN or aravis:<camera>?<settings>")
          ->required();
      app.add_option("--joints", o->joints,
                     "Joint source read beside every frame: dynamixel:/dev/ttyUSB0?baud=1000000&protocol=1, lines:-, "
                     "lines:FILE, lines:tcp://127.0.0.1:PORT (docs/devices.md)");
      app.add_option("--joint-map", o->joint_map, "Joint map of --joints (armcal.joint_map; optional for lines:)");
      app.add_option("-o,--csv", o->csv, "CSV of joint angles over time (must not exist unless --force)")->required();
      app.add_option("--overlay", o->overlay,
                     "Write an overlay video (MJPG .avi): markers, map axes, the estimated arm");
      app.add_option("--overlay-scale", o->overlay_scale, "Scale of the overlay video frames, (0, 1] (default 0.5)")
          ->check(armcal::cli::inRange(armcal::NumberRange::between(0.01, 1)));
      armcal::cli::addJsonOption(app, o->json, "Also write every frame's full estimate as JSON at the end");
      app.add_option("--fps", o->fps, "Frame rate for image folders and the overlay video (default 23)")
          ->check(armcal::cli::inRange(armcal::NumberRange::positive("frames/s").upTo(10000)));
      app.add_option("--max-frames", o->max_frames, "Stop after this many frames (0 = all)")
          ->check(armcal::cli::inRange(armcal::NumberRange::count(0, 1e15)));
      app.add_flag("--no-hints", o->no_hints, "Do not seed detection with the previous frame's pose");
      app.add_flag("--deg", o->deg,
                   "The CSV's angle columns and the printed estimate - reading in degrees (default radians)");
      app.add_flag("--quiet", o->quiet, "Do not print a line for every failed frame");
      app.add_flag("--force", o->force, "Overwrite existing output files");
      return [o]() { return run(*o); };
    },
    61);

}  // namespace
