// Reading and writing marker map files (docs/formats/marker_map.md).
#include <charconv>
#include <cmath>
#include <sstream>

#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "armcal/core/yaml_keys.hpp"
#include "armcal/core/yaml_util.hpp"
#include "armcal/markers/dictionary.hpp"
#include "armcal/markers/marker_map.hpp"

namespace armcal {
namespace fs = std::filesystem;
namespace {

constexpr const char* kFormat = "armcal.marker_map";
constexpr int kFormatVersion = 2;  // 2: sheets and markers placed by a full pose

/// Shortest decimal text that reads back to exactly `v`.
std::string exact(double v) {
  if (v == 0) return "0";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

double unitScale(const YAML::Node& root, const std::string& where) {
  if (!root["units"]) return 1.0;
  const std::string u = yamlString(root, "units", where);
  if (u == "m") return 1.0;
  if (u == "cm") return 0.01;
  if (u == "mm") return 0.001;
  throw InputError(where + ": field 'units': expected 'm', 'cm' or 'mm', got '" + u + "'");
}

void checkKeys(const YAML::Node& node, std::initializer_list<const char*> known, const std::string& where) {
  requireKnownKeys(node, std::vector<std::string>(known.begin(), known.end()), where);
}

/// Where a planar layout's markers go while reading.
struct Layout {
  MarkerMap* map;
  int sheet;  // -1: the map's plane
  bool has_default_size;
  double default_size;  // metres
  double scale;         // file units -> metres
  int version;
  std::string name;  // for the grid's errors
};

/// A pose from `position` [x, y, z] (file units) with `rpy` / `rpy_deg` (roll, pitch, yaw; default
/// 0), or from `matrix_key` (a 4x4 row-major matrix, translation in file units).
Pose readPose(const YAML::Node& node, const char* matrix_key, const std::string& where, double scale) {
  if (node[matrix_key]) {
    if (node["position"] || node["rpy"] || node["rpy_deg"]) {
      throw InputError(where + ": give '" + matrix_key + "' or 'position' with 'rpy', not both");
    }
    std::vector<double> m = yamlDoubles(node, matrix_key, 16, where);
    for (int r = 0; r < 3; ++r) m[static_cast<std::size_t>(r * 4 + 3)] *= scale;
    const std::string what = where + ": field '" + matrix_key + "'";
    return poseFromRowMajor(m, what);
  }
  const std::vector<double> p = yamlDoubles(node, "position", 3, where);
  if (node["rpy"] && node["rpy_deg"]) throw InputError(where + ": give 'rpy' (rad) or 'rpy_deg', not both");
  std::vector<double> rpy{0, 0, 0};
  if (node["rpy"]) rpy = yamlDoubles(node, "rpy", 3, where);
  if (node["rpy_deg"]) {
    rpy = yamlDoubles(node, "rpy_deg", 3, where);
    for (double& a : rpy) a *= units::kRadPerDeg;
  }
  for (const double a : rpy) {
    if (std::abs(a) > 100) throw InputError(where + ": field 'rpy': angles beyond ±100 rad are not angles");
  }
  Pose T = Pose::Identity();
  T.linear() = fromRollPitchYaw(rpy[0], rpy[1], rpy[2]);
  T.translation() = Eigen::Vector3d(p[0], p[1], p[2]) * scale;
  return T;
}

/// Reads `markers` or `grid` of `node` into layout.map (on layout.sheet). On the map's plane
/// (sheet -1) of a version-2 file a marker may instead be placed alone by its full pose.
void readLayout(const YAML::Node& node, const std::string& where, const Layout& layout) {
  MarkerMap& map = *layout.map;
  const double scale = layout.scale;
  if (node["grid"]) {
    const std::string gw = where + ": grid";
    const YAML::Node g = node["grid"];
    if (!g.IsMap()) throw InputError(gw + ": expected a mapping {cols, rows, first_id, pitch, order}");
    checkKeys(g, {"cols", "rows", "first_id", "pitch", "order"}, gw);
    if (!layout.has_default_size) throw InputError(where + ": missing field 'marker_size' (required with 'grid')");
    const auto pitch = yamlDoubles(g, "pitch", 2, gw);
    std::string order = g["order"] ? yamlString(g, "order", gw) : "column";
    if (order != "column" && order != "row") {
      throw InputError(gw + ": field 'order': expected 'column' or 'row', got '" + order + "'");
    }
    MarkerMap grid;
    try {
      grid = makeGridMap(layout.name, map.dictionary_file.empty() ? map.dictionary_name : map.dictionary_file.string(),
                         yamlInt(g, "cols", gw), yamlInt(g, "rows", gw), g["first_id"] ? yamlInt(g, "first_id", gw) : 0,
                         layout.default_size, pitch[0] * scale, pitch[1] * scale, order == "column");
    } catch (const InputError& e) {
      throw InputError(gw + ": " + e.what());
    }
    for (MarkerPlacement m : grid.markers) {
      m.sheet = layout.sheet;
      map.markers.push_back(m);
    }
    return;
  }
  const YAML::Node ms = yamlRequire(node, "markers", where);
  if (!ms.IsSequence()) throw InputError(where + ": field 'markers': expected a list of {id, x, y}");
  for (std::size_t i = 0; i < ms.size(); ++i) {
    const std::string mw = where + ": markers[" + std::to_string(i) + "]";
    const YAML::Node m = ms[i];
    if (!m.IsMap()) throw InputError(mw + ": expected a mapping {id, x, y, rotation, size}");
    const bool posed = m["position"] || m["map_T_marker"] || m["rpy"] || m["rpy_deg"];
    if (posed && layout.version < 2) {
      throw InputError(mw + ": a marker placed by its pose (position, rpy, map_T_marker) needs format_version: 2");
    }
    if (posed && layout.sheet >= 0) {
      throw InputError(mw + ": a sheet is flat: place its markers by x, y and rotation in the sheet's frame");
    }
    if (posed) {
      checkKeys(m, {"id", "position", "rpy", "rpy_deg", "map_T_marker", "size"}, mw);
    } else {
      checkKeys(m, {"id", "x", "y", "rotation", "rotation_deg", "size"}, mw);
    }
    MarkerPlacement p;
    p.id = yamlInt(m, "id", mw);
    p.sheet = layout.sheet;
    if (posed) {
      map.sheets.push_back({"", readPose(m, "map_T_marker", mw, scale)});
      p.sheet = static_cast<int>(map.sheets.size()) - 1;
    } else {
      p.x = yamlDouble(m, "x", mw) * scale;
      p.y = yamlDouble(m, "y", mw) * scale;
      if (m["rotation"] && m["rotation_deg"])
        throw InputError(mw + ": give 'rotation' (rad) or 'rotation_deg', not both");
      p.rotation = m["rotation_deg"] ? units::radiansFromDegrees(yamlDouble(m, "rotation_deg", mw))
                                     : yamlDoubleOr(m, "rotation", 0.0, mw);
    }
    if (m["size"]) {
      p.size = yamlDouble(m, "size", mw) * scale;
    } else if (layout.has_default_size) {
      p.size = layout.default_size;
    } else {
      throw InputError(mw + ": missing field 'size' (and the map has no 'marker_size')");
    }
    map.markers.push_back(p);
  }
}

}  // namespace

static MarkerMap parseMarkerMapBody(const std::string& yaml_text, const std::string& where, const fs::path& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw InputError(where + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) + ", column " +
                     std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw InputError(where + ": expected a YAML mapping (a marker map file)");
  checkKeys(root,
            {"format", "format_version", "name", "dictionary", "units", "marker_size", "markers", "grid", "sheets"},
            where);
  const std::string format = yamlString(root, "format", where);
  if (format != kFormat) {
    throw InputError(where + ": field 'format': expected '" + std::string(kFormat) + "', got '" + format + "'");
  }
  const int version = yamlInt(root, "format_version", where);
  if (version < 1 || version > kFormatVersion) {
    throw InputError(where + ": field 'format_version': this armcal reads version " + std::to_string(kFormatVersion) +
                     ", the file has " + std::to_string(version));
  }
  const double scale = unitScale(root, where);
  MarkerMap map;
  map.name = root["name"] ? yamlString(root, "name", where) : fs::path(where).stem().string();
  map.dictionary_name = root["dictionary"] ? yamlString(root, "dictionary", where) : "DICT_6X6_250";
  if (predefinedDictionary(map.dictionary_name)) {
    map.dictionary = loadDictionary(map.dictionary_name);
  } else {
    fs::path dict_path(map.dictionary_name);
    if (dict_path.is_relative()) dict_path = base_dir / dict_path;
    try {
      map.dictionary = loadDictionary(dict_path.string());
    } catch (const InputError& e) {
      throw InputError(where + ": field 'dictionary': " + e.what());
    }
    map.dictionary_file = fs::absolute(dict_path).lexically_normal();
  }
  const bool has_default_size = static_cast<bool>(root["marker_size"]);
  const double default_size = has_default_size ? yamlDouble(root, "marker_size", where) * scale : 0.0;
  if (version < 2) {
    for (const char* key : {"sheets"}) {
      if (root[key]) throw InputError(where + ": field '" + key + "': needs format_version: 2 (the file says 1)");
    }
  }
  Layout top{&map, -1, has_default_size, default_size, scale, version, map.name};
  if (root["grid"] && root["markers"]) throw InputError(where + ": give either 'markers' or 'grid', not both");
  if (root["grid"] || root["markers"] || !root["sheets"]) readLayout(root, where, top);
  if (root["sheets"]) {
    const YAML::Node sheets = root["sheets"];
    if (!sheets.IsSequence())
      throw InputError(where + ": field 'sheets': expected a list of {name, position, rpy, markers}");
    for (std::size_t i = 0; i < sheets.size(); ++i) {
      const YAML::Node sh = sheets[i];
      const std::string sw = where + ": sheets[" + std::to_string(i) + "]";
      if (!sh.IsMap()) throw InputError(sw + ": expected a mapping {name, position, rpy, markers}");
      checkKeys(sh, {"name", "position", "rpy", "rpy_deg", "map_T_sheet", "marker_size", "markers", "grid"}, sw);
      MarkerSheet sheet;
      sheet.name = yamlString(sh, "name", sw);
      if (sheet.name.empty()) throw InputError(sw + ": field 'name': must not be empty");
      sheet.map_T_sheet = readPose(sh, "map_T_sheet", sw, scale);
      map.sheets.push_back(sheet);
      Layout layout = top;
      layout.sheet = static_cast<int>(map.sheets.size()) - 1;
      layout.name = map.name + "_" + sheet.name;
      if (sh["marker_size"]) {
        layout.has_default_size = true;
        layout.default_size = yamlDouble(sh, "marker_size", sw) * scale;
      }
      if (sh["grid"] && sh["markers"]) throw InputError(sw + ": give either 'markers' or 'grid', not both");
      readLayout(sh, sw, layout);
    }
  }
  map.validate(where);
  return map;
}

MarkerMap parseMarkerMap(const std::string& yaml_text, const std::string& where, const fs::path& base_dir) {
  return withYamlErrors(where, [&] { return parseMarkerMapBody(yaml_text, where, base_dir); });
}

MarkerMap loadMarkerMap(const fs::path& path) {
  const std::string text = readTextFile(path);
  fs::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  return parseMarkerMap(text, path.string(), dir);
}

std::string markerMapYaml(const MarkerMap& map, const fs::path& out_dir) {
  std::string dictionary = map.dictionary_name;
  if (!map.dictionary_file.empty()) {
    std::error_code ec;
    const fs::path rel = fs::relative(map.dictionary_file, fs::absolute(out_dir.empty() ? "." : out_dir), ec);
    dictionary = (ec || rel.empty()) ? map.dictionary_file.string() : rel.string();
  }
  const bool v1 = map.sheets.empty();
  std::ostringstream s;
  s << "# armcal marker map (docs/formats/marker_map.md). Units: metres, radians.\n"
    << "format: " << kFormat << "\n"
    << "format_version: " << (v1 ? 1 : kFormatVersion) << "\n"
    << "name: " << YAML::Node(map.name) << "\n"
    << "dictionary: " << YAML::Node(dictionary) << "\n"
    << "units: m\n";
  bool same_size = !map.markers.empty();
  for (const auto& m : map.markers) same_size = same_size && m.size == map.markers.front().size;
  if (same_size) s << "marker_size: " << exact(map.markers.front().size) << "\n";
  auto triple = [](const Eigen::Vector3d& v) {
    return "[" + exact(v.x()) + ", " + exact(v.y()) + ", " + exact(v.z()) + "]";
  };
  auto pose = [&](const Pose& T) {
    return "position: " + triple(T.translation()) + ", rpy: " + triple(rollPitchYaw(T.linear()));
  };
  auto planar = [&](const MarkerPlacement& m, const char* indent) {
    s << indent << "- {id: " << m.id << ", x: " << exact(m.x) << ", y: " << exact(m.y)
      << ", rotation: " << exact(m.rotation);
    if (!same_size) s << ", size: " << exact(m.size);
    s << "}\n";
  };
  // A sheet written as one marker's pose: unnamed, exactly that marker, at the sheet's origin.
  std::vector<int> count(map.sheets.size(), 0);
  for (const auto& m : map.markers)
    if (m.sheet >= 0) ++count[static_cast<std::size_t>(m.sheet)];
  auto alone = [&](const MarkerPlacement& m) {
    return m.sheet >= 0 && map.sheets[static_cast<std::size_t>(m.sheet)].name.empty() &&
           count[static_cast<std::size_t>(m.sheet)] == 1 && m.x == 0 && m.y == 0 && m.rotation == 0;
  };
  bool any_top = false;
  for (const auto& m : map.markers) any_top = any_top || m.sheet < 0 || alone(m);
  if (any_top) s << "markers:\n";
  for (const auto& m : map.markers) {
    if (m.sheet < 0) {
      planar(m, "  ");
    } else if (alone(m)) {
      s << "  - {id: " << m.id << ", " << pose(map.sheets[static_cast<std::size_t>(m.sheet)].map_T_sheet);
      if (!same_size) s << ", size: " << exact(m.size);
      s << "}\n";
    }
  }
  bool any_sheet = false;
  for (std::size_t k = 0; k < map.sheets.size(); ++k) {
    bool written_here = false;
    for (const auto& m : map.markers) {
      if (m.sheet != static_cast<int>(k) || alone(m)) continue;
      if (!any_sheet) s << "sheets:\n";
      any_sheet = true;
      if (!written_here) {
        const std::string name = map.sheets[k].name.empty() ? "sheet_" + std::to_string(k) : map.sheets[k].name;
        s << "  - name: " << YAML::Node(name) << "\n"
          << "    position: " << triple(map.sheets[k].map_T_sheet.translation()) << "\n"
          << "    rpy: " << triple(rollPitchYaw(map.sheets[k].map_T_sheet.linear())) << "\n"
          << "    markers:\n";
        written_here = true;
      }
      planar(m, "      ");
    }
  }
  return s.str();
}

void saveMarkerMap(const fs::path& path, const MarkerMap& map, Overwrite policy) {
  map.validate("marker map '" + map.name + "'");
  fs::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  writeTextAtomically(path, markerMapYaml(map, dir), policy);
}

}  // namespace armcal
