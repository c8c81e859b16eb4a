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
#include "armcal/report/table_units.hpp"
#include "armcal/report/validation_report.hpp"
#include "command.hpp"
#include "json_output.hpp"
#include "marker_run.hpp"

namespace {

namespace fs = std::filesystem;

struct Options {
  armcal::cli::MarkerRunOptions run;
  std::string csv_dir;
  std::string json;
  double true_distance = 0;
};

int run(const Options& o) {
  using namespace armcal;
  const Overwrite policy = o.run.force ? Overwrite::kAllow : Overwrite::kRefuse;
  const std::vector<std::string> csv_names = validationCsvNames();
  if (!o.csv_dir.empty()) {
    std::error_code ec;
    fs::create_directories(o.csv_dir, ec);
    if (!fs::is_directory(o.csv_dir)) throw InputError("--csv " + o.csv_dir + ": cannot create the directory");
    for (const auto& n : csv_names) checkWritable(fs::path(o.csv_dir) / n, policy);
  }
  armcal::cli::checkJsonOutput(o.json, policy);
  if (o.true_distance < 0 || !std::isfinite(o.true_distance)) throw InputError("--true-distance must be >= 0 metres");

  cli::MarkerRun run = cli::runMarkerPipeline(o.run, false);
  cli::reportImagesWithoutMap(run, "validate");
  std::vector<ValidationImage> imgs;
  for (const auto& r : run.results) imgs.push_back({r.file, r.detections, r.map_pose});
  const std::optional<double> truth = o.true_distance > 0 ? std::optional<double>(o.true_distance) : std::nullopt;
  const MapValidation v = validateMap(imgs, run.map, truth);
  const std::vector<Table> tables = {validationMarkerTable(v), validationNeighbourTable(v), validationSummaryTable(v)};
  // The console in the --deg/--mm units; the CSV and JSON keep the paper's cm and deg.
  for (const auto& t : tables) std::cout << "\n" << tableInUnits(t, o.run.console.units()).toText();
  if (!o.csv_dir.empty()) {
    for (std::size_t i = 0; i < tables.size(); ++i) {
      const fs::path p = fs::path(o.csv_dir) / csv_names[i];
      writeTextAtomically(p, tables[i].toCsv(), policy);
      std::cout << "wrote " << p.string() << "\n";
    }
  }
  if (!o.json.empty()) {
    const nlohmann::json doc = validationJson(v, imgs, run.map.name, {o.run.camera_file, o.run.map_file});
    armcal::cli::writeJsonOutput(o.json, doc, policy);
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
          "The console is in metres and radians (--mm, --deg), each header naming its unit; the CSV and\n"
          "JSON keep the paper's cm and deg whatever the flags. Formats: docs/formats/validation.md.");
      armcal::cli::addMarkerRunOptions(app, o->run);
      app.add_option("--csv", o->csv_dir, "Write the three tables as CSV into DIR");
      armcal::cli::addJsonOption(app, o->json, "Write the validation as JSON (armcal.validation v2)");
      app.add_option("--true-distance", o->true_distance,
                     "Measured distance from the camera to the map origin, metres (for the distance error)");
      return [o]() { return run(*o); };
    },
    41);

}  // namespace
