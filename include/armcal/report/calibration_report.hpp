// armcal/report/calibration_report.hpp — the tables and JSON of a camera calibration.
//
// A calibration is judged by more than its RMS (mrcal's lesson): the report shows RMS and the worst
// residual, every view's RMS with outliers flagged, the standard deviation of every intrinsic, the
// rejected views with the reason, and how much of the image the corners covered.
//
//   armcal::CameraCalibrationResult r = armcal::calibrateCameraFromViews(views, pattern, {});
//   std::cout << armcal::calibrationSummaryTable(r).toText() << armcal::intrinsicsTable(r).toText();
//   armcal::writeJsonAtomically("report.json", armcal::calibrationReportJson(r), armcal::Overwrite::kRefuse);
#pragma once

#include <nlohmann/json.hpp>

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

/// The whole report as a JSON document (format "armcal.calibration_report", version 1):
/// camera, rms_px, worst_px, std_dev, views[], coverage, warnings, and the three tables.
nlohmann::json calibrationReportJson(const CameraCalibrationResult& result, const CameraModel* truth = nullptr);

}  // namespace armcal
