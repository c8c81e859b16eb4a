// `armcal simulate`: a simulated camera-on-arm dataset with ground truth (see calibration/simulation.hpp).
#include <iostream>
#include <memory>
#include <sstream>

#include "arm_options.hpp"
#include "armcal/calibration/pattern_spec.hpp"
#include "armcal/calibration/simulation.hpp"
#include "armcal/core/units.hpp"
#include "armcal/kinematics/robot_model.hpp"
#include "armcal/report/table.hpp"
#include "command.hpp"
#include "image_formation_args.hpp"
#include "option_checks.hpp"
#include "robot_args.hpp"

namespace {

using armcal::units::kRadPerDeg;

struct Options {
  std::string robot = "phantomx_reactor";
  std::string base, tip;
  std::string camera, camera_preset, map, map_preset, target, output;
  double camera_scale = 1.0;
  int poses = 40, held_out = 0, candidates = 400;
  std::uint64_t seed = 1;
  double length_dev_mm = 2.0, angle_dev_deg = 1.0;
  double joint_step_deg = 300.0 / 1024.0;
  std::string ee_T_cam, base_T_map;
  std::vector<double> tool_poses;  // --tool-poses MM,DEG
  double blur = 0.8, noise = 2.0;
  armcal::cli::ImageFormationArgs formation;
  bool force = false;
};

int run(const Options& o) {
  using namespace armcal;
  SimulationOptions s;
  s.nominal = robotModelByName(o.robot, o.base, o.tip);
  s.camera = cli::cameraOption(o.camera, o.camera_preset, o.camera_scale);
  if (!o.target.empty()) {
    if (!o.map.empty() || !o.map_preset.empty())
      throw InputError("--target: give a board or a map (--map, --map-preset), not both");
    s.board = parsePatternSpec(o.target, "--target");
    s.base_T_map = defaultBaseTBoard();
  } else {
    s.map = cli::mapOption(o.map, o.map_preset);
  }
  s.poses = o.poses;
  s.held_out = o.held_out;
  s.seed = o.seed;
  s.candidates = o.candidates;
  if (o.length_dev_mm < 0 || o.angle_dev_deg < 0 || o.joint_step_deg < 0) {
    throw InputError("--length-deviation-mm, --angle-deviation-deg and --joint-step-deg must be >= 0");
  }
  s.length_deviation = o.length_dev_mm * 1e-3;
  s.angle_deviation = armcal::units::radiansFromDegrees(o.angle_dev_deg);
  s.joint_quantum = armcal::units::radiansFromDegrees(o.joint_step_deg);
  if (!o.ee_T_cam.empty()) s.ee_T_cam = cli::parsePoseOption(o.ee_T_cam, "--ee-T-cam");
  if (!o.base_T_map.empty()) s.base_T_map = cli::parsePoseOption(o.base_T_map, "--base-T-map");
  if (!o.tool_poses.empty()) {
    s.tool_poses = true;
    s.tool_position_sigma = o.tool_poses[0] * 1e-3;
    s.tool_rotation_sigma = o.tool_poses[1] * kRadPerDeg;
  }
  s.render.blur_sigma_px = o.blur;
  s.render.noise_sigma = o.noise;
  cli::applyImageFormationArgs(o.formation, &s.render);
  const Overwrite policy = o.force ? Overwrite::kAllow : Overwrite::kRefuse;
  std::error_code ec;
  std::filesystem::create_directories(o.output, ec);
  checkWritable(std::filesystem::path(o.output) / "dataset.yaml", policy);

  const SimulationPlan plan = planSimulation(s);
  std::ostringstream planned;
  planned << "simulate: " << plan.samples.size() << " configurations see the " << (s.board ? "board" : "map") << " ("
          << plan.trials << " drawn within the joint limits)";
  if (plan.planned_o1 > 0)
    planned << "; calibration samples chosen among " << o.candidates << " candidates by O1 (" << plan.planned_o1 << ")";
  std::cerr << wrapText(planned.str(), kConsoleColumns, "  ") << "\n";
  writeSimulatedDataset(o.output, s, plan, policy, [](std::size_t done, std::size_t total, const std::string& what) {
    cli::printProgress("render", done, total, what);
  });
  std::ostringstream wrote;
  wrote.precision(4);
  wrote << "wrote " << o.output << "/dataset.yaml (" << o.poses << " calibration + " << o.held_out
        << " held-out samples), truth.yaml, robot_true.yaml, images/\n"
        << "camera " << s.camera.width << "x" << s.camera.height << " px, "
        << (s.board ? s.board->describe() : "map " + s.map.name) << ", base_T_map " << cli::poseOptionText(s.base_T_map)
        << ", ee_T_cam " << cli::poseOptionText(s.ee_T_cam) << " (m, deg)\n"
        << "quantisation floor (true model at the " << o.joint_step_deg
        << " deg readings vs true camera position): " << (o.held_out > 0 ? "held-out" : "all") << " mean "
        << plan.floor_mean_m * 1e3 << " mm, max " << plan.floor_max_m * 1e3 << " mm (all samples mean "
        << plan.floor_all_mean_m * 1e3 << " mm)";
  std::cout << wrapText(wrote.str(), kConsoleColumns, "  ") << "\n";
  return 0;
}

const bool registered = armcal::cli::registerCommand(
    "simulate", "Simulate a camera-on-arm dataset (true arm, rendered map images, quantised joints)",
    [](CLI::App& app) -> armcal::cli::Runner {
      auto o = std::make_shared<Options>();
      app.footer(
          "Builds a 'true' arm (nominal DH ± deviations, seeded), a camera on its end-effector (ee_T_cam)\n"
          "and a map fixed in the world (base_T_map); samples joint configurations within the limits that\n"
          "see the map; renders the images (blur, noise) and quantises the joint readings like AX-12\n"
          "servos (0.293 deg). Writes a dataset folder (docs/formats/dataset.md) + truth files, and reports\n"
          "the quantisation floor: the TRUE model at the readings vs the true camera position.\n"
          "Default layout: map on the floor 0.75 m below the base, 0.2 m in front, face up; the camera\n"
          "looks along the wrist's approach axis (docs/identification.md).\n\n"
          "Examples:\n"
          "  armcal simulate --robot phantomx_reactor --camera-preset paper --map-preset paper_a \\\n"
          "      --poses 40 --held-out 20 --seed 1 -o sim_reactor\n"
          "  armcal identify sim_reactor -o sim_reactor/calibrated\n\n" +
          armcal::cli::imageFormationHelp() +
          "With --shift the images move but camera.yaml keeps the true principal point: the dataset's camera is then\n"
          "off by the shift, as a mis-calibrated principal point would be.\n");
      app.add_option("--robot", o->robot, "Nominal robot: preset name, robot YAML file or URDF (--base, --tip)")
          ->capture_default_str();
      armcal::cli::addChainOptions(app, o->base, o->tip);
      app.add_option("--camera", o->camera, "Camera file (OpenCV YAML / ROS camera_info)");
      app.add_option("--camera-preset", o->camera_preset, "Built-in camera: 'paper'");
      app.add_option("--camera-scale", o->camera_scale,
                     "Scale the camera (same field of view, fewer pixels; e.g. 0.5 for fast tests)")
          ->check(armcal::cli::inRange(armcal::NumberRange::between(0.01, 10)))
          ->capture_default_str();
      app.add_option("--map", o->map, "Marker map file");
      app.add_option("--map-preset", o->map_preset, "Built-in map: paper_a, paper_b, paper_c");
      app.add_option("--target", o->target,
                     "A board as the target instead of the map: 'chessboard:cols=9,rows=6,square=0.025' or "
                     "'charuco:squares_x=5,squares_y=7,square=0.04,marker=0.02,dictionary=DICT_6X6_250' (metres; "
                     "placed face up where the map would lie unless --base-T-map; samples drawn at random)");
      app.add_option("--poses", o->poses, "Calibration samples")
          ->check(armcal::cli::inRange(armcal::NumberRange::count(1, 100000)))
          ->capture_default_str();
      app.add_option("--held-out", o->held_out, "Extra held-out (validation) samples")
          ->check(armcal::cli::inRange(armcal::NumberRange::count(0, 100000)))
          ->capture_default_str();
      app.add_option("--candidates", o->candidates,
                     "Plan the capture: choose the --poses calibration samples among this many visible random "
                     "configurations by the observability index O1 (as plan-poses does; 0 = random samples; DH "
                     "robots only, a URDF robot's samples are random)")
          ->check(armcal::cli::inRange(armcal::NumberRange::count(1, 10000000)))
          ->capture_default_str();
      app.add_option("--seed", o->seed, "Random seed (true arm, configurations, noise)")->capture_default_str();
      app.add_option("--length-deviation-mm", o->length_dev_mm,
                     "True b, a = nominal ± U(this) mm (URDF robot: each joint origin's x, y, z)")
          ->check(armcal::cli::inRange(armcal::NumberRange::between(0, 1000, "mm")))
          ->capture_default_str();
      app.add_option(
             "--angle-deviation-deg", o->angle_dev_deg,
             "True theta offset, alpha = nominal ± U(this) deg (URDF robot: each joint origin's roll, pitch, yaw)")
          ->check(armcal::cli::inRange(armcal::NumberRange::between(0, 90, "deg")))
          ->capture_default_str();
      app.add_option("--joint-step-deg", o->joint_step_deg, "Joint reading quantisation step (0 = exact)")
          ->check(armcal::cli::inRange(armcal::NumberRange::between(0, 90, "deg")))
          ->capture_default_str();
      app.add_option("--ee-T-cam", o->ee_T_cam, "Camera mount 'x,y,z,roll,pitch,yaw' (m, deg)");
      app.add_option("--base-T-map", o->base_T_map,
                     "Map (or --target board) placement 'x,y,z,roll,pitch,yaw' (m, deg)");
      app.add_option("--tool-poses", o->tool_poses,
                     "Also write robot-reported tool poses (base_T_tool: the true ee pose with Gaussian noise of "
                     "sigma MM,DEG per axis) for `armcal handeye`, e.g. 0.2,0.02")
          ->expected(2)
          ->delimiter(',')
          ->check(armcal::cli::inRange(armcal::NumberRange::between(1e-6, 1000)));
      app.add_option("--blur", o->blur, "Render blur sigma, px")
          ->check(armcal::cli::inRange(armcal::NumberRange::between(0, 50, "px")))
          ->capture_default_str();
      app.add_option("--noise", o->noise, "Render noise sigma, grey levels")
          ->check(armcal::cli::inRange(armcal::NumberRange::between(0, 255, "grey levels")))
          ->capture_default_str();
      armcal::cli::addImageFormationOptions(app, o->formation);
      app.add_option("-o,--output", o->output, "Dataset folder to write")->required();
      app.add_flag("--force", o->force, "Overwrite an existing dataset");
      return [o]() { return run(*o); };
    },
    60);

}  // namespace
