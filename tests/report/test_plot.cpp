// Plot rendering: every series type to PNG and SVG, pixels where the data are, degenerate input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <regex>

#include "armcal/core/error.hpp"
#include "armcal/report/plot.hpp"
#include "armcal/report/plot3d.hpp"
#include "support/test_support.hpp"

using namespace armcal::plot;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// Count of pixels within `tol` (per channel, 0..255) of `c` in a BGR image.
int countColor(const cv::Mat& bgr, const Color& c, int tol = 40, cv::Rect roi = {}) {
  if (roi.area() == 0) roi = cv::Rect(0, 0, bgr.cols, bgr.rows);
  roi &= cv::Rect(0, 0, bgr.cols, bgr.rows);
  const int b = static_cast<int>(c.b * 255), g = static_cast<int>(c.g * 255), r = static_cast<int>(c.r * 255);
  int n = 0;
  for (int y = roi.y; y < roi.y + roi.height; ++y) {
    for (int x = roi.x; x < roi.x + roi.width; ++x) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      if (std::abs(p[0] - b) <= tol && std::abs(p[1] - g) <= tol && std::abs(p[2] - r) <= tol) ++n;
    }
  }
  return n;
}

// True when the pixel neighbourhood (radius r, in PNG pixels) around (x, y) holds colour c.
bool colorNear(const cv::Mat& bgr, const Color& c, double x, double y, int r = 3) {
  return countColor(bgr, c, 40, cv::Rect(static_cast<int>(x) - r, static_cast<int>(y) - r, 2 * r + 1, 2 * r + 1)) > 0;
}

// Renders `f` to PNG at `scale` and decodes it back.
cv::Mat renderPng(const Figure& f, const std::string& name, double scale = 1.0) {
  static const auto dir = armcal::test::scratchDir("plots");
  const auto path = dir / (name + ".png");
  f.writePng(path, armcal::Overwrite::kRefuse, scale);
  cv::Mat img = cv::imread(path.string(), cv::IMREAD_COLOR);
  EXPECT_FALSE(img.empty()) << path;
  return img;
}

// Minimal well-formedness check: balanced tags with matching names, no stray '<'.
bool wellFormedXml(const std::string& s, std::string* why) {
  std::vector<std::string> stack;
  std::size_t i = 0;
  while ((i = s.find('<', i)) != std::string::npos) {
    const std::size_t j = s.find('>', i);
    if (j == std::string::npos) {
      *why = "unterminated tag";
      return false;
    }
    std::string tag = s.substr(i + 1, j - i - 1);
    i = j + 1;
    if (tag.empty()) {
      *why = "empty tag";
      return false;
    }
    if (tag[0] == '?' || tag[0] == '!') continue;
    if (tag[0] == '/') {
      const std::string name = tag.substr(1, tag.find_first_of(" \t\n") - 1);
      if (stack.empty() || stack.back() != name) {
        *why = "mismatched </" + name + ">";
        return false;
      }
      stack.pop_back();
      continue;
    }
    const bool self = tag.back() == '/';
    const std::string name = tag.substr(0, tag.find_first_of(" \t\n/"));
    if (!self) stack.push_back(name);
  }
  if (!stack.empty()) {
    *why = "unclosed <" + stack.back() + ">";
    return false;
  }
  return true;
}

std::size_t countOf(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t i = s.find(what); i != std::string::npos; i = s.find(what, i + 1)) ++n;
  return n;
}

}  // namespace

