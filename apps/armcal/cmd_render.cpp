// `armcal render`: synthetic chessboard views with exact ground truth.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "armcal/camera/camera_io.hpp"
#include "armcal/camera/image_file.hpp"
#include "armcal/core/error.hpp"
#include "armcal/sim/chessboard_texture.hpp"
#include "armcal/sim/render_truth.hpp"
#include "armcal/sim/renderer.hpp"
#include "armcal/sim/view_poses.hpp"
#include "command.hpp"
#include "image_formation_args.hpp"
#include "option_checks.hpp"

namespace {

struct Options {
  std::string camera;
  std::string preset = "paper";
  int cols = 6, rows = 8;
  double square = 0.020, margin = 0.010;
  std::vector<std::string> poses;
  bool deg = false;
  int random = 0;
  std::vector<double> distance{1.0, 1.5};
  std::uint64_t seed = 1;
  armcal::RenderOptions render;
  armcal::cli::ImageFormationArgs formation;
  std::string output_dir;
  bool force = false;
};

armcal::Pose parsePose(const std::string& text, bool deg) {
  std::stringstream ss(text);
  std::vector<double> v;
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw armcal::InputError("--pose '" + text + "': '" + item + "' is not a number");
    }
    if (!std::isfinite(v.back())) {
      throw armcal::InputError("--pose '" + text + "': expected finite numbers, got '" + item + "'");
    }
  }
  if (v.size() != 6) {
    throw armcal::InputError("--pose '" + text + "': expected 6 numbers roll,pitch,yaw,x,y,z (got " +
                             std::to_string(v.size()) + ")");
  }
  const double k = deg ? M_PI / 180.0 : 1.0;
  armcal::Pose p = armcal::Pose::Identity();
  p.linear() = armcal::fromRollPitchYaw(v[0] * k, v[1] * k, v[2] * k);
  p.translation() = Eigen::Vector3d(v[3], v[4], v[5]);
  return p;
}

int run(const Options& o) {
  using namespace armcal;
  namespace fs = std::filesystem;
  CameraModel cam;
  if (!o.camera.empty()) {
    cam = loadCamera(o.camera);
  } else if (o.preset == "paper") {
    cam = paperBaslerCamera();
  } else {
    throw InputError("--preset: unknown preset '" + o.preset + "' (known: paper)");
  }
  const ChessboardTexture board(o.cols, o.rows, o.square, o.margin);
  RenderOptions render = o.render;
  cli::applyImageFormationArgs(o.formation, &render);
  std::string why;
  if (!render.isValid(&why)) throw InputError("render options: " + why);
  std::vector<Pose> poses;
  for (const auto& p : o.poses) poses.push_back(parsePose(p, o.deg));
  if (o.random > 0) {
    if (o.distance.size() != 2) throw InputError("--distance: expected MIN MAX in metres");
    ViewPoseOptions vo;
    vo.min_distance = o.distance[0];
    vo.max_distance = o.distance[1];
    vo.seed = o.seed;
    const auto random = calibrationViewPoses(cam, board.bounds(), o.random, vo);
    poses.insert(poses.end(), random.begin(), random.end());
  }
  if (poses.empty()) throw InputError("give at least one --pose or --random N");
  const Overwrite policy = o.force ? Overwrite::kAllow : Overwrite::kRefuse;
  std::error_code ec;
  fs::create_directories(o.output_dir, ec);
  if (!fs::is_directory(o.output_dir)) throw InputError(o.output_dir + ": cannot create output directory");
  auto name = [](std::size_t i) {
    char b[32];
    std::snprintf(b, sizeof b, "view_%03zu", i);
    return std::string(b);
  };
  for (std::size_t i = 0; i < poses.size(); ++i) {
    checkWritable(fs::path(o.output_dir) / (name(i) + ".png"), policy);
    checkWritable(fs::path(o.output_dir) / (name(i) + ".json"), policy);
  }
  int visible_views = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (armcal::cli::interrupted()) throw Error("interrupted; completed views were kept", ExitCode::kInterrupted);
    RenderOptions ro = render;
    ro.noise_seed = render.noise_seed + i;
    const cv::Mat img = renderPlanarTarget(cam, board, poses[i], ro);
    RenderTruth truth = computeRenderTruth(renderedCamera(cam, ro), poses[i], board.corners());
    truth.options = ro;
    truth.image_file = name(i) + ".png";
    truth.target = {{"kind", "chessboard"}, {"cols", o.cols}, {"rows", o.rows}, {"square", o.square},
                    {"margin", o.margin}};
    bool all = true;
    for (const auto& p : truth.points) all = all && p.visible;
    visible_views += all;
    writeImage(fs::path(o.output_dir) / truth.image_file, img, policy);
    writeRenderTruth(fs::path(o.output_dir) / (name(i) + ".json"), truth, policy);
    armcal::cli::printProgress("rendering", i + 1, poses.size(), truth.image_file);
  }
  std::cout << "rendered " << poses.size() << " view(s) of a " << o.cols << "x" << o.rows << " chessboard ("
            << o.square << " m squares) into " << o.output_dir << "; " << visible_views
            << " show every corner\n";
  return 0;
}

