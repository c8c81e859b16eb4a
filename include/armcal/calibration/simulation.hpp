// armcal/calibration/simulation.hpp — simulated camera-on-arm datasets with exact ground truth.
//
// The simulator builds a "true" arm whose DH parameters deviate from the nominal model (uniform,
// seeded: ±2 mm on every b and a, ±1° on every θ offset and α by default), mounts a camera on its
// end-effector (`ee_T_cam`), fixes a marker map in the world (`base_T_map`), and samples joint
// configurations uniformly within the joint limits, keeping those from which the camera sees the map
// well (map_observation.hpp, ViewCriteria) — by default the calibration samples are the `poses`
// of 400 such candidates that maximise the observability index O1 (pose_selection.hpp), the
// held-out ones random. Joint *readings* are the true angles quantised like the
// Dynamixel AX-12 servos of the PhantomX Reactor: 300° / 1024 steps = 0.293°. Images are rendered by
// the project's renderer (module sim) with blur and noise; the dataset and its truth files are written
// in the same format as a real capture (docs/formats/dataset.md).
//
// World layout (the default, see docs/identification.md): the paper's camera (fx ≈ 7567 px, 12 mm
// lens) sees only ~18° × 15°, so its map must be 0.6–1.2 m away for 4–6 of paper_a's markers to fit
// in the frame, while the Reactor reaches only ~0.38 m. The arm therefore stands on a post or a
// table edge and the map lies on the floor, 0.75 m below the base frame and 0.2 m in front of it,
// face up. The camera looks along the wrist's approach axis (z5), which points down at the
// Reactor's home pose, so the arm can look at the map from every azimuth of joint 1 and every roll of
// joint 5 — a good spread for identification.
//
// The target may be a chessboard or ChArUco board instead (SimulationOptions::board, `armcal
// simulate --target`): placed at base_T_map (its target frame, printed face toward −z, so
// defaultBaseTBoard() lays it face up where the map would lie), views accepted when every corner is
// in the image (predictBoardView), rendered as the board's texture with a white margin of one
// square; the dataset then names the board (`target:`) and no map.
//
// The quantisation floor: even the TRUE model, evaluated at the quantised readings, misses the true
// camera position (≈0.6 mm mean at this layout); the plan reports it, and no calibration can beat it.
//
//   armcal::SimulationOptions o;  o.nominal = armcal::phantomxReactor();
//   o.camera = armcal::paperBaslerCamera();  o.map = armcal::markerMapPreset("paper_a");
//   armcal::SimulationPlan plan = armcal::planSimulation(o);
//   armcal::writeSimulatedDataset("sim_ds", o, plan, armcal::Overwrite::kRefuse, {});
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <random>
#include <vector>

#include "armcal/calibration/dataset.hpp"
#include "armcal/calibration/map_observation.hpp"
#include "armcal/camera/calibration_pattern.hpp"
#include "armcal/camera/camera_model.hpp"
#include "armcal/core/progress.hpp"
#include "armcal/core/units.hpp"
#include "armcal/kinematics/robot_model.hpp"
#include "armcal/markers/marker_map.hpp"
#include "armcal/markers/marker_map_texture.hpp"
#include "armcal/sim/renderer.hpp"