TEST(Plot, LineAndScatterPixelsWhereTheDataAre) {
  std::vector<double> x, y1, y2;
  for (int i = 0; i <= 20; ++i) {
    x.push_back(i);
    y1.push_back(0.5 + 0.02 * i * i);
    y2.push_back(10.0 - 0.1 * i);  // never overlaps y1
  }
  Figure f("Reprojection error per view", 640, 400);
  f.xLabel("view").yLabel("RMS error", "px");
  f.line("RMS", x, y1, Style().withMarker(Marker::kCircle));
  f.scatter("worst", x, y2, Style().withMarker(Marker::kSquare, 8));
  const cv::Mat img = renderPng(f, "line", 1.0);
  ASSERT_EQ(img.cols, 640);
  ASSERT_EQ(img.rows, 400);
  int hits1 = 0, hits2 = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const PixelPoint p1 = f.dataToPixel(x[i], y1[i]);
    const PixelPoint p2 = f.dataToPixel(x[i], y2[i]);
    hits1 += colorNear(img, paletteColor(0), p1.x, p1.y);
    EXPECT_TRUE(colorNear(img, paletteColor(0), p1.x, p1.y)) << i << " at " << p1.x << "," << p1.y;
    hits2 += colorNear(img, paletteColor(1), p2.x, p2.y);
    EXPECT_GT(p1.x, 0);
    EXPECT_LT(p1.x, 640);
    EXPECT_GT(p1.y, 0);
    EXPECT_LT(p1.y, 400);
  }
  EXPECT_EQ(hits1, 21);
  EXPECT_EQ(hits2, 21);
  // Higher data values are higher on the page (y up), later views to the right.
  EXPECT_LT(f.dataToPixel(0, 3).y, f.dataToPixel(0, 1).y);
  EXPECT_LT(f.dataToPixel(1, 0).x, f.dataToPixel(2, 0).x);
  // A 2× PNG has twice the pixels and the same content at twice the coordinates.
  const cv::Mat img2 = renderPng(f, "line2x", 2.0);
  EXPECT_EQ(img2.cols, 1280);
  EXPECT_EQ(img2.rows, 800);
  const PixelPoint p = f.dataToPixel(x[10], y1[10]);
  EXPECT_TRUE(colorNear(img2, paletteColor(0), 2 * p.x, 2 * p.y, 4));
}

TEST(Plot, BarsGroupedWithLabels) {
  Figure f("Distances between markers", 640, 400);
  f.yLabel("distance", "cm");
  f.bars({"14-15", "14-16", "14-17"}, {{"truth", {9.45, 18.9, 11.35}, {}}, {"measured", {9.41, 18.95, 11.30}, {}}},
         true, 2);
  const cv::Mat img = renderPng(f, "bars");
  // Centre of the first group's first bar (at x = 0 − 0.4 + 0.2) is filled with colour 0 halfway up.
  const PixelPoint a = f.dataToPixel(-0.2, 9.45 / 2);
  const PixelPoint b = f.dataToPixel(0.2, 18.95 / 2 + 5);  // group 1, category 0 ends at 9.41: white
  const PixelPoint c = f.dataToPixel(1.2, 18.95 / 2);
  EXPECT_TRUE(colorNear(img, paletteColor(0), a.x, a.y, 1));
  EXPECT_FALSE(colorNear(img, paletteColor(1), b.x, b.y, 1));
  EXPECT_TRUE(colorNear(img, paletteColor(1), c.x, c.y, 1));
  // Bars start at zero: zero is the bottom of the plot frame (y = 0 maps below y = 1, by the same
  // amount as 1 → 2), and the frame starts there: colour 0 just above zero, none below.
  const PixelPoint zero = f.dataToPixel(-0.2, 0.0);
  EXPECT_NEAR(zero.y - f.dataToPixel(-0.2, 1.0).y, f.dataToPixel(-0.2, 1.0).y - f.dataToPixel(-0.2, 2.0).y, 1e-9);
  EXPECT_TRUE(colorNear(img, paletteColor(0), zero.x, zero.y - 3, 1));
  EXPECT_FALSE(colorNear(img, paletteColor(0), zero.x, zero.y + 4, 1));
  const std::string svg = f.toSvg();
  std::string why;
  EXPECT_TRUE(wellFormedXml(svg, &why)) << why;
}

TEST(Plot, EstimatesWithErrorBarsAndTruth) {
  Figure f("Parameter estimates", 640, 360);
  f.xLabel("deviation from nominal", "mm");
  f.estimates({"a1", "a2", "b3", "a4"}, {0.5, -1.2, 2.0, 0.1}, {0.2, 0.3, 0.5, 0.1}, {0.4, -1.0, 2.2, kNaN});
  const cv::Mat img = renderPng(f, "estimates");
  // Category 0 is on top (labels listed top to bottom).
  EXPECT_LT(f.dataToPixel(0, 0).y, f.dataToPixel(0, 3).y);
  // Error bar of b3 spans 1.5 … 2.5: bar colour at 1.6, not at 2.7.
  const PixelPoint inside = f.dataToPixel(1.6, 2), outside = f.dataToPixel(2.7, 2);
  EXPECT_TRUE(colorNear(img, paletteColor(0), inside.x, inside.y, 1));
  EXPECT_FALSE(colorNear(img, paletteColor(0), outside.x, outside.y, 1));
  // Truth marker (hollow diamond, colour 1) at 2.2: its outline is within 5 px.
  const PixelPoint t = f.dataToPixel(2.2, 2);
  EXPECT_TRUE(colorNear(img, paletteColor(1), t.x, t.y, 5));
}

