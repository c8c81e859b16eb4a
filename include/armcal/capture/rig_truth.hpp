// armcal/capture/rig_truth.hpp — the ground truth of the simulated rig, and adding it to a capture.
//
// The simulated Reactor (simulated_rig.hpp) renders what a camera on a TRUE arm would see. Servos
// report whole ticks (an AX-12A's 0.293°), while a real shaft rests anywhere inside the tick it
// reports. The rig models that: the true shaft position at a reported tick k of servo joint j is
// k + u, with u ∈ (−½, ½) a fixed pseudo-random function of (seed, j, k) — so the reading error is
// uniform over one tick, as in `armcal simulate`, and the truth of any reading can be recomputed
// from the reading alone. The true joint angle is the joint map applied to k + u; the true camera
// pose is the true arm's FK at it times the true mount ee_T_cam.
//
// A rig folder (written by `armcal sim-rig`) holds rig.yaml (format armcal.sim_rig v1: seed,
// joint map, truth file), truth.yaml + robot_true.yaml (armcal.simulation_truth), the nominal
// robot, the camera and the map. annotateRigCapture() turns a dataset captured on the rig into a
// dataset with truth (q_true, base_T_cam_true per sample, truth.yaml with the quantisation floor)
// in a new folder, whose paths point at the capture's images — the capture is not touched.
//
//   armcal::RigTruth truth = armcal::loadRigTruth("rig/");
//   Eigen::VectorXd q_true = truth.trueJoints(reading_ticks);
//   armcal::annotateRigCapture("capture/", "rig/", "capture_truth/", armcal::Overwrite::kRefuse);
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "armcal/calibration/dataset.hpp"
#include "armcal/core/atomic_file.hpp"
#include "armcal/devices/joint_map.hpp"
#include "armcal/kinematics/robot_model.hpp"

namespace armcal {

/// Offset u ∈ (−½, ½) ticks of the true shaft from reported tick `tick` of joint `joint` (see above).
double rigTickOffset(std::uint64_t seed, std::size_t joint, std::int64_t tick);

/// What the rig knows and the capture does not.
struct RigTruth {
  std::uint64_t seed = 1;              ///< Seeds the true arm and the sub-tick offsets.
  JointMap joint_map;                  ///< Servo ticks ↔ model angles (the rig's servos).
  RobotModel robot;                    ///< The true arm.
  Pose ee_T_cam = Pose::Identity();    ///< True camera mount.
  Pose base_T_map = Pose::Identity();  ///< True map placement (true base frame).
  double joint_quantum = 0;            ///< One tick of joint 1, radians (the readings' resolution).

  /// True joint angles [rad] at servo positions `ticks` (one per joint, fractional while moving:
  /// the offset of the nearest whole tick is added).
  Eigen::VectorXd trueJoints(const std::vector<double>& ticks) const;
  /// True joint angles [rad] for a reading `q` [rad] the rig's servos reported.
  Eigen::VectorXd trueJointsOfReading(const Eigen::VectorXd& q) const;
  /// True camera pose in the true base frame at true joints `q_true`.
  Pose baseTCam(const Eigen::VectorXd& q_true) const;
};

/// Writes a rig folder's truth: rig.yaml, truth.yaml, robot_true.yaml, joint_map.yaml.
void saveRigTruth(const std::filesystem::path& dir, const RigTruth& truth, Overwrite policy);
/// Reads a rig folder's truth (rig.yaml and the files it names). InputError names file and field.
RigTruth loadRigTruth(const std::filesystem::path& dir);

/// Writes `out_dir`/dataset.yaml + truth.yaml + robot_true.yaml: the capture in `capture_dir` with
/// every sample's q_true and base_T_cam_true from the rig truth in `rig_dir`, and the quantisation
/// floor (true model at the readings vs the truth; held-out samples, or all when none). Image,
/// robot, camera and map paths point into `capture_dir` (absolute). Refuses an existing
/// out_dir/dataset.yaml unless `policy` is kAllow. Returns the annotated dataset.
Dataset annotateRigCapture(const std::filesystem::path& capture_dir, const std::filesystem::path& rig_dir,
                           const std::filesystem::path& out_dir, Overwrite policy);

}  // namespace armcal
