// armcal/report/fk_check_report.hpp — the armcal.fk_check document: the hand-eye initialisation and
// the nominal model's P against P_c (calibration/fk_vision_check.hpp).
//
// One writer and one reader for the result of `armcal run`'s fk stage (stages/fk/fk_check.json,
// docs/formats/fk_check.md, version kFkCheckFormatVersion); the run's report reads it back.
//
//   const armcal::FkVisionCheck check = armcal::checkFkAgainstVision(nominal, hand_eye, samples);
//   armcal::writeJsonAtomically("fk_check.json", armcal::fkCheckJson(check), armcal::Overwrite::kRefuse);
//   const armcal::FkVisionCheck back = armcal::readFkCheck("fk_check.json");
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

#include "armcal/calibration/fk_vision_check.hpp"

namespace armcal {

/// Version of the armcal.fk_check format written here.
inline constexpr int kFkCheckFormatVersion = 1;

/// The armcal.fk_check document of `check`: every hand-eye method (as identification.json's
/// hand_eye), the best one's name and poses, the methods' spread, every sample's P and P_c (base
/// frame, m), |P − P_c| and the rotation angle, their mean and maximum.
nlohmann::json fkCheckJson(const FkVisionCheck& check);

/// Reads a file written from fkCheckJson (poses bit for bit). Throws InputError naming the file
/// and field when it is not such a document.
FkVisionCheck readFkCheck(const std::filesystem::path& file);

}  // namespace armcal
