#include "armcal/report/validation_report.hpp"

#include "armcal/core/json_document.hpp"
#include "armcal/core/units.hpp"

namespace armcal {

namespace {
constexpr double kCm = 100.0;
using units::kDegPerRad;

std::vector<double> xyz(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
}  // namespace

Table validationMarkerTable(const MapValidation& v) {
  Table t("Camera w.r.t. each marker (paper Table 1; P_c = -R^T t, R_c = R^T)");
  t.addColumn("image").addColumn("id").addColumn("X_i", "cm", 2).addColumn("Y_i", "cm", 2).addColumn("Z_i", "cm", 2);
  t.addColumn("X_c", "cm", 2).addColumn("Y_c", "cm", 2).addColumn("Z_c", "cm", 2);
  t.addColumn("roll_c", "deg", 2).addColumn("pitch_c", "deg", 2).addColumn("yaw_c", "deg", 2);
  t.addColumn("rms", "px", 3).addColumn("ambiguous");
  for (const auto& m : v.markers) {
    t.addRow({m.image, static_cast<double>(m.id), m.cam_p_marker.x() * kCm, m.cam_p_marker.y() * kCm,
              m.cam_p_marker.z() * kCm, m.marker_p_cam.x() * kCm, m.marker_p_cam.y() * kCm, m.marker_p_cam.z() * kCm,
              m.marker_rpy_cam.x() * kDegPerRad, m.marker_rpy_cam.y() * kDegPerRad, m.marker_rpy_cam.z() * kDegPerRad,
              m.reprojection_rms_px, std::string(m.ambiguous ? "yes" : "no")});
  }
  return t;
}

Table validationNeighbourTable(const MapValidation& v) {
  Table t("Distances between neighbouring marker centres (paper Table 2)");
  t.addColumn("image").addColumn("id-id").addColumn("direction").addColumn("measured", "cm", 3);
  t.addColumn("true", "cm", 3).addColumn("error", "cm", 3).addColumn("error", "%", 3);
  for (const auto& n : v.neighbours) {
    t.addRow({n.image, std::to_string(n.id_a) + "-" + std::to_string(n.id_b),
              std::string(n.horizontal ? "horizontal" : "vertical"), n.measured_m * kCm, n.true_m * kCm,
              n.error_m * kCm, 100 * n.error_m / n.true_m});
  }
  return t;
}

Table validationSummaryTable(const MapValidation& v) {
  Table t("Summary (paper Table 3)");
  t.addColumn("reading").addColumn("horizontal", "cm", 4).addColumn("vertical", "cm", 4);
  t.addColumn("map distance", "cm", 3).addColumn("marker depth Z", "cm", 3);
  const auto& h = v.horizontal;
  const auto& w = v.vertical;
  const auto& d = v.distance;
  auto num = [](bool ok, double x) -> Cell { return ok ? Cell(x) : Cell(); };
  const bool hd = h.pairs > 0, vd = w.pairs > 0, md = d.images > 0, td = d.true_m.has_value() && md;
  t.addRow({std::string("measured"), num(hd, h.mean_measured_m * kCm), num(vd, w.mean_measured_m * kCm),
            num(md, d.mean_map_distance_m * kCm), d.mean_marker_depth_m * kCm});
  t.addRow({std::string("true value"), num(hd, h.mean_true_m * kCm), num(vd, w.mean_true_m * kCm),
            num(td, d.true_m.value_or(0) * kCm), Cell()});
  t.addRow(
      {std::string("error"), num(hd, h.error_m * kCm), num(vd, w.error_m * kCm), num(td, d.error_m * kCm), Cell()});
  t.addRow(
      {std::string("% error"), num(hd, h.percent_error), num(vd, w.percent_error), num(td, d.percent_error), Cell()});
  t.addRow({std::string("mean |error| per pair"), num(hd, h.mean_abs_error_m * kCm), num(vd, w.mean_abs_error_m * kCm),
            Cell(), Cell()});
  t.addNote(std::to_string(h.pairs) + " horizontal and " + std::to_string(w.pairs) +
            " vertical pair measurements; map distance = |P_c| from the map pose (camera to map origin)" +
            (td ? "" : "; give --true-distance for its error"));
  return t;
}

std::vector<std::string> validationCsvNames() {
  return {"table1_marker_poses.csv", "table2_neighbour_distances.csv", "table3_summary.csv"};
}

nlohmann::json distanceSummaryJson(const DistanceSummary& s) {
  return nlohmann::json{
      {"pairs", s.pairs},     {"mean_measured_m", s.mean_measured_m}, {"mean_true_m", s.mean_true_m},
      {"error_m", s.error_m}, {"percent_error", s.percent_error},     {"mean_abs_error_m", s.mean_abs_error_m}};
}

nlohmann::json validationSummaryJson(const MapValidation& v) {
  nlohmann::json j;
  j["horizontal"] = distanceSummaryJson(v.horizontal);
  j["vertical"] = distanceSummaryJson(v.vertical);
  j["distance"] = {{"images", v.distance.images},
                   {"mean_map_distance_m", v.distance.mean_map_distance_m},
                   {"mean_marker_depth_m", v.distance.mean_marker_depth_m},
                   {"true_m", v.distance.true_m ? nlohmann::json(*v.distance.true_m) : nlohmann::json()},
                   {"error_m", v.distance.error_m},
                   {"percent_error", v.distance.percent_error}};
  return j;
}

nlohmann::json validationImagesJson(const std::vector<ValidationImage>& images) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& im : images) {
    nlohmann::json e = {
        {"image", im.name}, {"markers", im.detections.markers.size()}, {"foreign_ids", im.detections.foreign_ids}};
    if (im.map_pose) {
      e["rms_px"] = im.map_pose->rms_px;
      e["distance_m"] = im.map_pose->map_p_cam.norm();
      e["cam_T_map"] = poseToRowMajor(im.map_pose->cam_T_map);
    }
    a.push_back(e);
  }
  return a;
}

