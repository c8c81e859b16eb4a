// `armcal map`: define a marker map (make), print it at exact size (print), show its truth (show).
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "armcal/camera/camera_io.hpp"
#include "armcal/camera/image_file.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/json_document.hpp"
#include "armcal/core/transform.hpp"
#include "armcal/core/units.hpp"
#include "armcal/markers/dictionary.hpp"
#include "armcal/markers/free_markers.hpp"
#include "armcal/markers/map_builder.hpp"
#include "armcal/markers/map_printer.hpp"
#include "armcal/markers/marker_map.hpp"
#include "armcal/report/marker_map_plot.hpp"
#include "armcal/report/table.hpp"
#include "armcal/report/table_units.hpp"
#include "command.hpp"
#include "console_units.hpp"
#include "entry_checks.hpp"
#include "json_output.hpp"
#include "option_checks.hpp"
#include "renamed_option.hpp"

namespace {

struct Options {
  // shared
  std::string input, preset, output;
  bool force = false;
  // make
  std::string grid, pitch, order = "column", dictionary = "DICT_6X6_250", name;
  int first_id = 0;
  double size = 0;
  bool cm = false;
  // print
  std::string paper = "a4";
  double dpi = 600;
  bool no_decorations = false;
  // show
  std::string format = "text";
  // build
  std::string camera_file, image_size, marker_sizes, sheets, plot;
  // show, build
  std::string json;
  armcal::cli::ConsoleUnitFlags console;  // --deg / --mm: the printed units (the JSON keeps cm and deg)
  double marker_size = 0;
  int reference = -1;
  std::vector<std::string> images;
};

armcal::MarkerMap inputMap(const Options& o) {
  if (o.input.empty() == o.preset.empty()) throw armcal::InputError("give exactly one of a map FILE or --preset");
  return o.preset.empty() ? armcal::loadMarkerMap(o.input) : armcal::markerMapPreset(o.preset);
}

std::vector<double> parseNumbers(const std::string& text, char sep, const std::string& flag) {
  std::vector<double> out;
  std::stringstream s(text);
  std::string part;
  while (std::getline(s, part, sep)) {
    try {
      std::size_t used = 0;
      out.push_back(std::stod(part, &used));
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw armcal::InputError(flag + ": expected numbers separated by '" + std::string(1, sep) + "', got '" + text +
                               "'");
    }
  }
  return out;
}

int runMake(const Options& o) {
  using namespace armcal;
  const Overwrite policy = o.force ? Overwrite::kAllow : Overwrite::kRefuse;
  if (o.output.empty()) throw InputError("-o/--output: required");
  checkWritable(o.output, policy);
  MarkerMap map;
  if (!o.preset.empty()) {
    if (!o.grid.empty()) throw InputError("give either --preset or --grid, not both");
    map = markerMapPreset(o.preset);
  } else {
    if (o.grid.empty()) throw InputError("give --grid COLSxROWS (with --size and --pitch) or --preset");
    const auto dims = parseNumbers(o.grid, 'x', "--grid");
    if (dims.size() != 2 || dims[0] != std::floor(dims[0]) || dims[1] != std::floor(dims[1])) {
      throw InputError("--grid: expected COLSxROWS such as 2x3, got '" + o.grid + "'");
    }
    if (dims[0] < 1 || dims[1] < 1 || dims[0] > 1e5 || dims[1] > 1e5)
      throw InputError("--grid: expected 1 to 100000 markers each way, got '" + o.grid + "'");
    if (o.size <= 0) throw InputError("--size: expected the marker side (> 0), got " + std::to_string(o.size));
    if (o.order != "column" && o.order != "row")
      throw InputError("--order: expected 'column' or 'row', got '" + o.order + "'");
    std::vector<double> pitch = o.pitch.empty() ? std::vector<double>{} : parseNumbers(o.pitch, ',', "--pitch");
    if (pitch.size() == 1) pitch.push_back(pitch[0]);
    if (pitch.size() != 2) throw InputError("--pitch: expected PX,PY (or one value for both), got '" + o.pitch + "'");
    const double unit = o.cm ? 0.01 : 1.0;
    std::ostringstream size_text;
    size_text << o.size << (o.cm ? " (--cm)" : "");
    cli::warnIfMillimetres("--size", size_text.str(), o.size * unit);
    const std::string name = o.name.empty() ? std::filesystem::path(o.output).stem().string() : o.name;
    map = makeGridMap(name, o.dictionary, static_cast<int>(dims[0]), static_cast<int>(dims[1]), o.first_id,
                      o.size * unit, pitch[0] * unit, pitch[1] * unit, o.order == "column");
  }
  if (!o.name.empty()) map.name = o.name;
  saveMarkerMap(o.output, map, policy);
  const auto box = map.extent();
  std::cout << "wrote " << o.output << ": " << map.markers.size() << " markers, " << map.dictionary_name << ", "
            << box.sizes().x() * 100 << " x " << box.sizes().y() * 100 << " cm\n";
  return 0;
}

// Prints one flat map (a whole flat map, or one sheet of a 3-D map) and says how to check it.
void printOne(const armcal::MarkerMap& map, const std::string& output, const Options& o, armcal::Overwrite policy) {
  using namespace armcal;
  PrintOptions opts;
  opts.paper = o.paper;
  opts.dpi = o.dpi;
  opts.decorations = !o.no_decorations;
  const PrintLayout layout = printMarkerMap(map, output, opts, policy);
  std::cout.setf(std::ios::fixed);
  std::cout.precision(1);
  std::cout << "wrote " << output << ": map '" << map.name << "' on " << layout.paper << " ("
            << layout.page_width * 1000 << " x " << layout.page_height * 1000 << " mm), smallest margin "
            << layout.min_margin * 1000 << " mm\n";
  std::ostringstream check;
  check.setf(std::ios::fixed);
  check.precision(2);
  check << "print it at 100 % (\"actual size\"), then check with a vernier: marker side "
        << map.markers.front().size * 1000 << " mm";
  bool said_h = false, said_v = false;
  for (const auto& n : markerNeighbours(map)) {
    bool& said = n.horizontal ? said_h : said_v;
    if (said) continue;
    said = true;
    check << (n.horizontal ? ", horizontal pitch " : ", vertical pitch ") << n.distance * 1000 << " mm";
  }
  check << " (armcal map show lists every pair)";
  std::cout << wrapText(check.str(), kConsoleColumns, "  ") << "\n";
  for (const auto& w : layout.warnings) std::cerr << "armcal map print: warning: " << w << "\n";
}

int runPrint(const Options& o) {
  using namespace armcal;
  const Overwrite policy = o.force ? Overwrite::kAllow : Overwrite::kRefuse;
  if (o.output.empty()) throw InputError("-o/--output: required (a .pdf, .svg or .png file)");
  const MarkerMap map = inputMap(o);
  if (map.sheets.empty()) {
    checkWritable(o.output, policy);
    printOne(map, o.output, o, policy);
    return 0;
  }
  // A 3-D map: every sheet (and the markers on the map's plane) on its own page at true scale,
  // OUTPUT's stem + "_" + the sheet's name. All outputs are checked before any is written.
  const std::filesystem::path out(o.output);
  std::vector<std::pair<MarkerMap, std::string>> pages;
  for (int k = -1; k < static_cast<int>(map.sheets.size()); ++k) {
    MarkerMap sheet = map.sheetMap(k);
    if (sheet.markers.empty()) continue;
    const std::string suffix = sheet.name.size() > map.name.size() ? sheet.name.substr(map.name.size()) : "_plane";
    const std::filesystem::path page = out.parent_path() / (out.stem().string() + suffix + out.extension().string());
    checkWritable(page, policy);
    pages.emplace_back(std::move(sheet), page.string());
  }
  std::cout << "map '" << map.name << "' has " << pages.size() << " flat sheets; one file each:\n";
  for (const auto& [sheet, page] : pages) printOne(sheet, page, o, policy);
  return 0;
}

/// `--format`'s rendering; `--format json` was replaced by `--json FILE|-` (docs/cli.md).
std::string render(const armcal::Table& t, const std::string& format) {
  if (format == "text") return t.toText();
  if (format == "csv") return t.toCsv();
  if (format == "md") return t.toMarkdown();
  if (format == "json")
    throw armcal::InputError(
        "--format json is now --json FILE ('--json -' prints the JSON on stdout), as on every "
        "command");
  throw armcal::InputError("--format: expected text, csv or md, got '" + format + "'");
}

int runShow(const Options& o) {
  using namespace armcal;
  render(Table(), o.format);  // a bad --format is refused before anything is written
  const Overwrite policy = o.force ? Overwrite::kAllow : Overwrite::kRefuse;
  cli::requireDistinctOutputs({o.plot, o.json});
  cli::checkJsonOutput(o.json, policy);
  const MarkerMap map = inputMap(o);
  if (!o.plot.empty()) {
    checkWritable(o.plot, policy);
    markerMapFigure(map, {}, "Marker map '" + map.name + "'").writeSvg(o.plot, policy);
    std::cout << "wrote " << o.plot << "\n";
  }
  Table markers("Marker map '" + map.name + "' (" + map.dictionary_name + ")");
  // The note's extent in the file's cm (armcal.map_show) and in the console's units.
  const DisplayUnits shown = o.console.units();
  std::ostringstream note, shown_note;
  if (map.sheets.empty()) {
    markers.addColumn("id")
        .addColumn("x", "cm", 3)
        .addColumn("y", "cm", 3)
        .addColumn("rotation", "deg", 2)
        .addColumn("side", "cm", 3);
    for (const auto& m : map.markers) {
      markers.addRow({std::to_string(m.id), m.x * 100, m.y * 100, units::degreesFromRadians(m.rotation), m.size * 100});
    }
    const auto box = map.extent();
    note << "extent " << box.sizes().x() * 100 << " x " << box.sizes().y() * 100
         << " cm; map frame x right, y up, origin as the file states";
    shown_note << "extent " << shown.length(box.sizes().x()) << " x " << shown.length(box.sizes().y()) << " "
               << shown.lengthName() << "; map frame x right, y up, origin as the file states";
  } else {
    // A 3-D map: every marker's pose map_T_marker (centre and roll/pitch/yaw) in the map frame.
    markers.addColumn("id")
        .addColumn("sheet")
        .addColumn("x", "cm", 3)
        .addColumn("y", "cm", 3)
        .addColumn("z", "cm", 3)
        .addColumn("roll", "deg", 2)
        .addColumn("pitch", "deg", 2)
        .addColumn("yaw", "deg", 2)
        .addColumn("side", "cm", 3);
    for (std::size_t i = 0; i < map.markers.size(); ++i) {
      const auto& m = map.markers[i];
      const Pose T = map.mapTMarker(i);
      const Eigen::Vector3d rpy = rollPitchYaw(T.linear()).unaryExpr(&units::degreesFromRadians);
      const std::string sheet = m.sheet < 0 ? "(map plane)"
                                : map.sheets[static_cast<std::size_t>(m.sheet)].name.empty()
                                    ? "(alone)"
                                    : map.sheets[static_cast<std::size_t>(m.sheet)].name;
      markers.addRow({std::to_string(m.id), sheet, T.translation().x() * 100, T.translation().y() * 100,
                      T.translation().z() * 100, rpy.x(), rpy.y(), rpy.z(), m.size * 100});
    }
    const auto box = map.extent3d();
    note << "3-D map, " << map.sheets.size() << " sheets; extent " << box.sizes().x() * 100 << " x "
         << box.sizes().y() * 100 << " x " << box.sizes().z() * 100
         << " cm; marker poses map_T_marker in the map frame";
    shown_note << "3-D map, " << map.sheets.size() << " sheets; extent " << shown.length(box.sizes().x()) << " x "
               << shown.length(box.sizes().y()) << " x " << shown.length(box.sizes().z()) << " " << shown.lengthName()
               << "; marker poses map_T_marker in the map frame";
  }
  Table shown_markers = tableInUnits(markers, shown);
  markers.addNote(note.str());
  shown_markers.addNote(shown_note.str());
  Table neighbours(map.sheets.empty() ? "Neighbour distances, truth (cf. the paper's Table 2)"
                                      : "Neighbour distances on each sheet, truth");
  neighbours.addColumn("pair")
      .addColumn("direction")
      .addColumn("dx", "cm", 3)
      .addColumn("dy", "cm", 3)
      .addColumn("distance", "cm", 3);
  for (const auto& n : markerNeighbours(map)) {
    neighbours.addRow({std::to_string(n.id_a) + "-" + std::to_string(n.id_b), n.horizontal ? "horizontal" : "vertical",
                       n.dx * 100, n.dy * 100, n.distance * 100});
  }
  std::cout << render(shown_markers, o.format) << "\n" << render(tableInUnits(neighbours, shown), o.format);
  if (!o.json.empty()) {
    nlohmann::json doc = jsonDocument("armcal.map_show", 1);
    doc["map"] = map.name;
    doc["markers"] = markers.toJson();
    doc["neighbours"] = neighbours.toJson();
    cli::writeJsonOutput(o.json, doc, policy);
  }
  return 0;
}

int runBuild(const Options& o) {
  using namespace armcal;
  const Overwrite policy = o.force ? Overwrite::kAllow : Overwrite::kRefuse;
  if (o.output.empty()) throw InputError("-o/--output: required (the map file to write)");
  cli::requireInputFiles(o.images);
  checkWritable(o.output, policy);
  cli::checkJsonOutput(o.json, policy);
  if (!o.plot.empty()) checkWritable(o.plot, policy);
  cli::requireDistinctOutputs({o.output, o.json, o.plot});
  if (o.marker_size == 0 && o.marker_sizes.empty())
    throw InputError("give --marker-size SIDE (metres) and/or --marker-sizes ID=SIDE,...");
  const MarkerSizes sizes = MarkerSizes::parse(o.marker_size, o.marker_sizes, "--marker-size/--marker-sizes");
  cli::warnMarkerSidesIfMillimetres(sizes.per_id);
  const CameraModel camera = loadCamera(o.camera_file, nullptr, cli::parseImageSize(o.image_size));
  const auto dictionary = loadDictionary(o.dictionary);
  MapBuildOptions bo;
  bo.reference_id = o.reference;
  if (!o.sheets.empty()) bo.rigid_sheets = loadMarkerMap(o.sheets);
  // Detection.
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<MapBuildView> views;
  for (std::size_t i = 0; i < o.images.size(); ++i) {
    if (cli::interrupted()) throw InputError("interrupted: nothing written");
    const cv::Mat gray = readGrayImage(o.images[i]);
    if (gray.cols != camera.width || gray.rows != camera.height) {
      std::ostringstream m;
      m << o.images[i] << ": image is " << gray.cols << "x" << gray.rows << " px but camera " << o.camera_file
        << " is calibrated for " << camera.width << "x" << camera.height << " px";
      throw InputError(m.str());
    }
    views.push_back({o.images[i], detectFreeMarkers(gray, *dictionary, sizes, camera)});
    cli::printProgress("map build: detect", i + 1, o.images.size(), o.images[i]);
  }
  const double detect_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string name = o.name.empty() ? std::filesystem::path(o.output).stem().string() : o.name;
  const MapBuildResult r = buildMarkerMap(views, camera, o.dictionary, name, bo);
  Table t("Built map '" + name + "': " + std::to_string(r.markers.size()) + " markers, reference " +
          std::to_string(r.reference_id));
  t.addColumn("id")
      .addColumn("sheet")
      .addColumn("views")
      .addColumn("rms", "px", 3)
      .addColumn("x", "cm", 3)
      .addColumn("y", "cm", 3)
      .addColumn("z", "cm", 3)
      .addColumn("sigma_pos", "mm", 3)
      .addColumn("sigma_rot", "deg", 4);
  for (const BuiltMarker& m : r.markers) {
    const Eigen::Vector3d p = m.map_T_marker.translation() * 100;
    t.addRow({std::to_string(m.id), m.reference ? "(reference)" : m.sheet, static_cast<double>(m.views), m.rms_px,
              p.x(), p.y(), p.z(), m.position_sigma.norm() * 1e3, units::degreesFromRadians(m.orientation_sigma)});
  }
  int used = 0;
  for (const auto& v : r.views) used += v.used;
  std::ostringstream note;
  note << used << "/" << views.size() << " images used; corner RMS " << r.rms_px << " px (noise sigma " << r.sigma_px
       << " px); detection " << detect_s << " s, initialisation " << r.init_seconds << " s, adjustment "
       << r.solve_seconds << " s";
  t.addNote(note.str());
  std::cout << tableInUnits(t, o.console.units()).toText();
  for (const auto& w : r.warnings) std::cerr << "armcal map build: warning: " << w << "\n";
  saveMarkerMap(o.output, r.map, policy);
  std::cout << "wrote " << o.output << "\n";
  if (!o.json.empty()) {
    nlohmann::json doc = jsonDocument("armcal.map_build", 1);
    doc["camera_file"] = o.camera_file;
    doc["dictionary"] = o.dictionary;
    doc["map_file"] = o.output;
    doc["seconds_detection"] = detect_s;
    doc.update(mapBuildReportJson(r));
    cli::writeJsonOutput(o.json, doc, policy);
  }
  if (!o.plot.empty()) {
    std::vector<Pose> map_T_cams;
    for (const auto& v : r.views)
      if (v.used) map_T_cams.push_back(v.cam_T_map.inverse());
    markerMapFigure(r.map, map_T_cams, "Built map '" + name + "' and the camera poses").writeSvg(o.plot, policy);
    std::cout << "wrote " << o.plot << "\n";
  }
  return 0;
}

const bool registered = armcal::cli::registerCommand(
    "map", "Define, print at exact size and show a marker map; build one from photographs",
    [](CLI::App& app) -> armcal::cli::Runner {
      auto o = std::make_shared<Options>();
      app.require_subcommand(1);
      app.footer(
          "Examples:\n"
          "  armcal map make --preset paper_a -o paper_a.yaml\n"
          "  armcal map make --grid 2x3 --first-id 14 --size 0.08 --pitch 0.1135,0.0945 -o a.yaml\n"
          "  armcal map print a.yaml -o a.pdf                 # A4, vector, exact size\n"
          "  armcal map print --preset paper_c -o c.png --dpi 300 --paper fit\n"
          "  armcal map show a.yaml                           # markers and neighbour distances\n"
          "  armcal map build --camera cam.yaml --marker-size 0.07 -o built.yaml --json r.json img_*.png\n"
          "Map files: docs/formats/marker_map.md. How to print and check a map: docs/markers_maps.md.");

      CLI::App* make = app.add_subcommand("make", "Write a map file from the grid shorthand or a preset");
      make->add_option("--grid", o->grid, "COLSxROWS markers, e.g. 2x3");
      make->add_option("--first-id", o->first_id, "Id of the top-left marker (default 0)");
      make->add_option("--size", o->size, "Marker side (black square), metres (cm with --cm)")
          ->check(armcal::cli::inRange(armcal::NumberRange::positive().upTo(100)));
      make->add_option("--pitch", o->pitch, "Centre pitch PX,PY (horizontal,vertical), metres (cm with --cm)");
      make->add_option("--order", o->order, "Id order: 'column' (down each column, as the paper) or 'row'")
          ->capture_default_str();
      make->add_option("--dictionary", o->dictionary, "OpenCV dictionary name or custom dictionary file")
          ->capture_default_str();
      make->add_option("--name", o->name, "Map name printed on the sheet (default: output file stem)");
      make->add_flag("--cm", o->cm, "--size and --pitch are in centimetres");
      make->add_option("--preset", o->preset, "Write a built-in map: paper_a, paper_b, paper_c");
      make->add_option("-o,--output", o->output, "Map file to write (YAML)")->required();
      make->add_flag("--force", o->force, "Overwrite an existing output");
      make->footer("The grid's origin is its centre; row 1 is at the top of the page (map +y).");

      CLI::App* print = app.add_subcommand("print", "Write a printable PDF/SVG/PNG of a map at exact physical size");
      print->add_option("file", o->input, "Map file");
      print->add_option("--preset", o->preset, "Print a built-in map instead: paper_a, paper_b, paper_c");
      print->add_option("-o,--output", o->output, "Output .pdf (vector), .svg (vector) or .png (raster)")->required();
      print->add_option("--dpi", o->dpi, "PNG resolution, dots per inch")
          ->check(armcal::cli::inRange(armcal::NumberRange::between(10, 2400, "dpi")))
          ->capture_default_str();
      print
          ->add_option("--paper", o->paper,
                       "a4 | letter (orientation chosen to fit) | a4-portrait | a4-landscape | letter-portrait | "
                       "letter-landscape | fit")
          ->capture_default_str();
      print->add_flag("--no-decorations", o->no_decorations, "Markers only: no rulers, scale bar, labels or text");
      print->add_flag("--force", o->force, "Overwrite an existing output");
      print->footer(
          "Print the PDF at 100 % / \"actual size\" (never \"fit to page\"), then measure a marker's side and\n"
          "the centre pitch with a vernier; the sheet prints their nominal values, and a scale bar and\n"
          "rulers to check the printer's scale in both directions.");

      CLI::App* show = app.add_subcommand("show", "Print a map's markers and true neighbour distances");
      show->add_option("file", o->input, "Map file");
      show->add_option("--preset", o->preset, "Show a built-in map instead: paper_a, paper_b, paper_c");
      show->add_option("--format", o->format, "Console tables as text, csv or md")->capture_default_str();
      armcal::cli::addJsonOption(*show, o->json, "Write both tables as JSON (armcal.map_show v1)");
      show->add_option("--plot", o->plot, "Also write an SVG drawing the map in 3-D");
      show->add_flag("--force", o->force, "Overwrite an existing --plot or --json file");
      armcal::cli::addConsoleUnitFlags(*show, o->console);
      show->footer(
          "The console tables are in metres and radians (--mm, --deg), each header naming its unit; the\n"
          "JSON (armcal.map_show) keeps the paper's cm and deg whatever the flags.");

      CLI::App* build = app.add_subcommand("build", "Build a 3-D map from photographs of markers placed by hand");
      build->add_option("images", o->images, "Images of the markers")->required();
      build->add_option("--camera", o->camera_file, "Camera calibration file (OpenCV YAML or ROS camera_info)")
          ->required();
      armcal::cli::imageSizeOption(*build, o->image_size);
      build->add_option("--dictionary", o->dictionary, "The markers' dictionary")->capture_default_str();
      build->add_option("--marker-size", o->marker_size, "Printed marker side, metres")
          ->check(armcal::cli::metresInRange("--marker-size", armcal::NumberRange::positive("m").upTo(10), 0.5));
      build->add_option("--marker-sizes", o->marker_sizes, "Sides of particular ids, ID=SIDE,... (metres)");
      build->add_option("--reference", o->reference, "Marker that defines the map frame (default: the one seen most)");
      build->add_option("--sheets", o->sheets, "Map file whose sheets are kept rigid (markers printed on one sheet)");
      build->add_option("--name", o->name, "Map name (default: output file stem)");
      build->add_option("-o,--output", o->output, "Map file to write (armcal.marker_map v2)")->required();
      armcal::cli::addJsonOption(*build, o->json, "Write the build report as JSON (armcal.map_build v1)");
      armcal::cli::addRenamedOption(*build, "--report", "--json", "every command's JSON document is --json FILE");
      build->add_option("--plot", o->plot, "SVG to write: the markers and camera poses in 3-D");
      build->add_flag("--force", o->force, "Overwrite existing outputs");
      armcal::cli::addConsoleUnitFlags(*build, o->console);
      build->footer(
          "Detects every marker in each image, initialises each marker's pose from single-marker poses\n"
          "(the IPPE ambiguity resolved across images), then bundle-adjusts all marker and camera poses\n"
          "on every corner (docs/markers_maps.md, 'Build a map from photographs'). Prints per marker the\n"
          "images, corner RMS and position/orientation sigma; warns about markers never connected to\n"
          "the rest, seen in one image, or disagreeing (wrong size?). Nothing is written on failure.\n"
          "The console table is in metres and radians (--mm, --deg); the map file and the JSON keep their documented "
          "units.");

      return [o, make, print, show, build]() {
        if (build->parsed()) return runBuild(*o);
        if (make->parsed()) return runMake(*o);
        if (print->parsed()) return runPrint(*o);
        if (show->parsed()) return runShow(*o);
        throw armcal::InputError("expected a subcommand: make, print, show or build");
      };
    },
    20);

}  // namespace
