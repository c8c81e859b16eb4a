// `armcal plan-poses`: choose the joint configurations to capture (maximise O1, pose_selection.hpp).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <random>

#include "arm_options.hpp"
#include "armcal/calibration/dataset.hpp"
#include "armcal/calibration/pose_selection.hpp"
#include "armcal/calibration/simulation.hpp"
#include "armcal/core/units.hpp"
#include "armcal/kinematics/robot_model.hpp"
#include "armcal/report/table.hpp"
#include "command.hpp"
#include "option_checks.hpp"

namespace {

struct Options {
  std::string robot = "phantomx_reactor";
  std::string camera, camera_preset, map, map_preset, output, units = "deg";
  double camera_scale = 1.0;
  int poses = 40, candidates = 1000;
  unsigned seed = 1;
  std::string ee_T_cam, base_T_map;
  double pixel_sigma = 0.2, joint_sigma_deg = 300.0 / 1024.0 / std::sqrt(12.0);
  bool force = false;
};

int run(const Options& o) {
  using namespace armcal;
  const RobotModel model = robotModelByName(o.robot);
  const CameraModel camera = cli::cameraOption(o.camera, o.camera_preset, o.camera_scale);
  const MarkerMap map = cli::mapOption(o.map, o.map_preset);
  const Pose ee_T_cam = o.ee_T_cam.empty() ? defaultEeTCam() : cli::parsePoseOption(o.ee_T_cam, "--ee-T-cam");
  const Pose base_T_map = o.base_T_map.empty() ? defaultBaseTMap() : cli::parsePoseOption(o.base_T_map, "--base-T-map");
  jointUnitToRadians(o.units, "--units");
  if (o.poses < 1 || o.candidates < o.poses) {
    throw InputError("--candidates (" + std::to_string(o.candidates) + ") must be >= --poses (" +
                     std::to_string(o.poses) + ") >= 1");
  }
  const Overwrite policy = o.force ? Overwrite::kAllow : Overwrite::kRefuse;
  checkWritable(o.output, policy);

  std::mt19937_64 rng(o.seed);
  long trials = 0;
  ViewCriteria view;
  const auto cand = sampleVisibleConfigurations(
      model, camera, map, ee_T_cam, base_T_map, view, static_cast<std::size_t>(o.candidates), rng, 20000000, &trials,
      [](std::size_t done, std::size_t total, const std::string& what) {
        cli::printProgress("plan-poses: candidates that see the map", done, total, what);
      });
  if (cand.size() < static_cast<std::size_t>(o.poses)) {
    throw NotFoundError("only " + std::to_string(cand.size()) + " configurations see the map after " +
                        std::to_string(trials) + " trials; check --base-T-map / --ee-T-cam");
  }
  std::cerr << "plan-poses: " << cand.size() << " candidates see the map (" << trials << " drawn)\n";
  PoseSelectionOptions so;
  so.count = static_cast<std::size_t>(o.poses);
  so.pixel_sigma = o.pixel_sigma;
  so.joint_sigma = armcal::units::radiansFromDegrees(o.joint_sigma_deg);
  so.seed = o.seed;
  so.progress = [](std::size_t done, std::size_t total, const std::string& what) {
    cli::printProgress("plan-poses: choose", done, total, what);
  };
  const PoseSelection sel = selectPoses(model, camera, map, ee_T_cam, base_T_map, cand, so);

  std::vector<std::vector<double>> q;
  std::vector<std::string> names, images;
  for (std::size_t k = 0; k < sel.chosen.size(); ++k) {
    const auto& c = cand[sel.chosen[k]];
    q.emplace_back(c.data(), c.data() + c.size());
    char n[32];
    std::snprintf(n, sizeof(n), "s%03zu", k);
    names.push_back(n);
    images.push_back(std::string("images/") + n + ".png");
  }
  saveJointCsv(o.output, q, names, images, o.units, policy);
  Table t("Pose plan");
  t.addColumn("set").addColumn("samples").addColumn("O1", "", 5).addColumn("condition_number", "", 4);
  t.addRow({std::string("chosen (greedy + exchange)"), static_cast<double>(sel.chosen.size()), sel.o1,
            sel.condition_number});
  t.addRow({std::string("random subsets (mean)"), static_cast<double>(sel.chosen.size()), sel.random_o1_mean,
            std::monostate{}});
  t.addNote(std::to_string(sel.parameters.size()) + " identifiable parameters; " + std::to_string(sel.exchanges) +
            " exchanges; O1 over the scaled (1 mm, 1 mrad) marginal information, pixel sigma " +
            std::to_string(o.pixel_sigma) + " px, joint sigma " + std::to_string(o.joint_sigma_deg) + " deg");
  std::cout << t.toText() << "wrote " << o.output << " (" << o.units << ")\n";
  return 0;
}

const bool registered = armcal::cli::registerCommand(
    "plan-poses", "Choose joint configurations that maximise the observability index O1",
    [](CLI::App& app) -> armcal::cli::Runner {
      auto o = std::make_shared<Options>();
      app.footer(
          "Draws candidate configurations within the joint limits from which the camera (mount --ee-T-cam)\n"
          "sees the map (placed at --base-T-map), then picks --poses of them maximising Borm & Menq's O1\n"
          "(greedy, then exchange passes), and writes them as a joints CSV 'sample,image,q1..qn' that\n"
          "a dataset.yaml can name (joints_csv:) once the images are captured.\n"
          "Defaults are the simulator's layout (map on the floor 0.75 m below the base).\n\n"
          "Examples:\n"
          "  armcal plan-poses --camera-preset paper --map-preset paper_a --poses 40 -o plan.csv\n"
          "  armcal plan-poses --robot my_arm.yaml --camera cam.yaml --map map.yaml \\\n"
          "      --base-T-map 0.3,0,-0.6,0,0,90 --ee-T-cam 0.03,0,0.015,0,0,90 -o plan.csv\n");
      app.add_option("--robot", o->robot, "Robot: preset name or robot YAML file")->capture_default_str();
      app.add_option("--camera", o->camera, "Camera file");
      app.add_option("--camera-preset", o->camera_preset, "Built-in camera: 'paper'");
      app.add_option("--camera-scale", o->camera_scale, "Scale the camera (same field of view)")
          ->check(armcal::cli::inRange(armcal::NumberRange::between(0.01, 10)))
          ->capture_default_str();
      app.add_option("--map", o->map, "Marker map file");
      app.add_option("--map-preset", o->map_preset, "Built-in map: paper_a, paper_b, paper_c");
      app.add_option("--ee-T-cam", o->ee_T_cam, "Camera mount guess 'x,y,z,roll,pitch,yaw' (m, deg)");
      app.add_option("--base-T-map", o->base_T_map, "Map placement guess 'x,y,z,roll,pitch,yaw' (m, deg)");
      app.add_option("--poses", o->poses, "Configurations to choose")
          ->check(armcal::cli::inRange(armcal::NumberRange::count(1, 100000)))
          ->capture_default_str();
      app.add_option("--candidates", o->candidates, "Candidate configurations to draw")
          ->check(armcal::cli::inRange(armcal::NumberRange::count(1, 10000000)))
          ->capture_default_str();
      app.add_option("--seed", o->seed, "Random seed")->capture_default_str();
      app.add_option("--pixel-sigma", o->pixel_sigma, "Corner noise sigma, px")
          ->check(armcal::cli::inRange(armcal::NumberRange::between(1e-3, 100, "px")))
          ->capture_default_str();
      app.add_option("--joint-sigma-deg", o->joint_sigma_deg, "Joint reading noise sigma, deg")
          ->check(armcal::cli::inRange(armcal::NumberRange::between(1e-6, 90, "deg")))
          ->capture_default_str();
      app.add_option("--units", o->units, "Units of the CSV joint values: deg or rad")->capture_default_str();
      app.add_option("-o,--output", o->output, "Joints CSV to write")->required();
      app.add_flag("--force", o->force, "Overwrite an existing output");
      return [o]() { return run(*o); };
    },
    65);

}  // namespace
