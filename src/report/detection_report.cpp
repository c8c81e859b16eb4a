#include "armcal/report/detection_report.hpp"

#include <iomanip>
#include <sstream>

#include "armcal/core/error.hpp"
#include "armcal/core/json_document.hpp"
#include "armcal/core/transform.hpp"
#include "armcal/report/table.hpp"
#include "json_read.hpp"

namespace armcal {

namespace {

using report_detail::field;
using report_detail::fieldAs;

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json cornersJson(const MarkerCorners& c) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& q : c) a.push_back({q.x(), q.y()});
  return a;
}

nlohmann::json poseJson(const Pose& T) {
  cv::Vec3d r, t;
  toRvecTvec(T, r, t);
  return {{"matrix", poseToRowMajor(T)}, {"rvec", {r[0], r[1], r[2]}}, {"tvec", {t[0], t[1], t[2]}}};
}

nlohmann::json markerJson(const MarkerDetection& m) {
  nlohmann::json mj;
  mj["id"] = m.id;
  mj["corners_px"] = cornersJson(m.corners_px);
  mj["edge_rms_px"] = m.edge_rms_px;
  nlohmann::json cands = nlohmann::json::array();
  for (int k = 0; k < 2; ++k) {
    nlohmann::json c = poseJson(m.pose.cam_T_marker[k]);
    c["reprojection_rms_px"] = m.pose.reprojection_rms_px[k];
    cands.push_back(c);
  }
  mj["cam_T_marker"] = cands;
  mj["ambiguous"] = m.pose.ambiguous;
  const Pose marker_T_cam = m.pose.cam_T_marker[0].inverse();
  mj["marker_p_cam"] = vec(marker_T_cam.translation());
  mj["marker_rpy_cam"] = vec(rollPitchYaw(marker_T_cam.rotation()));
  return mj;
}

nlohmann::json mapPoseJson(const MapPose& mp) {
  nlohmann::json p = poseJson(mp.cam_T_map);
  nlohmann::json cov = nlohmann::json::array();
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b) cov.push_back(mp.covariance(a, b));
  p["covariance_rvec_tvec"] = cov;
  p["map_p_cam"] = vec(mp.map_p_cam);
  p["map_p_cam_sigma"] = vec(mp.map_p_cam_covariance.diagonal().cwiseMax(0).cwiseSqrt());
  p["map_rpy_cam"] = vec(mp.map_rpy_cam);
  p["distance_m"] = mp.map_p_cam.norm();
  p["rms_px"] = mp.rms_px;
  p["max_px"] = mp.max_px;
  p["sigma_px"] = mp.sigma_px;
  p["used_ids"] = mp.used_ids;
  nlohmann::json rej = nlohmann::json::array();
  for (const auto& x : mp.rejected) rej.push_back({{"id", x.id}, {"rms_px", x.rms_px}, {"reason", x.reason}});
  p["rejected"] = rej;
  nlohmann::json res = nlohmann::json::array();
  for (const auto& c : mp.residuals)
    res.push_back({{"id", c.id},
                   {"corner", c.corner},
                   {"residual_px", {c.residual_px.x(), c.residual_px.y()}},
                   {"used", c.used}});
  p["residuals"] = res;
  return p;
}

MarkerCorners cornersFromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 4) throw InputError(where + ": expected 4 corners [u, v]");
  MarkerCorners c;
  for (std::size_t k = 0; k < 4; ++k) {
    if (!j[k].is_array() || j[k].size() != 2) throw InputError(where + ": expected 4 corners [u, v]");
    c[k] =
        Eigen::Vector2d(report_detail::valueAs<double>(j[k][0], where), report_detail::valueAs<double>(j[k][1], where));
  }
  return c;
}

DetectionRecord detectionRecordFromJson(const nlohmann::json& j, const std::string& where) {
  DetectionRecord r;
  r.file = fieldAs<std::string>(j, "file", where);
  r.status = fieldAs<std::string>(j, "status", where);
  const nlohmann::json& markers = field(j, "markers", where);
  if (!markers.is_array()) throw InputError(where + ": field 'markers': expected an array");
  for (std::size_t i = 0; i < markers.size(); ++i) {
    const std::string mw = where + ": markers[" + std::to_string(i) + "]";
    r.markers.emplace_back(jsonInt(field(markers[i], "id", mw), mw + ": field 'id'"),
                           cornersFromJson(field(markers[i], "corners_px", mw), mw + ": corners_px"));
  }
  r.foreign_ids = fieldAs<std::vector<int>>(j, "foreign_ids", where);
  const nlohmann::json& pose = field(j, "cam_T_map", where);
  if (!pose.is_null()) {
    r.cam_T_map =
        report_detail::poseBitForBit(field(pose, "matrix", where + ": cam_T_map"), where + ": cam_T_map.matrix");
    r.used_ids = fieldAs<std::vector<int>>(pose, "used_ids", where + ": cam_T_map");
  }
  r.map_pose_error = j.value("map_pose_error", std::string());
  const bool ok = r.status == "ok";
  if (r.status != "ok" && r.status != "map_not_found" && r.status != "no_map_pose") {
    throw InputError(where + ": field 'status': expected ok, map_not_found or no_map_pose, got '" + r.status + "'");
  }
  if (ok != r.cam_T_map.has_value() || (r.status == "map_not_found") != r.markers.empty()) {
    throw InputError(where + ": field 'status' '" + r.status + "' does not match its markers and cam_T_map");
  }
  return r;
}

