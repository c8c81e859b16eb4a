#include "armcal/report/plot.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <variant>

#include "armcal/core/error.hpp"
#include "armcal/report/nice_ticks.hpp"
#include "armcal/report/table.hpp"

namespace armcal::plot {

Color Color::hex(unsigned rgb, double alpha) {
  return {((rgb >> 16) & 0xff) / 255.0, ((rgb >> 8) & 0xff) / 255.0, (rgb & 0xff) / 255.0, alpha};
}

std::string Color::css() const {
  auto c = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); };
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c(r), c(g), c(b));
  return buf;
}

Color paletteColor(std::size_t i) {
  // Okabe & Ito (2008), reordered so the first colours contrast most on white; yellow last.
  static const unsigned kPalette[] = {0x0072B2, 0xD55E00, 0x009E73, 0xCC79A7,
                                      0xE69F00, 0x56B4E9, 0x000000, 0xF0E442};
  return Color::hex(kPalette[i % (sizeof kPalette / sizeof kPalette[0])]);
}

Color viridis(double t) {
  // matplotlib's viridis sampled at t = 0, 0.1, …, 1 (sRGB), linearly interpolated.
  static const unsigned char kStops[11][3] = {{68, 1, 84},    {72, 36, 117},  {65, 68, 135},  {53, 95, 141},
                                              {42, 120, 142}, {33, 145, 140}, {34, 168, 132}, {68, 191, 112},
                                              {122, 209, 81}, {189, 223, 38}, {253, 231, 37}};
  if (!std::isfinite(t)) t = 0.0;
  t = std::clamp(t, 0.0, 1.0) * 10.0;
  const int i = std::min(9, static_cast<int>(t));
  const double f = t - i;
  auto mix = [&](int k) { return ((1 - f) * kStops[i][k] + f * kStops[i + 1][k]) / 255.0; };
  return {mix(0), mix(1), mix(2), 1.0};
}