TEST(Plot, HistogramCountsAreBarHeights) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 0.3);
  std::vector<double> v;
  for (int i = 0; i < 2000; ++i) v.push_back(n(rng));
  v.push_back(kNaN);
  Figure f("Residual distribution", 640, 400);
  f.xLabel("residual", "px").histogram("residuals", v, 20);
  const cv::Mat img = renderPng(f, "hist");
  // The centre bin is tall: colour present at x = 0 at 60 % of the axis-top count, and absent
  // far out in the tail at the same height.
  EXPECT_TRUE(colorNear(img, paletteColor(0), f.dataToPixel(0.0, 50).x, f.dataToPixel(0.0, 50).y, 2));
  EXPECT_FALSE(colorNear(img, paletteColor(0), f.dataToPixel(0.95, 50).x, f.dataToPixel(0.95, 50).y, 2));
}

TEST(Plot, QuiverOverImageHasYDownAndScaleArrow) {
  std::vector<double> u, v, du, dv;
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 8; ++j) {
      u.push_back(100 + 200 * i);
      v.push_back(100 + 220 * j);
      du.push_back(0.3 * std::cos(i + j));
      dv.push_back(0.3 * std::sin(i + j));
    }
  }
  Figure f("Residuals over the image", 760, 640);
  f.imageAxes(2048, 1800).quiver("residual", u, v, du, dv);
  // y down: v = 0 is above v = 1000.
  EXPECT_LT(f.dataToPixel(0, 0).y, f.dataToPixel(0, 1000).y);
  // Equal aspect: 1000 px in u and v have the same length on the page.
  EXPECT_NEAR(f.dataToPixel(1000, 0).x - f.dataToPixel(0, 0).x, f.dataToPixel(0, 1000).y - f.dataToPixel(0, 0).y, 0.5);
  // Auto scale: 95th percentile (0.3 px) becomes ~6 % of 2048 px ⇒ ×~400, a nice number.
  const double s = f.quiverScale();
  EXPECT_GE(s, 200.0);
  EXPECT_LE(s, 1000.0);
  const double mant = s / std::pow(10.0, std::floor(std::log10(s)));
  EXPECT_TRUE(std::abs(mant - 1) < 1e-9 || std::abs(mant - 2) < 1e-9 || std::abs(mant - 5) < 1e-9) << s;
  const cv::Mat img = renderPng(f, "quiver");
  // The arrow tip of the first residual is drawn.
  const PixelPoint tip = f.dataToPixel(u[0] + 0.8 * s * du[0], v[0] + 0.8 * s * dv[0]);
  EXPECT_TRUE(colorNear(img, paletteColor(0), tip.x, tip.y, 2));
  // An explicit scale is used as given.
  Figure g;
  g.imageAxes(100, 100).quiver("r", {50}, {50}, {1}, {0}, 10.0);
  EXPECT_DOUBLE_EQ(g.quiverScale(), 10.0);
}

TEST(Plot, HeatMapCellsAndColourBar) {
  // 4 rows × 6 cols over a 600 × 400 px image; value = column index; one NaN cell.
  std::vector<double> v;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 6; ++c) v.push_back(c);
  v[2 * 6 + 3] = kNaN;
  Figure f("RMS residual over the image", 700, 420);
  f.imageAxes(600, 400).heatMap(v, 4, 6, -0.5, 599.5, -0.5, 399.5, "RMS residual", "px");
  const cv::Mat img = renderPng(f, "heat");
  const PixelPoint first = f.dataToPixel(50, 50), last = f.dataToPixel(550, 350), nan = f.dataToPixel(350, 250);
  EXPECT_TRUE(colorNear(img, viridis(0.0), first.x, first.y, 1));
  EXPECT_TRUE(colorNear(img, viridis(1.0), last.x, last.y, 1));
  EXPECT_TRUE(colorNear(img, viridis(0.6), f.dataToPixel(350, 50).x, f.dataToPixel(350, 50).y, 1));
  EXPECT_TRUE(colorNear(img, Color::hex(0xFFFFFF), nan.x, nan.y, 1));  // NaN cell blank
  // The colour bar right of the plot shows both ends of the map.
  const int right = static_cast<int>(f.dataToPixel(599.5, 0).x);
  const cv::Rect bar(right + 5, 0, img.cols - right - 5, img.rows);
  EXPECT_GT(countColor(img, viridis(0.0), 20, bar), 10);
  EXPECT_GT(countColor(img, viridis(1.0), 20, bar), 10);
  EXPECT_THROW(f.heatMap({1, 2, 3}, 2, 2, 0, 1, 0, 1, "x"), std::invalid_argument);
  // viridis: the published end points, clamped outside [0, 1].
  EXPECT_EQ(viridis(0.0).css(), "#440154");
  EXPECT_EQ(viridis(1.0).css(), "#fde725");
  EXPECT_EQ(viridis(-3.0).css(), "#440154");
  EXPECT_EQ(viridis(kNaN).css(), "#440154");
}