namespace armcal {

/// The default camera mount: 3 cm off the flange along ee x, 1.5 cm along the approach axis,
/// looking along ee z (the approach axis) with a small tilt: rpy (1°, −1.5°, 90°).
Pose defaultEeTCam();

/// The default map placement: on the floor 0.75 m below the base, 0.2 m in front, face up,
/// rotated 15° about the vertical and tilted by (2°, −1°): translation (0.20, 0.0, −0.75) m.
Pose defaultBaseTMap();

/// The default board placement: defaultBaseTMap() turned by 180° about its x axis, so the board's
/// printed face (toward its −z) looks up as the map's does.
Pose defaultBaseTBoard();

/// The printed sheet the simulator renders: A4 portrait when the map fits on it with 1 cm to spare
/// (the paper's maps do), else the map's extent with the texture's default quiet zone.
MarkerMapTexture simulationSheet(const MarkerMap& map);

/// What to simulate.
struct SimulationOptions {
  RobotModel nominal;  ///< Nominal arm (the model a user would start from).
  CameraModel camera;  ///< Camera (intrinsics are exact: no camera error is simulated).
  MarkerMap map;       ///< The map on the floor (unused when `board` is set).
  /// A chessboard or ChArUco board as the target instead of the map (validated, orientable:
  /// board_observation.hpp); base_T_map then places its target frame. Calibration samples are then
  /// drawn at random (the O1 planning needs a map).
  std::optional<CalibrationPattern> board;
  int poses = 40;                              ///< Calibration samples. Default 40.
  int held_out = 0;                            ///< Extra samples marked `held_out` (validation). Default 0.
  std::uint64_t seed = 1;                      ///< Seeds the true model, the configurations and the noise. Default 1.
  double length_deviation = 0.002;             ///< True b, a = nominal ± U(length_deviation), metres. Default 2 mm.
  double angle_deviation = units::kRadPerDeg;  ///< True θ offset, α = nominal ± U(·), radians. Default 1°.
  Pose ee_T_cam = defaultEeTCam();             ///< True camera mount.
  Pose base_T_map = defaultBaseTMap();         ///< True target placement (the map's, or the board's).
  double joint_quantum = units::radiansFromDegrees(300.0 / 1024.0);  ///< Reading step, radians (AX-12); 0 = none.
  ViewCriteria view;                                                 ///< Which views are accepted.
  RenderOptions render = [] {
    RenderOptions r;
    r.blur_sigma_px = 0.8;
    r.noise_sigma = 2.0;
    return r;
  }();                        ///< Rendering (blur 0.8 px, noise σ 2 grey levels by default).
  long max_trials = 5000000;  ///< Give up after this many rejected configurations.
  /// Planned capture (issue item 5): draw this many visible candidate configurations and choose the
  /// `poses` calibration samples among them by O1 (selectPoses, with the *nominal* model, the
  /// mount and map placement above, σ_px 0.2 and the readings' σ_q = joint_quantum/√12), as a user
  /// planning the capture with `armcal plan-poses` would. Held-out samples are drawn at random.
  /// 0 (or ≤ poses): the calibration samples are random too. Default 400.
  int candidates = 400;
  /// Robot-reported tool poses (`armcal handeye`): when true, every sample also gets `base_T_tool`,
  /// the true base_T_ee perturbed by N(0, tool_position_sigma²) per axis of translation and
  /// Exp(N(0, tool_rotation_sigma²) per axis)·R, seeded; the dataset states them as pose_sigma.
  bool tool_poses = false;
  double tool_position_sigma = 2e-4;               ///< Metres, ≥ 0. Default 0.2 mm.
  double tool_rotation_sigma = 0.02 * M_PI / 180;  ///< Radians, ≥ 0. Default 0.02°.
};

/// One simulated sample.
struct SimulatedSample {
  Eigen::VectorXd q_true;              ///< True joint angles, radians.
  Eigen::VectorXd q_read;              ///< Quantised readings, radians.
  Pose base_T_cam = Pose::Identity();  ///< True camera pose (true base frame).
  bool held_out = false;               ///< Validation sample.
};

/// The simulated world before rendering.
struct SimulationPlan {
  RobotModel truth;                      ///< The true arm.
  std::vector<SimulatedSample> samples;  ///< Calibration samples first, then held-out ones.
  long trials = 0;                       ///< Configurations drawn to find them.
  double floor_mean_m = 0;               ///< Held-out (or all, when none) mean |true model at readings − truth|, m.
  double floor_max_m = 0;                ///< ... max, m.
  double floor_all_mean_m = 0;           ///< Mean over all samples, m.
  double planned_o1 = 0;                 ///< O1 of the chosen calibration samples (0 when not planned).
};

/// A copy of `nominal` with every θ offset and α moved by U(−angle, angle) and every b and a by
/// U(−length, length), from `rng`.
RobotModel perturbRobotModel(const RobotModel& nominal, double length, double angle, std::mt19937_64& rng);

/// Readings of the true angles: round(q / quantum)·quantum (quantum 0: unchanged).
Eigen::VectorXd quantiseJoints(const Eigen::VectorXd& q, double quantum);

/// Random configurations within the joint limits (finite limits required; ±π otherwise) from which
/// `camera` on `model` (mount ee_T_cam) sees `map` at base_T_map under `view`. Returns up to
/// `count` of them, having drawn at most `max_trials`; *trials receives the number drawn.
/// `progress` (may be empty) is called with (found, count) at every configuration found.
std::vector<Eigen::VectorXd> sampleVisibleConfigurations(const RobotModel& model, const CameraModel& camera,
                                                         const MarkerMap& map, const Pose& ee_T_cam,
                                                         const Pose& base_T_map, const ViewCriteria& view,
                                                         std::size_t count, std::mt19937_64& rng, long max_trials,
                                                         long* trials = nullptr, const ProgressCallback& progress = {});

/// As above, with any target: a configuration is kept when `visible(cam_T_target)` is true.
std::vector<Eigen::VectorXd> sampleVisibleConfigurations(const RobotModel& model, const Pose& ee_T_cam,
                                                         const Pose& base_T_target,
                                                         const std::function<bool(const Pose&)>& visible,
                                                         std::size_t count, std::mt19937_64& rng, long max_trials,
                                                         long* trials = nullptr, const ProgressCallback& progress = {});

/// Builds the true arm and the samples. Throws InputError on invalid options and NotFoundError when
/// not enough configurations see the map within max_trials (naming how many were found).
SimulationPlan planSimulation(const SimulationOptions& options);

/// Renders every sample and writes the dataset folder `dir` (created if missing): dataset.yaml,
/// robot.yaml (nominal, in its file units), camera.yaml, map.yaml (not for a board), truth.yaml,
/// robot_true.yaml, images/sNNN.png. Refuses to overwrite dataset.yaml unless `policy` is kAllow; dataset.yaml is
/// written last, so an interrupted run never leaves a loadable half dataset.
void writeSimulatedDataset(const std::filesystem::path& dir, const SimulationOptions& options,
                           const SimulationPlan& plan, Overwrite policy, const ProgressCallback& progress);

}  // namespace armcal