namespace {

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

void setColor(cairo_t* cr, const Color& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

void setFont(cairo_t* cr, double size, bool bold = false) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double textWidth(cairo_t* cr, const std::string& s) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

// Draws `s` with its anchor at (x, y): ha 0 = left, 0.5 = centre, 1 = right; va 0 = top,
// 0.5 = middle, 1 = baseline.
void drawText(cairo_t* cr, const std::string& s, double x, double y, double ha, double va) {
  if (s.empty()) return;
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  const double w = textWidth(cr, s);
  const double cap = fe.ascent * 0.72;  // roughly the cap height
  double by = y;
  if (va == 0.0) by = y + cap;
  else if (va == 0.5) by = y + cap / 2.0;
  cairo_move_to(cr, x - ha * w, by);
  cairo_show_text(cr, s.c_str());
  cairo_new_path(cr);
}

void applyDash(cairo_t* cr, Dash d, double width) {
  if (d == Dash::kDashed) {
    const double pattern[] = {6.0 * std::max(1.0, width / 1.8), 4.0 * std::max(1.0, width / 1.8)};
    cairo_set_dash(cr, pattern, 2, 0.0);
  } else if (d == Dash::kDotted) {
    const double pattern[] = {1.0, 3.0 + width};
    cairo_set_dash(cr, pattern, 2, 0.0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  } else {
    cairo_set_dash(cr, nullptr, 0, 0.0);
  }
}

void markerPath(cairo_t* cr, Marker m, double cx, double cy, double d) {
  const double r = d / 2.0;
  switch (m) {
    case Marker::kNone: break;
    case Marker::kCircle: cairo_new_sub_path(cr); cairo_arc(cr, cx, cy, r, 0, 2 * M_PI); break;
    case Marker::kSquare: cairo_rectangle(cr, cx - r * 0.9, cy - r * 0.9, 1.8 * r, 1.8 * r); break;
    case Marker::kTriangle:
      cairo_move_to(cr, cx, cy - 1.15 * r);
      cairo_line_to(cr, cx + r, cy + 0.75 * r);
      cairo_line_to(cr, cx - r, cy + 0.75 * r);
      cairo_close_path(cr);
      break;
    case Marker::kDiamond:
      cairo_move_to(cr, cx, cy - 1.2 * r);
      cairo_line_to(cr, cx + r, cy);
      cairo_line_to(cr, cx, cy + 1.2 * r);
      cairo_line_to(cr, cx - r, cy);
      cairo_close_path(cr);
      break;
    case Marker::kCross:
      cairo_move_to(cr, cx - r, cy - r); cairo_line_to(cr, cx + r, cy + r);
      cairo_move_to(cr, cx - r, cy + r); cairo_line_to(cr, cx + r, cy - r);
      break;
    case Marker::kPlus:
      cairo_move_to(cr, cx - r, cy); cairo_line_to(cr, cx + r, cy);
      cairo_move_to(cr, cx, cy - r); cairo_line_to(cr, cx, cy + r);
      break;
  }
}

void drawMarker(cairo_t* cr, const Style& s, const Color& c, double cx, double cy) {
  if (s.marker == Marker::kNone) return;
  cairo_save(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  markerPath(cr, s.marker, cx, cy, s.marker_size);
  const bool stroke_only = s.marker == Marker::kCross || s.marker == Marker::kPlus;
  if (stroke_only) {
    setColor(cr, c);
    cairo_set_line_width(cr, 1.6);
    cairo_stroke(cr);
  } else if (s.filled) {
    setColor(cr, c);
    cairo_fill_preserve(cr);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
    cairo_set_line_width(cr, 0.8);
    cairo_stroke(cr);
  } else {
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_fill_preserve(cr);
    setColor(cr, c);
    cairo_set_line_width(cr, 1.6);
    cairo_stroke(cr);
  }
  cairo_restore(cr);
}

void drawArrow(cairo_t* cr, double xa, double ya, double xb, double yb, double width) {
  const double len = std::hypot(xb - xa, yb - ya);
  if (!(len > 0.05)) return;
  cairo_move_to(cr, xa, ya);
  cairo_line_to(cr, xb, yb);
  cairo_set_line_width(cr, width);
  cairo_stroke(cr);
  const double head = std::min(6.0, 0.4 * len);
  if (head < 1.5) return;
  const double ang = std::atan2(yb - ya, xb - xa);
  const double spread = 0.45;
  cairo_move_to(cr, xb, yb);
  cairo_line_to(cr, xb - head * std::cos(ang - spread), yb - head * std::sin(ang - spread));
  cairo_line_to(cr, xb - head * std::cos(ang + spread), yb - head * std::sin(ang + spread));
  cairo_close_path(cr);
  cairo_fill(cr);
}

void checkSizes(const std::string& what, const std::string& name, std::size_t n,
                std::initializer_list<std::size_t> others) {
  for (std::size_t m : others) {
    if (m != n) {
      throw std::invalid_argument("plot " + what + " '" + name + "': coordinate arrays differ in size (" +
                                  std::to_string(n) + " vs " + std::to_string(m) + ")");
    }
  }
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

std::string formatValue(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", std::max(0, decimals), v);
  std::string s = buf;
  if (!s.empty() && s[0] == '-') s.replace(0, 1, "\u2212");
  return s;
}

}  // namespace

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
  void render(cairo_t* cr) const;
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

Figure::Figure(std::string title, int width_px, int height_px) : impl_(std::make_unique<Impl>()) {
  impl_->title = std::move(title);
  impl_->width = std::max(80, width_px);
  impl_->height = std::max(60, height_px);
}
Figure::~Figure() = default;
Figure::Figure(const Figure& o) : impl_(std::make_unique<Impl>(*o.impl_)) {}
Figure& Figure::operator=(const Figure& o) {
  if (this != &o) impl_ = std::make_unique<Impl>(*o.impl_);
  return *this;
}
Figure::Figure(Figure&&) noexcept = default;
Figure& Figure::operator=(Figure&&) noexcept = default;

Figure& Figure::xLabel(std::string label, std::string unit) {
  impl_->xaxis.label = std::move(label);
  impl_->xaxis.unit = std::move(unit);
  return *this;
}
Figure& Figure::yLabel(std::string label, std::string unit) {
  impl_->yaxis.label = std::move(label);
  impl_->yaxis.unit = std::move(unit);
  return *this;
}
Figure& Figure::xRange(double lo, double hi) {
  impl_->xaxis.range = std::make_pair(lo, hi);
  return *this;
}
Figure& Figure::yRange(double lo, double hi) {
  impl_->yaxis.range = std::make_pair(lo, hi);
  return *this;
}
Figure& Figure::yFromZero(bool on) {
  impl_->y_from_zero = on;
  return *this;
}
Figure& Figure::equalAspect(bool on) {
  impl_->equal_aspect = on;
  return *this;
}
Figure& Figure::yDown(bool on) {
  impl_->ydown = on;
  return *this;
}
Figure& Figure::imageAxes(int width, int height) {
  xRange(-0.5, width - 0.5);
  yRange(-0.5, height - 0.5);
  impl_->ydown = true;
  impl_->equal_aspect = true;
  if (impl_->xaxis.label.empty()) xLabel("u", "px");
  if (impl_->yaxis.label.empty()) yLabel("v", "px");
  return *this;
}
Figure& Figure::grid(bool on) {
  impl_->grid = on;
  return *this;
}
Figure& Figure::legend(LegendPosition position) {
  impl_->legend = position;
  return *this;
}
Figure& Figure::hideAxes(bool hide) {
  impl_->hide_axes = hide;
  return *this;
}
Figure& Figure::xCategories(std::vector<std::string> labels) {
  impl_->xaxis.categories = std::move(labels);
  return *this;
}
Figure& Figure::yCategories(std::vector<std::string> labels) {
  impl_->yaxis.categories = std::move(labels);
  impl_->ydown = true;
  return *this;
}
Figure& Figure::note(std::string text) {
  impl_->note = std::move(text);
  return *this;
}

Figure& Figure::line(const std::string& name, const std::vector<double>& x, const std::vector<double>& y,
                     Style style) {
  checkSizes("line", name, x.size(), {y.size()});
  LineSeries s{name, x, y, style, impl_->nextColor(style.color), false};
  impl_->series.emplace_back(std::move(s));
  return *this;
}

Figure& Figure::scatter(const std::string& name, const std::vector<double>& x, const std::vector<double>& y,
                        Style style) {
  checkSizes("scatter", name, x.size(), {y.size()});
  if (style.marker == Marker::kNone) style.marker = Marker::kCircle;
  LineSeries s{name, x, y, style, impl_->nextColor(style.color), true};
  impl_->series.emplace_back(std::move(s));
  return *this;
}

Figure& Figure::bars(const std::vector<std::string>& categories, const std::vector<BarGroup>& groups,
                     bool value_labels, int label_decimals) {
  BarSeries s{categories, groups, value_labels, label_decimals};
  for (BarGroup& g : s.groups) {
    checkSizes("bars", g.name, categories.size(), {g.values.size()});
    g.color = impl_->nextColor(g.color);
  }
  impl_->xaxis.categories = categories;
  impl_->series.emplace_back(std::move(s));
  return *this;
}

Figure& Figure::errorBars(const std::string& name, const std::vector<double>& x, const std::vector<double>& y,
                          const std::vector<double>& sigma, Orientation orientation, Style style) {
  checkSizes("errorBars", name, x.size(), {y.size(), sigma.size()});
  if (style.marker == Marker::kNone) style.marker = Marker::kCircle;
  ErrorSeries s{name, x, y, sigma, orientation, style, impl_->nextColor(style.color)};
  impl_->series.emplace_back(std::move(s));
  return *this;
}

Figure& Figure::estimates(const std::vector<std::string>& labels, const std::vector<double>& estimate,
                          const std::vector<double>& sigma, const std::vector<double>& truth,
                          Orientation orientation, const std::string& name) {
  checkSizes("estimates", name, labels.size(), {estimate.size(), sigma.size()});
  if (!truth.empty()) checkSizes("estimates", name + " (truth)", labels.size(), {truth.size()});
  std::vector<double> index(labels.size());
  for (std::size_t i = 0; i < index.size(); ++i) index[i] = static_cast<double>(i);
  Style truth_style;
  truth_style.withMarker(Marker::kDiamond, 9.0).hollow();
  if (orientation == Orientation::kHorizontal) {
    yCategories(labels);
    errorBars(name, estimate, index, sigma, Orientation::kHorizontal);
    if (!truth.empty()) scatter("truth", truth, index, truth_style);
  } else {
    xCategories(labels);
    errorBars(name, index, estimate, sigma, Orientation::kVertical);
    if (!truth.empty()) scatter("truth", index, truth, truth_style);
  }
  return *this;
}

Figure& Figure::histogram(const std::string& name, const std::vector<double>& values, int bins, Style style) {
  std::vector<double> v;
  for (double x : values) if (std::isfinite(x)) v.push_back(x);
  HistSeries h{name, {}, {}, impl_->nextColor(style.color)};
  if (!v.empty()) {
    const auto [mn, mx] = std::minmax_element(v.begin(), v.end());
    double lo = *mn, hi = *mx;
    if (bins <= 0) {
      const double iqr = percentile(v, 0.75) - percentile(v, 0.25);
      const double width = 2.0 * iqr / std::cbrt(static_cast<double>(v.size()));
      bins = width > 0 ? static_cast<int>(std::ceil((hi - lo) / width)) : 10;
      bins = std::clamp(bins, 5, 60);
    }
    if (hi - lo <= 0) {
      const double half = lo == 0 ? 0.5 : 0.05 * std::abs(lo);
      lo -= half;
      hi += half;
    }
    h.edges.resize(bins + 1);
    for (int i = 0; i <= bins; ++i) h.edges[i] = lo + (hi - lo) * i / bins;
    h.counts.assign(bins, 0.0);
    for (double x : v) {
      int i = static_cast<int>((x - lo) / (hi - lo) * bins);
      h.counts[std::clamp(i, 0, bins - 1)] += 1.0;
    }
  }
  if (impl_->yaxis.label.empty()) yLabel("count");
  impl_->series.emplace_back(std::move(h));
  return *this;
}

Figure& Figure::quiver(const std::string& name, const std::vector<double>& x, const std::vector<double>& y,
                       const std::vector<double>& dx, const std::vector<double>& dy, double scale, Style style) {
  checkSizes("quiver", name, x.size(), {y.size(), dx.size(), dy.size()});
  if (style.line_width == Style{}.line_width) style.line_width = 1.2;
  QuiverSeries q{name, x, y, dx, dy, std::isfinite(scale) && scale > 0 ? scale : 0.0, style,
                 impl_->nextColor(style.color)};
  impl_->series.emplace_back(std::move(q));
  return *this;
}

Figure& Figure::heatMap(const std::vector<double>& values, int rows, int cols, double x_lo, double x_hi, double y_lo,
                        double y_hi, const std::string& label, const std::string& unit, double v_lo, double v_hi) {
  if (rows < 0 || cols < 0 || values.size() != static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols)) {
    throw std::invalid_argument("plot heatMap '" + label + "': " + std::to_string(values.size()) + " values for " +
                                std::to_string(rows) + " x " + std::to_string(cols) + " cells");
  }
  HeatSeries h{values, rows, cols, x_lo, x_hi, y_lo, y_hi, v_lo, v_hi, unit.empty() ? label : label + " [" + unit + "]"};
  if (!(v_lo < v_hi)) {
    h.v_lo = std::numeric_limits<double>::infinity();
    h.v_hi = -h.v_lo;
    for (double v : values) {
      if (std::isfinite(v)) { h.v_lo = std::min(h.v_lo, v); h.v_hi = std::max(h.v_hi, v); }
    }
    if (!(h.v_lo <= h.v_hi)) { h.v_lo = 0.0; h.v_hi = 1.0; }
    if (h.v_lo == h.v_hi) { h.v_lo -= 0.5; h.v_hi += 0.5; }
  }
  impl_->series.emplace_back(std::move(h));
  return *this;
}

Figure& Figure::referenceLine(const std::string& name, double a, double b, Style style) {
  if (!style.color) style.color = Color::hex(0x888888);
  if (style.dash == Dash::kSolid) style.dash = Dash::kDashed;
  if (style.line_width == Style{}.line_width) style.line_width = 1.2;
  impl_->series.emplace_back(RefLine{name, a, b, style, *style.color});
  return *this;
}

Figure& Figure::axesTriad(const std::array<std::array<double, 2>, 3>& directions,
                          const std::array<std::string, 3>& labels) {
  impl_->triad = directions;
  impl_->triad_labels = labels;
  return *this;
}

Figure& Figure::scaleBar(const std::string& unit) {
  impl_->scale_bar_unit = unit;
  return *this;
}

int Figure::width() const { return impl_->width; }
int Figure::height() const { return impl_->height; }
const std::string& Figure::title() const { return impl_->title; }

namespace {
// A scratch context for measuring text outside a render.
struct MeasureContext {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 4, 4);
  cairo_t* cr = cairo_create(surface);
  ~MeasureContext() {
    cairo_destroy(cr);
    cairo_surface_destroy(surface);
  }
};
}  // namespace

double Figure::quiverScale() const {
  MeasureContext m;
  return impl_->layout(m.cr).quiver_scale;
}

PixelPoint Figure::dataToPixel(double x, double y) const {
  MeasureContext m;
  const Layout L = impl_->layout(m.cr);
  return {L.X(x), L.Y(y)};
}

Layout Figure::Impl::layout(cairo_t* cr) const {
  Layout L;
  Bounds bx, by;
  const bool xcat = !xaxis.categories.empty();
  const bool ycat = !yaxis.categories.empty();
  for (const Series& s : series) {
    if (const auto* l = std::get_if<LineSeries>(&s)) {
      for (std::size_t i = 0; i < l->x.size(); ++i) {
        if (std::isfinite(l->x[i]) && std::isfinite(l->y[i])) { bx.add(l->x[i]); by.add(l->y[i]); }
      }
    } else if (const auto* b = std::get_if<BarSeries>(&s)) {
      by.add(0.0);
      by.anchor_zero = true;
      for (const BarGroup& g : b->groups) for (double v : g.values) by.add(v);
    } else if (const auto* e = std::get_if<ErrorSeries>(&s)) {
      for (std::size_t i = 0; i < e->x.size(); ++i) {
        if (!std::isfinite(e->x[i]) || !std::isfinite(e->y[i])) continue;
        const double sg = std::isfinite(e->sigma[i]) ? std::abs(e->sigma[i]) : 0.0;
        if (e->orientation == Orientation::kVertical) {
          bx.add(e->x[i]); by.add(e->y[i] - sg); by.add(e->y[i] + sg);
        } else {
          by.add(e->y[i]); bx.add(e->x[i] - sg); bx.add(e->x[i] + sg);
        }
      }
    } else if (const auto* h = std::get_if<HistSeries>(&s)) {
      if (!h->edges.empty()) {
        bx.add(h->edges.front()); bx.add(h->edges.back());
        by.add(0.0);
        by.anchor_zero = true;
        for (double c : h->counts) by.add(c);
      }
    } else if (const auto* q = std::get_if<QuiverSeries>(&s)) {
      for (std::size_t i = 0; i < q->x.size(); ++i) {
        if (std::isfinite(q->x[i]) && std::isfinite(q->y[i])) { bx.add(q->x[i]); by.add(q->y[i]); }
      }
    } else if (const auto* hm = std::get_if<HeatSeries>(&s)) {
      bx.add(hm->x_lo); bx.add(hm->x_hi);
      by.add(hm->y_lo); by.add(hm->y_hi);
    }
  }
  if (y_from_zero && by.valid()) {
    by.add(0.0);
    by.anchor_zero = true;
  }
  L.x_categorical = xcat;
  L.y_categorical = ycat;
  L.ydown = ydown || ycat;

  // Ranges before layout (equal aspect may widen one later).
  auto resolve = [](const AxisSpec& a, Bounds b, bool categorical, double& lo, double& hi, bool& fixed) {
    fixed = true;
    if (categorical) {
      lo = -0.5;
      hi = static_cast<double>(a.categories.size()) - 0.5;
      if (a.categories.empty()) hi = 0.5;
    } else if (a.range && std::isfinite(a.range->first) && std::isfinite(a.range->second) &&
               a.range->first != a.range->second) {
      lo = std::min(a.range->first, a.range->second);
      hi = std::max(a.range->first, a.range->second);
    } else {
      fixed = false;
      if (!b.valid()) { lo = 0.0; hi = 1.0; return; }
      lo = b.lo;
      hi = b.hi;
      const double pad = 0.03 * (hi - lo);
      if (!(b.anchor_zero && lo == 0.0)) lo -= pad;
      if (!(b.anchor_zero && hi == 0.0)) hi += pad;
    }
  };
  bool xfixed = false, yfixed = false;
  resolve(xaxis, bx, xcat, L.xlo, L.xhi, xfixed);
  resolve(yaxis, by, ycat, L.ylo, L.yhi, yfixed);

  // Margins from text sizes.
  const double pad = 12.0;
  double top = pad + (title.empty() ? 4.0 : kTitleSize + 12.0);
  double bottom = pad;
  double left = pad, right = pad + 6.0;
  if (!note.empty()) bottom += kSmallSize + 8.0;

  auto ticksFor = [&](double lo, double hi, bool fixed, bool categorical, std::size_t ncat, double span_px,
                      double px_per_tick) {
    if (categorical) {
      NiceTicks t;
      t.lo = lo; t.hi = hi; t.step = 1.0; t.decimals = 0;
      for (std::size_t i = 0; i < ncat; ++i) t.values.push_back(static_cast<double>(i));
      return t;
    }
    const int target = std::clamp(static_cast<int>(span_px / px_per_tick), 3, 10);
    return fixed ? niceTicksWithin(lo, hi, target) : niceTicks(lo, hi, target);
  };
  auto tickLabel = [](const AxisSpec& a, const NiceTicks& t, double v, bool categorical) {
    if (categorical) {
      const long i = std::lround(v);
      return (i >= 0 && i < static_cast<long>(a.categories.size())) ? a.categories[i] : std::string();
    }
    return t.format(v);
  };

  // First pass: rough plot size to choose tick counts, then measure labels.
  const double approx_w = width - 110.0, approx_h = height - top - 60.0;
  L.xt = ticksFor(L.xlo, L.xhi, xfixed, xcat, xaxis.categories.size(), approx_w, 90.0);
  L.yt = ticksFor(L.ylo, L.yhi, yfixed, ycat, yaxis.categories.size(), approx_h, 55.0);
  // Follow-the-data axes end at the outermost ticks when that costs little space (≤ 15 % more
  // than the padded data span); otherwise they keep the padded span with the ticks inside it.
  auto settle = [](NiceTicks& t, double& lo, double& hi, bool fixed, bool categorical, double span_px, double per) {
    if (fixed || categorical) return;
    if (t.hi - t.lo <= 1.15 * (hi - lo)) {
      lo = t.lo;
      hi = t.hi;
    } else {
      t = niceTicksWithin(lo, hi, std::clamp(static_cast<int>(span_px / per), 3, 10));
    }
  };
  settle(L.xt, L.xlo, L.xhi, xfixed, xcat, approx_w, 90.0);
  settle(L.yt, L.ylo, L.yhi, yfixed, ycat, approx_h, 55.0);

  setFont(cr, kTickSize);
  double ytick_w = 0.0;
  if (!hide_axes) for (double v : L.yt.values) ytick_w = std::max(ytick_w, textWidth(cr, tickLabel(yaxis, L.yt, v, ycat)));
  double xtick_w = 0.0;
  if (!hide_axes) for (double v : L.xt.values) xtick_w = std::max(xtick_w, textWidth(cr, tickLabel(xaxis, L.xt, v, xcat)));
  if (!hide_axes) {
    left += ytick_w + 8.0;
    if (!yaxis.text().empty()) left += kLabelSize + 8.0;
    bottom += kTickSize + 10.0;
    if (!xaxis.text().empty()) bottom += kLabelSize + 8.0;
  }
  // Colour bar of a heat map on the right: bar, tick labels, rotated label.
  for (const Series& s : series) {
    if (const auto* hm = std::get_if<HeatSeries>(&s)) {
      setFont(cr, kTickSize);
      const NiceTicks t = niceTicksWithin(hm->v_lo, hm->v_hi, 5);
      double w = 0.0;
      for (double v : t.values) w = std::max(w, textWidth(cr, t.format(v)));
      right += 18.0 + 14.0 + 6.0 + w + (hm->label.empty() ? 0.0 : kLabelSize + 10.0);
      break;
    }
  }
  // Legend outside on the right.
  if (legend == LegendPosition::kOutsideRight) {
    setFont(cr, kLegendSize);
    double w = 0.0;
    for (const auto& e : legendEntries()) w = std::max(w, textWidth(cr, e.name));
    if (w > 0) right += w + 44.0;
  }
  L.x0 = left;
  L.x1 = width - right;
  L.y0 = top;
  L.y1 = height - bottom;
  // Rotated category labels when they do not fit side by side.
  if (!hide_axes && xcat && !xaxis.categories.empty()) {
    const double slot = (L.x1 - L.x0) / static_cast<double>(xaxis.categories.size());
    if (xtick_w > 0.92 * slot) {
      L.rotate_x_labels = true;
      const double extra = std::min(0.5 * height, xtick_w * std::sin(M_PI / 5.0));
      L.y1 -= extra;
    }
  }
  if (L.x1 - L.x0 < 20) L.x1 = L.x0 + 20;
  if (L.y1 - L.y0 < 20) L.y1 = L.y0 + 20;

  // Equal aspect: widen a free axis; shrink the plot when both are fixed.
  if (equal_aspect) {
    const double w = L.x1 - L.x0, h = L.y1 - L.y0;
    const double sx = w / (L.xhi - L.xlo), sy = h / (L.yhi - L.ylo);
    if (!xfixed && sx > sy) {
      const double c = 0.5 * (L.xlo + L.xhi), half = 0.5 * w / sy;
      L.xlo = c - half; L.xhi = c + half;
      xfixed = true;
    } else if (!yfixed && sy > sx) {
      const double c = 0.5 * (L.ylo + L.yhi), half = 0.5 * h / sx;
      L.ylo = c - half; L.yhi = c + half;
      yfixed = true;
    } else if (sx > sy) {
      const double nw = sy * (L.xhi - L.xlo);
      L.x0 += 0.5 * (w - nw); L.x1 = L.x0 + nw;
    } else if (sy > sx) {
      const double nh = sx * (L.yhi - L.ylo);
      L.y0 += 0.5 * (h - nh); L.y1 = L.y0 + nh;
    }
  }
  // Final ticks inside the final ranges.
  if (xfixed && !xcat) L.xt = niceTicksWithin(L.xlo, L.xhi, std::clamp(static_cast<int>((L.x1 - L.x0) / 90.0), 3, 10));
  if (yfixed && !ycat) L.yt = niceTicksWithin(L.ylo, L.yhi, std::clamp(static_cast<int>((L.y1 - L.y0) / 55.0), 3, 10));

  // Quiver scale.
  for (const Series& s : series) {
    if (const auto* q = std::get_if<QuiverSeries>(&s)) {
      std::vector<double> len;
      for (std::size_t i = 0; i < q->dx.size(); ++i) {
        const double l = std::hypot(q->dx[i], q->dy[i]);
        if (std::isfinite(l) && std::isfinite(q->x[i]) && std::isfinite(q->y[i])) len.push_back(l);
      }
      const double p95 = percentile(len, 0.95);
      L.quiver_ref = p95 > 0 ? niceNumber(p95, true) : 1.0;
      if (q->scale > 0) L.quiver_scale = q->scale;
      else L.quiver_scale = p95 > 0 ? niceNumber(0.06 * (L.xhi - L.xlo) / p95, true) : 1.0;
      break;
    }
  }
  return L;
}

std::vector<Figure::Impl::LegendEntry> Figure::Impl::legendEntries() const {
  std::vector<LegendEntry> out;
  for (const Series& s : series) {
    if (const auto* l = std::get_if<LineSeries>(&s)) {
      if (l->name.empty()) continue;
      Style st = l->style;
      out.push_back({l->name, LegendEntry::kLine, st, l->color});
      if (l->markers_only) out.back().style.line_width = 0.0;
    } else if (const auto* b = std::get_if<BarSeries>(&s)) {
      for (const BarGroup& g : b->groups) if (!g.name.empty()) out.push_back({g.name, LegendEntry::kBox, {}, *g.color});
    } else if (const auto* e = std::get_if<ErrorSeries>(&s)) {
      if (!e->name.empty()) out.push_back({e->name, LegendEntry::kError, e->style, e->color});
    } else if (const auto* h = std::get_if<HistSeries>(&s)) {
      if (!h->name.empty()) out.push_back({h->name, LegendEntry::kBox, {}, h->color});
    } else if (const auto* q = std::get_if<QuiverSeries>(&s)) {
      if (!q->name.empty()) out.push_back({q->name, LegendEntry::kArrow, q->style, q->color});
    } else if (const auto* r = std::get_if<RefLine>(&s)) {
      if (!r->name.empty()) out.push_back({r->name, LegendEntry::kLine, r->style, r->color});
    }
  }
  return out;
}

void Figure::Impl::drawSeries(cairo_t* cr, const Layout& L) const {
  for (const Series& s : series) {
    cairo_save(cr);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    if (const auto* l = std::get_if<LineSeries>(&s)) {
      if (!l->markers_only && l->style.line_width > 0) {
        bool pen = false;
        for (std::size_t i = 0; i < l->x.size(); ++i) {
          if (!std::isfinite(l->x[i]) || !std::isfinite(l->y[i])) { pen = false; continue; }
          if (pen) cairo_line_to(cr, L.X(l->x[i]), L.Y(l->y[i]));
          else cairo_move_to(cr, L.X(l->x[i]), L.Y(l->y[i]));
          pen = true;
        }
        setColor(cr, l->color);
        cairo_set_line_width(cr, l->style.line_width);
        applyDash(cr, l->style.dash, l->style.line_width);
        cairo_stroke(cr);
      }
      for (std::size_t i = 0; i < l->x.size(); ++i) {
        if (std::isfinite(l->x[i]) && std::isfinite(l->y[i])) drawMarker(cr, l->style, l->color, L.X(l->x[i]), L.Y(l->y[i]));
      }
    } else if (const auto* b = std::get_if<BarSeries>(&s)) {
      const std::size_t m = std::max<std::size_t>(1, b->groups.size());
      const double bw = 0.8 / static_cast<double>(m);
      for (std::size_t j = 0; j < b->groups.size(); ++j) {
        const BarGroup& g = b->groups[j];
        for (std::size_t i = 0; i < g.values.size(); ++i) {
          const double v = g.values[i];
          if (!std::isfinite(v)) continue;
          const double xa = L.X(static_cast<double>(i) - 0.4 + j * bw), xb = L.X(static_cast<double>(i) - 0.4 + (j + 1) * bw);
          const double ya = L.Y(0.0), yb = L.Y(v);
          cairo_rectangle(cr, xa + 0.5, std::min(ya, yb), std::max(0.5, xb - xa - 1.0), std::abs(yb - ya));
          setColor(cr, *g.color);
          cairo_fill(cr);
          if (b->value_labels) {
            setFont(cr, kSmallSize);
            setColor(cr, kInk);
            const bool up = (v >= 0) != L.ydown;
            drawText(cr, formatValue(v, b->decimals), 0.5 * (xa + xb), up ? yb - 4.0 : yb + 4.0, 0.5, up ? 1.0 : 0.0);
          }
        }
      }
    } else if (const auto* e = std::get_if<ErrorSeries>(&s)) {
      setColor(cr, e->color);
      cairo_set_line_width(cr, std::min(e->style.line_width, 1.6));
      const double cap = 4.0;
      for (std::size_t i = 0; i < e->x.size(); ++i) {
        if (!std::isfinite(e->x[i]) || !std::isfinite(e->y[i])) continue;
        const double sg = std::isfinite(e->sigma[i]) ? std::abs(e->sigma[i]) : 0.0;
        const double cx = L.X(e->x[i]), cy = L.Y(e->y[i]);
        if (sg > 0) {
          if (e->orientation == Orientation::kVertical) {
            const double ya = L.Y(e->y[i] - sg), yb = L.Y(e->y[i] + sg);
            cairo_move_to(cr, cx, ya); cairo_line_to(cr, cx, yb);
            cairo_move_to(cr, cx - cap, ya); cairo_line_to(cr, cx + cap, ya);
            cairo_move_to(cr, cx - cap, yb); cairo_line_to(cr, cx + cap, yb);
          } else {
            const double xa = L.X(e->x[i] - sg), xb = L.X(e->x[i] + sg);
            cairo_move_to(cr, xa, cy); cairo_line_to(cr, xb, cy);
            cairo_move_to(cr, xa, cy - cap); cairo_line_to(cr, xa, cy + cap);
            cairo_move_to(cr, xb, cy - cap); cairo_line_to(cr, xb, cy + cap);
          }
          cairo_stroke(cr);
        }
      }
      for (std::size_t i = 0; i < e->x.size(); ++i) {
        if (std::isfinite(e->x[i]) && std::isfinite(e->y[i])) drawMarker(cr, e->style, e->color, L.X(e->x[i]), L.Y(e->y[i]));
      }
    } else if (const auto* h = std::get_if<HistSeries>(&s)) {
      for (std::size_t i = 0; i < h->counts.size(); ++i) {
        if (h->counts[i] <= 0) continue;
        const double xa = L.X(h->edges[i]), xb = L.X(h->edges[i + 1]);
        const double ya = L.Y(0.0), yb = L.Y(h->counts[i]);
        cairo_rectangle(cr, xa, std::min(ya, yb), xb - xa, std::abs(yb - ya));
        Color c = h->color;
        c.a = 0.85;
        setColor(cr, c);
        cairo_fill_preserve(cr);
        cairo_set_source_rgb(cr, 1, 1, 1);
        cairo_set_line_width(cr, 0.8);
        cairo_stroke(cr);
      }
    } else if (const auto* q = std::get_if<QuiverSeries>(&s)) {
      setColor(cr, q->color);
      for (std::size_t i = 0; i < q->x.size(); ++i) {
        if (!std::isfinite(q->x[i]) || !std::isfinite(q->y[i]) || !std::isfinite(q->dx[i]) || !std::isfinite(q->dy[i])) continue;
        const double xa = L.X(q->x[i]), ya = L.Y(q->y[i]);
        const double xb = L.X(q->x[i] + L.quiver_scale * q->dx[i]), yb = L.Y(q->y[i] + L.quiver_scale * q->dy[i]);
        cairo_arc(cr, xa, ya, 1.3, 0, 2 * M_PI);
        cairo_fill(cr);
        drawArrow(cr, xa, ya, xb, yb, q->style.line_width);
      }
    } else if (const auto* hm = std::get_if<HeatSeries>(&s)) {
      const double cw = (hm->x_hi - hm->x_lo) / std::max(1, hm->cols), ch = (hm->y_hi - hm->y_lo) / std::max(1, hm->rows);
      for (int r = 0; r < hm->rows; ++r) {
        for (int c = 0; c < hm->cols; ++c) {
          const double v = hm->values[static_cast<std::size_t>(r) * hm->cols + c];
          if (!std::isfinite(v)) continue;
          const double xa = L.X(hm->x_lo + c * cw), xb = L.X(hm->x_lo + (c + 1) * cw);
          const double ya = L.Y(hm->y_lo + r * ch), yb = L.Y(hm->y_lo + (r + 1) * ch);
          // 0.3 px overlap hides anti-aliasing seams between cells.
          cairo_rectangle(cr, std::min(xa, xb) - 0.3, std::min(ya, yb) - 0.3, std::abs(xb - xa) + 0.6, std::abs(yb - ya) + 0.6);
          setColor(cr, viridis((v - hm->v_lo) / (hm->v_hi - hm->v_lo)));
          cairo_fill(cr);
        }
      }
    } else if (const auto* r = std::get_if<RefLine>(&s)) {
      if (std::isfinite(r->a) && std::isfinite(r->b)) {
        cairo_move_to(cr, L.X(L.xlo), L.Y(r->a + r->b * L.xlo));
        cairo_line_to(cr, L.X(L.xhi), L.Y(r->a + r->b * L.xhi));
        setColor(cr, r->color);
        cairo_set_line_width(cr, r->style.line_width);
        applyDash(cr, r->style.dash, r->style.line_width);
        cairo_stroke(cr);
      }
    }
    cairo_restore(cr);
  }
}

void Figure::Impl::drawLegend(cairo_t* cr, const Layout& L) const {
  if (legend == LegendPosition::kNone) return;
  const auto entries = legendEntries();
  if (entries.empty()) return;
  setFont(cr, kLegendSize);
  double tw = 0.0;
  for (const auto& e : entries) tw = std::max(tw, textWidth(cr, e.name));
  const double row = 18.0, sw = 26.0;
  const double bw = tw + sw + 22.0, bh = row * entries.size() + 8.0;
  const double inset = 8.0;
  double bx = L.x1 - bw - inset, by = L.y0 + inset;
  LegendPosition pos = legend;
  if (pos == LegendPosition::kBest) {
    // Count data points under each inside corner; prefer top-right on ties.
    std::vector<PixelPoint> pts;
    for (const Series& s : series) {
      if (const auto* l = std::get_if<LineSeries>(&s)) {
        for (std::size_t i = 0; i < l->x.size(); ++i) pts.push_back({L.X(l->x[i]), L.Y(l->y[i])});
        if (!l->markers_only) {  // interpolate lines so a segment crossing a corner counts
          for (std::size_t i = 1; i < l->x.size(); ++i) {
            for (int k = 1; k < 8; ++k) {
              const double t = k / 8.0;
              pts.push_back({L.X(l->x[i - 1] * (1 - t) + l->x[i] * t), L.Y(l->y[i - 1] * (1 - t) + l->y[i] * t)});
            }
          }
        }
      } else if (const auto* e = std::get_if<ErrorSeries>(&s)) {
        for (std::size_t i = 0; i < e->x.size(); ++i) pts.push_back({L.X(e->x[i]), L.Y(e->y[i])});
      } else if (const auto* q = std::get_if<QuiverSeries>(&s)) {
        for (std::size_t i = 0; i < q->x.size(); ++i) pts.push_back({L.X(q->x[i]), L.Y(q->y[i])});
      } else if (const auto* h = std::get_if<HistSeries>(&s)) {
        for (std::size_t i = 0; i < h->counts.size(); ++i) {
          const double xc = 0.5 * (h->edges[i] + h->edges[i + 1]);
          for (int k = 0; k <= 4; ++k) pts.push_back({L.X(xc), L.Y(h->counts[i] * k / 4.0)});
        }
      } else if (const auto* b = std::get_if<BarSeries>(&s)) {
        for (const BarGroup& g : b->groups) {
          for (std::size_t i = 0; i < g.values.size(); ++i) {
            for (int k = 0; k <= 4; ++k) pts.push_back({L.X(static_cast<double>(i)), L.Y(g.values[i] * k / 4.0)});
          }
        }
      }
    }
    // The lower corners may hold the quiver key / scale bar (right) and the axes triad (left).
    bool quiver_key = false;
    for (const Series& s : series) quiver_key = quiver_key || std::holds_alternative<QuiverSeries>(s);
    std::vector<LegendPosition> order = {LegendPosition::kTopRight, LegendPosition::kTopLeft};
    if (!quiver_key && !scale_bar_unit) order.push_back(LegendPosition::kBottomRight);
    if (!triad) order.push_back(LegendPosition::kBottomLeft);
    std::size_t best = std::numeric_limits<std::size_t>::max();
    for (LegendPosition p : order) {
      const double cx = (p == LegendPosition::kTopLeft || p == LegendPosition::kBottomLeft) ? L.x0 + inset : L.x1 - bw - inset;
      const double cy = (p == LegendPosition::kTopLeft || p == LegendPosition::kTopRight) ? L.y0 + inset : L.y1 - bh - inset;
      std::size_t n = 0;
      for (const PixelPoint& q : pts) {
        if (q.x >= cx - 4 && q.x <= cx + bw + 4 && q.y >= cy - 4 && q.y <= cy + bh + 4) ++n;
      }
      if (n < best) { best = n; pos = p; }
    }
  }
  switch (pos) {
    case LegendPosition::kTopLeft: bx = L.x0 + inset; by = L.y0 + inset; break;
    case LegendPosition::kBottomLeft: bx = L.x0 + inset; by = L.y1 - bh - inset; break;
    case LegendPosition::kBottomRight: bx = L.x1 - bw - inset; by = L.y1 - bh - inset; break;
    case LegendPosition::kOutsideRight: bx = L.x1 + 14.0; by = L.y0; break;
    default: break;
  }
  cairo_save(cr);
  cairo_rectangle(cr, bx, by, bw, bh);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.88);
  cairo_fill_preserve(cr);
  setColor(cr, Color::hex(0xBBBBBB));
  cairo_set_line_width(cr, 0.8);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const auto& e = entries[i];
    const double cy = by + 4.0 + row * (i + 0.5);
    const double sx0 = bx + 8.0, sx1 = sx0 + sw;
    setColor(cr, e.color);
    switch (e.kind) {
      case Impl::LegendEntry::kLine:
        if (e.style.line_width > 0) {
          cairo_save(cr);
          cairo_move_to(cr, sx0, cy);
          cairo_line_to(cr, sx1, cy);
          cairo_set_line_width(cr, e.style.line_width);
          applyDash(cr, e.style.dash, e.style.line_width);
          cairo_stroke(cr);
          cairo_restore(cr);
        }
        drawMarker(cr, e.style, e.color, 0.5 * (sx0 + sx1), cy);
        break;
      case Impl::LegendEntry::kBox:
        cairo_rectangle(cr, sx0 + 4, cy - 5, sw - 8, 10);
        cairo_fill(cr);
        break;
      case Impl::LegendEntry::kError:
        cairo_set_line_width(cr, 1.4);
        cairo_move_to(cr, sx0 + 2, cy); cairo_line_to(cr, sx1 - 2, cy);
        cairo_move_to(cr, sx0 + 2, cy - 4); cairo_line_to(cr, sx0 + 2, cy + 4);
        cairo_move_to(cr, sx1 - 2, cy - 4); cairo_line_to(cr, sx1 - 2, cy + 4);
        cairo_stroke(cr);
        drawMarker(cr, e.style, e.color, 0.5 * (sx0 + sx1), cy);
        break;
      case Impl::LegendEntry::kArrow:
        drawArrow(cr, sx0 + 2, cy, sx1 - 2, cy, e.style.line_width);
        break;
    }
    setFont(cr, kLegendSize);
    setColor(cr, kInk);
    drawText(cr, e.name, sx1 + 8.0, cy, 0.0, 0.5);
  }
  cairo_restore(cr);
}

