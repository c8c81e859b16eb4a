// `armcal sim-rig`: the simulated Reactor (servos on a pty, a GigE camera on 127.0.0.1), and adding
// its truth to a capture made on it (capture/simulated_rig.hpp, capture/rig_truth.hpp).
#include <chrono>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "arm_options.hpp"
#include "armcal/capture/rig_truth.hpp"
#include "armcal/capture/simulated_rig.hpp"
#include "armcal/core/units.hpp"
#include "armcal/kinematics/robot_model.hpp"
#include "armcal/report/table.hpp"
#include "command.hpp"

namespace {

struct ServeOptions {
  std::string robot = "phantomx_reactor", camera, camera_preset = "paper", map, map_preset = "paper_a";
  std::string joint_map, output, serial = "armcal-rig";
  double camera_scale = 1.0, blur = 0.8, noise = 2.0, speed_scale = 1.0, fps = 10, duration = 0;
  double length_dev_mm = 2.0, angle_dev_deg = 1.0;
  std::uint64_t seed = 1;
  int baud = 1000000;
  bool force = false;
};

struct TruthOptions {
  std::string rig, capture, output;
  bool force = false;
};

int serve(const ServeOptions& o) {
  using namespace armcal;
  SimulatedRigOptions s;
  s.nominal = robotModelByName(o.robot);
  s.camera = cli::cameraOption(o.camera, o.camera.empty() ? o.camera_preset : "", o.camera_scale);
  s.map = cli::mapOption(o.map, o.map.empty() ? o.map_preset : "");
  s.joint_map = loadJointMap(o.joint_map);
  s.seed = o.seed;
  if (o.length_dev_mm < 0 || o.angle_dev_deg < 0)
    throw InputError("--length-deviation-mm, --angle-deviation-deg: expected >= 0");
  s.length_deviation = o.length_dev_mm * 1e-3;
  s.angle_deviation = armcal::units::radiansFromDegrees(o.angle_dev_deg);
  s.render.blur_sigma_px = o.blur;
  s.render.noise_sigma = o.noise;
  if (!(o.speed_scale > 0)) throw InputError("--speed-scale: expected a value > 0");
  s.bus.speed_scale = o.speed_scale;
  s.bus.baud = o.baud;
  if (!(o.fps > 0)) throw InputError("--fps: expected a value > 0");
  s.fps = o.fps;
  s.camera_serial = o.serial;
  if (o.duration < 0) throw InputError("--duration: expected a time >= 0 s");
  const Overwrite policy = o.force ? Overwrite::kAllow : Overwrite::kRefuse;
  std::error_code ec;
  std::filesystem::create_directories(o.output, ec);
  checkWritable(std::filesystem::path(o.output) / "rig.yaml", policy);
  SimulatedRig rig(s);
  rig.writeFolder(o.output, policy);
  std::cout << "simulated rig running (Ctrl-C stops it" << (o.duration > 0 ? ", or after --duration" : "") << ")\n"
            << "  joints: " << rig.jointSpec() << "\n"
            << "  camera: " << rig.cameraSpec() << "\n"
            << wrapText("  wrote " + o.output +
                            "/rig.yaml, truth.yaml, robot_true.yaml, joint_map.yaml, robot.yaml, camera.yaml, map.yaml",
                        kConsoleColumns, "    ")
            << "\n"
            << std::flush;
  const auto t0 = std::chrono::steady_clock::now();
  while (!cli::interrupted()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (o.duration > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > o.duration)
      break;
  }
  std::cout << "simulated rig stopped (" << rig.rendersMade() << " images rendered)\n";
  return 0;
}

int truth(const TruthOptions& o) {
  using namespace armcal;
  const Dataset ds = annotateRigCapture(o.capture, o.rig, o.output, o.force ? Overwrite::kAllow : Overwrite::kRefuse);
  const SimulationTruth t = loadSimulationTruth(std::filesystem::path(o.output) / "truth.yaml");
  std::ostringstream s;
  s.precision(4);
  s << "wrote " << o.output << "/dataset.yaml, truth.yaml, robot_true.yaml\n  " << ds.samples.size() << " samples of "
    << o.capture << " with q_true and base_T_cam_true\n"
    << "quantisation floor (true model at the readings vs true camera position): "
    << (ds.heldOutIndices().empty() ? "all" : "held-out") << " mean " << t.floor_mean_m * 1e3 << " mm, max "
    << t.floor_max_m * 1e3 << " mm";
  std::cout << wrapText(s.str(), kConsoleColumns, "    ") << "\n";
  return 0;
}

const bool registered = armcal::cli::registerCommand(
    "sim-rig", "A simulated PhantomX Reactor: Dynamixel servos on a pty, a GigE camera on 127.0.0.1",
    [](CLI::App& app) -> armcal::cli::Runner {
      auto so = std::make_shared<ServeOptions>();
      auto to = std::make_shared<TruthOptions>();
      app.require_subcommand(1);
      app.footer(
          "The rig for trying `armcal capture` without hardware (docs/capture.md). `serve` starts AX-12A\n"
          "servos answering the Dynamixel protocol on a pseudo-terminal and a GigE Vision camera on\n"
          "127.0.0.1 (Aravis's fake camera) whose frames are renders of the map seen from a TRUE arm — the\n"
          "nominal model perturbed as `armcal simulate --seed` perturbs it — at the servos' positions; the\n"
          "true shaft sits inside the tick each servo reports (uniform, fixed per tick), so readings are\n"
          "quantised like a real AX-12A's. It prints the --joints and --source specs to give `capture`\n"
          "and writes the rig folder (truth, joint map, robot, camera, map). `truth` adds the rig's truth\n"
          "to a capture made on it (a new dataset folder pointing at the capture's images), so identify\n"
          "and estimate report errors against the truth.\n\n"
          "Examples:\n"
          "  armcal sim-rig serve --joint-map examples/joint_map_reactor.yaml --camera-scale 0.5 -o rig &\n"
          "  armcal plan-poses --camera rig/camera.yaml --map rig/map.yaml --poses 40 -o plan.csv\n"
          "  armcal capture --source 'aravis:armcal-rig?trigger=software&pixel_format=Mono8' \\\n"
          "      --joints 'dynamixel:/dev/pts/N?baud=1000000&protocol=1' --joint-map rig/joint_map.yaml \\\n"
          "      --camera rig/camera.yaml --map rig/map.yaml --poses plan.csv --move -o cap\n"
          "  armcal sim-rig truth --rig rig --capture cap -o cap_truth\n"
          "  armcal identify cap_truth -o cap_truth/calibrated\n");
      CLI::App* s = app.add_subcommand("serve", "Start the simulated rig and write its folder");
      s->add_option("--joint-map", so->joint_map, "Joint map of the servos (e.g. examples/joint_map_reactor.yaml)")
          ->required();
      s->add_option("--robot", so->robot, "Nominal robot: preset name or robot YAML file")->capture_default_str();
      s->add_option("--camera", so->camera, "Camera file (instead of --camera-preset)");
      s->add_option("--camera-preset", so->camera_preset, "Built-in camera")->capture_default_str();
      s->add_option("--camera-scale", so->camera_scale, "Scale the camera (same field of view, fewer pixels)")
          ->capture_default_str();
      s->add_option("--map", so->map, "Marker map file (instead of --map-preset)");
      s->add_option("--map-preset", so->map_preset, "Built-in map")->capture_default_str();
      s->add_option("--seed", so->seed, "Seed of the true arm, the sub-tick truth and the noise")
          ->capture_default_str();
      s->add_option("--length-deviation-mm", so->length_dev_mm, "True b, a = nominal ± U(this) mm")
          ->capture_default_str();
      s->add_option("--angle-deviation-deg", so->angle_dev_deg, "True theta offset, alpha = nominal ± U(this) deg")
          ->capture_default_str();
      s->add_option("--blur", so->blur, "Render blur sigma, px")->capture_default_str();
      s->add_option("--noise", so->noise, "Render noise sigma, grey levels")->capture_default_str();
      s->add_option("--speed-scale", so->speed_scale, "Servo speed multiplier (> 1: quicker moves)")
          ->capture_default_str();
      s->add_option("--baud", so->baud, "The servos' baud rate")->capture_default_str();
      s->add_option("--fps", so->fps, "Camera frame rate when free running")->capture_default_str();
      s->add_option("--serial", so->serial, "The camera's serial number")->capture_default_str();
      s->add_option("--duration", so->duration, "Stop after this many seconds (0: at Ctrl-C)")->capture_default_str();
      s->add_option("-o,--output", so->output, "Rig folder to write")->required();
      s->add_flag("--force", so->force, "Overwrite an existing rig folder");
      CLI::App* t = app.add_subcommand("truth", "Add the rig's truth to a capture made on it");
      t->add_option("--rig", to->rig, "The rig folder (sim-rig serve -o)")->required();
      t->add_option("--capture", to->capture, "The capture's dataset folder")->required();
      t->add_option("-o,--output", to->output, "Dataset folder to write (the capture is not changed)")->required();
      t->add_flag("--force", to->force, "Overwrite an existing output");
      return [s, so, to]() { return s->parsed() ? serve(*so) : truth(*to); };
    },
    61);

}  // namespace
