// armcal/estimation/hand_eye_file.hpp — the two fixed transforms that tie the camera to the arm.
//
// Estimating joint angles from what the arm's camera sees needs, besides the robot model, the
// camera and the map, two rigid transforms (docs/conventions.md, "Frames and transforms"):
//
//   ee_T_cam    the camera mount: camera frame → end-effector frame (the last DH frame);
//   base_T_map  the map placement: map frame → robot base frame.
//
// With them, one image's map pose gives the end-effector pose in the base frame:
//   base_T_ee = base_T_map · cam_T_map⁻¹ · ee_T_cam⁻¹.
//
// `loadHandEye` reads them from any armcal YAML file that carries both as top-level fields
// `ee_T_cam` and `base_T_map`, each a row-major 4×4 matrix of 16 numbers (metres): the
// identification's output (`armcal identify`), a simulated dataset's truth file
// (format armcal.simulation_truth) or a file written by `saveHandEye` (format armcal.hand_eye,
// docs/formats/estimates.md). The file's `format` field is recorded but any format is accepted as
// long as both fields are present and rigid.
//
//   armcal::HandEye he = armcal::loadHandEye("identified.yaml");
//   armcal::Pose base_T_ee = he.base_T_map * cam_T_map.inverse() * he.ee_T_cam.inverse();
#pragma once

#include <filesystem>
#include <string>

#include "armcal/core/atomic_file.hpp"
#include "armcal/core/transform.hpp"

namespace armcal {

/// The camera mount on the arm and the map placement in the base frame.
struct HandEye {
  Pose ee_T_cam = Pose::Identity();    ///< Camera frame → ee frame (metres).
  Pose base_T_map = Pose::Identity();  ///< Map frame → base frame (metres).
  std::string source_format;           ///< `format` of the file it was read from ("" when none).
};

/// Reads ee_T_cam and base_T_map (16 row-major numbers each) from a YAML file. Throws InputError
/// naming the file and the field when a field is missing, has the wrong size or is not rigid.
HandEye loadHandEye(const std::filesystem::path& path);

/// Writes a hand-eye file (format armcal.hand_eye, version 1) atomically.
void saveHandEye(const std::filesystem::path& path, const HandEye& hand_eye, Overwrite policy);

}  // namespace armcal
