// MarkerMap: presets, geometry, file round trips, dictionaries and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "armcal/core/error.hpp"
#include "armcal/markers/dictionary.hpp"
#include "armcal/markers/marker_map.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

void writeFile(const std::filesystem::path& p, const std::string& text) {
  std::ofstream f(p);
  f << text;
}

MarkerMap parse(const std::string& body, const std::filesystem::path& dir = ".") {
  return parseMarkerMap("format: armcal.marker_map\nformat_version: 1\n" + body, "test.yaml", dir);
}

std::string errorOf(const std::string& body) {
  try {
    parse(body);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(MarkerMapPreset, PaperAHasTheTable2Layout) {
  const MarkerMap map = markerMapPreset("paper_a");
  ASSERT_EQ(map.markers.size(), 6u);
  EXPECT_EQ(map.dictionary_name, "DICT_6X6_250");
  const auto at = [&](int id) { return map.markers[static_cast<std::size_t>(map.indexOf(id))]; };
  // 14-15-16 run down the first column, 17-18-19 down the second (paper Table 2).
  EXPECT_LT(at(14).x, 0);
  EXPECT_GT(at(14).y, 0);
  EXPECT_NEAR(at(14).x, at(15).x, 1e-15);
  EXPECT_NEAR(at(14).y - at(15).y, 0.0945, 1e-15);
  EXPECT_NEAR(at(15).y - at(16).y, 0.0945, 1e-15);
  EXPECT_NEAR(at(17).x - at(14).x, 0.1135, 1e-15);
  EXPECT_NEAR(at(17).y, at(14).y, 1e-15);
  // Origin at the grid centre.
  double sx = 0, sy = 0;
  for (const auto& m : map.markers) {
    sx += m.x;
    sy += m.y;
    EXPECT_EQ(m.size, 0.08);
  }
  EXPECT_NEAR(sx, 0, 1e-15);
  EXPECT_NEAR(sy, 0, 1e-15);
  EXPECT_EQ(map.indexOf(13), -1);
}

TEST(MarkerMapPreset, NeighboursAreThePaperTruthValues) {
  struct Expect {
    const char* name;
    double h, v;
    std::size_t nh, nv;
  };
  for (const Expect& e : {Expect{"paper_a", 0.1135, 0.0945, 3, 4}, Expect{"paper_b", 0.1134, 0.0958, 3, 4},
                          Expect{"paper_c", 0.0718, 0.0686, 6, 6}}) {
    const auto ns = markerNeighbours(markerMapPreset(e.name));
    std::size_t nh = 0, nv = 0;
    for (const auto& n : ns) {
      (n.horizontal ? nh : nv)++;
      EXPECT_NEAR(n.distance, n.horizontal ? e.h : e.v, 1e-12) << e.name << " " << n.id_a << "-" << n.id_b;
    }
    EXPECT_EQ(nh, e.nh) << e.name;
    EXPECT_EQ(nv, e.nv) << e.name;
  }
  const auto ns = markerNeighbours(markerMapPreset("paper_a"));
  EXPECT_EQ(ns[0].id_a, 14);
  EXPECT_EQ(ns[0].id_b, 17);
  EXPECT_TRUE(ns[0].horizontal);
  EXPECT_EQ(ns[3].id_a, 14);
  EXPECT_EQ(ns[3].id_b, 15);
  EXPECT_FALSE(ns[3].horizontal);
}

TEST(MarkerMapPreset, PresetsFitA4WithMargins) {
  // A4 is 210 x 297 mm. Report the margins each preset leaves in portrait and landscape.
  for (const auto& name : markerMapPresetNames()) {
    const auto box = markerMapPreset(name).extent();
    const double w = box.sizes().x(), h = box.sizes().y();
    const double portrait = std::min(0.210 - w, 0.297 - h) / 2;
    const double landscape = std::min(0.297 - w, 0.210 - h) / 2;
    EXPECT_GT(std::max(portrait, landscape), 0.005) << name;  // >= 5 mm (printers' unprintable edge)
    RecordProperty(name + "_portrait_margin_mm", std::to_string(portrait * 1000));
    RecordProperty(name + "_landscape_margin_mm", std::to_string(landscape * 1000));
  }
  EXPECT_NEAR(markerMapPreset("paper_a").extent().sizes().x(), 0.1935, 1e-12);
  EXPECT_NEAR(markerMapPreset("paper_a").extent().sizes().y(), 0.269, 1e-12);
  EXPECT_THROW(markerMapPreset("paper_z"), InputError);
}

TEST(MarkerMapGeometry, CornersFollowTheConventionUnderRandomPlacements) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-1, 1), ang(-M_PI, M_PI), size(0.01, 0.2);
  MarkerMap map;
  map.dictionary = loadDictionary("DICT_6X6_250");
  for (int k = 0; k < 200; ++k) {
    MarkerPlacement m{k, pos(rng), pos(rng), k < 4 ? k * M_PI / 2 : ang(rng), size(rng)};
    map.markers = {m};
    const auto c = map.cornersInMap(0);
    const Eigen::Vector3d u(std::cos(m.rotation), std::sin(m.rotation), 0);   // marker x in map
    const Eigen::Vector3d v(-std::sin(m.rotation), std::cos(m.rotation), 0);  // marker y in map
    EXPECT_NEAR(((c[1] - c[0]) - m.size * u).norm(), 0, 1e-12);               // top edge runs along marker +x
    EXPECT_NEAR(((c[0] - c[3]) - m.size * v).norm(), 0, 1e-12);               // left edge runs up marker +y
    EXPECT_NEAR(((c[0] + c[2]) / 2 - Eigen::Vector3d(m.x, m.y, 0)).norm(), 0, 1e-12);
    const Pose map_T_marker = map.mapTMarker(0);
    EXPECT_NEAR((map_T_marker * Eigen::Vector3d(m.size / 2, -m.size / 2, 0) - c[2]).norm(), 0, 1e-12);
    EXPECT_NEAR(map_T_marker.linear().determinant(), 1.0, 1e-12);
  }
}

