// `armcal render`: synthetic views of a chessboard, a ChArUco board or a flat marker map with exact
// ground truth (the inputs of calibrate, detect, validate and map build, made without a camera).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "armcal/calibration/simulation.hpp"
#include "armcal/camera/camera_io.hpp"
#include "armcal/camera/image_file.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "armcal/markers/marker_map.hpp"
#include "armcal/markers/marker_map_texture.hpp"
#include "armcal/sim/charuco_texture.hpp"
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
  std::string pattern = "chessboard";
  int cols = 6, rows = 8;
  int squares_x = 0, squares_y = 0;
  double square = 0.020, margin = 0.010, marker = 0;
  std::string dictionary = "DICT_6X6_250";
  std::string map;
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
  const double k = deg ? armcal::units::kRadPerDeg : 1.0;
  armcal::Pose p = armcal::Pose::Identity();
  p.linear() = armcal::fromRollPitchYaw(v[0] * k, v[1] * k, v[2] * k);
  p.translation() = Eigen::Vector3d(v[3], v[4], v[5]);
  return p;
}

// What is rendered: the texture, the points whose truth is written, and how --random poses (drawn
// for a sheet whose printed face looks toward -z, like the chessboard) map onto the target's frame.
struct Target {
  std::unique_ptr<armcal::PlanarTexture> texture;
  std::vector<Eigen::Vector3d> points;
  std::vector<int> ids;
  armcal::PrintedFace face = armcal::PrintedFace::kNegativeZ;
  armcal::PlaneBounds pose_bounds;                        // the sheet in the frame --random poses are drawn for
  armcal::Pose view_T_target = armcal::Pose::Identity();  // that frame -> the target's frame
  nlohmann::json description;
  std::string what;
};

// A flat marker map: the sheet `armcal simulate` renders (an A4 sheet around a map that fits one,
// docs/formats/dataset.md), printed face +z, so a --random pose is turned by 180 deg about x.
Target mapTarget(const Options& o) {
  using namespace armcal;
  const MarkerMap map = markerMapFileOrPreset(o.map);
  if (!map.isFlat()) {
    throw InputError("--map " + o.map +
                     ": a 3-D map (sheets not in one plane) cannot be rendered as one sheet; "
                     "render each sheet's map (armcal map show) or simulate a dataset");
  }
  auto texture = std::make_unique<MarkerMapTexture>(simulationSheet(map));
  Target t;
  const PlaneBounds b = texture->bounds();
  t.pose_bounds = {b.min_x, -b.max_y, b.max_x, -b.min_y};
  t.view_T_target.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  t.face = PrintedFace::kPositiveZ;
  nlohmann::json markers = nlohmann::json::array();
  for (std::size_t m = 0; m < map.markers.size(); ++m) {
    const auto corners = map.cornersInMap(m);
    for (int k = 0; k < 4; ++k) {
      t.points.push_back(corners[k]);
      t.ids.push_back(map.markers[m].id * 4 + k);
    }
    markers.push_back({{"id", map.markers[m].id}, {"size", map.markers[m].size}});
  }
  t.description = {{"kind", "marker_map"},
                   {"name", map.name},
                   {"dictionary", map.dictionary_name},
                   {"sheet", {b.min_x, b.min_y, b.max_x, b.max_y}},
                   {"markers", markers}};
  t.what = "map '" + map.name + "' (" + std::to_string(map.markers.size()) + " markers)";
  t.texture = std::move(texture);
  return t;
}

