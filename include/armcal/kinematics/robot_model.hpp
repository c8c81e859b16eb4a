// armcal/kinematics/robot_model.hpp — a serial arm: a Denavit–Hartenberg table or a chain of
// general joints (fixed origin transform + axis, the URDF model).
//
// A RobotModel is the const description of an arm (Pinocchio's "Model"): its convention, one
// DhJoint per joint (type, θ offset, b, a, α, limits — or, for the joint-origin convention, the
// joint's origin transform and axis), the base transform `base_T_0` and the tool transform
// `ee_T_tool`. Everything inside is SI (metres, radians). The per-query scratch space —
// the frames of one forward-kinematics evaluation and the Jacobian — lives in a separate RobotData
// (Pinocchio's "Data"), so one model can serve many threads, each with its own RobotData.
//
// Conventions (docs/conventions.md, "Kinematics"): standard DH joint i contributes
// `(i−1)_T_i = Rz(θi)·Tz(bi)·Tx(ai)·Rx(αi)` with θi = qi + θ_offset_i (revolute) or
// bi = qi + b_i (prismatic, `b` then being the offset). Modified DH (Craig) is
// `Rx(αi)·Tx(ai)·Rz(θi)·Tz(bi)`, where the row i of the table holds α_{i−1}, a_{i−1}.
// The joint-origin convention (DhConvention::kJointOrigins, what a URDF chain is read into) has
// `(i−1)_T_i = origin_i · M_i(qi)` with M_i a rotation by qi about the unit `axis_i` (revolute)
// or a translation qi·axis_i (prismatic), both in frame i; after the last joint the fixed
// `n_T_ee` (the URDF's trailing fixed joints) gives the ee. Fixed joints inside the chain are
// folded into the next joint's origin. DH models ignore `origin`, `axis` and `n_T_ee`.
//
// Robot files are YAML (docs/formats/robot_model.md). They declare their units, e.g. the paper's
// Table 4 in centimetres and degrees; loading converts to SI and remembers the file's units so that
// saving writes the same units back (the identification step writes a calibrated model "in the
// same format as the input").
//
//   armcal::RobotModel arm = armcal::loadRobotModel("reactor.yaml");   // or phantomxReactor()
//   armcal::RobotData data(arm);
//   armcal::Pose base_T_ee = armcal::forwardKinematics(arm, data, q);  // forward_kinematics.hpp
//   armcal::saveRobotModel("reactor_calibrated.yaml", arm, armcal::Overwrite::kRefuse);
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "armcal/core/atomic_file.hpp"
#include "armcal/core/transform.hpp"

namespace armcal {

/// Kind of a joint: rotation about its z axis, or translation along it.
enum class JointType { kRevolute, kPrismatic };

/// Denavit–Hartenberg convention of a model.
enum class DhConvention {
  kStandard,  ///< Rz(θ)·Tz(b)·Tx(a)·Rx(α) — the paper's (Saha's) convention; the default.
  kModified,  ///< Rx(α)·Tx(a)·Rz(θ)·Tz(b) — Craig's convention.
  /// Not DH: joint i is origin_i · (rotation about / translation along axis_i by qi), the URDF
  /// model; the DH fields of every DhJoint are unused (0).
  kJointOrigins,
};

/// One row of the DH table, in SI units.
struct DhJoint {
  std::string name;                       ///< Joint name (for messages and tables), e.g. "q1".
  JointType type = JointType::kRevolute;  ///< Revolute (q adds to θ) or prismatic (q adds to b).
  double theta_offset = 0.0;              ///< θ offset [rad]: θ = q + theta_offset (revolute) or θ (prismatic).
  double b = 0.0;                         ///< Joint offset b [m] along z (for prismatic joints: b = q + this).
  double a = 0.0;                         ///< Link length a [m] along x.
  double alpha = 0.0;                     ///< Twist α [rad] about x.
  double q_min = -1e300;                  ///< Lower joint limit [rad or m].
  double q_max = 1e300;                   ///< Upper joint limit [rad or m].
  /// kJointOrigins only: joint frame i in frame i−1 at q = 0 (the URDF joint's <origin>, with
  /// any fixed joints before it folded in).
  Pose origin = Pose::Identity();
  /// kJointOrigins only: unit joint axis in joint frame i (the URDF joint's <axis>).
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
};

/// Units a robot file is written in; remembered from loading so saving writes the same units.
struct RobotFileUnits {
  std::string length = "m";   ///< "m", "cm" or "mm".
  std::string angle = "rad";  ///< "rad" or "deg".
  /// Metres per file length unit (1, 0.01, 0.001); throws InputError on an unknown unit.
  double lengthScale() const;
  /// Radians per file angle unit (1 or π/180); throws InputError on an unknown unit.
  double angleScale() const;
};

/// The constant description of a serial arm (all SI). Validate with `validate()`.
struct RobotModel {
  std::string name;                                   ///< Model name, e.g. "phantomx_reactor".
  DhConvention convention = DhConvention::kStandard;  ///< DH convention of `joints`.
  std::vector<DhJoint> joints;                        ///< DH rows, joint 1..n.
  Pose base_T_0 = Pose::Identity();                   ///< Frame 0 of the DH table in the robot base frame.
  Pose ee_T_tool = Pose::Identity();                  ///< Tool (e.g. camera mount) in the last DH frame (ee).
  /// kJointOrigins only: the ee in the last joint frame n (a URDF's fixed joints after the last
  /// moving joint, up to the tip link). DH models: identity, unused.
  Pose n_T_ee = Pose::Identity();
  RobotFileUnits file_units;  ///< Units used when this model is saved.
  std::string note;           ///< Free text kept through load/save (provenance).

