// Private to src/report/plot*.cpp: the Figure's internals shared by the files that draw it —
// plot.cpp (colours and the Figure's API: what to draw), plot_layout.cpp (ranges, ticks, margins,
// legend entries), plot_series.cpp (lines, bars, error bars, histograms, arrows, heat maps),
// plot_legend.cpp, plot_render.cpp (frame, axes, title, triad, scale bar; SVG/PNG output) and
// plot_cairo.cpp (text, markers, dashes and arrows on a cairo context).
#pragma once

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "armcal/report/nice_ticks.hpp"
#include "armcal/report/plot.hpp"

namespace armcal::plot {
namespace detail {

constexpr const char* kFont = "DejaVu Sans";
constexpr double kTitleSize = 15.0;
constexpr double kLabelSize = 12.5;
constexpr double kTickSize = 11.0;
constexpr double kLegendSize = 11.5;
constexpr double kSmallSize = 10.0;
const Color kInk = Color::hex(0x222222);
const Color kFrame = Color::hex(0x555555);
const Color kGrid = Color::hex(0xE3E3E3);
const Color kMuted = Color::hex(0x666666);

struct LineSeries {
  std::string name;
  std::vector<double> x, y;
  Style style;
  Color color;
  bool markers_only = false;
  bool fill = false;  // polygon(): a filled, closed path instead of a line
};
struct BarSeries {
  std::vector<std::string> categories;
  std::vector<BarGroup> groups;  // colours resolved
  bool value_labels = false;
  int decimals = 2;
};
struct ErrorSeries {
  std::string name;
  std::vector<double> x, y, sigma;
  Orientation orientation = Orientation::kVertical;
  Style style;
  Color color;
};
struct HistSeries {
  std::string name;
  std::vector<double> edges;   // bins + 1
  std::vector<double> counts;  // bins
  Color color;
};
struct QuiverSeries {
  std::string name;
  std::vector<double> x, y, dx, dy;
  double scale = 0.0;  // 0 = automatic
  Style style;
  Color color;
};
struct RefLine {
  std::string name;
  double a = 0.0, b = 0.0;
  Style style;
  Color color;
};
struct HeatSeries {
  std::vector<double> values;
  int rows = 0, cols = 0;
  double x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
  double v_lo = 0, v_hi = 1;
  std::string label;
};
using Series = std::variant<LineSeries, BarSeries, ErrorSeries, HistSeries, QuiverSeries, RefLine, HeatSeries>;

struct AxisSpec {
  std::string label, unit;
  std::optional<std::pair<double, double>> range;
  std::vector<std::string> categories;
  std::string text() const { return unit.empty() ? label : label + " [" + unit + "]"; }
};

struct Bounds {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  bool anchor_zero = false;  // bars/histograms: do not pad below/above zero
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
};

struct Layout {
  double x0 = 0, y0 = 0, x1 = 1, y1 = 1;  // plot rectangle, device px
  double xlo = 0, xhi = 1, ylo = 0, yhi = 1;
  bool ydown = false;
  NiceTicks xt, yt;
  bool x_categorical = false, y_categorical = false;
  bool rotate_x_labels = false;
  double quiver_scale = 0.0, quiver_ref = 0.0;
  double X(double x) const { return x0 + (x - xlo) / (xhi - xlo) * (x1 - x0); }
  double Y(double y) const {
    const double t = (y - ylo) / (yhi - ylo);
    return ydown ? y0 + t * (y1 - y0) : y1 - t * (y1 - y0);
  }
};

// Space around the plot rectangle, device px.
struct Margins {
  double top, bottom, left, right;
};

inline void setColor(cairo_t* cr, const Color& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }
void setFont(cairo_t* cr, double size, bool bold = false);
double textWidth(cairo_t* cr, const std::string& s);
// Draws `s` with its anchor at (x, y): ha 0 = left, 0.5 = centre, 1 = right; va 0 = top,
// 0.5 = middle, 1 = baseline.
void drawText(cairo_t* cr, const std::string& s, double x, double y, double ha, double va);
void applyDash(cairo_t* cr, Dash d, double width);
void markerPath(cairo_t* cr, Marker m, double cx, double cy, double d);
void drawMarker(cairo_t* cr, const Style& s, const Color& c, double cx, double cy);
void drawArrow(cairo_t* cr, double xa, double ya, double xb, double yb, double width);
// Throws std::invalid_argument naming the plot call and series when a coordinate array's size
// differs from n.
void checkSizes(const std::string& what, const std::string& name, std::size_t n,
                std::initializer_list<std::size_t> others);
double percentile(std::vector<double> v, double p);
std::string formatValue(double v, int decimals);

// A scratch context for measuring text outside a render.
struct MeasureContext {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 4, 4);
  cairo_t* cr = cairo_create(surface);
  ~MeasureContext() {
    cairo_destroy(cr);
    cairo_surface_destroy(surface);
  }
};

}  // namespace detail
using namespace detail;

struct Figure::Impl {
  std::string title;
  int width = 760, height = 460;
  AxisSpec xaxis, yaxis;
  bool equal_aspect = false, ydown = false, grid = true, hide_axes = false, y_from_zero = false;
  LegendPosition legend = LegendPosition::kBest;
  std::string note;
  std::vector<Series> series;
  std::size_t next_color = 0;
  std::optional<std::array<std::array<double, 2>, 3>> triad;
  std::array<std::string, 3> triad_labels;
  std::optional<std::string> scale_bar_unit;

  Color nextColor(const std::optional<Color>& c) {
    if (c) return *c;
    return paletteColor(next_color++);
  }

  Layout layout(cairo_t* cr) const;
  // The steps of layout (plot_layout.cpp).
  void dataBounds(Bounds& bx, Bounds& by) const;  // every series' extent
  Margins titleMargins() const;                   // what the title and the note take
  double widestTickLabel(cairo_t* cr, const AxisSpec& a, const NiceTicks& t, bool categorical) const;
  void addLabelMargins(cairo_t* cr, double ytick_w, Margins& m) const;  // tick/axis labels, colour bar, legend
  void placePlotRectangle(const Margins& m, double xtick_w, Layout& L) const;
  void setQuiverScale(Layout& L) const;
  void render(cairo_t* cr) const;
  // The parts render draws, in its order (plot_render.cpp).
  void drawGrid(cairo_t* cr, const Layout& L) const;
  void drawAxes(cairo_t* cr, const Layout& L) const;  // frame, ticks, tick and axis labels
  void drawTitleAndNote(cairo_t* cr) const;
  void drawQuiverKey(cairo_t* cr, const Layout& L) const;  // the first quiver's scale arrow
  void drawColourBar(cairo_t* cr, const Layout& L) const;  // the first heat map's colour bar
  void drawTriad(cairo_t* cr, const Layout& L) const;
  void drawScaleBar(cairo_t* cr, const Layout& L) const;
  void drawSeries(cairo_t* cr, const Layout& L) const;
  void drawLegend(cairo_t* cr, const Layout& L) const;
  struct LegendEntry {
    std::string name;
    enum Kind { kLine, kBox, kError, kArrow } kind;
    Style style;
    Color color;
  };
  std::vector<LegendEntry> legendEntries() const;
};

}  // namespace armcal::plot