Target makeTarget(const Options& o) {
  using namespace armcal;
  if (o.pattern == "map") return mapTarget(o);
  Target t;
  if (o.pattern == "charuco") {
    if (o.squares_x == 0 || o.squares_y == 0 || o.marker == 0) {
      throw InputError("--pattern charuco needs --squares-x, --squares-y and --marker");
    }
    if (!(o.marker < o.square))
      throw InputError("--marker: expected less than --square (" + std::to_string(o.square) + " m)");
    auto board = std::make_unique<CharucoTexture>(o.squares_x, o.squares_y, o.square, o.marker,
                                                  loadDictionary(o.dictionary), o.margin);
    t.points = board->corners();
    t.description = {{"kind", "charuco"},  {"squares_x", o.squares_x}, {"squares_y", o.squares_y},
                     {"square", o.square}, {"marker", o.marker},       {"dictionary", o.dictionary},
                     {"margin", o.margin}};
    t.what = "a " + std::to_string(o.squares_x) + "x" + std::to_string(o.squares_y) + " ChArUco board";
    t.texture = std::move(board);
  } else {
    auto board = std::make_unique<ChessboardTexture>(o.cols, o.rows, o.square, o.margin);
    t.points = board->corners();
    t.description = {
        {"kind", "chessboard"}, {"cols", o.cols}, {"rows", o.rows}, {"square", o.square}, {"margin", o.margin}};
    t.what = "a " + std::to_string(o.cols) + "x" + std::to_string(o.rows) + " chessboard";
    t.texture = std::move(board);
  }
  t.pose_bounds = t.texture->bounds();
  return t;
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
  const Target target = makeTarget(o);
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
    for (const Pose& p : calibrationViewPoses(cam, target.pose_bounds, o.random, vo)) {
      poses.push_back(p * target.view_T_target);
    }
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
    const cv::Mat img = renderPlanarTarget(cam, *target.texture, poses[i], ro);
    RenderTruth truth = computeRenderTruth(renderedCamera(cam, ro), poses[i], target.points, target.ids, target.face);
    truth.options = ro;
    truth.image_file = name(i) + ".png";
    truth.target = target.description;
    bool all = true;
    for (const auto& p : truth.points) all = all && p.visible;
    visible_views += all;
    writeImage(fs::path(o.output_dir) / truth.image_file, img, policy);
    writeRenderTruth(fs::path(o.output_dir) / (name(i) + ".json"), truth, policy);
    armcal::cli::printProgress("rendering", i + 1, poses.size(), truth.image_file);
  }
  std::cout << "rendered " << poses.size() << " view(s) of " << target.what << " into " << o.output_dir << "; "
            << visible_views << " show every " << (o.pattern == "map" ? "marker corner" : "corner") << "\n";
  return 0;
}

