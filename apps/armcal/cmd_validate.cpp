// `armcal validate`: the paper's check of a calibration with a marker map (section 3.2, Tables 1–3):
// camera pose w.r.t. each marker, neighbour distances from single-marker poses vs the map's truth,
// and the map-to-camera distance (docs/markers_detection.md, docs/formats/validation.md).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include "armcal/core/error.hpp"
#include "armcal/core/json_document.hpp"
#include "armcal/markers/map_validation.hpp"
#include "armcal/report/table.hpp"
#include "command.hpp"
#include "marker_run.hpp"

namespace {

namespace fs = std::filesystem;

struct Options {
  armcal::cli::MarkerRunOptions run;
  std::string csv_dir;
  std::string json;
  double true_distance = 0;
};

constexpr double kCm = 100.0;
constexpr double kDeg = 180.0 / M_PI;

armcal::Table markerTable(const armcal::MapValidation& v) {
  armcal::Table t("Camera w.r.t. each marker (paper Table 1; P_c = -R^T t, R_c = R^T)");
  t.addColumn("image").addColumn("id").addColumn("X_i", "cm", 2).addColumn("Y_i", "cm", 2).addColumn("Z_i", "cm", 2);
  t.addColumn("X_c", "cm", 2).addColumn("Y_c", "cm", 2).addColumn("Z_c", "cm", 2);
  t.addColumn("roll_c", "deg", 2).addColumn("pitch_c", "deg", 2).addColumn("yaw_c", "deg", 2);
  t.addColumn("rms", "px", 3).addColumn("ambiguous");
  for (const auto& m : v.markers) {
    t.addRow({m.image, static_cast<double>(m.id), m.cam_p_marker.x() * kCm, m.cam_p_marker.y() * kCm,
              m.cam_p_marker.z() * kCm, m.marker_p_cam.x() * kCm, m.marker_p_cam.y() * kCm,
              m.marker_p_cam.z() * kCm, m.marker_rpy_cam.x() * kDeg, m.marker_rpy_cam.y() * kDeg,
              m.marker_rpy_cam.z() * kDeg, m.reprojection_rms_px, std::string(m.ambiguous ? "yes" : "no")});
  }
  return t;
}

armcal::Table neighbourTable(const armcal::MapValidation& v) {
  armcal::Table t("Distances between neighbouring marker centres (paper Table 2)");
  t.addColumn("image").addColumn("id-id").addColumn("direction").addColumn("measured", "cm", 3);
  t.addColumn("true", "cm", 3).addColumn("error", "cm", 3).addColumn("error", "%", 3);
  for (const auto& n : v.neighbours) {
    t.addRow({n.image, std::to_string(n.id_a) + "-" + std::to_string(n.id_b),
              std::string(n.horizontal ? "horizontal" : "vertical"), n.measured_m * kCm, n.true_m * kCm,
              n.error_m * kCm, 100 * n.error_m / n.true_m});
  }
  return t;
}

armcal::Table summaryTable(const armcal::MapValidation& v) {
  armcal::Table t("Summary (paper Table 3)");
  t.addColumn("reading").addColumn("horizontal", "cm", 4).addColumn("vertical", "cm", 4);
  t.addColumn("map distance", "cm", 3).addColumn("marker depth Z", "cm", 3);
  const auto& h = v.horizontal;
  const auto& w = v.vertical;
  const auto& d = v.distance;
  auto num = [](bool ok, double x) -> armcal::Cell { return ok ? armcal::Cell(x) : armcal::Cell(); };
  const bool hd = h.pairs > 0, vd = w.pairs > 0, md = d.images > 0, td = d.true_m.has_value() && md;
  t.addRow({std::string("measured"), num(hd, h.mean_measured_m * kCm), num(vd, w.mean_measured_m * kCm),
            num(md, d.mean_map_distance_m * kCm), d.mean_marker_depth_m * kCm});
  t.addRow({std::string("true value"), num(hd, h.mean_true_m * kCm), num(vd, w.mean_true_m * kCm),
            num(td, d.true_m.value_or(0) * kCm), armcal::Cell()});
  t.addRow({std::string("error"), num(hd, h.error_m * kCm), num(vd, w.error_m * kCm), num(td, d.error_m * kCm),
            armcal::Cell()});
  t.addRow({std::string("% error"), num(hd, h.percent_error), num(vd, w.percent_error), num(td, d.percent_error),
            armcal::Cell()});
  t.addRow({std::string("mean |error| per pair"), num(hd, h.mean_abs_error_m * kCm), num(vd, w.mean_abs_error_m * kCm),
            armcal::Cell(), armcal::Cell()});
  t.addNote(std::to_string(h.pairs) + " horizontal and " + std::to_string(w.pairs) +
            " vertical pair measurements; map distance = |P_c| from the map pose (camera to map origin)" +
            (td ? "" : "; give --true-distance for its error"));
  return t;
}

int run(const Options& o) {
  using namespace armcal;
  const Overwrite policy = o.run.force ? Overwrite::kAllow : Overwrite::kRefuse;
  const std::vector<std::string> csv_names = {"table1_marker_poses.csv", "table2_neighbour_distances.csv",
                                              "table3_summary.csv"};
  if (!o.csv_dir.empty()) {
    std::error_code ec;
    fs::create_directories(o.csv_dir, ec);
    if (!fs::is_directory(o.csv_dir)) throw InputError("--csv " + o.csv_dir + ": cannot create the directory");
    for (const auto& n : csv_names) checkWritable(fs::path(o.csv_dir) / n, policy);
  }
  if (!o.json.empty()) checkWritable(o.json, policy);
  if (o.true_distance < 0 || !std::isfinite(o.true_distance)) throw InputError("--true-distance must be >= 0 metres");

  cli::MarkerRun run = cli::runMarkerPipeline(o.run, false);
  cli::reportImagesWithoutMap(run, "validate");
  std::vector<ValidationImage> imgs;
  for (const auto& r : run.results) imgs.push_back({r.file, r.detections, r.map_pose});
  const std::optional<double> truth = o.true_distance > 0 ? std::optional<double>(o.true_distance) : std::nullopt;
  const MapValidation v = validateMap(imgs, run.map, truth);
  const std::vector<Table> tables = {markerTable(v), neighbourTable(v), summaryTable(v)};
  for (const auto& t : tables) std::cout << "\n" << t.toText();
  if (!o.csv_dir.empty()) {
    for (std::size_t i = 0; i < tables.size(); ++i) {
      const fs::path p = fs::path(o.csv_dir) / csv_names[i];
      writeTextAtomically(p, tables[i].toCsv(), policy);
      std::cout << "wrote " << p.string() << "\n";
    }
  }
  if (!o.json.empty()) {
    nlohmann::json doc = jsonDocument("armcal.validation", 1);
    doc["camera_file"] = o.run.camera_file;
    doc["map"] = {{"name", run.map.name}, {"source", o.run.map_file}};
    doc["images"] = o.run.images;
    doc["images_without_map"] = run.without_map;
    auto summary = [](const DistanceSummary& s) {
      return nlohmann::json{{"pairs", s.pairs},           {"mean_measured_m", s.mean_measured_m},
                            {"mean_true_m", s.mean_true_m}, {"error_m", s.error_m},
                            {"percent_error", s.percent_error}, {"mean_abs_error_m", s.mean_abs_error_m}};
    };
    doc["horizontal"] = summary(v.horizontal);
    doc["vertical"] = summary(v.vertical);
    doc["distance"] = {{"images", v.distance.images},
                       {"mean_map_distance_m", v.distance.mean_map_distance_m},
                       {"mean_marker_depth_m", v.distance.mean_marker_depth_m},
                       {"true_m", v.distance.true_m ? nlohmann::json(*v.distance.true_m) : nlohmann::json()},
                       {"error_m", v.distance.error_m},
                       {"percent_error", v.distance.percent_error}};
    nlohmann::json tj = nlohmann::json::array();
    for (const auto& t : tables) tj.push_back(t.toJson());
    doc["tables"] = tj;
    writeJsonAtomically(o.json, doc, policy);
    std::cout << "wrote " << o.json << "\n";
  }
  return 0;
}

const bool registered = armcal::cli::registerCommand(
    "validate", "Check a calibration with a marker map: the paper's Tables 1-3",
    [](CLI::App& app) -> armcal::cli::Runner {
      auto o = std::make_shared<Options>();
      app.footer(
          "Examples:\n"
          "  armcal validate --camera cam.yaml --map a.yaml img_*.png --csv tables/ --json validation.json\n"
          "  armcal validate --camera cam.yaml --map paper_a shot.png --true-distance 1.1234\n"
          "Prints (and writes as CSV/JSON) the paper's section 3.2 check: the camera's position and\n"
          "orientation w.r.t. each marker (Table 1, eq. 14), the centre-to-centre distances of\n"
          "horizontally and vertically neighbouring markers measured from single-marker poses vs the\n"
          "map's truth (Table 2), and their averages, errors and % errors with the map-to-camera\n"
          "distance (Table 3). Images without the map are warned about; exit 3 when none had it.\n"
          "Formats: docs/formats/validation.md.");
      armcal::cli::addMarkerRunOptions(app, o->run);
      app.add_option("--csv", o->csv_dir, "Write the three tables as CSV into DIR");
      app.add_option("--json", o->json, "Write the validation as JSON (armcal.validation v1)");
      app.add_option("--true-distance", o->true_distance,
                     "Measured distance from the camera to the map origin, metres (for the distance error)");
      return [o]() { return run(*o); };
    },
    41);

}  // namespace
