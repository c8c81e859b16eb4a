#include "armcal/report/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "armcal/core/error.hpp"
#include "plot_internal.hpp"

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
  static const unsigned kPalette[] = {0x0072B2, 0xD55E00, 0x009E73, 0xCC79A7, 0xE69F00, 0x56B4E9, 0x000000, 0xF0E442};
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

Figure& Figure::line(const std::string& name, const std::vector<double>& x, const std::vector<double>& y, Style style) {
  checkSizes("line", name, x.size(), {y.size()});
  LineSeries s{name, x, y, style, impl_->nextColor(style.color), false};
  impl_->series.emplace_back(std::move(s));
  return *this;
}

Figure& Figure::polygon(const std::string& name, const std::vector<double>& x, const std::vector<double>& y,
                        Style style) {
  checkSizes("polygon", name, x.size(), {y.size()});
  LineSeries s{name, x, y, style, impl_->nextColor(style.color), false};
  s.fill = true;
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

Figure& Figure::bars(const std::vector<std::string>& categories, const std::vector<BarGroup>& groups, bool value_labels,
                     int label_decimals) {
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
                          const std::vector<double>& sigma, const std::vector<double>& truth, Orientation orientation,
                          const std::string& name) {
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
  for (double x : values)
    if (std::isfinite(x)) v.push_back(x);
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
  QuiverSeries q{
      name, x, y, dx, dy, std::isfinite(scale) && scale > 0 ? scale : 0.0, style, impl_->nextColor(style.color)};
  impl_->series.emplace_back(std::move(q));
  return *this;
}

Figure& Figure::heatMap(const std::vector<double>& values, int rows, int cols, double x_lo, double x_hi, double y_lo,
                        double y_hi, const std::string& label, const std::string& unit, double v_lo, double v_hi) {
  if (rows < 0 || cols < 0 || values.size() != static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols)) {
    throw std::invalid_argument("plot heatMap '" + label + "': " + std::to_string(values.size()) + " values for " +
                                std::to_string(rows) + " x " + std::to_string(cols) + " cells");
  }
  HeatSeries h{values, rows, cols, x_lo, x_hi,
               y_lo,   y_hi, v_lo, v_hi, unit.empty() ? label : label + " [" + unit + "]"};
  if (!(v_lo < v_hi)) {
    h.v_lo = std::numeric_limits<double>::infinity();
    h.v_hi = -h.v_lo;
    for (double v : values) {
      if (std::isfinite(v)) {
        h.v_lo = std::min(h.v_lo, v);
        h.v_hi = std::max(h.v_hi, v);
      }
    }
    if (!(h.v_lo <= h.v_hi)) {
      h.v_lo = 0.0;
      h.v_hi = 1.0;
    }
    if (h.v_lo == h.v_hi) {
      h.v_lo -= 0.5;
      h.v_hi += 0.5;
    }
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

double Figure::quiverScale() const {
  MeasureContext m;
  return impl_->layout(m.cr).quiver_scale;
}

PixelPoint Figure::dataToPixel(double x, double y) const {
  MeasureContext m;
  const Layout L = impl_->layout(m.cr);
  return {L.X(x), L.Y(y)};
}

}  // namespace armcal::plot