void Figure::Impl::render(cairo_t* cr) const {
  const Layout L = layout(cr);
  cairo_save(cr);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);

  auto tickLabel = [](const AxisSpec& a, const NiceTicks& t, double v, bool categorical) {
    if (categorical) {
      const long i = std::lround(v);
      return (i >= 0 && i < static_cast<long>(a.categories.size())) ? a.categories[i] : std::string();
    }
    return t.format(v);
  };

  // Grid.
  if (grid && !hide_axes) {
    setColor(cr, kGrid);
    cairo_set_line_width(cr, 0.8);
    for (double v : L.xt.values) {
      const double x = std::round(L.X(v)) + 0.5;
      cairo_move_to(cr, x, L.y0); cairo_line_to(cr, x, L.y1);
    }
    for (double v : L.yt.values) {
      const double y = std::round(L.Y(v)) + 0.5;
      cairo_move_to(cr, L.x0, y); cairo_line_to(cr, L.x1, y);
    }
    cairo_stroke(cr);
    // Zero line slightly darker when zero is inside a value axis.
    setColor(cr, Color::hex(0xC4C4C4));
    if (!L.y_categorical && L.ylo < 0 && L.yhi > 0) {
      cairo_move_to(cr, L.x0, std::round(L.Y(0)) + 0.5); cairo_line_to(cr, L.x1, std::round(L.Y(0)) + 0.5);
    }
    if (!L.x_categorical && L.xlo < 0 && L.xhi > 0) {
      cairo_move_to(cr, std::round(L.X(0)) + 0.5, L.y0); cairo_line_to(cr, std::round(L.X(0)) + 0.5, L.y1);
    }
    cairo_stroke(cr);
  }

  // Series, clipped to the plot area.
  cairo_save(cr);
  cairo_rectangle(cr, L.x0, L.y0, L.x1 - L.x0, L.y1 - L.y0);
  cairo_clip(cr);
  drawSeries(cr, L);
  cairo_restore(cr);

  // Frame, ticks, labels.
  if (!hide_axes) {
    setColor(cr, kFrame);
    cairo_set_line_width(cr, 1.0);
    cairo_rectangle(cr, std::round(L.x0) + 0.5, std::round(L.y0) + 0.5, std::round(L.x1 - L.x0), std::round(L.y1 - L.y0));
    cairo_stroke(cr);
    setFont(cr, kTickSize);
    for (double v : L.xt.values) {
      const double x = std::round(L.X(v)) + 0.5;
      setColor(cr, kFrame);
      cairo_move_to(cr, x, L.y1); cairo_line_to(cr, x, L.y1 + 4.0);
      cairo_stroke(cr);
      setColor(cr, kInk);
      const std::string s = tickLabel(xaxis, L.xt, v, L.x_categorical);
      if (L.rotate_x_labels) {
        cairo_save(cr);
        cairo_translate(cr, x, L.y1 + 8.0);
        cairo_rotate(cr, -M_PI / 5.0);
        drawText(cr, s, 0.0, 0.0, 1.0, 0.5);
        cairo_restore(cr);
      } else {
        drawText(cr, s, x, L.y1 + 7.0, 0.5, 0.0);
      }
    }
    double ytick_w = 0.0;
    for (double v : L.yt.values) {
      const double y = std::round(L.Y(v)) + 0.5;
      setColor(cr, kFrame);
      cairo_move_to(cr, L.x0 - 4.0, y); cairo_line_to(cr, L.x0, y);
      cairo_stroke(cr);
      setColor(cr, kInk);
      const std::string s = tickLabel(yaxis, L.yt, v, L.y_categorical);
      ytick_w = std::max(ytick_w, textWidth(cr, s));
      drawText(cr, s, L.x0 - 7.0, y, 1.0, 0.5);
    }
    setFont(cr, kLabelSize);
    setColor(cr, kInk);
    if (!xaxis.text().empty()) {
      double ybase = height - 12.0 - (note.empty() ? 0.0 : kSmallSize + 8.0);
      drawText(cr, xaxis.text(), 0.5 * (L.x0 + L.x1), ybase - 2.0, 0.5, 1.0);
    }
    if (!yaxis.text().empty()) {
      cairo_save(cr);
      cairo_translate(cr, L.x0 - ytick_w - 14.0, 0.5 * (L.y0 + L.y1));
      cairo_rotate(cr, -M_PI / 2.0);
      drawText(cr, yaxis.text(), 0.0, 0.0, 0.5, 1.0);
      cairo_restore(cr);
    }
  }
  if (!title.empty()) {
    setFont(cr, kTitleSize, true);
    setColor(cr, kInk);
    drawText(cr, title, 0.5 * width, 12.0, 0.5, 0.0);
  }
  if (!note.empty()) {
    setFont(cr, kSmallSize);
    setColor(cr, kMuted);
    drawText(cr, note, 12.0, height - 10.0, 0.0, 1.0);
  }

  // Quiver scale arrow (lower right, inside the plot).
  for (const Series& s : series) {
    if (const auto* q = std::get_if<QuiverSeries>(&s)) {
      const double len_px = std::abs(L.X(L.quiver_ref * L.quiver_scale) - L.X(0.0));
      char label[96];
      const std::string unit = xaxis.unit.empty() ? "" : " " + xaxis.unit;
      const NiceTicks fmt = niceTicks(0.0, L.quiver_ref, 2);
      std::snprintf(label, sizeof label, "%s%s (arrows \u00d7%g)", fmt.format(L.quiver_ref).c_str(), unit.c_str(), L.quiver_scale);
      setFont(cr, kSmallSize);
      const double tw = textWidth(cr, label);
      const double bw = std::max(tw, len_px) + 16.0, bh = 34.0;
      const double bx = L.x1 - bw - 8.0, by = L.y1 - bh - 8.0;
      cairo_rectangle(cr, bx, by, bw, bh);
      cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
      cairo_fill_preserve(cr);
      setColor(cr, Color::hex(0xBBBBBB));
      cairo_set_line_width(cr, 0.8);
      cairo_stroke(cr);
      setColor(cr, q->color);
      drawArrow(cr, bx + 8.0, by + 10.0, bx + 8.0 + len_px, by + 10.0, q->style.line_width + 0.3);
      setColor(cr, kInk);
      drawText(cr, label, bx + 8.0, by + bh - 7.0, 0.0, 1.0);
      break;
    }
  }

  // Colour bar of the (first) heat map.
  for (const Series& s : series) {
    if (const auto* hm = std::get_if<HeatSeries>(&s)) {
      const double bx = L.x1 + 18.0, bw = 14.0;
      const int slices = 96;
      for (int k = 0; k < slices; ++k) {
        const double ya = L.y1 - (L.y1 - L.y0) * k / slices, yb = L.y1 - (L.y1 - L.y0) * (k + 1) / slices;
        cairo_rectangle(cr, bx, yb - 0.3, bw, ya - yb + 0.6);
        setColor(cr, viridis((k + 0.5) / slices));
        cairo_fill(cr);
      }
      setColor(cr, kFrame);
      cairo_set_line_width(cr, 0.8);
      cairo_rectangle(cr, bx, L.y0, bw, L.y1 - L.y0);
      cairo_stroke(cr);
      setFont(cr, kTickSize);
      const NiceTicks t = niceTicksWithin(hm->v_lo, hm->v_hi, 5);
      double w = 0.0;
      for (double v : t.values) {
        const double y = L.y1 - (v - hm->v_lo) / (hm->v_hi - hm->v_lo) * (L.y1 - L.y0);
        setColor(cr, kFrame);
        cairo_move_to(cr, bx + bw, y); cairo_line_to(cr, bx + bw + 4.0, y);
        cairo_stroke(cr);
        setColor(cr, kInk);
        drawText(cr, t.format(v), bx + bw + 6.0, y, 0.0, 0.5);
        w = std::max(w, textWidth(cr, t.format(v)));
      }
      if (!hm->label.empty()) {
        setFont(cr, kLabelSize);
        cairo_save(cr);
        cairo_translate(cr, bx + bw + 10.0 + w, 0.5 * (L.y0 + L.y1));
        cairo_rotate(cr, M_PI / 2.0);
        drawText(cr, hm->label, 0.0, 0.0, 0.5, 1.0);
        cairo_restore(cr);
      }
      break;
    }
  }

  // Axes triad (lower left).
  if (triad) {
    const double ox = L.x0 + 34.0, oy = L.y1 - 34.0, len = 24.0;
    const Color colors[3] = {Color::hex(0xCC3311), Color::hex(0x228833), Color::hex(0x0055CC)};
    setFont(cr, kSmallSize, true);
    for (int k = 0; k < 3; ++k) {
      const double dx = (*triad)[k][0], dy = (*triad)[k][1];
      const double tx = ox + len * dx, ty = oy - len * dy;
      setColor(cr, colors[k]);
      drawArrow(cr, ox, oy, tx, ty, 1.6);
      const double n = std::hypot(dx, dy);
      const double lx = n > 1e-6 ? tx + 8.0 * dx / n : tx + 6.0, ly = n > 1e-6 ? ty - 8.0 * dy / n : ty;
      drawText(cr, triad_labels[k], lx, ly, 0.5, 0.5);
    }
  }
  // Scale bar (lower right).
  if (scale_bar_unit) {
    const double target = 0.2 * (L.xhi - L.xlo);
    const double len = niceNumber(target, true);
    const double len_px = std::abs(L.X(len) - L.X(0.0));
    const double xr = L.x1 - 14.0, y = L.y1 - 16.0;
    setColor(cr, kInk);
    cairo_set_line_width(cr, 2.0);
    cairo_move_to(cr, xr - len_px, y); cairo_line_to(cr, xr, y);
    cairo_move_to(cr, xr - len_px, y - 4); cairo_line_to(cr, xr - len_px, y + 4);
    cairo_move_to(cr, xr, y - 4); cairo_line_to(cr, xr, y + 4);
    cairo_stroke(cr);
    setFont(cr, kSmallSize);
    const NiceTicks fmt = niceTicks(0.0, len, 2);
    drawText(cr, fmt.format(len) + (scale_bar_unit->empty() ? "" : " " + *scale_bar_unit), xr - 0.5 * len_px, y - 7.0, 0.5, 1.0);
  }

  drawLegend(cr, L);
  cairo_restore(cr);
}