  /// Number of joints n.
  int dof() const { return static_cast<int>(joints.size()); }
  /// True for a DH table (standard or modified), false for the joint-origin convention.
  bool isDh() const { return convention != DhConvention::kJointOrigins; }
  /// The DH parameters packed 4 per joint — θ offset, b, a, α — the layout taken by the
  /// templated `dhChainTransform` (for identification with Ceres).
  std::vector<double> dhParameters() const;
  /// Sets the DH parameters from the packed layout of `dhParameters()` (4·n values).
  void setDhParameters(const std::vector<double>& packed);
  /// Throws InputError (naming `where`) when the model is unusable: no joints, non-finite values,
  /// q_min > q_max, a non-rigid base/tool/origin transform, a zero joint axis.
  void validate(const std::string& where = "robot model") const;
};

/// Per-query workspace for one model (Pinocchio's "Data"): filled by forwardKinematics().
struct RobotData {
  RobotData() = default;
  /// Allocates the workspace for `model` (n + 1 frames, a 6×n Jacobian).
  explicit RobotData(const RobotModel& model);
  /// `base_T_frame[i]` = base_T_i for i = 0..n (frame 0 is base_T_0, frame n is the ee).
  std::vector<Pose> base_T_frame;
  /// Geometric Jacobian filled by geometricJacobian(): 6×n, base frame, linear rows then angular.
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian;
};

/// The PhantomX Reactor (5 revolute joints) from the paper's Table 4, standard DH:
/// b1 = 3.82 cm, α1 = 90°; b2 = 3.34 cm, a2 = 14.52 cm; a3 = 14.37 cm; α4 = 90°; b5 = 4.71 cm.
/// Joint limits ±150° on every joint: the span of the arm's Dynamixel AX-12 servos (300°), not a
/// value from the paper. Saved in cm/deg, as the paper writes it.
RobotModel phantomxReactor();

/// The Universal Robots UR5e from its published standard DH table (Universal Robots, "Parameters
/// for calculations of kinematics and dynamics"): d1 = 0.1625, a2 = −0.425, a3 = −0.3922,
/// d4 = 0.1333, d5 = 0.0997, d6 = 0.0996 m; α = 90°, 0, 0, 90°, −90°, 0; θ offsets 0. Joint
/// limits ±360° (the controller's range). Saved in m/rad. Joint names as in UR's URDF
/// (shoulder_pan_joint … wrist_3_joint).
RobotModel ur5e();

/// Names accepted by `robotModelByName` (built-in presets).
std::vector<std::string> robotPresetNames();

/// A preset by name (see robotPresetNames()) or, if `name_or_path` is not a preset, a robot file:
/// robot YAML, or a URDF (a file whose text starts with '<'), whose serial chain runs from link
/// `base` to link `tip` (empty: the root link and the single leaf link; see urdf_robot.hpp).
/// `base`/`tip` given for a preset or a YAML file is an InputError.
RobotModel robotModelByName(const std::string& name_or_path, const std::string& base = "", const std::string& tip = "");

/// Joint-origin model with the same kinematics as `model` (a DH model is converted: joint i's
/// origin is the constant part of DH row i−1 — base_T_0 for the first joint —, axis z, and the
/// constant part of the last row becomes n_T_ee; the ee and tool frames are the DH ones, FK agrees
/// to round-off). A joint-origin model is returned unchanged.
RobotModel jointOriginModel(const RobotModel& model);

/// Loads a robot file into SI: robot YAML (docs/formats/robot_model.md) or, when the file's text
/// starts with '<', a URDF with the default chain (see robotModelByName). Throws InputError
/// naming the file and the field on any problem.
RobotModel loadRobotModel(const std::filesystem::path& path);

/// Parses robot YAML text; `where` names the source in error messages.
RobotModel robotModelFromYaml(const std::string& text, const std::string& where);

/// The model as robot YAML in `model.file_units` (round-trips through robotModelFromYaml).
std::string robotModelToYaml(const RobotModel& model);

/// Writes robotModelToYaml(model) atomically.
void saveRobotModel(const std::filesystem::path& path, const RobotModel& model, Overwrite policy);

/// Throws InputError when `q` has the wrong size or a non-finite value (naming `where`).
void checkJointVector(const RobotModel& model, const Eigen::VectorXd& q, const std::string& where);

/// Indices of the joints of `q` outside [q_min, q_max] (empty when all are inside).
std::vector<int> jointsOutsideLimits(const RobotModel& model, const Eigen::VectorXd& q);

/// "q5 = -180.00 deg outside [-150.00, 150.00] deg" for every violated joint, joined by "; ".
std::string describeLimitViolations(const RobotModel& model, const Eigen::VectorXd& q);

}  // namespace armcal
