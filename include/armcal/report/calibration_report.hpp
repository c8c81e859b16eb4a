// armcal/report/calibration_report.hpp — the tables and JSON of a camera calibration.
//
// A calibration is judged by more than its RMS (mrcal's lesson): the report shows RMS and the worst
// residual, every view's RMS with outliers flagged, the standard deviation of every intrinsic, the
// rejected views with the reason, and how much of the image the corners covered.
//
//   armcal::CameraCalibrationResult r = armcal::calibrateCameraFromViews(views, pattern, {});
//   std::cout << armcal::calibrationSummaryTable(r).toText() << armcal::intrinsicsTable(r).toText();
//   armcal::writeJsonAtomically("report.json", armcal::calibrationReportJson(r), armcal::Overwrite::kRefuse);
//   const armcal::CalibrationReportFile back = armcal::readCalibrationReport("report.json");
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "armcal/camera/calibration.hpp"
#include "armcal/report/table.hpp"

namespace armcal {

/// RMS, worst residual, views used/rejected, corners, coverage of the image and of its edges.
Table calibrationSummaryTable(const CameraCalibrationResult& result);

/// fx, fy, cx, cy, k1, k2, p1, p2, k3 with their standard deviations; with `truth`, also the true
/// value, the error and the error in standard deviations.
Table intrinsicsTable(const CameraCalibrationResult& result, const CameraModel* truth = nullptr);

/// One row per view: used, corners, RMS, worst residual, outlier flag, rejection reason.
Table calibrationViewsTable(const CameraCalibrationResult& result);

/// Version of the armcal.calibration_report format written here (2: every used view's corners and
/// residuals).
inline constexpr int kCalibrationReportFormatVersion = 2;

/// The whole report as a JSON document (format "armcal.calibration_report", version
/// kCalibrationReportFormatVersion; docs/calibration.md): camera, rms_px, worst_px, std_dev, views[]
/// (a used view with its corners_px and residuals_px), coverage, warnings, with `truth` the true
/// camera, and the three tables.
nlohmann::json calibrationReportJson(const CameraCalibrationResult& result, const CameraModel* truth = nullptr);

/// A calibration report read back: the calibration and the true camera when the report has one.
struct CalibrationReportFile {
  /// The calibration: camera (size, intrinsics, lens), RMS and worst residual, standard deviations,
  /// every view (with cam_T_target, corners and residuals of a used one), coverage, warnings,
  /// pattern. Read bit for bit except cam_T_target (from its rvec/tvec, to rounding).
  CameraCalibrationResult result;
  std::optional<CameraModel> truth;  ///< The report's `truth` (intrinsics and lens; no image size).
};

/// Reads a file written from calibrationReportJson (version 1 or 2; a version 1 report has no
/// corners or residuals). Throws InputError naming the file when it is not such a report.
CalibrationReportFile readCalibrationReport(const std::filesystem::path& file);

}  // namespace armcal
