// armcal/report/plot.hpp — 2-D engineering plots drawn with cairo, to SVG (inline HTML) and PNG.
//
// A Figure is a titled pair of axes (labels with units, "nice" ticks, a light grid, a legend) and a
// list of series: lines, scatter markers, grouped bars, error bars (estimate ± σ with an optional
// truth marker), histograms, heat maps with a colour bar, and a residual vector field ("quiver") drawn over an image-sized frame
// with y pointing down. Series take their colours from a colour-blind-safe palette (Okabe & Ito)
// unless a Style says otherwise. Non-finite values are skipped (a NaN breaks a line), empty series
// draw nothing, a zero-width range is widened: no input makes a Figure throw while rendering.
//
//   using namespace armcal::plot;
//   Figure f("Reprojection error per view");
//   f.xLabel("view").yLabel("RMS error", "px");
//   f.line("RMS", view_index, rms_px, Style().withMarker(Marker::kCircle));
//   f.line("worst", view_index, worst_px, Style().withDash(Dash::kDashed));
//   f.writePng("out/reprojection.png", armcal::Overwrite::kAllow);   // raster, 2× resolution
//   std::string svg = f.toSvg("fig1-");                              // for an inline <svg>
//
//   Figure r("Residuals over the image");
//   r.imageAxes(2448, 2048).quiver("residual", u_px, v_px, du_px, dv_px);  // arrows auto-scaled
//
// Units: figure sizes are CSS pixels (1/96 in); data are in whatever units the axis labels state.
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "armcal/core/atomic_file.hpp"

typedef struct _cairo cairo_t;

namespace armcal::plot {

/// An sRGB colour with alpha, components in [0, 1].
struct Color {
  double r = 0.0, g = 0.0, b = 0.0, a = 1.0;
  /// From 0xRRGGBB.
  static Color hex(unsigned rgb, double alpha = 1.0);
  /// "#rrggbb" (alpha ignored).
  std::string css() const;
};

/// The i-th colour of the categorical palette (Okabe–Ito, colour-blind safe; wraps after 8).
Color paletteColor(std::size_t i);

/// The viridis colour map (perceptually uniform, colour-blind safe) at t ∈ [0, 1] (clamped;
/// NaN gives the t = 0 colour).
Color viridis(double t);

/// Marker shapes for scatter plots and line vertices.
enum class Marker { kNone, kCircle, kSquare, kTriangle, kDiamond, kCross, kPlus };

/// Line dash patterns.
enum class Dash { kSolid, kDashed, kDotted };

/// Direction of error bars and of horizontal/vertical layouts.
enum class Orientation { kVertical, kHorizontal };

/// Where the legend goes; kBest picks the inside corner covering the fewest data points.
enum class LegendPosition { kBest, kTopRight, kTopLeft, kBottomRight, kBottomLeft, kOutsideRight, kNone };

/// How a series is drawn. An unset colour takes the next palette colour.
struct Style {
  std::optional<Color> color;     ///< Stroke/fill colour; unset = next palette colour.
  double line_width = 1.8;        ///< Line width, CSS px.
  Dash dash = Dash::kSolid;       ///< Dash pattern of lines.
  Marker marker = Marker::kNone;  ///< Marker at each point (scatter default: circle).
  double marker_size = 7.0;       ///< Marker diameter, CSS px.
  bool filled = true;             ///< Filled (true) or outlined markers.
  bool round_caps = false;        ///< Round line ends (thick segments that meet at joints).

