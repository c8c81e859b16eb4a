// `armcal robot export`: a robot (preset, robot YAML or a URDF's chain) written as a URDF and/or
// as robot YAML (docs/formats/urdf.md, docs/formats/robot_model.md).
#include <filesystem>
#include <iostream>
#include <memory>

#include "armcal/core/error.hpp"
#include "armcal/kinematics/robot_model.hpp"
#include "armcal/kinematics/urdf_robot.hpp"
#include "command.hpp"
#include "entry_checks.hpp"
#include "robot_args.hpp"

namespace {

struct Options {
  std::string robot, base, tip, urdf, yaml;
  bool force = false;
};

int runExport(const Options& o) {
  using namespace armcal;
  if (o.urdf.empty() && o.yaml.empty()) throw InputError("give --urdf FILE and/or --yaml FILE (what to write)");
  std::error_code ec;
  if (std::filesystem::is_regular_file(o.robot, ec)) cli::requireInputFiles(std::vector<std::string>{o.robot});
  cli::requireDistinctOutputs({o.urdf, o.yaml});
  const Overwrite policy = o.force ? Overwrite::kAllow : Overwrite::kRefuse;
  for (const std::string& out : {o.urdf, o.yaml}) {
    if (!out.empty()) checkWritable(out, policy);
  }
  const RobotModel m = robotModelByName(o.robot, o.base, o.tip);
  if (!o.urdf.empty()) saveUrdf(o.urdf, m, policy);
  if (!o.yaml.empty()) saveRobotModel(o.yaml, m, policy);
  std::cout << "robot " << m.name << " (" << m.dof() << " joints, " << (m.isDh() ? "DH" : "joint origins") << ")";
  if (!o.urdf.empty()) std::cout << " -> " << o.urdf << " (URDF, base_link .. ee_link)";
  if (!o.yaml.empty()) std::cout << " -> " << o.yaml << " (robot YAML)";
  std::cout << "\n";
  if (!o.urdf.empty() && !m.ee_T_tool.isApprox(Pose::Identity())) {
    std::cerr << "armcal robot export: note: the robot's ee_T_tool is not part of the URDF (its ee is ee_link)\n";
  }
  return 0;
}

const bool registered = armcal::cli::registerCommand(
    "robot", "Convert robots: a DH robot or a URDF's chain written as URDF and/or robot YAML",
    [](CLI::App& app) -> armcal::cli::Runner {
      auto o = std::make_shared<Options>();
      app.require_subcommand(1);
      app.footer(
          "armcal robot export --robot ROBOT [--base LINK --tip LINK] [--urdf OUT.urdf] [--yaml OUT.yaml] [--force]\n"
          "  Writes the robot as a URDF (links base_link, link_1 .. link_n, ee_link; joint i's origin is the\n"
          "  constant part of DH row i-1, its axis z; the DH table's last row is the fixed joint\n"
          "  ee_fixed_joint; base_T_0 is folded into the first origin; ee_T_tool is not written) and/or as\n"
          "  robot YAML (a URDF's chain as convention joint_origins, format version 2). The URDF read back\n"
          "  gives the DH forward kinematics to round-off (docs/formats/urdf.md).\n\n"
          "Examples:\n"
          "  armcal robot export --robot ur5e --urdf ur5e.urdf\n"
          "  armcal robot export --robot phantomx_reactor --urdf reactor.urdf --yaml reactor.yaml\n"
          "  armcal robot export --robot arm.urdf --base base_link --tip tool0 --yaml arm_chain.yaml\n"
          "Exit codes: 0 ok, 2 bad input (unknown robot, bad file, output exists without --force).");
      CLI::App* exp = app.add_subcommand("export", "Write a robot as URDF and/or robot YAML");
      exp->add_option("--robot", o->robot, armcal::cli::robotOptionHelp())->required();
      armcal::cli::addChainOptions(*exp, o->base, o->tip);
      exp->add_option("--urdf", o->urdf, "URDF file to write");
      exp->add_option("--yaml", o->yaml, "Robot YAML file to write (docs/formats/robot_model.md)");
      exp->add_flag("--force", o->force, "Overwrite existing outputs");
      return [o, exp]() {
        if (exp->parsed()) return runExport(*o);
        throw armcal::InputError("expected a subcommand: export");
      };
    },
    43);

}  // namespace