const bool registered = armcal::cli::registerCommand(
    "render", "Render views of a chessboard, ChArUco board or marker map with exact truth (PNG + JSON)",
    [](CLI::App& app) -> armcal::cli::Runner {
      auto o = std::make_shared<Options>();
      app.footer(
          "Examples:\n"
          "  armcal render --random 24 --distance 1.0 1.5 --blur 1.2 --noise 2 -o views/   # paper camera\n"
          "  armcal render --camera camera.yaml --pose 0,0,0,-0.05,-0.07,1.2 -o views/\n"
          "  armcal render --deg --pose 20,-10,5,-0.05,-0.07,1.2 --cols 9 --rows 6 --square 0.025 -o views/\n"
          "  armcal render --pattern charuco --squares-x 5 --squares-y 7 --square 0.04 --marker 0.02 \\\n"
          "                --random 20 --distance 1.3 1.8 -o charuco/\n"
          "  armcal render --pattern map --map paper_a --random 12 --distance 1.4 2.0 -o shots/   # map photographs\n"
          "--pose is cam_T_target as roll,pitch,yaw (radians, or degrees with --deg; R = Rz(yaw)Ry(pitch)Rx(roll))\n"
          "and x,y,z (metres) of the target frame in the camera frame: the chessboard's first inner corner, the\n"
          "ChArUco board's outer corner beside marker 0 (OpenCV's board frame), the map's origin (map frame, z\n"
          "toward the viewer). --random N draws N poses a careful user would take (tilted, spread over the\n"
          "field, the whole sheet in view). A map is rendered on the sheet `armcal simulate` uses (an A4\n"
          "sheet around a map that fits one); 3-D maps are refused.\n"
          "Each view_NNN.png comes with view_NNN.json (docs/formats/render_truth.md): camera, pose and every\n"
          "corner's exact pixel (integer coordinates are pixel centres) and visibility: chessboard and ChArUco\n"
          "inner corners (OpenCV's ids), or every marker's 4 corners (id = marker id * 4 + corner).\n\n" +
          armcal::cli::imageFormationHelp());
      app.add_option("--camera", o->camera, "Camera file (default: --preset paper)");
      app.add_option("--preset", o->preset, "Built-in camera: paper")->capture_default_str();
      app.add_option("--pattern", o->pattern,
                     "What to render: chessboard, charuco (a ChArUco board) or map (a flat marker map)")
          ->check(CLI::IsMember({"chessboard", "charuco", "map"}))
          ->capture_default_str();
      auto* cols_opt = app.add_option("--cols", o->cols, "Inner corners per row")
                           ->check(armcal::cli::inRange(armcal::NumberRange::count(2, 1000)))
                           ->capture_default_str();
      auto* rows_opt = app.add_option("--rows", o->rows, "Inner corners per column")
                           ->check(armcal::cli::inRange(armcal::NumberRange::count(2, 1000)))
                           ->capture_default_str();
      auto* sx_opt = app.add_option("--squares-x", o->squares_x, "ChArUco: squares along x")
                         ->check(armcal::cli::inRange(armcal::NumberRange::count(2, 1000)));
      auto* sy_opt = app.add_option("--squares-y", o->squares_y, "ChArUco: squares along y")
                         ->check(armcal::cli::inRange(armcal::NumberRange::count(2, 1000)));
      auto* square_opt =
          app.add_option("--square", o->square, "Square side, metres (chessboard, ChArUco)")
              ->check(armcal::cli::metresInRange("--square", armcal::NumberRange::positive("m").upTo(10), 0.5))
              ->capture_default_str();
      auto* marker_opt =
          app.add_option("--marker", o->marker, "ChArUco: marker side, metres (< --square)")
              ->check(armcal::cli::metresInRange("--marker", armcal::NumberRange::positive("m").upTo(10), 0.5));
      auto* dict_opt =
          app.add_option("--dictionary", o->dictionary, "ChArUco: ArUco dictionary (OpenCV name or custom file)")
              ->capture_default_str();
      auto* map_opt = app.add_option(
          "--map", o->map,
          "Map: marker map file or preset (paper_a, paper_b, paper_c); its sheet as armcal simulate prints it");
      auto* margin_opt = app.add_option("--margin", o->margin, "White margin, metres (chessboard, ChArUco)")
                             ->check(armcal::cli::inRange(armcal::NumberRange::between(0, 10, "m")))
                             ->capture_default_str();
      app.add_option("--pose", o->poses, "cam_T_target: roll,pitch,yaw,x,y,z (repeatable)");
      app.add_flag("--deg", o->deg, "--pose angles are in degrees");
      app.add_option("--random", o->random, "Add N random calibration poses")
          ->check(armcal::cli::inRange(armcal::NumberRange::count(0, 100000)));
      app.add_option("--distance", o->distance, "Distance range of --random, metres (MIN MAX)")
          ->check(armcal::cli::inRange(armcal::NumberRange::positive("m").upTo(1000)))
          ->expected(2);
      app.add_option("--seed", o->seed, "Seed of --random poses")->capture_default_str();
      app.add_option("--blur", o->render.blur_sigma_px, "Optical blur, Gaussian sigma in px")
          ->check(armcal::cli::inRange(armcal::NumberRange::between(0, 50, "px")))
          ->capture_default_str();
      app.add_option("--noise", o->render.noise_sigma, "Sensor noise, Gaussian sigma in grey levels")
          ->check(armcal::cli::inRange(armcal::NumberRange::between(0, 255, "grey levels")))
          ->capture_default_str();
      app.add_option("--noise-seed", o->render.noise_seed, "Seed of the noise (view i uses seed + i)")
          ->capture_default_str();
      app.add_option("--black", o->render.black_level, "Grey level of black ink")
          ->check(armcal::cli::inRange(armcal::NumberRange::between(0, 255, "grey levels")))
          ->capture_default_str();
      app.add_option("--white", o->render.white_level, "Grey level of white paper")
          ->check(armcal::cli::inRange(armcal::NumberRange::between(0, 255, "grey levels")))
          ->capture_default_str();
      app.add_option("--background", o->render.background, "Grey level outside the sheet")
          ->check(armcal::cli::inRange(armcal::NumberRange::between(0, 255, "grey levels")))
          ->capture_default_str();
      app.add_option("--edge-samples", o->render.edge_samples, "N of the NxN supersampling at edges")
          ->check(armcal::cli::inRange(armcal::NumberRange::count(1, 64)))
          ->capture_default_str();
      armcal::cli::addImageFormationOptions(app, o->formation);
      app.add_option("-o,--output", o->output_dir, "Output directory (created when missing)")->required();
      app.add_flag("--force", o->force, "Overwrite existing output files");
      return [o, cols_opt, rows_opt, sx_opt, sy_opt, square_opt, marker_opt, dict_opt, map_opt, margin_opt]() {
        // An option of another pattern is a mistake (a --map without --pattern map would render a chessboard).
        const std::vector<std::pair<CLI::Option*, std::string>> owner = {
            {cols_opt, "chessboard"},
            {rows_opt, "chessboard"},
            {sx_opt, "charuco"},
            {sy_opt, "charuco"},
            {marker_opt, "charuco"},
            {dict_opt, "charuco"},
            {map_opt, "map"},
            {square_opt, o->pattern == "map" ? "chessboard or charuco" : o->pattern},
            {margin_opt, o->pattern == "map" ? "chessboard or charuco" : o->pattern}};
        for (const auto& [opt, pattern] : owner) {
          if (opt->count() > 0 && pattern.find(o->pattern) == std::string::npos) {
            throw armcal::InputError(opt->get_name() + ": applies to --pattern " + pattern + " (this is --pattern " +
                                     o->pattern + ")");
          }
        }
        if (o->pattern == "map" && o->map.empty())
          throw armcal::InputError("--pattern map needs --map FILE or a preset name");
        return run(*o);
      };
    },
    15);

}  // namespace
