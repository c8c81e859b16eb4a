// armcal/calibration/fk_vision_check.hpp — the paper's check of a model before identification:
// the camera position forward kinematics predicts (P) against the one vision measures (P_c).
//
// With the hand-eye initialisation (hand_eye.hpp: ee_T_cam and base_T_map from AX = ZB on the
// nominal model), each sample gives two camera poses in the base frame:
//
//   P   = base_T_ee(q_reading) · ee_T_cam                 (the model at the joint readings)
//   P_c = base_T_map · cam_T_map⁻¹                        (the map pose seen in the image)
//
// |P − P_c| over the samples is what the nominal model gets wrong (the identification then
// removes it); the angle between their rotations likewise. `armcal run`'s fk stage makes this
// check and writes it through report/fk_check_report.hpp (armcal.fk_check, docs/formats/fk_check.md).
//
//   const armcal::FkVisionCheck check = armcal::checkFkAgainstVision(nominal, hand_eye, samples);
//   check.mean_error_m; check.samples[i].base_p_cam_fk;
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "armcal/calibration/hand_eye.hpp"
#include "armcal/core/transform.hpp"
#include "armcal/kinematics/robot_model.hpp"

namespace armcal {

/// One sample to check: its joint readings and the map pose its image gave.
struct FkVisionInput {
  std::string name;                   ///< Sample name.
  bool held_out = false;              ///< Held out of the identification.
  Eigen::VectorXd q;                  ///< Joint readings, rad (m for a prismatic joint).
  Pose cam_T_map = Pose::Identity();  ///< Map in the camera frame (vision).
};

/// One sample's P against P_c (base frame).
struct FkVisionSample {
  std::string name;                                             ///< Sample name.
  bool held_out = false;                                        ///< Held out of the identification.
  Eigen::Vector3d base_p_cam_fk = Eigen::Vector3d::Zero();      ///< P: camera position by forward kinematics, m.
  Eigen::Vector3d base_p_cam_vision = Eigen::Vector3d::Zero();  ///< P_c: camera position by vision, m.
  double position_error_m = 0;                                  ///< |P − P_c|, m.
  double rotation_error_rad = 0;                                ///< Angle between the two camera rotations, rad.
};

/// The hand-eye initialisation and every sample's P against P_c under its best solution.
struct FkVisionCheck {
  HandEyeResult hand_eye;               ///< All methods; best() gives ee_T_cam and base_T_map.
  std::vector<FkVisionSample> samples;  ///< In the order given.
  double mean_error_m = 0;              ///< Mean |P − P_c| over the samples, m.
  double max_error_m = 0;               ///< Largest |P − P_c|, m.
};

/// P against P_c for every sample under hand_eye.best() with `model` (e.g. the nominal model the
/// hand-eye was solved on). Throws InputError when `samples` is empty or a sample's q does not
/// have the model's joint count.
FkVisionCheck checkFkAgainstVision(const RobotModel& model, const HandEyeResult& hand_eye,
                                   const std::vector<FkVisionInput>& samples);

}  // namespace armcal
