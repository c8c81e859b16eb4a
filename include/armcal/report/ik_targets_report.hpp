// armcal/report/ik_targets_report.hpp — the armcal.ik_targets document: the targets of `armcal
// run`'s ik stage, each solved into an armcal.ik document (kinematics_report.hpp), and the paper's
// Table 5 check (kinematics/paper_table5.hpp).
//
// The ik stage writes stages/ik/targets.json (this document, docs/formats/ik_targets.md, version
// kIkTargetsFormatVersion) and, per target, the armcal.ik document `armcal ik --robot ROBOT
// --refine-idealised --json FILE` writes for the target and reading recorded here; the run's
// report reads both back.
//
//   armcal::IkTargets t;  t.robot_file = "stages/identify/robot_calibrated.yaml";
//   t.targets.push_back(entry);  // name, kind, document, htm or position/approach, q_reading, distances
//   armcal::writeJsonAtomically("targets.json", armcal::ikTargetsJson(t), armcal::Overwrite::kRefuse);
//   const armcal::IkTargets back = armcal::readIkTargets("targets.json");
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "armcal/kinematics/paper_table5.hpp"
#include "armcal/kinematics/reactor_ik.hpp"

namespace armcal {

/// Version of the armcal.ik_targets format written here.
inline constexpr int kIkTargetsFormatVersion = 1;

/// One target of the ik stage.
struct IkTargetEntry {
  std::string name;      ///< "paper Table 5 target" or the dataset sample's name.
  std::string kind;      ///< "paper", "held_out" or "sample" (a calibration sample: no held-out ones).
  std::string document;  ///< Its armcal.ik document, relative to the folder of the targets file.
  /// A 6-D target as `armcal ik --htm` takes it: the 16 numbers of base_T_ee (row-major, m), before
  /// poseFromRowMajor re-orthonormalises them; empty for a 5-D target.
  std::vector<double> htm;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< 5-D target: --position [m], base frame.
  Eigen::Vector3d approach = Eigen::Vector3d::UnitZ();   ///< 5-D target: --approach (as given), base frame.
  /// The joint reading of the sample [rad] (`armcal ik --current`); empty for the paper's target.
  Eigen::VectorXd q_reading;
  /// Per solution of the document, its wrapped joint distance to q_reading (wrappedJointDistance)
  /// [rad]; empty without a reading.
  std::vector<double> distance_to_reading_rad;

  /// The IK target exactly as `armcal ik` makes it from --htm, or from --position and --approach.
  IkPoseTarget target() const;
};

/// What the ik stage solved: the model, every target and, for a Reactor-class nominal model, the
/// paper's Table 5 checked on the nominal model.
struct IkTargets {
  std::string robot_file;  ///< The model the documents solve (`armcal ik --robot`).
  std::vector<IkTargetEntry> targets;
  std::optional<PaperTable5Check> paper_table5;
};

/// The armcal.ik_targets document of `t`.
nlohmann::json ikTargetsJson(const IkTargets& t);

/// Reads a file written from ikTargetsJson (numbers bit for bit). Throws InputError naming the file
/// and field when it is not such a document.
IkTargets readIkTargets(const std::filesystem::path& file);

}  // namespace armcal