  Style& withColor(Color c) {
    color = c;
    return *this;
  }
  Style& withWidth(double w) {
    line_width = w;
    return *this;
  }
  Style& withDash(Dash d) {
    dash = d;
    return *this;
  }
  Style& withMarker(Marker m, double size = 7.0) {
    marker = m;
    marker_size = size;
    return *this;
  }
  Style& hollow() {
    filled = false;
    return *this;
  }
  Style& withRoundCaps() {
    round_caps = true;
    return *this;
  }
};

/// One group of a grouped bar chart: a name (legend) and one value per category.
struct BarGroup {
  std::string name;            ///< Legend entry.
  std::vector<double> values;  ///< One value per category (NaN = no bar).
  std::optional<Color> color;  ///< Unset = next palette colour.
};

/// Where a figure puts a data point, in CSS px of the rendered image (origin top-left).
struct PixelPoint {
  double x = 0.0, y = 0.0;
};

/// A 2-D plot. Build it with the chaining setters and series calls, then render.
class Figure {
 public:
  /// @param title     text above the plot (may be empty)
  /// @param width_px  rendered width, CSS px (PNG pixels at scale 1)
  /// @param height_px rendered height, CSS px
  explicit Figure(std::string title = {}, int width_px = 760, int height_px = 460);
  ~Figure();
  Figure(const Figure&);
  Figure& operator=(const Figure&);
  Figure(Figure&&) noexcept;
  Figure& operator=(Figure&&) noexcept;

  /// Axis label and unit; shown as "label [unit]".
  Figure& xLabel(std::string label, std::string unit = {});
  Figure& yLabel(std::string label, std::string unit = {});
  /// Fixes an axis range (data units); ticks are then chosen inside it. Unset = follow the data.
  Figure& xRange(double lo, double hi);
  Figure& yRange(double lo, double hi);
  /// The y axis starts at (or ends at) zero even when the data do not reach it (errors, counts).
  Figure& yFromZero(bool on = true);
  /// One data unit is the same length on both axes.
  Figure& equalAspect(bool on = true);
  /// y grows downwards (image coordinates).
  Figure& yDown(bool on = true);
  /// Image frame of `width` × `height` px: x ∈ [−0.5, w − 0.5], y ∈ [−0.5, h − 0.5] downwards,
  /// equal aspect, axes labelled "u [px]" / "v [px]" (OpenCV pixel-centre convention).
  Figure& imageAxes(int width, int height);
  /// Light grid lines at the ticks (on by default).
  Figure& grid(bool on);
  Figure& legend(LegendPosition position);
  /// Hides ticks, tick labels and the frame (for projections where ticks mean nothing).
  Figure& hideAxes(bool hide = true);
  /// Category labels at x = 0, 1, …, n−1 (bars and vertical error bars set these themselves).
  Figure& xCategories(std::vector<std::string> labels);
  /// Category labels listed top to bottom at y = 0, 1, …, n−1 (y then grows downwards).
  Figure& yCategories(std::vector<std::string> labels);
  /// A short text under the plot (e.g. the source of the data).
  Figure& note(std::string text);