DetectionsFile detectionsFromJson(const nlohmann::json& doc, const std::string& where) {
  DetectionsFile f;
  f.camera_file = fieldAs<std::string>(doc, "camera_file", where);
  f.map_source = fieldAs<std::string>(field(doc, "map", where), "source", where + ": map");
  const nlohmann::json& images = field(doc, "images", where);
  if (!images.is_array()) throw InputError(where + ": field 'images': expected an array");
  for (std::size_t i = 0; i < images.size(); ++i) {
    f.images.push_back(detectionRecordFromJson(images[i], where + ": images[" + std::to_string(i) + "]"));
  }
  f.images_without_map = fieldAs<std::vector<std::string>>(doc, "images_without_map", where);
  return f;
}

}  // namespace

std::string mapDetectionText(const std::string& file, const MapDetection& d, const MarkerMap& map,
                             const DisplayUnits& u) {
  std::ostringstream line;
  line << std::fixed << std::setprecision(2);
  line << d.detections.markers.size() << "/" << map.markers.size() << " markers of map " << map.name;
  if (d.map_pose) {
    const MapPose& mp = *d.map_pose;
    const Eigen::Vector3d p = mp.map_p_cam;
    line << std::setprecision(u.lengthDecimals(1)) << ", camera at (" << u.length(p.x()) << ", " << u.length(p.y())
         << ", " << u.length(p.z()) << ") " << u.lengthName() << " in the map frame, distance " << u.length(p.norm())
         << " " << u.lengthName() << ", reprojection RMS " << std::setprecision(3) << mp.rms_px << " px, max "
         << mp.max_px << " px";
    for (const auto& rej : mp.rejected) line << "\n  rejected from the map pose: " << rej.reason;
  } else if (!d.detections.markers.empty()) {
    line << ", no map pose: " << d.map_pose_error;
  }
  for (const auto& rej : d.detections.rejected) line << "\n  dropped: " << rej.reason;
  if (!d.detections.foreign_ids.empty()) {
    line << "\n  ignored " << d.detections.foreign_ids.size() << " marker(s) of the dictionary not in the map (ids";
    for (int id : d.detections.foreign_ids) line << " " << id;
    line << ")";
  }
  // The file name first; when the message does not fit on its line, the name stands alone and the
  // message wraps below it, so that where it wraps does not depend on the path's length.
  const std::string text = line.str();
  const std::string one = file + ": " + text;
  if (displayWidth(one.substr(0, one.find('\n'))) <= kConsoleColumns) return wrapText(one, kConsoleColumns, "    ");
  return file + ":\n" + wrapText("    " + text, kConsoleColumns, "    ");
}

nlohmann::json mapDetectionJson(const std::string& file, const MapDetection& d) {
  const MarkerDetections& det = d.detections;
  nlohmann::json j;
  j["file"] = file;
  j["status"] = d.status();
  j["used_hints"] = det.used_hints;
  j["search"] = det.used_hints ? "hints" : (det.used_coarse_search ? "coarse" : "thorough");
  j["candidate_downscale"] = det.downscale;
  nlohmann::json markers = nlohmann::json::array();
  for (const auto& m : det.markers) markers.push_back(markerJson(m));
  j["markers"] = markers;
  nlohmann::json rejected = nlohmann::json::array();
  for (const auto& x : det.rejected)
    rejected.push_back({{"id", x.id}, {"corners_px", cornersJson(x.corners_px)}, {"reason", x.reason}});
  j["dropped_detections"] = rejected;
  j["foreign_ids"] = det.foreign_ids;
  if (d.map_pose) {
    j["cam_T_map"] = mapPoseJson(*d.map_pose);
  } else {
    j["cam_T_map"] = nullptr;
    if (!d.map_pose_error.empty()) j["map_pose_error"] = d.map_pose_error;
  }
  return j;
}

nlohmann::json detectionsJson(const DetectionsDocument& doc) {
  if (doc.map == nullptr) throw Error("detectionsJson: the document has no map");
  nlohmann::json j = jsonDocument("armcal.detections", kDetectionsFormatVersion);
  j["camera_file"] = doc.camera_file;
  j["map"] = {{"name", doc.map->name},
              {"source", doc.map_source},
              {"dictionary", doc.map->dictionary_name},
              {"markers", doc.map->markers.size()}};
  j["refinement"] = doc.refinement;
  j["outlier_px"] = doc.outlier_px;
  nlohmann::json images = nlohmann::json::array();
  for (const auto& [file, d] : doc.images) images.push_back(mapDetectionJson(file, d));
  j["images"] = images;
  j["images_without_map"] = doc.images_without_map;
  return j;
}

DetectionsFile readDetections(const std::filesystem::path& file) {
  return report_detail::readDocument(file, "armcal.detections", kDetectionsFormatVersion, "detections",
                                     "docs/formats/detections.md", detectionsFromJson);
}

}  // namespace armcal