nlohmann::json validationJson(const MapValidation& v, const std::vector<ValidationImage>& images,
                              const std::string& map_name, const ValidationSources& sources) {
  nlohmann::json doc = jsonDocument("armcal.validation", kValidationFormatVersion);
  doc["camera_file"] = sources.camera_file;
  doc["map"] = {{"name", map_name}, {"source", sources.map_source}};
  std::vector<std::string> names, without;
  for (const auto& im : images) {
    names.push_back(im.name);
    if (im.detections.markers.empty()) without.push_back(im.name);
  }
  doc["images"] = names;
  doc["images_without_map"] = without;
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& m : v.markers) {
    rows.push_back({{"image", m.image},
                    {"id", m.id},
                    {"cam_p_marker", xyz(m.cam_p_marker)},
                    {"marker_p_cam", xyz(m.marker_p_cam)},
                    {"marker_rpy_cam", xyz(m.marker_rpy_cam)},
                    {"rms_px", m.reprojection_rms_px},
                    {"ambiguous", m.ambiguous}});
  }
  doc["markers"] = rows;
  nlohmann::json nb = nlohmann::json::array();
  for (const auto& n : v.neighbours) {
    nb.push_back({{"image", n.image},
                  {"id_a", n.id_a},
                  {"id_b", n.id_b},
                  {"horizontal", n.horizontal},
                  {"measured_m", n.measured_m},
                  {"true_m", n.true_m},
                  {"error_m", n.error_m}});
  }
  doc["neighbours"] = nb;
  doc["image_results"] = validationImagesJson(images);
  doc.update(validationSummaryJson(v));
  doc["tables"] = {validationMarkerTable(v).toJson(), validationNeighbourTable(v).toJson(),
                   validationSummaryTable(v).toJson()};
  return doc;
}

}  // namespace armcal