const bool registered = armcal::cli::registerCommand(
    "render", "Render synthetic chessboard views with exact ground truth (PNG + JSON)",
    [](CLI::App& app) -> armcal::cli::Runner {
      auto o = std::make_shared<Options>();
      app.footer(
          "Examples:\n"
          "  armcal render --random 24 --distance 1.0 1.5 --blur 1.2 --noise 2 -o views/   # paper camera\n"
          "  armcal render --camera camera.yaml --pose 0,0,0,-0.05,-0.07,1.2 -o views/\n"
          "  armcal render --deg --pose 20,-10,5,-0.05,-0.07,1.2 --cols 9 --rows 6 --square 0.025 -o views/\n"
          "--pose is cam_T_target as roll,pitch,yaw (radians, or degrees with --deg; R = Rz(yaw)Ry(pitch)Rx(roll))\n"
          "and x,y,z (metres): the board's first inner corner in the camera frame. --random N draws N poses\n"
          "a careful user would take (tilted, spread over the field, the whole board in view).\n"
          "Each view_NNN.png comes with view_NNN.json (docs/formats/render_truth.md): camera, pose and every\n"
          "corner's exact pixel (integer coordinates are pixel centres) and visibility.\n\n" +
          armcal::cli::imageFormationHelp());
      app.add_option("--camera", o->camera, "Camera file (default: --preset paper)");
      app.add_option("--preset", o->preset, "Built-in camera: paper")->capture_default_str();
      app.add_option("--cols", o->cols, "Inner corners per row")->check(armcal::cli::inRange(armcal::NumberRange::count(2, 1000)))->capture_default_str();
      app.add_option("--rows", o->rows, "Inner corners per column")->check(armcal::cli::inRange(armcal::NumberRange::count(2, 1000)))->capture_default_str();
      app.add_option("--square", o->square, "Square side, metres")->check(armcal::cli::metresInRange("--square", armcal::NumberRange::positive("m").upTo(10), 0.5))->capture_default_str();
      app.add_option("--margin", o->margin, "White margin, metres")->check(armcal::cli::inRange(armcal::NumberRange::between(0, 10, "m")))->capture_default_str();
      app.add_option("--pose", o->poses, "cam_T_target: roll,pitch,yaw,x,y,z (repeatable)");
      app.add_flag("--deg", o->deg, "--pose angles are in degrees");
      app.add_option("--random", o->random, "Add N random calibration poses")->check(armcal::cli::inRange(armcal::NumberRange::count(0, 100000)));
      app.add_option("--distance", o->distance, "Distance range of --random, metres (MIN MAX)")->check(armcal::cli::inRange(armcal::NumberRange::positive("m").upTo(1000)))->expected(2);
      app.add_option("--seed", o->seed, "Seed of --random poses")->capture_default_str();
      app.add_option("--blur", o->render.blur_sigma_px, "Optical blur, Gaussian sigma in px")->check(armcal::cli::inRange(armcal::NumberRange::between(0, 50, "px")))->capture_default_str();
      app.add_option("--noise", o->render.noise_sigma, "Sensor noise, Gaussian sigma in grey levels")->check(armcal::cli::inRange(armcal::NumberRange::between(0, 255, "grey levels")))->capture_default_str();
      app.add_option("--noise-seed", o->render.noise_seed, "Seed of the noise (view i uses seed + i)")->capture_default_str();
      app.add_option("--black", o->render.black_level, "Grey level of black ink")->check(armcal::cli::inRange(armcal::NumberRange::between(0, 255, "grey levels")))->capture_default_str();
      app.add_option("--white", o->render.white_level, "Grey level of white paper")->check(armcal::cli::inRange(armcal::NumberRange::between(0, 255, "grey levels")))->capture_default_str();
      app.add_option("--background", o->render.background, "Grey level outside the sheet")->check(armcal::cli::inRange(armcal::NumberRange::between(0, 255, "grey levels")))->capture_default_str();
      app.add_option("--edge-samples", o->render.edge_samples, "N of the NxN supersampling at edges")->check(armcal::cli::inRange(armcal::NumberRange::count(1, 64)))->capture_default_str();
      armcal::cli::addImageFormationOptions(app, o->formation);
      app.add_option("-o,--output", o->output_dir, "Output directory (created when missing)")->required();
      app.add_flag("--force", o->force, "Overwrite existing output files");
      return [o]() { return run(*o); };
    },
    15);

}  // namespace
