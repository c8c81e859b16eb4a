// armcal/capture/simulated_rig.hpp — a simulated PhantomX Reactor with a GigE camera on its wrist.
//
// The rig lets `armcal capture` (and everything after it) run without hardware, through exactly the
// code paths real devices take:
//   * the servos are a SimulatedDynamixelBus on a pseudo-terminal (AX-12A servos answering the
//     Dynamixel protocol, goals moving at a set speed, the moving flag), opened by the capture as
//     `dynamixel:/dev/pts/N`;
//   * the camera is Aravis's fake GigE Vision camera served on 127.0.0.1 (FakeGigECamera), opened
//     by the capture as `aravis:127.0.0.1?…`; its image content is this rig's render;
//   * each frame is rendered when the camera produces it: servo positions → the joint map (plus the
//     sub-tick truth of rig_truth.hpp) → the TRUE arm's FK (a perturbed copy of the nominal model,
//     drawn exactly as `armcal simulate` draws it from the seed) → ee_T_cam → the map at base_T_map
//     → the sim renderer through the camera with blur and noise (as simulate renders).
// The rig writes its truth into a folder (rig_truth.hpp: rig.yaml, truth.yaml, robot_true.yaml,
// joint_map.yaml, plus robot.yaml, camera.yaml, map.yaml for the capture to use) so a capture made
// on it can be compared with the truth. The destructor stops the camera and the bus.
//
//   armcal::SimulatedRigOptions o;  o.joint_map = armcal::loadJointMap("examples/joint_map_reactor.yaml");
//   armcal::SimulatedRig rig(o);
//   rig.writeFolder("rig", armcal::Overwrite::kRefuse);
//   // armcal capture --joints <rig.jointSpec()> --source <rig.cameraSpec()> ...
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "armcal/camera/camera_model.hpp"
#include "armcal/capture/rig_truth.hpp"
#include "armcal/devices/joint_map.hpp"
#include "armcal/devices/simulated_dynamixel_bus.hpp"
#include "armcal/kinematics/robot_model.hpp"
#include "armcal/markers/marker_map.hpp"
#include "armcal/sim/renderer.hpp"

namespace armcal {

/// What to simulate (defaults: the `armcal simulate` study's).
struct SimulatedRigOptions {
  RobotModel nominal;                                     ///< Nominal arm [phantomxReactor()].
  CameraModel camera;                                     ///< Camera [paperBaslerCamera()].
  MarkerMap map;                                          ///< Map [paper_a].
  JointMap joint_map;                                     ///< The servos (ids, resolution, zero, direction); required.
  std::uint64_t seed = 1;                                 ///< True arm, sub-tick truth and render noise.
  double length_deviation = 0.002;                        ///< True b, a = nominal ± U(·), m [2 mm].
  double angle_deviation = 3.14159265358979323846 / 180;  ///< True θ offset, α ± U(·), rad [1°].
  Pose ee_T_cam;                                          ///< True camera mount [defaultEeTCam()].
  Pose base_T_map;                                        ///< True map placement [defaultBaseTMap()].
  RenderOptions render;                                   ///< Blur 0.8 px, noise σ 2 grey levels.
  SimulatedBusOptions bus;                                ///< Baud, protocol, speed scale of the servos.
  double fps = 10;                                        ///< The fake camera's frame rate when free running.
  std::string camera_serial = "armcal-rig";               ///< Serial number the fake camera reports.
  SimulatedRigOptions();
};

/// The running rig (see the header comment).
class SimulatedRig {
 public:
  /// Builds the true arm, starts the servo bus and the camera. InputError for invalid options,
  /// DeviceError when the pty or the camera cannot be started.
  explicit SimulatedRig(const SimulatedRigOptions& options);
  ~SimulatedRig();
  SimulatedRig(const SimulatedRig&) = delete;
  SimulatedRig& operator=(const SimulatedRig&) = delete;

  /// `dynamixel:/dev/pts/N?baud=…&protocol=…` — the capture's --joints.
  std::string jointSpec() const;
  /// `aravis:127.0.0.1?trigger=software&pixel_format=Mono8` — the capture's --source.
  std::string cameraSpec() const;
  /// The rig's truth (true arm, mount, map placement, sub-tick seed, joint map).
  const RigTruth& truth() const;
  /// The servo bus (positions, fault injection).
  SimulatedDynamixelBus& bus();
  /// Current servo positions, one per joint (the joint's own servo), ticks.
  std::vector<double> servoPositions() const;
  /// The image the camera sees now (8-bit grey, camera size). Thread-safe; cached while the servo
  /// positions do not change.
  cv::Mat frameNow() const;
  /// Images rendered so far (cache misses).
  std::size_t rendersMade() const;
  /// Writes the rig folder: rig.yaml, truth.yaml, robot_true.yaml, joint_map.yaml, robot.yaml
  /// (nominal), camera.yaml, map.yaml. Refuses an existing rig.yaml unless `policy` is kAllow.
  void writeFolder(const std::filesystem::path& dir, Overwrite policy) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace armcal