TEST(MarkerMapFile, RoundTripIsExactForRandomMaps) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ang(-M_PI, M_PI), size(0.005, 0.05);
  const auto dir = test::scratchDir("roundtrip");
  for (int trial = 0; trial < 20; ++trial) {
    MarkerMap map;
    map.name = "random map " + std::to_string(trial);
    map.dictionary_name = trial % 2 ? "DICT_4X4_50" : "DICT_ARUCO_ORIGINAL";
    map.dictionary = loadDictionary(map.dictionary_name);
    const bool same = trial % 3 == 0;
    for (int k = 0; k < 12; ++k) {  // non-overlapping: one marker per 0.1 m cell of a 4x3 grid
      map.markers.push_back({(k * 7 + trial) % 50, (k % 4) * 0.1 + 0.01 * ang(rng), (k / 4) * 0.1,
                             k == 0 ? 0.0 : ang(rng), same ? 0.03 : size(rng)});
    }
    const auto path = dir / ("m" + std::to_string(trial) + ".yaml");
    saveMarkerMap(path, map, Overwrite::kRefuse);
    const MarkerMap back = loadMarkerMap(path);
    EXPECT_EQ(back.name, map.name);
    EXPECT_EQ(back.dictionary_name, map.dictionary_name);
    ASSERT_EQ(back.markers.size(), map.markers.size());
    for (std::size_t i = 0; i < map.markers.size(); ++i) {
      EXPECT_EQ(back.markers[i].id, map.markers[i].id);
      EXPECT_EQ(back.markers[i].x, map.markers[i].x);
      EXPECT_EQ(back.markers[i].y, map.markers[i].y);
      EXPECT_EQ(back.markers[i].rotation, map.markers[i].rotation);
      EXPECT_EQ(back.markers[i].size, map.markers[i].size);
    }
    EXPECT_THROW(saveMarkerMap(path, map, Overwrite::kRefuse), InputError);
    EXPECT_NO_THROW(saveMarkerMap(path, map, Overwrite::kAllow));
  }
}

TEST(MarkerMapFile, UnitsGridAndDegrees) {
  const MarkerMap cm = parse("units: cm\nmarker_size: 8\nmarkers:\n  - {id: 3, x: 10, y: -5, rotation_deg: 90}\n");
  EXPECT_DOUBLE_EQ(cm.markers[0].x, 0.10);
  EXPECT_DOUBLE_EQ(cm.markers[0].y, -0.05);
  EXPECT_DOUBLE_EQ(cm.markers[0].size, 0.08);
  EXPECT_DOUBLE_EQ(cm.markers[0].rotation, M_PI / 2);
  const MarkerMap grid = parse(
      "name: g\nunits: cm\nmarker_size: 8\ngrid: {cols: 2, rows: 3, first_id: 14, pitch: [11.35, 9.45], order: "
      "column}\n");
  const MarkerMap preset = markerMapPreset("paper_a");
  ASSERT_EQ(grid.markers.size(), preset.markers.size());
  for (std::size_t i = 0; i < grid.markers.size(); ++i) {
    EXPECT_EQ(grid.markers[i].id, preset.markers[i].id);
    EXPECT_NEAR(grid.markers[i].x, preset.markers[i].x, 1e-15);
    EXPECT_NEAR(grid.markers[i].y, preset.markers[i].y, 1e-15);
  }
  const MarkerMap rows = parse("marker_size: 0.04\ngrid: {cols: 5, rows: 7, pitch: [0.05, 0.05], order: row}\n");
  EXPECT_EQ(rows.markers[1].id, 1);
  EXPECT_GT(rows.markers[1].x, rows.markers[0].x);  // row-major: id 1 right of id 0
  EXPECT_EQ(rows.dictionary_name, "DICT_6X6_250");  // the default dictionary
}