void Figure::draw(cairo_t* cr) const { impl_->render(cr); }

namespace {
void replaceAll(std::string& s, const std::string& from, const std::string& to) {
  std::string out;
  out.reserve(s.size() + s.size() / 16);
  std::size_t i = 0;
  for (std::size_t j = s.find(from); j != std::string::npos; j = s.find(from, i)) {
    out.append(s, i, j - i).append(to);
    i = j + from.size();
  }
  out.append(s, i, std::string::npos);
  s.swap(out);
}

cairo_status_t appendToString(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}
}  // namespace

std::string Figure::toSvg(const std::string& id_prefix) const {
  std::string svg;
  cairo_surface_t* surface = cairo_svg_surface_create_for_stream(appendToString, &svg, impl_->width, impl_->height);
  cairo_svg_surface_set_document_unit(surface, CAIRO_SVG_UNIT_PX);
  cairo_t* cr = cairo_create(surface);
  impl_->render(cr);
  const cairo_status_t status = cairo_status(cr);
  cairo_destroy(cr);
  cairo_surface_finish(surface);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS) {
    throw Error(std::string("plot '") + impl_->title + "': cairo SVG rendering failed: " + cairo_status_to_string(status));
  }
  // Drop the XML declaration (not allowed inside HTML), prefix ids, add a <title>.
  if (svg.rfind("<?xml", 0) == 0) svg.erase(0, svg.find('\n') + 1);
  if (!id_prefix.empty()) {
    replaceAll(svg, "id=\"", "id=\"" + id_prefix);
    replaceAll(svg, "href=\"#", "href=\"#" + id_prefix);
    replaceAll(svg, "url(#", "url(#" + id_prefix);
  }
  const std::size_t open = svg.find("<svg");
  const std::size_t close = open == std::string::npos ? open : svg.find('>', open);
  if (close != std::string::npos) {
    std::string head = svg.substr(open, close - open);
    if (head.find("role=") == std::string::npos) head += " role=\"img\"";
    svg.replace(open, close - open, head);
    const std::size_t after = svg.find('>', open) + 1;
    if (!impl_->title.empty()) svg.insert(after, "\n<title>" + htmlEscape(impl_->title) + "</title>");
  }
  return svg;
}

