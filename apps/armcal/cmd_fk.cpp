// `armcal fk`: forward kinematics of a DH arm — HTM, position and roll/pitch/yaw of the ee.
#include <iostream>
#include <memory>

#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/report/kinematics_report.hpp"
#include "command.hpp"
#include "json_output.hpp"
#include "robot_args.hpp"

namespace {

struct Options {
  std::string robot = "phantomx_reactor";
  std::string base, tip;
  std::vector<double> q;
  bool deg = false;
  std::string json;
  bool force = false;
  bool frames = false;
  bool allow_outside = false;
};

int run(const Options& o) {
  using namespace armcal;
  using namespace armcal::cli;
  const Overwrite policy = o.force ? Overwrite::kAllow : Overwrite::kRefuse;
  checkJsonOutput(o.json, policy);
  const RobotModel arm = robotModelByName(o.robot, o.base, o.tip);
  const Eigen::VectorXd q = jointVectorFromCli(arm, o.q, o.deg, "joint values");
  enforceLimits(arm, q, o.allow_outside, "fk", "joint values");
  RobotData data(arm);
  const Pose base_T_ee = forwardKinematics(arm, data, q);
  std::cout << "robot " << robotDescription(arm) << "\n\n";
  std::cout << fkTransformTable(base_T_ee).toText() << "\n"
            << fkFramesTable(arm, data, base_T_ee, o.deg, o.frames).toText();
  writeJsonOutput(o.json, fkJson(arm, q, data, base_T_ee), policy);
  return 0;
}

const bool registered = armcal::cli::registerCommand(
    "fk", "Forward kinematics: the ee pose (HTM, position, roll/pitch/yaw) for joint values",
    [](CLI::App& app) -> armcal::cli::Runner {
      auto o = std::make_shared<Options>();
      app.footer(
          "Computes base_T_ee = base_T_0 * 0_T_1(q1) ... (n-1)_T_n(qn) with the robot's DH table\n"
          "(standard DH: Rz(theta) Tz(b) Tx(a) Rx(alpha), theta = q + theta_offset) and prints the\n"
          "homogeneous transform, the position [m] and roll/pitch/yaw (R = Rz(yaw) Ry(pitch) Rx(roll)).\n"
          "A URDF robot's chain (--base to --tip) is origin_i * motion(q_i about/along axis_i) per joint,\n"
          "fixed joints folded in (docs/formats/urdf.md).\n"
          "Joint values are radians (metres for prismatic joints), or degrees with --deg.\n"
          "Joint limits: values outside the robot's limits are refused (exit 2) unless\n"
          "--allow-outside-limits, which computes anyway and warns on stderr.\n\n"
          "Examples:\n"
          "  armcal fk --robot phantomx_reactor --deg 0 0 0 0 0\n"
          "  armcal fk --robot phantomx_reactor --deg -- -70.14 0.59 90 -0.59 -150   # '--' before negative values\n"
          "  armcal fk --robot my_arm.yaml --frames --json - 0.1 0.2 0.3 0.4 0.5   # JSON on stdout, tables on stderr\n"
          "  armcal fk --robot ur5e.urdf --base base_link --tip tool0 --deg 0 -90 90 0 90 0\n"
          "Exit codes: 0 ok, 2 bad input (wrong number of joints, NaN, outside limits, bad robot file).\n"
          "JSON output: docs/kinematics.md (format armcal.fk, version 1).");
      app.add_option("--robot", o->robot, armcal::cli::robotOptionHelp())->capture_default_str();
      armcal::cli::addChainOptions(app, o->base, o->tip);
      app.add_option("q", o->q, "Joint values q1 ... qn")->required()->expected(-1)->allow_extra_args();
      app.add_flag("--deg", o->deg, "Joint values and printed angles in degrees");
      app.add_flag("--frames", o->frames, "Also print every intermediate DH frame");
      armcal::cli::addJsonOption(app, o->json, "Write the result as JSON (format armcal.fk)");
      app.add_flag("--force", o->force, "Overwrite an existing --json file");
      app.add_flag("--allow-outside-limits", o->allow_outside,
                   "Compute even when a joint is outside its limits (warns)");
      return [o]() { return run(*o); };
    },
    40);

}  // namespace
