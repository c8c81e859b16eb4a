// `armcal capture`: capture a camera-on-arm dataset from a camera and an arm (capture module).
#include <poll.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "arm_options.hpp"
#include "armcal/capture/capture_dataset.hpp"
#include "armcal/capture/manual_capture.hpp"
#include "armcal/capture/planned_capture.hpp"
#include "armcal/core/units.hpp"
#include "armcal/devices/frame_source.hpp"
#include "armcal/devices/joint_source.hpp"
#include "armcal/kinematics/robot_model.hpp"
#include "armcal/report/table.hpp"
#include "command.hpp"

namespace {

using armcal::units::kRadPerDeg;

struct Options {
  std::string source, joints, joint_map, output;
  std::string robot = "phantomx_reactor", camera, map, map_preset;
  std::string poses, held_out_poses, units = "deg";
  bool move = false, resume = false, force = false, torque_off = false, held_out = false;
  double speed_deg = 17.0, goal_tolerance_deg = 1.5, attempts = 2;
  double settle_tolerance_deg = 0.15, settle_time = 0.5, settle_timeout = 15;
  int frames = 3, flush_frames = -1, min_markers = 3;
  double margin_px = 10, exposure_tolerance_deg = 0.15;
  double auto_still = 0, min_change_deg = 2;
  int count = 0;
};

bool stdinLineReady(bool* quit) {
  pollfd p{STDIN_FILENO, POLLIN, 0};
  if (::poll(&p, 1, 0) <= 0 || !(p.revents & (POLLIN | POLLHUP))) return false;
  char buf[256];
  const ssize_t n = ::read(STDIN_FILENO, buf, sizeof(buf));
  if (n <= 0) return false;  // end of input: nothing requested
  for (ssize_t i = 0; i < n; ++i)
    if (buf[i] == 'q') *quit = true;
  return !*quit;
}

armcal::SampleOptions sampleOptions(const Options& o) {
  armcal::SampleOptions s;
  s.frames = o.frames;
  if (o.flush_frames >= 0) s.flush_frames = o.flush_frames;  // software-triggered sources drop none
  s.exposure_tolerance_rad = o.exposure_tolerance_deg * kRadPerDeg;
  s.view.min_markers = o.min_markers;
  s.view.margin_px = o.margin_px;
  return s;
}

armcal::CaptureDataset openDataset(const Options& o, const armcal::JointMap& map) {
  using namespace armcal;
  const Overwrite policy = o.force ? Overwrite::kAllow : Overwrite::kRefuse;
  if (o.resume) {
    if (!o.camera.empty() || !o.map.empty() || !o.map_preset.empty()) {
      throw InputError(
          "--resume continues with the capture's own camera.yaml and map.yaml: leave out --camera and --map");
    }
    CaptureDataset ds = CaptureDataset::resume(o.output);
    if (static_cast<std::size_t>(ds.robot().dof()) != map.size()) {
      throw InputError(o.joint_map + ": the joint map has " + std::to_string(map.size()) + " joints but " +
                       (std::filesystem::path(o.output) / "robot.yaml").string() + " has " +
                       std::to_string(ds.robot().dof()));
    }
    return ds;
  }
  if (o.camera.empty()) throw InputError("--camera: the calibrated camera file is required (or --resume)");
  CaptureSetup setup;
  setup.robot = robotModelByName(o.robot);
  setup.camera = loadCamera(o.camera);
  setup.map = cli::mapOption(o.map, o.map_preset);
  if (static_cast<std::size_t>(setup.robot.dof()) != map.size()) {
    throw InputError(o.joint_map + ": the joint map has " + std::to_string(map.size()) + " joints but the robot '" +
                     o.robot + "' has " + std::to_string(setup.robot.dof()));
  }
  setup.joint_units = "deg";
  if (!map.joints.empty() && map.joints[0].servo) {
    const auto& s = *map.joints[0].servo;
    setup.joint_resolution = s.range_deg / s.ticks / s.gear_ratio * kRadPerDeg;
  }
  setup.description = std::string("captured by armcal capture (") +
                      (o.poses.empty() ? "manual" : "planned, " + o.poses) + "); camera " + o.source + "; joints " +
                      o.joints;
  setup.camera_source = o.source;
  setup.joint_source = o.joints;
  return CaptureDataset::create(o.output, setup, policy);
}

int runPlanned(const Options& o, armcal::JointMap& map, armcal::CaptureDataset& ds, armcal::FrameSource& cam) {
  using namespace armcal;
  if (!o.move) {
    throw InputError(
        "planned capture moves the arm: add --move to allow it (check the workspace is clear, keep a "
        "hand on the power switch); --speed-deg limits the joint speed [17 deg/s]");
  }
  const auto poses = loadCapturePoses(o.poses, o.held_out_poses, o.units, map.size());
  PlannedCaptureOptions po;
  po.speed_rad_s = o.speed_deg * kRadPerDeg;
  po.goal_tolerance_rad = o.goal_tolerance_deg * kRadPerDeg;
  po.attempts = static_cast<int>(o.attempts);
  po.settle = {o.settle_tolerance_deg * kRadPerDeg, o.settle_time, o.settle_timeout};
  po.sample = sampleOptions(o);
  po.validate();
  JointSourceOptions jo;
  jo.cancelled = [] { return cli::interrupted(); };
  std::unique_ptr<JointDriver> arm = openJointDriver(o.joints, map, jo);
  std::cerr << wrapText("capture: " + std::to_string(poses.size()) + " poses from " + o.poses +
                            (o.held_out_poses.empty() ? "" : " + " + o.held_out_poses) + "; " +
                            std::to_string(ds.size()) + " already in " + o.output + "\n  arm: " + arm->description() +
                            "\n  camera: " + cam.description(),
                        kConsoleColumns, "    ")
            << "\n";
  const PlannedCaptureSummary sum = runPlannedCapture(
      *arm, cam, ds, poses, po,
      [](const PoseReport& r) {
        const char* what = r.outcome == PoseOutcome::kCaptured      ? "captured"
                           : r.outcome == PoseOutcome::kAlreadyDone ? "already captured"
                                                                    : "REJECTED";
        std::fprintf(stderr, "[%zu/%zu] %s %s", r.index + 1, r.total, r.name.c_str(), what);
        if (r.outcome != PoseOutcome::kAlreadyDone) {
          std::fprintf(stderr, " (settled in %.1f s, %d markers in view, sharpness %.0f)%s%s", r.settle_s, r.markers,
                       r.sharpness, r.outcome == PoseOutcome::kRejected ? ": " : "",
                       r.outcome == PoseOutcome::kRejected ? r.reason.c_str() : "");
        }
        std::fprintf(stderr, "\n");
      },
      [] { return cli::interrupted(); });
  std::cout << wrapText("wrote " + o.output + "/dataset.yaml", kConsoleColumns, "    ") << "\n  " << ds.size()
            << " samples (" << sum.captured << " captured now, " << sum.already_done << " from before, " << sum.rejected
            << " poses rejected)\n";
  if (sum.stopped)
    throw Error("interrupted; the " + std::to_string(ds.size()) + " samples written are kept (continue with --resume)",
                ExitCode::kInterrupted);
  return 0;
}

int runManual(const Options& o, armcal::JointMap& map, armcal::CaptureDataset& ds, armcal::FrameSource& cam) {
  using namespace armcal;
  if (!o.held_out_poses.empty()) throw InputError("--held-out-poses needs --poses (planned capture)");
  ManualCaptureOptions mo;
  mo.auto_still_s = o.auto_still;
  mo.min_change_rad = o.min_change_deg * kRadPerDeg;
  mo.settle.tolerance_rad = o.settle_tolerance_deg * kRadPerDeg;
  mo.settle.stable_s = o.settle_time;
  mo.sample = sampleOptions(o);
  mo.count = o.count;
  mo.held_out = o.held_out;
  mo.validate();
  JointSourceOptions jo;
  jo.cancelled = [] { return cli::interrupted(); };
  std::unique_ptr<JointSource> joints = openJointSource(o.joints, map, jo);
  if (o.torque_off) {
    auto* arm = dynamic_cast<JointDriver*>(joints.get());
    if (!arm)
      throw InputError("--torque-off: the joint source '" + o.joints + "' cannot switch torque (not dynamixel:)");
    arm->setTorque(false);
  }
  const bool tty = ::isatty(STDERR_FILENO);
  std::cerr << "capture (manual): pose the arm; Enter takes a sample, q + Enter ends"
            << (o.auto_still > 0
                    ? "; a sample is also taken when the arm has been still for " + std::to_string(o.auto_still) + " s"
                    : "")
            << "\n"
            << wrapText("  joints: " + joints->description() + "\n  camera: " + cam.description(), kConsoleColumns,
                        "    ")
            << "\n";
  bool quit = false;
  std::string last_event;
  const ManualCaptureSummary sum = runManualCapture(
      *joints, cam, ds, mo,
      [&](const ManualCaptureStatus& s) {
        char line[400];
        std::snprintf(line, sizeof(line), "markers %d (%d in view)  sharpness %.0f  still %.1f s  samples %zu  %s",
                      s.markers_seen, s.markers_in_view, s.sharpness, s.still_s, s.samples, s.coverage.c_str());
        if (s.last_event != last_event) {
          last_event = s.last_event;
          std::cerr << (tty ? "\r\033[K" : "") << s.last_event << "\n";
        }
        if (tty) std::cerr << "\r\033[K" << line << std::flush;
      },
      [&] { return stdinLineReady(&quit); }, [&] { return quit || cli::interrupted(); });
  if (tty) std::cerr << "\n";
  std::cout << wrapText("wrote " + o.output + "/dataset.yaml", kConsoleColumns, "    ") << "\n  " << ds.size()
            << " samples (" << sum.captured << " now, " << sum.rejected << " attempts rejected)\n";
  return 0;
}

int run(const Options& o) {
  using namespace armcal;
  if (o.units != "deg" && o.units != "rad") throw InputError("--units: expected deg or rad, got '" + o.units + "'");
  JointMap map = loadJointMap(o.joint_map);
  CaptureDataset ds = openDataset(o, map);
  std::vector<double> lo, hi;
  for (const auto& j : ds.robot().joints) {
    lo.push_back(j.q_min);
    hi.push_back(j.q_max);
  }
  map.setLimits(lo, hi, "robot model " + (std::filesystem::path(o.output) / "robot.yaml").string());
  std::unique_ptr<FrameSource> cam = openFrameSource(o.source);
  cam->requireSize(ds.camera().width, ds.camera().height, (std::filesystem::path(o.output) / "camera.yaml").string());
  return o.poses.empty() ? runManual(o, map, ds, *cam) : runPlanned(o, map, ds, *cam);
}

const bool registered = armcal::cli::registerCommand(
    "capture", "Capture a camera-on-arm dataset from a camera and an arm (planned or manual)",
    [](CLI::App& app) -> armcal::cli::Runner {
      auto o = std::make_shared<Options>();
      app.footer(
          "Writes a dataset folder (docs/formats/dataset.md) that identify, estimate and run take as it is,\n"
          "one sample at a time: each image is written, then dataset.yaml is rewritten atomically, so an\n"
          "interrupted capture keeps every sample taken; --resume continues it (planned: with the first pose\n"
          "not yet captured). docs/capture.md has the details, docs/user_guide.md the walk-through.\n\n"
          "Planned (--poses plan.csv from `armcal plan-poses`, and --move): for each pose, move at --speed-deg,\n"
          "wait until settled (readings within --settle-tolerance-deg for --settle-time s, no servo moving;\n"
          "error after --settle-timeout), check the goal was reached, read the joints, grab --frames frames\n"
          "and keep the sharpest, read the joints again (reject if they moved more than\n"
          "--exposure-tolerance-deg), require --min-markers map markers fully inside the image with\n"
          "--margin-px, then write the sample. Nothing moves without --move.\n\n"
          "Manual (no --poses): pose the arm by hand (--torque-off for Dynamixel servos) or with its own\n"
          "controller; Enter takes a sample, q + Enter ends, --auto-still S takes one whenever the arm has\n"
          "been still S seconds at a new pose. A status line shows markers seen, sharpness, samples and the\n"
          "joint-range coverage.\n\n"
          "Examples:\n"
          "  armcal plan-poses --camera camera.yaml --map paper_a.yaml --poses 40 -o plan.csv\n"
          "  armcal capture --source 'aravis:Basler-12345678?trigger=software&exposure_us=8000' \\\n"
          "      --joints 'dynamixel:/dev/ttyUSB0?baud=1000000' --joint-map reactor_joints.yaml \\\n"
          "      --camera camera.yaml --map paper_a.yaml --poses plan.csv --move -o capture\n"
          "  armcal capture ... --resume -o capture                       # after an interruption\n"
          "  armcal capture --source 0 --joints lines:tcp://127.0.0.1:5005 --joint-map arm_joints.yaml \\\n"
          "      --robot my_arm.yaml --camera camera.yaml --map map.yaml --auto-still 1.5 -o capture\n");
      app.add_option("--source", o->source, "Camera source spec (aravis:..., N, /dev/videoN; docs/capture.md)")
          ->required();
      app.add_option("--joints", o->joints, "Joint source spec (dynamixel:PORT?baud=..., lines:...)")->required();
      app.add_option("--joint-map", o->joint_map, "Joint map file (docs/formats/joint_map.md)")->required();
      app.add_option("--robot", o->robot, "Nominal robot: preset name or robot YAML file")->capture_default_str();
      app.add_option("--camera", o->camera, "Calibrated camera file (required unless --resume)");
      app.add_option("--map", o->map, "Marker map file");
      app.add_option("--map-preset", o->map_preset, "Built-in map: paper_a, paper_b, paper_c");
      app.add_option("--poses", o->poses, "Planned capture: pose list CSV 'sample,image,q1..qn' (plan-poses)");
      app.add_option("--held-out-poses", o->held_out_poses, "Planned: more poses, captured as held-out samples");
      app.add_option("--units", o->units, "Units of the pose CSV joint values: deg or rad")->capture_default_str();
      app.add_flag("--move", o->move, "Allow the planned capture to move the arm");
      app.add_option("--speed-deg", o->speed_deg, "Planned: joint speed of the moves, deg/s")->capture_default_str();
      app.add_option("--goal-tolerance-deg", o->goal_tolerance_deg, "Planned: settled reading vs goal, deg")
          ->capture_default_str();
      app.add_option("--attempts", o->attempts, "Planned: tries per pose when a sample is rejected")
          ->capture_default_str();
      app.add_option("--settle-tolerance-deg", o->settle_tolerance_deg, "Readings this still count as at rest, deg")
          ->capture_default_str();
      app.add_option("--settle-time", o->settle_time, "... for this long, s")->capture_default_str();
      app.add_option("--settle-timeout", o->settle_timeout, "Planned: give up waiting after this long, s")
          ->capture_default_str();
      app.add_option("--frames", o->frames, "Frames grabbed per sample; the sharpest is kept")->capture_default_str();
      app.add_option("--flush-frames", o->flush_frames,
                     "Free-running cameras: frames dropped before grabbing [2] (trigger=software: none)");
      app.add_option("--exposure-tolerance-deg", o->exposure_tolerance_deg,
                     "Largest joint change between the readings before and after the frames, deg")
          ->capture_default_str();
      app.add_option("--min-markers", o->min_markers, "Map markers needed fully in view")->capture_default_str();
      app.add_option("--margin-px", o->margin_px, "... with every corner this far inside the image, px")
          ->capture_default_str();
      app.add_option("--auto-still", o->auto_still, "Manual: take a sample when still this long, s (0: Enter only)")
          ->capture_default_str();
      app.add_option("--min-change-deg", o->min_change_deg,
                     "Manual, automatic samples: move this much between them, deg")
          ->capture_default_str();
      app.add_option("--count", o->count, "Manual: stop after this many new samples (0: until q)")
          ->capture_default_str();
      app.add_flag("--torque-off", o->torque_off,
                   "Manual: switch the servos' torque off so the arm can be posed by hand");
      app.add_flag("--held-out", o->held_out, "Manual: write the samples as held-out (validation) samples");
      app.add_flag("--resume", o->resume, "Continue the capture in the output folder");
      app.add_flag("--force", o->force, "Start again in a folder that holds a capture (its samples are replaced)");
      app.add_option("-o,--output", o->output, "Dataset folder to write")->required();
      return [o]() { return run(*o); };
    },
    62);

}  // namespace
