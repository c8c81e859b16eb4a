// python/src/bind_kinematics.cpp — armcal's kinematics module in Python: robot models (files,
// presets), forward kinematics, the geometric Jacobian and inverse kinematics with every solution.
#include <optional>

#include "armcal/core/error.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/kinematics/inverse_kinematics.hpp"
#include "armcal/kinematics/robot_model.hpp"
#include "armcal/kinematics/urdf_robot.hpp"
#include "convert.hpp"

namespace armcal::py {

namespace {

IkPoseTarget targetOf(const std::optional<Pose>& pose, const std::optional<Eigen::Vector3d>& position,
                      const std::optional<Eigen::Vector3d>& approach, const std::optional<double>& roll) {
  if (pose) {
    if (position || approach || roll) throw InputError("ik: give either target (a 4×4 pose) or position + approach [+ roll], not both");
    return IkPoseTarget::fromPose(*pose);
  }
  if (!position || !approach) throw InputError("ik: give target (a 4×4 pose) or position and approach (3 values each)");
  return roll ? IkPoseTarget::fromPositionApproachRoll(*position, *approach, *roll)
              : IkPoseTarget::fromPositionApproach(*position, *approach);
}

// armcal.ik: the library's one closed-form-or-numeric choice (inverse_kinematics.hpp), as `armcal ik`.
IkResult solveIkFromPython(const RobotModel& arm, const IkPoseTarget& target, const Eigen::VectorXd& q_reference,
                           bool numeric, std::uint64_t seed, bool respect_limits, bool refine_idealised) {
  const Eigen::VectorXd q_ref = q_reference.size() ? q_reference : Eigen::VectorXd::Zero(arm.dof());
  checkJointVector(arm, q_ref, "q_reference");
  IkOptions options;
  options.force_numeric = numeric;
  options.seed = seed;
  options.respect_limits = respect_limits;
  options.refine_idealised = refine_idealised;
  return solveIk(arm, target, q_ref, options);
}

}  // namespace

void bindKinematics(pyb::module_& m) {
  using namespace pybind11::literals;

  pyb::enum_<JointType>(m, "JointType", "Kind of a joint: rotation about its z axis, or translation along it.")
      .value("revolute", JointType::kRevolute)
      .value("prismatic", JointType::kPrismatic);
  pyb::enum_<DhConvention>(m, "DhConvention", "Denavit–Hartenberg convention of a model.")
      .value("standard", DhConvention::kStandard)
      .value("modified", DhConvention::kModified)
      .value("joint_origins", DhConvention::kJointOrigins);

  pyb::class_<DhJoint>(m, "DhJoint", "One row of the DH table, in SI units (metres, radians).")
      .def(pyb::init<>())
      .def_readwrite("name", &DhJoint::name, "Joint name, e.g. \"q1\".")
      .def_readwrite("type", &DhJoint::type, "Revolute (q adds to θ) or prismatic (q adds to b).")
      .def_readwrite("theta_offset", &DhJoint::theta_offset, "θ offset, rad.")
      .def_readwrite("b", &DhJoint::b, "Joint offset b along z, m.")
      .def_readwrite("a", &DhJoint::a, "Link length a along x, m.")
      .def_readwrite("alpha", &DhJoint::alpha, "Twist α about x, rad.")
      .def_readwrite("q_min", &DhJoint::q_min, "Lower joint limit, rad or m.")
      .def_readwrite("q_max", &DhJoint::q_max, "Upper joint limit, rad or m.")
      .def_readwrite("origin", &DhJoint::origin,
                     "joint_origins only: joint frame i in frame i−1 at q = 0 (the URDF joint's <origin>), 4×4.")
      .def_readwrite("axis", &DhJoint::axis, "joint_origins only: unit joint axis in joint frame i (the URDF <axis>).");

  pyb::class_<IkSolution>(m, "IkSolution", "One inverse-kinematics configuration and how well it reaches the requested target.")
      .def_readonly("q", &IkSolution::q, "Joint values, rad.")
      .def_readonly("position_error", &IkSolution::position_error, "|FK(q) position − requested position|, m.")
      .def_readonly("angle_error", &IkSolution::angle_error, "Rotation angle FK(q) vs requested, rad (approach angle for 5-D).")
      .def_readonly("within_limits", &IkSolution::within_limits, "All joints inside [q_min, q_max].")
      .def_readonly("shoulder_front", &IkSolution::shoulder_front, "θ1 from the first root (\"front\").")
      .def_readonly("elbow_up", &IkSolution::elbow_up, "Elbow above the shoulder–wrist line.")
      .def_readonly("elbow_height", &IkSolution::elbow_height, "z of the elbow in the base frame, m.")
      .def_property_readonly("branch", [](const IkSolution& s) { return branchName(s); }, "\"shoulder front, elbow up\" etc.");
  pyb::class_<IkResult>(m, "IkResult", "Every inverse-kinematics configuration of one target.")
      .def_property_readonly("method",
                             [](const IkResult& r) {
                               return std::string(r.method == IkMethod::kClosedForm ? "closed form"
                                                  : r.method == IkMethod::kNumeric  ? "numeric"
                                                                                    : "refined closed form");
                             },
                             "\"closed form\" (Reactor-class arms), \"refined closed form\" (refine_idealised: the "
                             "idealisation's closed form refined on the arm) or \"numeric\".")
      .def_readonly("solutions", &IkResult::solutions, "Configurations reaching the closest reachable target (up to 4 in closed form).")
      .def_readonly("other_branch", &IkResult::other_branch, "Closed form: the other θ1 root's configurations, which reach a different pose.")
      .def_readonly("reached", &IkResult::reached, "The pose the solutions reach (4×4).")
      .def_readonly("position_residual", &IkResult::position_residual, "|reached − requested| position, m.")
      .def_readonly("angle_residual", &IkResult::angle_residual, "Rotation (or approach) angle reached vs requested, rad.")
      .def_readonly("converged", &IkResult::converged, "Numeric IK converged (True for the closed form).")
      .def("reachable", [](const IkResult& r, double pt, double at) { return r.position_residual <= pt && r.angle_residual <= at; },
           "position_tol"_a = 1e-9, "angle_tol"_a = 1e-9, "Residuals within the tolerances (m, rad).");

  pyb::class_<RobotModel>(m, "RobotModel", "A serial arm described by its Denavit–Hartenberg table (SI units), base_T_0 and ee_T_tool.")
      .def(pyb::init<>())
      .def_readwrite("name", &RobotModel::name, "Model name.")
      .def_readwrite("convention", &RobotModel::convention, "DH convention of joints.")
      .def_readwrite("joints", &RobotModel::joints, "DH rows, joint 1..n (assign a whole list to change it).")
      .def_readwrite("base_T_0", &RobotModel::base_T_0, "Frame 0 of the DH table in the robot base frame (4×4).")
      .def_readwrite("ee_T_tool", &RobotModel::ee_T_tool, "Tool in the last DH frame (4×4).")
      .def_readwrite("note", &RobotModel::note, "Free text kept through load/save.")
      .def_readwrite("n_T_ee", &RobotModel::n_T_ee, "joint_origins only: the ee in the last joint frame (4×4).")
      .def("is_dh", &RobotModel::isDh, "True for a DH table (standard or modified), False for joint origins (URDF).")
      .def_property_readonly("dof", &RobotModel::dof, "Number of joints n.")
      .def("dh_parameters", &RobotModel::dhParameters, "DH parameters packed 4 per joint: θ offset, b, a, α.")
      .def("set_dh_parameters", [](RobotModel& r, const std::vector<double>& p) {
             if (p.size() != 4 * r.joints.size())
               throw InputError("set_dh_parameters: expected " + std::to_string(4 * r.joints.size()) + " values, got " + std::to_string(p.size()));
             r.setDhParameters(p);
           }, "packed"_a, "Sets the DH parameters from the packed layout of dh_parameters().")
      .def("validate", &RobotModel::validate, "where"_a = "robot model", "InputError naming `where` when the model is unusable.")
      .def("fk", [](const RobotModel& r, const Eigen::VectorXd& q) { return forwardKinematics(r, q); }, "q"_a,
           "base_T_ee(q) (4×4). InputError when q has the wrong size or a non-finite entry; limits are not checked.")
      .def("fk_tool", [](const RobotModel& r, const Eigen::VectorXd& q) { return forwardKinematicsTool(r, q); }, "q"_a,
           "base_T_tool(q) = base_T_ee(q) · ee_T_tool (4×4).")
      .def("fk_frames", [](const RobotModel& r, const Eigen::VectorXd& q) {
             RobotData data(r);
             forwardKinematics(r, data, q);
             return data.base_T_frame;
           }, "q"_a, "base_T_i for i = 0..n (frame 0 is base_T_0, frame n the ee), a list of 4×4.")
      .def("jacobian", [](const RobotModel& r, const Eigen::VectorXd& q, const std::string& point) {
             if (point != "ee" && point != "tool") throw InputError("jacobian: point must be \"ee\" or \"tool\", got \"" + point + "\"");
             RobotData data(r);
             return Eigen::MatrixXd(geometricJacobian(r, data, q, point == "ee" ? JacobianPoint::kEe : JacobianPoint::kTool));
           }, "q"_a, "point"_a = "ee",
           "Geometric Jacobian (6×n, base frame, rows vx vy vz ωx ωy ωz) at q, for the ee origin or the tool point.")
      .def("ik", [](const RobotModel& r, const std::optional<Pose>& target, const std::optional<Eigen::Vector3d>& position,
                    const std::optional<Eigen::Vector3d>& approach, const std::optional<double>& roll,
                    const std::optional<Eigen::VectorXd>& q_reference, bool numeric, std::uint64_t seed, bool respect_limits,
                    bool refine_idealised) {
             return solveIkFromPython(r, targetOf(target, position, approach, roll), q_reference.value_or(Eigen::VectorXd()), numeric, seed,
                                      respect_limits, refine_idealised);
           },
           "target"_a = pyb::none(), pyb::kw_only(), "position"_a = pyb::none(), "approach"_a = pyb::none(), "roll"_a = pyb::none(),
           "q_reference"_a = pyb::none(), "numeric"_a = false, "seed"_a = 1, "respect_limits"_a = true,
           "refine_idealised"_a = false,
           "Every IK configuration of the ee for a 4×4 target pose, or a position + approach axis (5-D, roll free; "
           "with roll a 6-D target), base frame, metres. Reactor-class arms: the closed form, all branches "
           "(as `armcal ik`); an arm near the class (a calibrated model) with refine_idealised=True: every "
           "closed-form configuration of its idealisation refined on the arm (`armcal ik --refine-idealised`); "
           "other arms (or numeric=True): numeric IK from q_reference (seeded restarts).")
      .def("joints_outside_limits", &jointsOutsideLimits, "q"_a, "Indices of the joints of q outside [q_min, q_max].")
      .def("__repr__", [](const RobotModel& r) { return "RobotModel('" + r.name + "', " + std::to_string(r.dof()) + " joints)"; });

  m.def("phantomx_reactor", &phantomxReactor, "The PhantomX Reactor (5 revolute joints) of the paper's Table 4, standard DH.");
  m.def("robot_preset_names", &robotPresetNames, "Names accepted by robot_by_name (built-in presets).");
  m.def("robot_by_name", &robotModelByName, "name_or_path"_a, "base"_a = "", "tip"_a = "",
        "A preset by name, or else a robot file (robot YAML, or a URDF whose chain runs from link base to link tip).");
  m.def("ur5e", &ur5e, "The Universal Robots UR5e preset.");
  m.def("joint_origin_model", &jointOriginModel, "robot"_a,
        "The same arm in the joint-origin convention (what a URDF describes).");
  m.def("looks_like_urdf", &looksLikeUrdf, "path"_a, "True when the file is a URDF (XML) robot.");
  m.def("load_urdf", [](const std::filesystem::path& p, const std::string& base, const std::string& tip) {
          return loadUrdfRobot(p, base, tip);
        }, "path"_a, "base"_a = "", "tip"_a = "",
        "A URDF robot's chain from link `base` to link `tip` (defaults: the root and the single leaf).");
  m.def("robot_from_urdf", &robotModelFromUrdf, "xml"_a, "where"_a = "URDF", "base"_a = "", "tip"_a = "",
        "Parses URDF text into a robot model.");
  m.def("robot_urdf", &robotModelToUrdf, "robot"_a, "The model as URDF text (a DH model via joint_origin_model).");
  m.def("save_urdf", [](const std::filesystem::path& p, const RobotModel& r, bool overwrite) {
          saveUrdf(p, r, overwrite ? Overwrite::kAllow : Overwrite::kRefuse);
        }, "path"_a, "robot"_a, "overwrite"_a = false, "Writes the model as URDF atomically.");
  m.def("load_robot", [](const std::filesystem::path& p) { return loadRobotModel(p); }, "path"_a,
        "Loads a robot YAML file into SI; InputError naming the file and the field on any problem.");
  m.def("robot_from_yaml", &robotModelFromYaml, "text"_a, "where"_a = "robot YAML", "Parses robot YAML text.");
  m.def("robot_yaml", &robotModelToYaml, "robot"_a, "The model as robot YAML in its file units.");
  m.def("save_robot",
        [](const std::filesystem::path& p, const RobotModel& r, bool overwrite) {
          saveRobotModel(p, r, overwrite ? Overwrite::kAllow : Overwrite::kRefuse);
        },
        "path"_a, "robot"_a, "overwrite"_a = false, "Writes the robot YAML atomically.");
}

}  // namespace armcal::py