TEST(MarkerMapFile, BadInputNamesTheField) {
  const auto has = [](const std::string& msg, const std::string& part) { return msg.find(part) != std::string::npos; };
  std::string e;
  e = errorOf("marker_size: 0.05\nmarkers:\n  - {id: 1, x: 0, y: 0}\n  - {id: 1, x: 0.1, y: 0}\n");
  EXPECT_TRUE(has(e, "test.yaml") && has(e, "markers[1]") && has(e, "duplicate id 1")) << e;
  e = errorOf("marker_size: 0.05\nmarkers:\n  - {id: 1, x: 0, y: 0}\n  - {id: 2, x: 0.049, y: 0}\n");
  EXPECT_TRUE(has(e, "overlaps") && has(e, "id 1") && has(e, "id 2")) << e;
  // Touching is allowed; a 45-degree marker reaches further (s/sqrt(2)) than its side/2.
  EXPECT_NO_THROW(parse("marker_size: 0.05\nmarkers:\n  - {id: 1, x: 0, y: 0}\n  - {id: 2, x: 0.05, y: 0}\n"));
  e = errorOf("marker_size: 0.05\nmarkers:\n  - {id: 1, x: 0, y: 0}\n  - {id: 2, x: 0.055, y: 0, rotation_deg: 45}\n");
  EXPECT_TRUE(has(e, "overlaps")) << e;
  e = errorOf("marker_size: 0.05\nmarkers:\n  - {id: 250, x: 0, y: 0}\n");
  EXPECT_TRUE(has(e, "field 'id'") && has(e, "outside dictionary DICT_6X6_250") && has(e, "0..249")) << e;
  e = errorOf("marker_size: -0.05\nmarkers:\n  - {id: 1, x: 0, y: 0}\n");
  EXPECT_TRUE(has(e, "field 'size'")) << e;
  e = errorOf("markers:\n  - {id: 1, x: 0, y: 0}\n");
  EXPECT_TRUE(has(e, "markers[0]") && has(e, "missing field 'size'")) << e;
  e = errorOf("dictionary: DICT_9X9_7\nmarker_size: 0.05\nmarkers:\n  - {id: 1, x: 0, y: 0}\n");
  EXPECT_TRUE(has(e, "field 'dictionary'") && has(e, "unknown dictionary 'DICT_9X9_7'")) << e;
  e = errorOf("dictionary: nosuch.yml\nmarker_size: 0.05\nmarkers:\n  - {id: 1, x: 0, y: 0}\n");
  EXPECT_TRUE(has(e, "field 'dictionary'") && has(e, "nosuch.yml")) << e;
  e = errorOf("units: inch\nmarker_size: 0.05\nmarkers: []\n");
  EXPECT_TRUE(has(e, "field 'units'")) << e;
  e = errorOf("marker_size: 0.05\nmarkers: []\n");
  EXPECT_TRUE(has(e, "no markers")) << e;
  e = errorOf("marker_size: 0.05\nmarkers:\n  - {id: 1, x: abc, y: 0}\n");
  EXPECT_TRUE(has(e, "markers[0]") && has(e, "field 'x'") && has(e, "abc")) << e;
  e = errorOf("marker_size: 0.05\nmarkrs: []\n");
  EXPECT_TRUE(has(e, "unknown field 'markrs'")) << e;
  e = errorOf("marker_size: 0.05\nmarkers: [\n");
  EXPECT_TRUE(has(e, "YAML syntax error")) << e;
  EXPECT_THROW(parseMarkerMap("format: armcal.robot\nformat_version: 1\n", "x.yaml", "."), InputError);
  EXPECT_THROW(parseMarkerMap("format: armcal.marker_map\nformat_version: 2\n", "x.yaml", "."), InputError);
  EXPECT_THROW(loadMarkerMap("/nonexistent/map.yaml"), InputError);
}

