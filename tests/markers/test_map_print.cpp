// Printable maps measured the way a user would check a print: the PDF is rasterised by poppler
// (pdftoppm, 300 dpi), the markers are found by OpenCV's cv::aruco::detectMarkers, and the marker
// sides (edge to edge, as a vernier would), centre pitches, rulers and scale bar are measured on the
// raster against their nominal size.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <map>
#include <opencv2/aruco.hpp>
#include <opencv2/imgcodecs.hpp>

#include "armcal/camera/camera_model.hpp"
#include "armcal/core/error.hpp"
#include "armcal/markers/map_printer.hpp"
#include "armcal/markers/marker_detector.hpp"
#include "armcal/markers/marker_map.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

constexpr double kDpi = 300;
constexpr double kPxPerMetre = kDpi / 0.0254;

std::string readAll(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

cv::Mat rasterisePdf(const std::filesystem::path& pdf) {
  const auto stem = pdf.parent_path() / "raster";
  const std::string cmd = "pdftoppm -r " + std::to_string(static_cast<int>(kDpi)) + " -gray -singlefile '" +
                          pdf.string() + "' '" + stem.string() + "'";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd << " (pdftoppm is in poppler-utils, scripts/install-deps.sh)";
  return cv::imread(stem.string() + ".pgm", cv::IMREAD_GRAYSCALE);
}

/// Page point (metres from the top-left) → raster pixel (OpenCV pixel-centre convention).
cv::Point2d toPx(const Eigen::Vector2d& page) { return {page.x() * kPxPerMetre - 0.5, page.y() * kPxPerMetre - 0.5}; }

struct Measured {
  double worst_side_rel = 0, worst_pitch_rel = 0, worst_position_px = 0;
  double ours_side_rel = 0, ours_position_px = 0;  // armcal's own detector (edge-line corners)
};

/// Sub-pixel position (pixel-centre coordinates) where the intensity along a line crosses
/// mid-grey, scanning from `from` (white, outside the marker) towards `to`; box-filtered raster
/// edges make this the edge itself, as a vernier's jaw would find it.
double edgeAlong(const cv::Mat& img, bool along_row, int line, int from, int to) {
  const int step = to > from ? 1 : -1;
  const auto at = [&](int i) {
    return static_cast<double>(along_row ? img.at<uchar>(line, i) : img.at<uchar>(i, line));
  };
  for (int i = from; i != to; i += step) {
    const double a = at(i), b = at(i + step);
    if (a >= 127.5 && b < 127.5) return i + step * (a - 127.5) / (a - b);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

/// Outer edges (left, right, top, bottom; pixels) of an axis-aligned marker (rotation k·90°)
/// located by its detected corners, each averaged over 21 scan lines through the marker.
std::array<double, 4> markerEdges(const cv::Mat& img, const std::vector<cv::Point2f>& c) {
  double l = 1e9, r = -1e9, t = 1e9, b = -1e9;  // any corner order: the marker may be rotated by k·90°
  for (const auto& p : c) {
    l = std::min<double>(l, p.x);
    r = std::max<double>(r, p.x);
    t = std::min<double>(t, p.y);
    b = std::max<double>(b, p.y);
  }
  std::array<double, 4> e{0, 0, 0, 0};
  constexpr int kLines = 21;
  for (int k = 0; k < kLines; ++k) {
    const double f = 0.1 + 0.8 * k / (kLines - 1);
    const int row = static_cast<int>(std::lround(t + f * (b - t))),
              col = static_cast<int>(std::lround(l + f * (r - l)));
    e[0] += edgeAlong(img, true, row, static_cast<int>(l) - 6, static_cast<int>(l) + 6) / kLines;
    e[1] += edgeAlong(img, true, row, static_cast<int>(r) + 6, static_cast<int>(r) - 6) / kLines;
    e[2] += edgeAlong(img, false, col, static_cast<int>(t) - 6, static_cast<int>(t) + 6) / kLines;
    e[3] += edgeAlong(img, false, col, static_cast<int>(b) + 6, static_cast<int>(b) - 6) / kLines;
  }
  return e;
}

/// Detects every marker of `map` in `img` (OpenCV), checks its corners against the layout, and
/// measures sides and centre pitches on the raster's edges. The maps printed here are axis-aligned.
/// `check_positions` = false when the raster's page offset is unknown (a browser rendering).
Measured measure(const MarkerMap& map, const PrintLayout& layout, const cv::Mat& img, double px_per_metre = kPxPerMetre,
                 bool check_positions = true) {
  auto params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(img, map.dictionary, corners, ids, params);
  Measured m;
  EXPECT_EQ(ids.size(), map.markers.size()) << map.name;
  std::map<int, cv::Point2d> centre_m;  // measured centres, metres on the page
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const int index = map.indexOf(ids[k]);
    EXPECT_GE(index, 0) << "unexpected id " << ids[k];
    if (index < 0) continue;
    const double nominal = map.markers[static_cast<std::size_t>(index)].size;
    const double quarter_turns = map.markers[static_cast<std::size_t>(index)].rotation / (M_PI / 2);
    if (std::abs(quarter_turns - std::round(quarter_turns)) < 1e-9) {  // edges are scan-line measurable
      const auto e = markerEdges(img, corners[k]);
      for (const double side_px : {e[1] - e[0], e[3] - e[2]}) {
        m.worst_side_rel = std::max(m.worst_side_rel, std::abs(side_px / px_per_metre - nominal) / nominal);
      }
      centre_m[ids[k]] = cv::Point2d((e[0] + e[1]) / 2 + 0.5, (e[2] + e[3]) / 2 + 0.5) / px_per_metre;
    }
    const auto truth = map.cornersInMap(static_cast<std::size_t>(index));
    for (int c = 0; c < 4 && check_positions; ++c) {
      const cv::Point2d q = toPx({layout.map_origin.x() + truth[c].x(), layout.map_origin.y() - truth[c].y()});
      m.worst_position_px = std::max(m.worst_position_px, std::hypot(corners[k][c].x - q.x, corners[k][c].y - q.y));
    }
  }
  // armcal's detector on the same raster (a distortion-free "camera" of the raster's size).
  CameraModel flat;
  flat.width = img.cols;
  flat.height = img.rows;
  flat.fx = flat.fy = 1000;
  flat.cx = img.cols / 2.0;
  flat.cy = img.rows / 2.0;
  const MarkerDetections ours = detectMapMarkers(img, map, flat);
  EXPECT_EQ(ours.markers.size(), map.markers.size()) << map.name << " (armcal detector)";
  for (const MarkerDetection& d : ours.markers) {
    const MarkerPlacement& placed = map.markers[static_cast<std::size_t>(d.map_index)];
    const auto truth = map.cornersInMap(static_cast<std::size_t>(d.map_index));
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector2d q = d.corners_px[c];
      const Eigen::Vector2d q_next = d.corners_px[(c + 1) % 4];
      m.ours_side_rel =
          std::max(m.ours_side_rel, std::abs((q_next - q).norm() / px_per_metre - placed.size) / placed.size);
      if (!check_positions) continue;
      const cv::Point2d t = toPx({layout.map_origin.x() + truth[c].x(), layout.map_origin.y() - truth[c].y()});
      m.ours_position_px = std::max(m.ours_position_px, std::hypot(q.x() - t.x, q.y() - t.y));
    }
  }
  for (const auto& n : markerNeighbours(map)) {
    if (!centre_m.count(n.id_a) || !centre_m.count(n.id_b)) continue;
    const cv::Point2d d = centre_m[n.id_b] - centre_m[n.id_a];
    m.worst_pitch_rel = std::max(m.worst_pitch_rel, std::abs(std::hypot(d.x, d.y) - n.distance) / n.distance);
  }
  return m;
}

/// Centres (pixels) of the dark runs along a row or column of `img`.
std::vector<double> darkRuns(const cv::Mat& img, bool along_row, int index, int from, int to) {
  std::vector<double> centres;
  double sum = 0, weight = 0;
  for (int i = from; i <= to; ++i) {
    const int v = along_row ? img.at<uchar>(index, i) : img.at<uchar>(i, index);
    const double dark = (255.0 - v) / 255.0;
    if (dark > 0.1) {
      sum += dark * i;
      weight += dark;
    } else if (weight > 0) {
      centres.push_back(sum / weight);
      sum = weight = 0;
    }
  }
  if (weight > 0) centres.push_back(sum / weight);
  return centres;
}

const PrintItem* findItem(const PrintLayout& layout, const std::string& kind) {
  for (const auto& item : layout.items) {
    if (item.kind == kind) return &item;
  }
  return nullptr;
}

TEST(MapPrint, PdfOfEveryPresetPrintsAtExactSize) {
  for (const auto& name : markerMapPresetNames()) {
    const MarkerMap map = markerMapPreset(name);
    const auto dir = test::scratchDir(name);
    const PrintLayout layout = printMarkerMap(map, dir / "map.pdf", PrintOptions{}, Overwrite::kRefuse);
    EXPECT_TRUE(layout.warnings.empty()) << name << ": " << (layout.warnings.empty() ? "" : layout.warnings[0]);
    EXPECT_GE(layout.min_margin, 0.005) << name;
    const cv::Mat img = rasterisePdf(dir / "map.pdf");
    ASSERT_FALSE(img.empty());
    // The sheet is the paper: A4 at 300 dpi is 2480 x 3508 px (portrait) or its transpose.
    EXPECT_NEAR(img.cols, layout.page_width * kPxPerMetre, 1.0) << name;
    EXPECT_NEAR(img.rows, layout.page_height * kPxPerMetre, 1.0) << name;

    const Measured m = measure(map, layout, img);
    std::cout << name << " (" << layout.paper << "): side error " << m.worst_side_rel * 100 << " %, pitch error "
              << m.worst_pitch_rel * 100 << " %, corner position " << m.worst_position_px << " px @300 dpi\n";
    EXPECT_LT(m.worst_side_rel, 0.001) << name;
    EXPECT_LT(m.worst_pitch_rel, 0.001) << name;
    EXPECT_LT(m.worst_position_px, 1.0) << name;
    std::cout << name << " armcal detector: side error " << m.ours_side_rel * 100 << " %, corner position "
              << m.ours_position_px << " px\n";
    EXPECT_LT(m.ours_side_rel, 0.001) << name;
    EXPECT_LT(m.ours_position_px, 0.5) << name;

    // Rulers: the cm ticks (the only ticks longer than 1.75 mm) are 10 mm apart.
    for (const bool horizontal : {true, false}) {
      const PrintItem* ruler = findItem(layout, horizontal ? "ruler_h" : "ruler_v");
      ASSERT_NE(ruler, nullptr) << name;
      const Eigen::Vector2d base = horizontal ? Eigen::Vector2d(ruler->min.x() + 0.001, ruler->max.y() - 0.0025)
                                              : Eigen::Vector2d(ruler->max.x() - 0.0025, ruler->min.y() + 0.001);
      const double probe = 0.0022;  // across the ruler from the baseline: only cm ticks reach here
      const cv::Point2d p = toPx(base + (horizontal ? Eigen::Vector2d(0, probe) : Eigen::Vector2d(probe, 0)));
      const double len = (horizontal ? ruler->max.x() - ruler->min.x() : ruler->max.y() - ruler->min.y()) - 0.002;
      const auto ticks = horizontal
                             ? darkRuns(img, true, static_cast<int>(std::lround(p.y)), static_cast<int>(p.x) - 3,
                                        static_cast<int>(p.x + len * kPxPerMetre) + 3)
                             : darkRuns(img, false, static_cast<int>(std::lround(p.x)), static_cast<int>(p.y) - 3,
                                        static_cast<int>(p.y + len * kPxPerMetre) + 3);
      ASSERT_GE(ticks.size(), 5u) << name;
      EXPECT_EQ(ticks.size(), static_cast<std::size_t>(std::floor(len * 100 + 1e-6)) + 1) << name;
      const double span_m = (ticks.back() - ticks.front()) / kPxPerMetre;
      const double nominal = 0.01 * static_cast<double>(ticks.size() - 1);
      EXPECT_LT(std::abs(span_m - nominal) / nominal, 0.001) << name << (horizontal ? " horizontal" : " vertical");
      std::cout << name << (horizontal ? " horizontal" : " vertical") << " ruler: " << nominal * 100
                << " cm span, error " << std::abs(span_m - nominal) / nominal * 100 << " %\n";
      // The ruler's zero is the map's left (top) edge.
      const double zero =
          horizontal ? layout.map_origin.x() + map.extent().min().x() : layout.map_origin.y() - map.extent().max().y();
      EXPECT_NEAR(ticks.front(), zero * kPxPerMetre - 0.5, 1.0) << name;
    }
    // Scale bar: its dark extent along its middle is its length.
    const PrintItem* bar = findItem(layout, "scale_bar");
    ASSERT_NE(bar, nullptr) << name;
    const cv::Point2d mid = toPx({bar->min.x(), (bar->min.y() + bar->max.y()) / 2 - 0.0003});
    int first = -1, last = -1;
    for (int u = static_cast<int>(mid.x) - 5; u <= static_cast<int>(mid.x + (bar->length + 0.0005) * kPxPerMetre);
         ++u) {
      if (img.at<uchar>(static_cast<int>(std::lround(mid.y)), u) < 128) {
        if (first < 0) first = u;
        last = u;
      }
    }
    EXPECT_NEAR((last - first + 1) / kPxPerMetre, bar->length, 1.5 / kPxPerMetre) << name;
    std::cout << name << " scale bar: " << (last - first + 1) / kPxPerMetre * 1000 << " mm for " << bar->length * 1000
              << " mm\n";

    // Quiet zone: nothing printed from 0.3 mm to 1.7 mm around every marker.
    for (std::size_t i = 0; i < map.markers.size(); ++i) {
      const auto c = map.cornersInMap(i);
      const cv::Point2d lo = toPx({layout.map_origin.x() + c[0].x(), layout.map_origin.y() - c[0].y()});
      const cv::Point2d hi = toPx({layout.map_origin.x() + c[2].x(), layout.map_origin.y() - c[2].y()});
      const double in = 0.0003 * kPxPerMetre, out = 0.0017 * kPxPerMetre;
      int dark = 0;
      for (int v = static_cast<int>(lo.y - out); v <= static_cast<int>(hi.y + out); ++v) {
        for (int u = static_cast<int>(lo.x - out); u <= static_cast<int>(hi.x + out); ++u) {
          const bool inside = u > lo.x - in && u < hi.x + in && v > lo.y - in && v < hi.y + in;
          if (!inside && img.at<uchar>(v, u) < 200) ++dark;
        }
      }
      EXPECT_EQ(dark, 0) << name << " id " << map.markers[i].id;
    }
  }
}

TEST(MapPrint, CustomDictionaryBoardOnFitPaper) {
  // The OpenCV tutorial GridBoard with its custom dictionary (tests/data/markers), 35 markers.
  const MarkerMap map =
      loadMarkerMap(std::filesystem::path(ARMCAL_SOURCE_DIR) / "tests/data/markers/aruco_gridboard_map.yaml");
  const auto dir = test::scratchDir("gridboard");
  PrintOptions opts;
  opts.paper = "fit";
  const PrintLayout layout = printMarkerMap(map, dir / "gb.pdf", opts, Overwrite::kRefuse);
  EXPECT_TRUE(layout.warnings.empty());
  const cv::Mat img = rasterisePdf(dir / "gb.pdf");
  ASSERT_FALSE(img.empty());
  const Measured m = measure(map, layout, img);
  std::cout << "gridboard (fit): side error " << m.worst_side_rel * 100 << " %, pitch error " << m.worst_pitch_rel * 100
            << " %, corner position " << m.worst_position_px << " px @300 dpi\n";
  EXPECT_LT(m.worst_side_rel, 0.001);
  EXPECT_LT(m.worst_pitch_rel, 0.001);
  EXPECT_LT(m.worst_position_px, 1.0);
  std::cout << "  armcal detector: side error " << m.ours_side_rel * 100 << " %, corner position " << m.ours_position_px
            << " px\n";
  EXPECT_LT(m.ours_side_rel, 0.001);
  EXPECT_LT(m.ours_position_px, 0.5);
}

TEST(MapPrint, RotatedMarkersPrintInTheirCornerOrder) {
  // Rotations of 0, 90, 180, -90 and 30 degrees: each corner must land where map_T_marker puts it.
  const MarkerMap map = parseMarkerMap(
      "format: armcal.marker_map\nformat_version: 1\nname: rotated\ndictionary: DICT_5X5_100\nunits: cm\nmarker_size: "
      "4\n"
      "markers:\n  - {id: 7, x: 0, y: 0}\n  - {id: 8, x: 7, y: 0, rotation_deg: 90}\n  - {id: 9, x: 0, y: -7, "
      "rotation_deg: 180}\n"
      "  - {id: 10, x: 7, y: -7, rotation_deg: -90}\n  - {id: 11, x: 14, y: -3.5, rotation_deg: 30}\n",
      "rotated.yaml", ".");
  const auto dir = test::scratchDir("rotated");
  PrintOptions opts;
  opts.paper = "fit";
  const PrintLayout layout = printMarkerMap(map, dir / "r.pdf", opts, Overwrite::kRefuse);
  EXPECT_TRUE(layout.warnings.empty()) << (layout.warnings.empty() ? "" : layout.warnings[0]);
  const cv::Mat img = rasterisePdf(dir / "r.pdf");
  ASSERT_FALSE(img.empty());
  const Measured m = measure(map, layout, img);
  std::cout << "rotated: side error " << m.worst_side_rel * 100 << " %, corner position " << m.worst_position_px
            << " px; armcal detector " << m.ours_position_px << " px\n";
  EXPECT_LT(m.worst_side_rel, 0.001);
  EXPECT_LT(m.worst_position_px, 1.0);
  EXPECT_LT(m.ours_position_px, 0.5);
}

TEST(MapPrint, PngAtChosenDpiHasExactSizeAndResolutionTag) {
  const MarkerMap map = markerMapPreset("paper_b");
  const auto dir = test::scratchDir("png");
  PrintOptions opts;
  opts.dpi = kDpi;
  const PrintLayout layout = printMarkerMap(map, dir / "b.png", opts, Overwrite::kRefuse);
  const cv::Mat img = cv::imread((dir / "b.png").string(), cv::IMREAD_GRAYSCALE);
  ASSERT_EQ(img.size(), cv::Size(2480, 3508));
  const Measured m = measure(map, layout, img);
  std::cout << "paper_b PNG: side error " << m.worst_side_rel * 100 << " %, pitch error " << m.worst_pitch_rel * 100
            << " %, corner position " << m.worst_position_px << " px\n";
  EXPECT_LT(m.worst_side_rel, 0.001);
  EXPECT_LT(m.worst_pitch_rel, 0.001);
  EXPECT_LT(m.worst_position_px, 1.0);
  // pHYs: 300 dpi = 11811 pixels per metre in both directions, unit metre.
  const std::string bytes = readAll(dir / "b.png");
  const std::size_t at = bytes.find("pHYs");
  ASSERT_NE(at, std::string::npos);
  const auto be32 = [&](std::size_t i) {
    return (static_cast<unsigned>(static_cast<unsigned char>(bytes[i])) << 24) |
           (static_cast<unsigned>(static_cast<unsigned char>(bytes[i + 1])) << 16) |
           (static_cast<unsigned>(static_cast<unsigned char>(bytes[i + 2])) << 8) |
           static_cast<unsigned>(static_cast<unsigned char>(bytes[i + 3]));
  };
  EXPECT_EQ(be32(at + 4), 11811u);
  EXPECT_EQ(be32(at + 8), 11811u);
  EXPECT_EQ(bytes[at + 12], 1);
}

TEST(MapPrint, SvgDeclaresThePhysicalPageSize) {
  const auto dir = test::scratchDir("svg");
  printMarkerMap(markerMapPreset("paper_a"), dir / "a.svg", PrintOptions{}, Overwrite::kRefuse);
  const std::string svg = readAll(dir / "a.svg");
  // 1 user unit = 1 pt = 1/72 inch: A4 is 595.2756 x 841.8898 pt.
  const auto attr = [&](const std::string& name) {
    const std::size_t at = svg.find(name + "=\"");
    return at == std::string::npos
               ? std::string()
               : svg.substr(at + name.size() + 2, svg.find('"', at + name.size() + 2) - at - name.size() - 2);
  };
  ASSERT_EQ(attr("width").substr(attr("width").size() - 2), "pt") << svg.substr(0, 300);
  EXPECT_NEAR(std::stod(attr("width")), 0.210 / 0.0254 * 72, 1e-4);
  EXPECT_NEAR(std::stod(attr("height")), 0.297 / 0.0254 * 72, 1e-4);
  EXPECT_NE(attr("viewBox").find("0 0 595.27"), std::string::npos) << attr("viewBox");
}

TEST(MapPrint, SvgRenderedByChromiumHasExactSize) {
  // An independent SVG renderer: headless Chromium at 3 CSS px per px, i.e. 288 dpi.
  if (std::system("command -v chromium > /dev/null 2>&1") != 0) GTEST_SKIP() << "chromium not installed (optional)";
  const MarkerMap map = markerMapPreset("paper_a");
  const auto dir = test::scratchDir("svg_chromium");
  const PrintLayout layout = printMarkerMap(map, dir / "a.svg", PrintOptions{}, Overwrite::kRefuse);
  const std::string cmd =
      "timeout 120 chromium --headless --no-sandbox --disable-gpu --hide-scrollbars "
      "--force-device-scale-factor=3 --window-size=794,1123 --screenshot='" +
      (dir / "a.png").string() + "' 'file://" + (dir / "a.svg").string() + "' > /dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0 || !std::filesystem::exists(dir / "a.png"))
    GTEST_SKIP() << "chromium could not render";
  const cv::Mat img = cv::imread((dir / "a.png").string(), cv::IMREAD_GRAYSCALE);
  const double px_per_metre = 3 * 96 / 0.0254;
  const Measured m = measure(map, layout, img, px_per_metre, false);
  std::cout << "paper_a SVG (chromium, 288 dpi): side error " << m.worst_side_rel * 100 << " %, pitch error "
            << m.worst_pitch_rel * 100 << " %\n";
  EXPECT_LT(m.worst_side_rel, 0.001);
  EXPECT_LT(m.worst_pitch_rel, 0.001);
}

TEST(MapPrint, PaperChoiceAndBadInput) {
  const MarkerMap a = markerMapPreset("paper_a");
  EXPECT_EQ(layoutMarkerMap(a, PrintOptions{}).paper, "A4 portrait");
  PrintOptions land;
  land.paper = "a4-landscape";
  EXPECT_THROW(layoutMarkerMap(a, land), InputError);  // 26.9 cm tall does not fit 21 cm
  PrintOptions letter;
  letter.paper = "letter";
  EXPECT_EQ(layoutMarkerMap(a, letter).paper, "Letter portrait");
  EXPECT_EQ(layoutMarkerMap(markerMapPreset("paper_c"), PrintOptions{}).paper, "A4 landscape");
  const MarkerMap big = makeGridMap("big", "DICT_6X6_250", 3, 3, 0, 0.1, 0.11, 0.11, true);
  try {
    layoutMarkerMap(big, PrintOptions{});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not fit"), std::string::npos) << e.what();
  }
  PrintOptions fit;
  fit.paper = "fit";
  const PrintLayout lf = layoutMarkerMap(big, fit);
  EXPECT_TRUE(lf.warnings.empty());
  EXPECT_GT(lf.page_width, 0.32);
  PrintOptions bad;
  bad.paper = "a3";
  EXPECT_THROW(layoutMarkerMap(a, bad), InputError);
  bad.paper = "a4";
  bad.dpi = 0;
  EXPECT_THROW(layoutMarkerMap(a, bad), InputError);
  const auto dir = test::scratchDir("bad");
  EXPECT_THROW(printMarkerMap(a, dir / "a.jpg", PrintOptions{}, Overwrite::kRefuse), InputError);
  printMarkerMap(a, dir / "a.pdf", PrintOptions{}, Overwrite::kRefuse);
  const auto size = std::filesystem::file_size(dir / "a.pdf");
  EXPECT_THROW(printMarkerMap(a, dir / "a.pdf", PrintOptions{}, Overwrite::kRefuse), InputError);
  EXPECT_EQ(std::filesystem::file_size(dir / "a.pdf"), size);
  EXPECT_NO_THROW(printMarkerMap(a, dir / "a.pdf", PrintOptions{}, Overwrite::kAllow));
  EXPECT_THROW(printMarkerMap(a, dir / "missing" / "a.pdf", PrintOptions{}, Overwrite::kRefuse), InputError);
  PrintOptions huge;
  huge.dpi = 2400;
  huge.paper = "fit";
  try {  // 1.02 m at 2400 dpi is 96 000 px: refused before anything is drawn
    printMarkerMap(makeGridMap("big", "DICT_4X4_250", 10, 10, 0, 0.08, 0.1, 0.1, true), dir / "big.png", huge,
                   Overwrite::kRefuse);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("use --dpi"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "big.png"));
}

}  // namespace
}  // namespace armcal