void Figure::writeSvg(const std::filesystem::path& path, Overwrite policy) const {
  const std::string svg = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + toSvg();
  writeTextAtomically(path, svg, policy);
}

void Figure::writePng(const std::filesystem::path& path, Overwrite policy, double scale) const {
  if (!std::isfinite(scale) || scale <= 0.0 || scale > 8.0) {
    throw std::invalid_argument("Figure::writePng: scale must be in (0, 8], got " + std::to_string(scale));
  }
  const int w = static_cast<int>(std::lround(impl_->width * scale));
  const int h = static_cast<int>(std::lround(impl_->height * scale));
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
  cairo_t* cr = cairo_create(surface);
  cairo_scale(cr, scale, scale);
  impl_->render(cr);
  cairo_destroy(cr);
  cairo_surface_flush(surface);
  try {
    writeAtomically(path, [&](const std::filesystem::path& tmp) {
      const cairo_status_t st = cairo_surface_write_to_png(surface, tmp.string().c_str());
      if (st != CAIRO_STATUS_SUCCESS) {
        throw Error(path.string() + ": cannot write PNG: " + cairo_status_to_string(st));
      }
    }, policy);
  } catch (...) {
    cairo_surface_destroy(surface);
    throw;
  }
  cairo_surface_destroy(surface);
}

}  // namespace armcal::plot