TEST(Dictionary, BitsMatchOpenCvDrawMarker) {
  for (const char* name :
       {"DICT_4X4_50", "DICT_6X6_250", "DICT_7X7_1000", "DICT_ARUCO_ORIGINAL", "DICT_APRILTAG_36h11"}) {
    const auto dict = loadDictionary(name);
    const int n = dict->markerSize;
    for (int id : {0, 1, 17, dictionarySize(*dict) - 1}) {
      cv::Mat img;
      dict->drawMarker(id, (n + 2) * 10, img, 1);  // OpenCV's own rendering, 10 px per cell
      const cv::Mat bits = markerBits(*dict, id);
      for (int r = 0; r < n + 2; ++r) {
        for (int c = 0; c < n + 2; ++c) {
          const bool white_cv = img.at<uchar>(r * 10 + 5, c * 10 + 5) > 127;
          const bool border = r == 0 || c == 0 || r == n + 1 || c == n + 1;
          const bool white_ours = !border && bits.at<uchar>(r - 1, c - 1) == 1;
          ASSERT_EQ(white_ours, white_cv) << name << " id " << id << " cell " << r << "," << c;
        }
      }
    }
    EXPECT_THROW(markerBits(*dict, dictionarySize(*dict)), InputError);
  }
  EXPECT_EQ(predefinedDictionaryNames().size(), 21u);
}

TEST(Dictionary, CustomFileMatchesOpenCvReadDictionary) {
  ARMCAL_REQUIRE_SHARED_DATA(data);
  const auto path = data / "aruco-gridboard" / "tutorial_dict.yml";
  const auto ours = loadDictionary(path.string());
  cv::FileStorage fs(path.string(), cv::FileStorage::READ);
  cv::aruco::Dictionary reference;
  ASSERT_TRUE(reference.readDictionary(fs.root()));
  EXPECT_EQ(ours->markerSize, 6);
  EXPECT_EQ(ours->maxCorrectionBits, reference.maxCorrectionBits);
  ASSERT_EQ(ours->bytesList.rows, 35);
  EXPECT_EQ(cv::norm(ours->bytesList, reference.bytesList, cv::NORM_INF), 0.0);
}

TEST(Dictionary, MalformedCustomFilesAreRejected) {
  const auto dir = test::scratchDir("dict");
  const auto check = [&](const std::string& body, const std::string& expect) {
    writeFile(dir / "d.yml", "%YAML:1.0\n" + body);
    try {
      loadDictionary((dir / "d.yml").string());
      ADD_FAILURE() << "no error for " << body;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
    }
  };
  check("nmarkers: 2\nmarkersize: 3\nmarker_0: \"101010101\"\n", "missing field 'marker_1'");
  check("nmarkers: 1\nmarkersize: 3\nmarker_0: \"10101010\"\n", "field 'marker_0'");
  check("nmarkers: 1\nmarkersize: 3\nmarker_0: \"10101010x\"\n", "field 'marker_0'");
  check("markersize: 3\nmarker_0: \"101010101\"\n", "missing field 'nmarkers'");
  check("nmarkers: 1\nmarkersize: 1\nmarker_0: \"1\"\n", "field 'markersize'");
  // A custom dictionary referenced relative to the map file's directory.
  writeFile(dir / "ok.yml",
            "%YAML:1.0\nnmarkers: 2\nmarkersize: 3\nmarker_0: \"101010101\"\nmarker_1: \"110011001\"\n");
  std::filesystem::create_directories(dir / "maps");
  writeFile(dir / "maps" / "m.yaml",
            "format: armcal.marker_map\nformat_version: 1\ndictionary: ../ok.yml\nmarker_size: 0.05\n"
            "markers:\n  - {id: 1, x: 0, y: 0}\n");
  const MarkerMap map = loadMarkerMap(dir / "maps" / "m.yaml");
  EXPECT_EQ(map.dictionary->bytesList.rows, 2);
  EXPECT_EQ(map.dictionary_file, std::filesystem::absolute(dir / "ok.yml").lexically_normal());
  // Saved elsewhere, the reference is rewritten relative to the new file's directory.
  std::filesystem::create_directories(dir / "out" / "deep");
  saveMarkerMap(dir / "out" / "deep" / "m2.yaml", map, Overwrite::kRefuse);
  EXPECT_EQ(loadMarkerMap(dir / "out" / "deep" / "m2.yaml").dictionary_file, map.dictionary_file);
  writeFile(dir / "maps" / "bad.yaml",
            "format: armcal.marker_map\nformat_version: 1\ndictionary: ../ok.yml\nmarker_size: 0.05\n"
            "markers:\n  - {id: 2, x: 0, y: 0}\n");
  EXPECT_THROW(loadMarkerMap(dir / "maps" / "bad.yaml"), InputError);  // id 2 outside a 2-marker dictionary
}

}  // namespace
}  // namespace armcal