TEST(Plot, Scene3dProjectsAndDrawsTriad) {
  using Eigen::Vector3d;
  const View3d view = View3d::fromDegrees(-60, 25);
  // Projection: world z is page up, the view direction projects to a point.
  EXPECT_NEAR(view.project(Vector3d::UnitZ()).x(), 0.0, 1e-12);
  EXPECT_GT(view.project(Vector3d::UnitZ()).y(), 0.0);
  EXPECT_NEAR(view.project(view.towardViewer()).norm(), 0.0, 1e-12);
  // Orthographic: lengths perpendicular to the view direction are preserved.
  const Vector3d right = Vector3d::UnitZ().cross(view.towardViewer()).normalized();
  EXPECT_NEAR(view.project(0.7 * right).norm(), 0.7, 1e-12);

  Scene3d scene(view);
  std::vector<Vector3d> arm = {{0, 0, 0}, {0, 0, 0.3}, {0.25, 0, 0.3}, {0.25, 0.2, 0.45}};
  scene.polyline("arm", arm, Style().withMarker(Marker::kCircle).withWidth(3));
  scene.points("camera (map)", {{0.3, 0.2, 0.4}, {0.1, 0.3, 0.35}});
  scene.segments("map → FK", {{0.3, 0.2, 0.4}}, {{0.31, 0.21, 0.41}});
  armcal::Pose base_T_cam = armcal::Pose::Identity();
  base_T_cam.translation() = Vector3d(0.25, 0.2, 0.45);
  scene.frame(base_T_cam, 0.05).groundGrid();
  EXPECT_THROW(scene.segments("bad", {{0, 0, 0}}, {}), std::invalid_argument);
  const Figure f = scene.toFigure("Arm", "m", 640, 480);
  const cv::Mat img = renderPng(f, "scene3d");
  ASSERT_EQ(img.cols, 640);
  // The elbow joint (0, 0, 0.3) projects where the arm's colour is.
  const Eigen::Vector2d e = view.project(arm[1]);
  const PixelPoint pe = f.dataToPixel(e.x(), e.y());
  EXPECT_TRUE(colorNear(img, paletteColor(0), pe.x, pe.y, 2));
  // Triad colours present (red x, green y, blue z).
  EXPECT_GT(countColor(img, Color::hex(0xCC3311), 30), 20);
  EXPECT_GT(countColor(img, Color::hex(0x0055CC), 30), 20);
}

TEST(Plot, SvgIsWellFormedWithPrefixedIdsAndTitle) {
  Figure f("Estimated vs read joint angles", 500, 400);
  f.xLabel("read", "deg").yLabel("estimated", "deg");
  f.referenceLine("y = x", 0, 1);
  f.errorBars("joint 1", {0, 10, 20, 30}, {0.2, 10.1, 19.7, 30.4}, {0.3, 0.3, 0.4, 0.5});
  const std::string svg = f.toSvg("fig7-");
  std::string why;
  ASSERT_TRUE(wellFormedXml(svg, &why)) << why;
  EXPECT_EQ(svg.find("<?xml"), std::string::npos);  // ready to inline in HTML
  EXPECT_NE(svg.find("<title>Estimated vs read joint angles</title>"), std::string::npos);
  EXPECT_NE(svg.find("viewBox=\"0 0 500 400\""), std::string::npos);
  // Every id and every reference carries the prefix.
  const std::regex id_re("id=\"([^\"]*)\"");
  int ids = 0;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), id_re); it != std::sregex_iterator(); ++it, ++ids) {
    EXPECT_EQ((*it)[1].str().rfind("fig7-", 0), 0u) << (*it)[1];
  }
  EXPECT_GT(ids, 0);  // glyph symbols
  EXPECT_EQ(countOf(svg, "href=\"#"), countOf(svg, "href=\"#fig7-"));
  // 4 markers + error bars + reference line + legend + frame: many paths.
  EXPECT_GT(countOf(svg, "<path"), 10u);
  const auto dir = armcal::test::scratchDir("svg");
  f.writeSvg(dir / "f.svg", armcal::Overwrite::kRefuse);
  EXPECT_THROW(f.writeSvg(dir / "f.svg", armcal::Overwrite::kRefuse), armcal::InputError);
  EXPECT_NO_THROW(f.writeSvg(dir / "f.svg", armcal::Overwrite::kAllow));
}

