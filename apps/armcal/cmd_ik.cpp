// `armcal ik`: inverse kinematics — every closed-form solution (Reactor-class arms) with its FK
// error, like the paper's Table 5, or the numeric solution for any other DH chain.
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/kinematics/inverse_kinematics.hpp"
#include "armcal/report/kinematics_report.hpp"
#include "command.hpp"
#include "json_output.hpp"
#include "option_checks.hpp"
#include "renamed_option.hpp"
#include "robot_args.hpp"

namespace {

struct Options {
  std::string robot = "phantomx_reactor";
  std::string base, tip;
  std::vector<double> position, approach, htm, current;
  double roll = 0;
  bool has_roll = false;
  bool deg = false;
  std::string json;
  bool force = false;
  bool numeric = false;
  bool refine_idealised = false;
  bool all = false;
  bool allow_outside = false;
  std::string prefer = "nearest";
  double tolerance = armcal::kIkDefaultToleranceM;
  double angle_tolerance_deg = armcal::kIkDefaultAngleToleranceDeg;
  std::uint64_t seed = 1;
};

std::string fmtG(double v, int prec = 3) {
  std::ostringstream s;
  s << std::setprecision(prec) << v;
  return s.str();
}

int run(const Options& o, bool roll_given) {
  using namespace armcal;
  using namespace armcal::cli;
  const Overwrite policy = o.force ? Overwrite::kAllow : Overwrite::kRefuse;
  checkJsonOutput(o.json, policy);
  const RobotModel arm = robotModelByName(o.robot, o.base, o.tip);
  const int n = arm.dof();
  if (!(o.tolerance > 0) || !(o.angle_tolerance_deg > 0))
    throw InputError("--tolerance and --angle-tolerance-deg must be > 0");

  // The target.
  IkPoseTarget target;
  if (!o.htm.empty()) {
    if (!o.position.empty() || !o.approach.empty() || roll_given) {
      throw InputError("give either --htm or --position/--approach [--roll], not both");
    }
    target = IkPoseTarget::fromPose(poseFromRowMajor(o.htm, "--htm"));
  } else {
    if (o.position.size() != 3) throw InputError("--position: expected 3 numbers x y z [m] (or give --htm)");
    const Eigen::Vector3d p(o.position[0], o.position[1], o.position[2]);
    if (!p.allFinite()) throw InputError("--position: values must be finite");
    if (o.approach.size() != 3) throw InputError("--approach: expected 3 numbers ax ay az (the ee z axis)");
    const Eigen::Vector3d a(o.approach[0], o.approach[1], o.approach[2]);
    if (!a.allFinite() || a.norm() < 1e-12) throw InputError("--approach: expected a finite non-zero direction");
    if (roll_given) {
      if (!std::isfinite(o.roll)) throw InputError("--roll: must be finite");
      target = IkPoseTarget::fromPositionApproachRoll(p, a, o.roll * (o.deg ? kRadPerDeg : 1.0));
    } else {
      target = IkPoseTarget::fromPositionApproach(p, a);
    }
  }
  Eigen::VectorXd q_current = Eigen::VectorXd::Zero(n);
  if (!o.current.empty()) q_current = jointVectorFromCli(arm, o.current, o.deg, "--current");
  IkPreference pref = IkPreference::kNearest;
  if (o.prefer == "low-elbow")
    pref = IkPreference::kLowElbow;
  else if (o.prefer != "nearest")
    throw InputError("--prefer: expected 'nearest' or 'low-elbow', got '" + o.prefer + "'");

  if (o.numeric && o.refine_idealised) throw InputError("give either --numeric or --refine-idealised, not both");
  IkOptions ik_options;
  ik_options.force_numeric = o.numeric;
  ik_options.seed = o.seed;
  ik_options.respect_limits = !o.allow_outside;
  ik_options.refine_idealised = o.refine_idealised;
  const IkResult ik = solveIk(arm, target, q_current, ik_options);
  const std::vector<IkSolution>& sols = ik.solutions;
  const double pos_res = ik.position_residual, ang_res = ik.angle_residual;
  const bool numeric_converged = ik.converged;
  IkReport report = makeIkReport(arm, target, ik, q_current, pref, o.tolerance, o.angle_tolerance_deg);
  report.show_other_branch = o.all;
  report.deg = o.deg;
  const bool reachable = report.reachable;
  const int preferred_in_limits = report.preferred >= 0 && sols[report.preferred].within_limits ? report.preferred : -1;
  std::cout << ikSolutionsTable(report).toText();
  if (!numeric_converged) {
    throw NotConvergedError(std::string(ik.method == IkMethod::kNumeric
                                            ? "numeric IK did not converge"
                                            : "no refined branch of the idealisation came within 5 mm") +
                            ": closest pose found is " + fmtG(pos_res) + " m and " + fmtG(ang_res / kRadPerDeg) +
                            " deg away (the target may be unreachable)");
  }
  if (!reachable) {
    throw UnreachableError("unreachable: closest pose is " + fmtG(pos_res) + " m and " + fmtG(ang_res / kRadPerDeg) +
                           " deg away (tolerances " + fmtG(o.tolerance) + " m, " + fmtG(o.angle_tolerance_deg) +
                           " deg)");
  }
  if (preferred_in_limits < 0 && !o.allow_outside) {
    throw UnreachableError("unreachable within the joint limits: every solution has a joint outside its limits (" +
                           describeLimitViolations(arm, sols.empty() ? q_current : sols[0].q) +
                           "); pass --allow-outside-limits to accept");
  }
  writeJsonOutput(o.json, ikJson(report), policy);  // only when the command succeeds, as every output
  return 0;
}

const bool registered = armcal::cli::registerCommand(
    "ik", "Inverse kinematics: every solution for an ee pose, with FK errors (paper Table 5)",
    [](CLI::App& app) -> armcal::cli::Runner {
      auto o = std::make_shared<Options>();
      app.footer(
          "Target: --position x y z [m] and --approach ax ay az (the ee z axis, base frame); optionally\n"
          "--roll r about the approach, measured from x0 = normalise(base z x approach) (base x if the\n"
          "approach is vertical). Without --roll the target is 5-D and q5 is taken from --current.\n"
          "Or --htm with the 16 numbers of base_T_ee (row-major, metres).\n\n"
          "Reactor-class arms (5 revolute joints, alpha1 = +-90, alpha2 = alpha3 = 0, a4 = 0, alpha4 = +-90,\n"
          "e.g. phantomx_reactor) are solved in closed form: every solution (up to 4: shoulder front/back\n"
          "x elbow up/down) is printed with its FK error. A 5-DOF arm cannot take an arbitrary 6-D pose:\n"
          "then the solutions of the closest reachable pose are printed (position kept, approach projected\n"
          "onto the arm's plane, best roll) with the residual; if the residual exceeds --tolerance /\n"
          "--angle-tolerance-deg the command fails with exit 4 ('unreachable: closest pose is ... away').\n"
          "Other arms (or --numeric) use Levenberg-Marquardt with seeded random restarts (exit 5 if it\n"
          "does not converge). An arm only near the class (e.g. a calibrated model, robot_calibrated.yaml)\n"
          "with --refine-idealised: every closed-form solution of its idealisation (twists snapped to\n"
          "multiples of 90 deg, a4 = 0; both shoulder roots) refined on the arm itself, every branch that\n"
          "comes within 5 mm listed (what `armcal run`'s ik stage does; exit 5 if none does). Solutions\n"
          "outside the joint limits are listed but not preferred; if none is inside, exit 4 unless\n"
          "--allow-outside-limits.\n\n"
          "Examples:\n"
          "  # the paper's Table 5 target, 5-D (roll free):\n"
          "  armcal ik --robot phantomx_reactor --deg --position 0.0334 -0.1908 0.1834 --approach 0.33983 -0.94049 0\n"
          "  # ... with the roll of the paper's solution 3 (q5 = -180 deg is outside the AX-12's +-150 deg):\n"
          "  armcal ik --robot phantomx_reactor --deg --position 0.0334 -0.1908 0.1834 --approach 0.33983 -0.94049 0 "
          "\\\n"
          "            --roll -90 --allow-outside-limits --all\n"
          "  armcal ik --robot arm.yaml --htm 1 0 0 0.2  0 1 0 0  0 0 1 0.1  0 0 0 1 --json -   # JSON on stdout\n"
          "Exit codes: 0 ok, 2 bad input, 4 unreachable, 5 numeric solver did not converge.\n"
          "JSON output: docs/kinematics.md (format armcal.ik, version 1).");
      app.add_option("--robot", o->robot, armcal::cli::robotOptionHelp())->capture_default_str();
      armcal::cli::addChainOptions(app, o->base, o->tip);
      app.add_option("--position", o->position, "Target ee position x y z [m], base frame")
          ->expected(3)
          ->allow_extra_args(false);
      app.add_option("--approach", o->approach, "Target approach axis (ee z) ax ay az, base frame")
          ->expected(3)
          ->allow_extra_args(false);
      CLI::Option* roll = app.add_option("--roll", o->roll, "Roll about the approach (rad, or deg with --deg)")
                              ->check(armcal::cli::inRange(armcal::NumberRange::finite()));
      app.add_option("--htm", o->htm, "Target base_T_ee: 16 numbers, row-major")->expected(16)->allow_extra_args(false);
      app.add_option("--current", o->current, "Current configuration (for the preferred solution and a free q5)")
          ->expected(-1);
      app.add_option("--prefer", o->prefer,
                     "Preferred solution: nearest (to --current) or low-elbow (the paper's choice)")
          ->capture_default_str();
      app.add_option("--tolerance", o->tolerance, "Largest position residual accepted as reachable [m]")
          ->check(armcal::cli::inRange(armcal::NumberRange::positive("m").upTo(1)))
          ->capture_default_str();
      app.add_option("--angle-tolerance-deg", o->angle_tolerance_deg,
                     "Largest angle residual accepted as reachable, degrees (whatever --deg says)")
          ->check(armcal::cli::inRange(armcal::NumberRange::positive("deg").upTo(180)))
          ->capture_default_str();
      armcal::cli::addRenamedOption(app, "--angle-tolerance", "--angle-tolerance-deg",
                                    "an option named ...-deg is in degrees whatever --deg says; docs/cli.md");
      app.add_flag("--deg", o->deg, "Angles (--roll, --current, printed joints) in degrees");
      app.add_flag("--numeric", o->numeric, "Use the numeric solver even for Reactor-class arms");
      app.add_flag("--refine-idealised", o->refine_idealised,
                   "Arm near the Reactor class: every closed-form solution of its idealisation refined on it");
      app.add_flag("--all", o->all, "Also list the other shoulder root's configurations (they reach another pose)");
      app.add_flag("--allow-outside-limits", o->allow_outside, "Accept solutions outside the joint limits");
      app.add_option("--seed", o->seed, "Seed of the numeric solver's random restarts")->capture_default_str();
      armcal::cli::addJsonOption(app, o->json, "Write the solutions as JSON (format armcal.ik)");
      app.add_flag("--force", o->force, "Overwrite an existing --json file");
      return [o, roll]() { return run(*o, roll->count() > 0); };
    },
    41);

}  // namespace