  /// Polyline through (x[i], y[i]); a non-finite coordinate breaks the line. Sizes must match
  /// (std::invalid_argument otherwise; the name is in the message).
  Figure& line(const std::string& name, const std::vector<double>& x, const std::vector<double>& y, Style style = {});
  /// A filled polygon through (x[i], y[i]) (closed; non-finite points skipped), in the style's
  /// colour and its alpha, without outline or markers; drawn in the order of the series.
  Figure& polygon(const std::string& name, const std::vector<double>& x, const std::vector<double>& y,
                  Style style = {});
  /// Markers at (x[i], y[i]) (default marker: circle).
  Figure& scatter(const std::string& name, const std::vector<double>& x, const std::vector<double>& y,
                  Style style = {});
  /// Grouped vertical bars: one cluster per category, one bar per group, optional value labels
  /// with `label_decimals` decimals above each bar. Sets the x categories.
  Figure& bars(const std::vector<std::string>& categories, const std::vector<BarGroup>& groups,
               bool value_labels = false, int label_decimals = 2);
  /// Error bars at (x[i], y[i]) ± sigma[i] along y (kVertical) or along x (kHorizontal), with a
  /// marker at the estimate.
  Figure& errorBars(const std::string& name, const std::vector<double>& x, const std::vector<double>& y,
                    const std::vector<double>& sigma, Orientation orientation = Orientation::kVertical,
                    Style style = {});
  /// Parameter estimates: one row (kHorizontal, labels listed top to bottom) or column (kVertical)
  /// per label, estimate ± sigma as an error bar, and — when `truth` is non-empty — a hollow
  /// diamond at the true value ("truth" in the legend). Sets the category axis.
  Figure& estimates(const std::vector<std::string>& labels, const std::vector<double>& estimate,
                    const std::vector<double>& sigma, const std::vector<double>& truth = {},
                    Orientation orientation = Orientation::kHorizontal, const std::string& name = "estimate ± σ");
  /// Histogram of `values` with `bins` equal bins (0 = automatic, Freedman–Diaconis clamped to
  /// [5, 60]); the y axis counts samples.
  Figure& histogram(const std::string& name, const std::vector<double>& values, int bins = 0, Style style = {});
  /// Vector field: an arrow from (x[i], y[i]) to (x[i] + s·dx[i], y[i] + s·dy[i]). `scale` s = 0
  /// chooses a nice factor that makes the 95th-percentile arrow ~6 % of the plot width. A scale
  /// arrow of nice length (in the x unit) is drawn in the lower-right corner with its meaning.
  Figure& quiver(const std::string& name, const std::vector<double>& x, const std::vector<double>& y,
                 const std::vector<double>& dx, const std::vector<double>& dy, double scale = 0.0, Style style = {});
  /// A heat map of a `rows` × `cols` grid of `values` (row-major; row 0 spans y ∈ [y_lo, y_lo + h],
  /// column 0 x ∈ [x_lo, x_lo + w]) covering [x_lo, x_hi] × [y_lo, y_hi] in data units, coloured
  /// with viridis from `v_lo` to `v_hi` (default, when v_lo ≥ v_hi: the finite minimum and maximum),
  /// with a colour bar at the right labelled "label [unit]". Non-finite cells stay blank.
  /// Throws std::invalid_argument when values.size() ≠ rows · cols.
  Figure& heatMap(const std::vector<double>& values, int rows, int cols, double x_lo, double x_hi, double y_lo,
                  double y_hi, const std::string& label, const std::string& unit = {}, double v_lo = 0.0,
                  double v_hi = 0.0);
  /// A straight reference line y = a + b·x across the plot (dashed grey unless styled).
  Figure& referenceLine(const std::string& name, double a, double b, Style style = {});
  /// An axes triad in the lower-left corner: the screen directions (right, up; unit length) of three
  /// axes and their labels, drawn red/green/blue (for 3-D projections).
  Figure& axesTriad(const std::array<std::array<double, 2>, 3>& directions,
                    const std::array<std::string, 3>& labels = {"x", "y", "z"});
  /// A scale bar of nice length in the lower-right corner, labelled in `unit` (for hidden axes).
  Figure& scaleBar(const std::string& unit);

  /// The scale factor a quiver will use (after automatic choice); 0 when the figure has no quiver.
  double quiverScale() const;
  /// Where a data point lands in the rendered image at scale 1 (CSS px, origin top-left).
  PixelPoint dataToPixel(double x, double y) const;
  int width() const;
  int height() const;
  const std::string& title() const;

  /// The figure as an SVG document (cairo SVG surface). Every id is prefixed with `id_prefix` so
  /// several figures can be inlined in one HTML page without id clashes; the root <svg> gets a
  /// <title> with the figure title and scales to its container width.
  std::string toSvg(const std::string& id_prefix = {}) const;
  /// Writes toSvg() to `path` atomically.
  void writeSvg(const std::filesystem::path& path, Overwrite policy) const;
  /// Renders a PNG of (scale·width) × (scale·height) pixels to `path` atomically.
  void writePng(const std::filesystem::path& path, Overwrite policy, double scale = 2.0) const;
  /// Draws the figure into a cairo context whose user space is CSS px, covering width × height.
  void draw(cairo_t* cr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace armcal::plot