TEST(Plot, YFromZeroAnchorsTheAxis) {
  Figure f;
  f.line("rms", {1, 2, 3}, {0.4, 0.5, 0.45});
  Figure g = f;
  g.yFromZero();
  // Without the anchor zero is off the plot (below its bottom); with it zero is the bottom.
  EXPECT_GT(f.dataToPixel(1, 0).y, f.dataToPixel(1, 0.4).y + 100);
  const double bottom = g.dataToPixel(1, 0).y;
  EXPECT_LT(bottom, g.height());
  EXPECT_GT(bottom, g.dataToPixel(1, 0.4).y);
}

TEST(Plot, MorePathsForMoreData) {
  Figure a("a"), b("b");
  a.scatter("s", {1, 2}, {1, 2});
  b.scatter("s", {1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10});
  // Cairo emits one <path> per filled+stroked marker pair at most; more points → more paths.
  EXPECT_GT(countOf(b.toSvg(), "<path"), countOf(a.toSvg(), "<path"));
}

TEST(Plot, DegenerateDataNeverCrash) {
  const auto dir = armcal::test::scratchDir("degenerate");
  std::vector<Figure> figs;
  figs.emplace_back("empty");
  figs.emplace_back("empty series");
  figs.back().line("nothing", {}, {}).scatter("none", {}, {}).histogram("h", {}).quiver("q", {}, {}, {}, {});
  figs.emplace_back("one point");
  figs.back().line("p", {1.0}, {2.0}).errorBars("e", {1.0}, {2.0}, {0.0});
  figs.emplace_back("zero range");
  figs.back().line("flat", {0, 1, 2}, {5, 5, 5}).histogram("const", {3, 3, 3});
  figs.emplace_back("all NaN");
  figs.back().line("nan", {kNaN, kNaN}, {kNaN, 1.0}).scatter("inf", {std::numeric_limits<double>::infinity()}, {1.0});
  figs.emplace_back("NaN breaks");
  figs.back().line("gaps", {0, 1, kNaN, 3, 4}, {0, 1, 2, kNaN, 4}).bars({"a", "b"}, {{"g", {kNaN, 1.0}, {}}});
  figs.emplace_back("tiny", 10, 10);
  figs.back().line("x", {0, 1}, {0, 1}).xLabel("a very long label", "unit");
  figs.emplace_back("huge values");
  figs.back().line("big", {0, 1}, {1e300, -1e300}).xRange(3, 3).yRange(kNaN, 1);
  figs.emplace_back("empty heat map");
  figs.back().heatMap({}, 0, 0, 0, 1, 0, 1, "v").heatMap({kNaN}, 1, 1, 0, 1, 0, 1, "nan");
  figs.emplace_back("zero quiver");
  figs.back().imageAxes(0, 0).quiver("q", {0}, {0}, {0}, {0});
  for (std::size_t i = 0; i < figs.size(); ++i) {
    SCOPED_TRACE(figs[i].title());
    EXPECT_NO_THROW(figs[i].writePng(dir / ("f" + std::to_string(i) + ".png"), armcal::Overwrite::kRefuse, 1.0));
    std::string svg, why;
    EXPECT_NO_THROW(svg = figs[i].toSvg());
    EXPECT_TRUE(wellFormedXml(svg, &why)) << why;
    const cv::Mat img = cv::imread((dir / ("f" + std::to_string(i) + ".png")).string());
    EXPECT_EQ(img.cols, std::max(80, figs[i].width()));
  }
  // Mismatched sizes are a caller error with the series name in the message.
  Figure f;
  try {
    f.line("rms", {1, 2}, {1});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'rms'"), std::string::npos);
  }
  EXPECT_THROW(f.writePng(dir / "bad.png", armcal::Overwrite::kAllow, 0.0), std::invalid_argument);
  EXPECT_THROW(f.writePng(dir / "no-such-dir" / "x.png", armcal::Overwrite::kAllow), armcal::InputError);
}
