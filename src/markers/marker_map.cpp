// MarkerMap geometry, validation, the grid shorthand and the paper's presets.
#include "armcal/markers/marker_map.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "armcal/core/error.hpp"
#include "armcal/markers/dictionary.hpp"

namespace armcal {
namespace {

/// Corners of markers[index] in its sheet's plane (sheet x, y).
std::array<Eigen::Vector2d, 4> corners2d(const MarkerMap& map, std::size_t index) {
  const auto c3 = map.cornersInMap(index);
  const Pose sheet_T_map = map.mapTSheet(map.markers[index].sheet).inverse();
  std::array<Eigen::Vector2d, 4> out;
  for (int k = 0; k < 4; ++k) out[k] = (sheet_T_map * c3[k]).head<2>();
  return out;
}

/// Penetration depth of two convex quadrilaterals along their separating axes (separating axis
/// theorem): <= 0 when they are disjoint or only touch, > 0 (metres) when their interiors overlap.
double overlapDepth(const std::array<Eigen::Vector2d, 4>& a, const std::array<Eigen::Vector2d, 4>& b) {
  double depth = std::numeric_limits<double>::infinity();
  for (const auto* poly : {&a, &b}) {
    for (int e = 0; e < 4; ++e) {
      const Eigen::Vector2d edge = (*poly)[(e + 1) % 4] - (*poly)[e];
      const Eigen::Vector2d axis = Eigen::Vector2d(-edge.y(), edge.x()).normalized();
      double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
      for (const auto& p : a) {
        amin = std::min(amin, axis.dot(p));
        amax = std::max(amax, axis.dot(p));
      }
      for (const auto& p : b) {
        bmin = std::min(bmin, axis.dot(p));
        bmax = std::max(bmax, axis.dot(p));
      }
      depth = std::min(depth, std::min(amax, bmax) - std::max(amin, bmin));
    }
  }
  return depth;
}

std::string cm(double metres) {
  std::ostringstream s;
  s.precision(6);
  s << metres * 100 << " cm";
  return s.str();
}

}  // namespace

int MarkerMap::indexOf(int id) const {
  for (std::size_t i = 0; i < markers.size(); ++i) {
    if (markers[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

Pose MarkerMap::mapTSheet(int sheet) const {
  if (sheet < 0) return Pose::Identity();
  return sheets.at(static_cast<std::size_t>(sheet)).map_T_sheet;
}

bool MarkerMap::isFlat() const {
  for (const auto& m : markers) {
    if (m.sheet < 0) continue;
    const Pose& T = mapTSheet(m.sheet);
    if (std::abs(T.translation().z()) > 1e-12 || (T.linear().col(2) - Eigen::Vector3d::UnitZ()).norm() > 1e-12)
      return false;
  }
  return true;
}

MarkerMap MarkerMap::sheetMap(int sheet) const {
  MarkerMap out;
  out.name = sheet < 0 || sheets.at(static_cast<std::size_t>(sheet)).name.empty()
                 ? name
                 : name + "_" + sheets[static_cast<std::size_t>(sheet)].name;
  if (sheet >= 0 && sheets.at(static_cast<std::size_t>(sheet)).name.empty()) {
    for (const auto& m : markers)
      if (m.sheet == sheet) out.name = name + "_marker_" + std::to_string(m.id);
  }
  out.dictionary_name = dictionary_name;
  out.dictionary = dictionary;
  out.dictionary_file = dictionary_file;
  for (const auto& m : markers) {
    if (m.sheet != sheet) continue;
    MarkerPlacement p = m;
    p.sheet = -1;
    out.markers.push_back(p);
  }
  return out;
}

Pose MarkerMap::mapTMarker(std::size_t index) const {
  const MarkerPlacement& m = markers.at(index);
  Pose map_T_marker = mapTSheet(m.sheet);
  map_T_marker.translate(Eigen::Vector3d(m.x, m.y, 0.0));
  map_T_marker.rotate(Eigen::AngleAxisd(m.rotation, Eigen::Vector3d::UnitZ()));
  return map_T_marker;
}

std::array<Eigen::Vector3d, 4> MarkerMap::cornersInMap(std::size_t index) const {
  const double h = markers.at(index).size / 2;
  const Pose map_T_marker = mapTMarker(index);
  return {map_T_marker * Eigen::Vector3d(-h, h, 0), map_T_marker * Eigen::Vector3d(h, h, 0),
          map_T_marker * Eigen::Vector3d(h, -h, 0), map_T_marker * Eigen::Vector3d(-h, -h, 0)};
}

double MarkerMap::cellSize(std::size_t index) const {
  if (!dictionary) throw InputError("marker map '" + name + "': no dictionary loaded");
  return markers.at(index).size / (dictionary->markerSize + 2);
}

Eigen::AlignedBox2d MarkerMap::extent(int sheet) const {
  Eigen::AlignedBox2d box;
  const Pose sheet_T_map = mapTSheet(sheet).inverse();
  for (std::size_t i = 0; i < markers.size(); ++i) {
    if (markers[i].sheet != sheet) continue;
    for (const auto& c : cornersInMap(i)) box.extend((sheet_T_map * c).head<2>());
  }
  return box;
}

Eigen::AlignedBox3d MarkerMap::extent3d() const {
  Eigen::AlignedBox3d box;
  for (std::size_t i = 0; i < markers.size(); ++i) {
    for (const auto& c : cornersInMap(i)) box.extend(c);
  }
  return box;
}

void MarkerMap::validate(const std::string& where) const {
  if (!dictionary) throw InputError(where + ": field 'dictionary': no dictionary loaded");
  if (markers.empty()) throw InputError(where + ": field 'markers': the map has no markers");
  for (std::size_t s = 0; s < sheets.size(); ++s) {
    const std::string sw = where + ": sheets[" + std::to_string(s) + "]" +
                           (sheets[s].name.empty() ? std::string() : " ('" + sheets[s].name + "')");
    const Pose& T = sheets[s].map_T_sheet;
    if (!T.matrix().allFinite()) throw InputError(sw + ": pose is not finite");
    if ((T.linear().transpose() * T.linear() - Eigen::Matrix3d::Identity()).norm() > 1e-9 ||
        T.linear().determinant() < 0) {
      throw InputError(sw + ": pose is not a rotation and a translation");
    }
    if (T.translation().norm() > 1000) throw InputError(sw + ": position is more than 1 km from the map origin");
    for (std::size_t t = 0; t < s; ++t) {
      if (!sheets[s].name.empty() && sheets[s].name == sheets[t].name) {
        throw InputError(sw + ": field 'name': duplicate sheet name (also sheets[" + std::to_string(t) + "])");
      }
    }
  }
  const int n = dictionarySize(*dictionary);
  for (std::size_t i = 0; i < markers.size(); ++i) {
    const MarkerPlacement& m = markers[i];
    const std::string field = where + ": markers[" + std::to_string(i) + "] (id " + std::to_string(m.id) + ")";
    if (m.id < 0 || m.id >= n) {
      throw InputError(field + ": field 'id': " + std::to_string(m.id) + " is outside dictionary " + dictionary_name +
                       " (ids 0.." + std::to_string(n - 1) + ")");
    }
    if (!std::isfinite(m.size) || m.size <= 0 || m.size > 10.0) {
      throw InputError(field + ": field 'size': expected a marker side in (0, 10] m, got " + std::to_string(m.size) +
                       " m");
    }
    if (!std::isfinite(m.x) || !std::isfinite(m.y) || !std::isfinite(m.rotation)) {
      throw InputError(field + ": placement is not finite");
    }
    if (m.sheet < -1 || m.sheet >= static_cast<int>(sheets.size())) {
      throw InputError(field + ": sheet index " + std::to_string(m.sheet) + " out of range (the map has " +
                       std::to_string(sheets.size()) + " sheets)");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (markers[j].id == m.id) {
        throw InputError(field + ": field 'id': duplicate id " + std::to_string(m.id) + " (also markers[" +
                         std::to_string(j) + "])");
      }
    }
  }
  constexpr double kTouchTolerance = 1e-7;  // 0.1 µm: markers may touch but not overlap.
  for (std::size_t i = 0; i < markers.size(); ++i) {
    const auto ci = corners2d(*this, i);
    const Eigen::Vector3d centre_i = mapTMarker(i).translation();
    for (std::size_t j = 0; j < i; ++j) {
      if (markers[j].sheet != markers[i].sheet) {
        // Different sheets: only a coincidence of centres is certainly wrong (a 3-D overlap test
        // would refuse markers on the two faces of a box edge that only touch).
        const double d = (mapTMarker(j).translation() - centre_i).norm();
        if (d < 0.5 * std::min(markers[i].size, markers[j].size)) {
          throw InputError(where + ": markers[" + std::to_string(i) + "] (id " + std::to_string(markers[i].id) +
                           ") and markers[" + std::to_string(j) + "] (id " + std::to_string(markers[j].id) +
                           ") are on different sheets but their centres are only " + cm(d) + " apart");
        }
        continue;
      }
      const double d = overlapDepth(ci, corners2d(*this, j));
      if (d > kTouchTolerance) {
        throw InputError(where + ": markers[" + std::to_string(i) + "] (id " + std::to_string(markers[i].id) +
                         ") overlaps markers[" + std::to_string(j) + "] (id " + std::to_string(markers[j].id) +
                         ") by " + cm(d) + "; centres (" + cm(markers[i].x) + ", " + cm(markers[i].y) + ") and (" +
                         cm(markers[j].x) + ", " + cm(markers[j].y) + ")");
      }
    }
  }
}

std::vector<MarkerNeighbour> markerNeighbours(const MarkerMap& map) {
  std::vector<MarkerNeighbour> out;
  const auto& ms = map.markers;
  for (const bool horizontal : {true, false}) {
    std::vector<MarkerNeighbour> part;
    for (std::size_t a = 0; a < ms.size(); ++a) {
      int best = -1;
      double best_d = 0;
      for (std::size_t b = 0; b < ms.size(); ++b) {
        if (a == b || ms[a].sheet != ms[b].sheet) continue;
        const double dx = ms[b].x - ms[a].x, dy = ms[b].y - ms[a].y;
        const double half = 0.5 * std::min(ms[a].size, ms[b].size);
        const double along = horizontal ? dx : -dy;  // right, or down the page
        const double across = horizontal ? dy : dx;
        if (along <= 0 || std::abs(across) >= half) continue;
        if (best < 0 || along < best_d) {
          best = static_cast<int>(b);
          best_d = along;
        }
      }
      if (best < 0) continue;
      MarkerNeighbour n;
      n.id_a = ms[a].id;
      n.id_b = ms[best].id;
      n.horizontal = horizontal;
      n.dx = ms[best].x - ms[a].x;
      n.dy = ms[best].y - ms[a].y;
      n.distance = std::hypot(n.dx, n.dy);
      part.push_back(n);
    }
    std::stable_sort(part.begin(), part.end(),
                     [](const MarkerNeighbour& l, const MarkerNeighbour& r) { return l.id_a < r.id_a; });
    out.insert(out.end(), part.begin(), part.end());
  }
  return out;
}

MarkerMap makeGridMap(const std::string& name, const std::string& dictionary_name, int cols, int rows, int first_id,
                      double size, double pitch_x, double pitch_y, bool column_major) {
  const std::string where = "grid map '" + name + "'";
  if (cols < 1 || rows < 1) {
    throw InputError(where + ": expected at least 1x1 markers, got " + std::to_string(cols) + "x" +
                     std::to_string(rows));
  }
  if (!std::isfinite(size) || size <= 0) throw InputError(where + ": marker size must be > 0");
  if (!std::isfinite(pitch_x) || !std::isfinite(pitch_y) || (cols > 1 && pitch_x <= 0) || (rows > 1 && pitch_y <= 0)) {
    throw InputError(where + ": pitch must be > 0");
  }
  if (first_id < 0) throw InputError(where + ": first id must be >= 0, got " + std::to_string(first_id));
  MarkerMap map;
  map.name = name;
  map.dictionary_name = dictionary_name;
  map.dictionary = loadDictionary(dictionary_name);
  if (!predefinedDictionary(dictionary_name)) {
    map.dictionary_file = std::filesystem::absolute(dictionary_name).lexically_normal();
  }
  // Refused before any work: ids beyond the dictionary (and int overflow of the id arithmetic).
  const long long n_dict = dictionarySize(*map.dictionary);
  if (static_cast<long long>(cols) * rows > n_dict - first_id) {
    throw InputError(where + ": " + std::to_string(cols) + "x" + std::to_string(rows) + " markers from id " +
                     std::to_string(first_id) + " need ids up to " +
                     std::to_string(static_cast<long long>(first_id) + static_cast<long long>(cols) * rows - 1) +
                     ", outside dictionary " + dictionary_name + " (ids 0.." + std::to_string(n_dict - 1) + ")");
  }
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      MarkerPlacement m;
      m.id = first_id + (column_major ? c * rows + r : r * cols + c);
      m.x = (c - 0.5 * (cols - 1)) * pitch_x;
      m.y = (0.5 * (rows - 1) - r) * pitch_y;  // row 0 at the top of the page (map +y)
      m.size = size;
      map.markers.push_back(m);
    }
  }
  std::stable_sort(map.markers.begin(), map.markers.end(),
                   [](const MarkerPlacement& a, const MarkerPlacement& b) { return a.id < b.id; });
  map.validate(where);
  return map;
}

std::vector<std::string> markerMapPresetNames() { return {"paper_a", "paper_b", "paper_c"}; }

MarkerMap markerMapFileOrPreset(const std::string& name_or_path) {
  std::error_code ec;
  if (std::filesystem::exists(name_or_path, ec)) return loadMarkerMap(name_or_path);
  const auto presets = markerMapPresetNames();
  if (std::find(presets.begin(), presets.end(), name_or_path) != presets.end()) return markerMapPreset(name_or_path);
  std::string known;
  for (const auto& n : presets) known += (known.empty() ? "" : ", ") + n;
  throw InputError(name_or_path + ": no such map file (and not a preset: " + known + ")");
}

MarkerMap markerMapPreset(const std::string& name) {
  // The paper's Fig. 3 maps (section 3.2, Tables 2-3): DICT_6X6_250, true pitches from Table 3.
  if (name == "paper_a") return makeGridMap(name, "DICT_6X6_250", 2, 3, 14, 0.08, 0.1135, 0.0945, true);
  if (name == "paper_b") return makeGridMap(name, "DICT_6X6_250", 2, 3, 20, 0.08, 0.1134, 0.0958, true);
  if (name == "paper_c") return makeGridMap(name, "DICT_6X6_250", 3, 3, 1, 0.06, 0.0718, 0.0686, true);
  std::string known;
  for (const auto& n : markerMapPresetNames()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown map preset '" + name + "' (known: " + known + ")");
}

}  // namespace armcal
