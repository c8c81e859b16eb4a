// `armcal plot-arm`: draw an arm in 3-D in one or more configurations (SVG or PNG, report/plot3d).
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/report/arm_plot.hpp"
#include "command.hpp"
#include "option_checks.hpp"
#include "renamed_option.hpp"
#include "robot_args.hpp"

namespace {

struct Options {
  std::string robot = "phantomx_reactor";
  std::string base, tip;
  std::vector<std::string> outputs;
  std::vector<std::string> qs;
  std::vector<double> target;
  bool deg = false;
  bool perspective = false;
  double azimuth_deg = 35;
  double elevation_deg = 25;
  int width = 480, height = 480;
  std::string title;
  bool force = false;
  bool allow_outside = false;
};

int run(const Options& o) {
  using namespace armcal;
  using namespace armcal::cli;
  const RobotModel arm = robotModelByName(o.robot, o.base, o.tip);
  if (o.qs.empty()) throw InputError("--q: give at least one configuration, e.g. --q \"0 0 0 0 0\"");
  const Overwrite policy = o.force ? Overwrite::kAllow : Overwrite::kRefuse;
  for (const std::string& out : o.outputs) {
    const std::string ext = std::filesystem::path(out).extension().string();
    if (ext != ".svg" && ext != ".png") throw InputError("-o " + out + ": expected a file ending in .svg or .png");
    checkWritable(out, policy);
  }
  std::vector<ArmPlotConfiguration> configs;
  for (std::size_t k = 0; k < o.qs.size(); ++k) {
    const std::string what = "--q #" + std::to_string(k + 1);
    const Eigen::VectorXd q = jointVectorFromCli(arm, parseNumberList(o.qs[k], what), o.deg, what);
    enforceLimits(arm, q, o.allow_outside, "plot-arm", what);
    std::ostringstream cap;
    cap << std::fixed << std::setprecision(o.deg ? 1 : 3) << "q = (";
    for (int i = 0; i < q.size(); ++i) cap << (i ? ", " : "") << jointForDisplay(arm, i, q[i], o.deg);
    const Eigen::Vector3d p = forwardKinematics(arm, q).translation();
    cap << ")" << (o.deg ? " deg" : "") << std::setprecision(3) << "  ee (" << p.x() << ", " << p.y() << ", " << p.z()
        << ") m";
    configs.push_back({q, cap.str()});
  }
  std::vector<Eigen::Vector3d> targets;
  if (!o.target.empty()) {
    if (o.target.size() != 3) throw InputError("--target: expected 3 numbers x y z [m]");
    targets.emplace_back(o.target[0], o.target[1], o.target[2]);
  }
  ArmPlotOptions opt;
  opt.view_azimuth = o.azimuth_deg * kRadPerDeg;
  opt.view_elevation = o.elevation_deg * kRadPerDeg;
  opt.perspective = o.perspective;
  opt.panel_width = o.width;
  opt.panel_height = o.height;
  opt.title = o.title.empty() ? arm.name : o.title;
  for (const std::string& out : o.outputs) {
    writeArmPlot(out, arm, configs, targets, opt, policy);
    std::cout << "wrote " << out << " (" << configs.size() << " configuration" << (configs.size() > 1 ? "s" : "")
              << ")\n";
  }
  return 0;
}

const bool registered = armcal::cli::registerCommand(
    "plot-arm", "Draw the arm in 3-D in one or more configurations (SVG/PNG), like the paper's Figs. 7-8",
    [](CLI::App& app) -> armcal::cli::Runner {
      auto o = std::make_shared<Options>();
      app.footer(
          "Draws each --q configuration in its own panel, side by side at a common scale: links (grey;\n"
          "for standard DH along the joint offset b, then along the link length a), joints (orange dots\n"
          "with their axis), frame triads (x red, y green, z blue) and the --target point (magenta x),\n"
          "seen from --azimuth-deg/--elevation-deg in orthographic or --perspective projection.\n"
          "The format follows the file name: .svg or .png (give -o twice for both).\n\n"
          "Examples:\n"
          "  # the paper's Fig. 8: the two true solutions of the Table 5 target\n"
          "  armcal plot-arm --robot phantomx_reactor --deg -o table5.svg -o table5.png \\\n"
          "      --q \"-70.14 0.59 90 -0.59 -180\" --q \"-70.14 90.59 -90 89.41 -180\" \\\n"
          "      --target 0.0334 -0.1908 0.1834 --allow-outside-limits\n"
          "  armcal plot-arm --robot arm.yaml -o home.png --q \"0 0 0 0 0\" --perspective --azimuth-deg 60\n"
          "Outputs are never overwritten without --force. Exit codes: 0 ok, 2 bad input.");
      app.add_option("--robot", o->robot, armcal::cli::robotOptionHelp())->capture_default_str();
      armcal::cli::addChainOptions(app, o->base, o->tip);
      app.add_option("-o,--output", o->outputs, "Output file (.svg or .png); repeat for several")->required();
      app.add_option("--q", o->qs,
                     "A configuration: n joint values in quotes, e.g. --q \"0 0 0 0 0\"; repeat for panels")
          ->required();
      app.add_option("--target", o->target, "A target point x y z [m] to mark")->expected(3);
      app.add_flag("--deg", o->deg, "Joint values in degrees");
      app.add_flag("--perspective", o->perspective, "Perspective projection (default orthographic)");
      app.add_option("--azimuth-deg", o->azimuth_deg, "View azimuth about base z, degrees (whatever --deg says)")
          ->check(armcal::cli::inRange(armcal::NumberRange::finite("deg")))
          ->capture_default_str();
      app.add_option("--elevation-deg", o->elevation_deg,
                     "View elevation above the base xy plane, degrees (whatever --deg says)")
          ->check(armcal::cli::inRange(armcal::NumberRange::between(-90, 90, "deg")))
          ->capture_default_str();
      for (const char* name : {"azimuth", "elevation"}) {
        armcal::cli::addRenamedOption(app, std::string("--") + name, std::string("--") + name + "-deg",
                                      "an option named ...-deg is in degrees whatever --deg says; docs/cli.md");
      }
      app.add_option("--width", o->width, "Panel width [px]")
          ->check(armcal::cli::inRange(armcal::NumberRange::count(16, 20000)))
          ->capture_default_str();
      app.add_option("--height", o->height, "Panel height [px]")
          ->check(armcal::cli::inRange(armcal::NumberRange::count(16, 20000)))
          ->capture_default_str();
      app.add_option("--title", o->title, "Title (default: the robot name)");
      app.add_flag("--allow-outside-limits", o->allow_outside, "Draw configurations outside the joint limits (warns)");
      app.add_flag("--force", o->force, "Overwrite existing outputs");
      return [o]() { return run(*o); };
    },
    42);

}  // namespace
