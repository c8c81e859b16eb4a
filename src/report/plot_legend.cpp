#include "plot_internal.hpp"

namespace armcal::plot {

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
      const double cx =
          (p == LegendPosition::kTopLeft || p == LegendPosition::kBottomLeft) ? L.x0 + inset : L.x1 - bw - inset;
      const double cy =
          (p == LegendPosition::kTopLeft || p == LegendPosition::kTopRight) ? L.y0 + inset : L.y1 - bh - inset;
      std::size_t n = 0;
      for (const PixelPoint& q : pts) {
        if (q.x >= cx - 4 && q.x <= cx + bw + 4 && q.y >= cy - 4 && q.y <= cy + bh + 4) ++n;
      }
      if (n < best) {
        best = n;
        pos = p;
      }
    }
  }
  switch (pos) {
    case LegendPosition::kTopLeft:
      bx = L.x0 + inset;
      by = L.y0 + inset;
      break;
    case LegendPosition::kBottomLeft:
      bx = L.x0 + inset;
      by = L.y1 - bh - inset;
      break;
    case LegendPosition::kBottomRight:
      bx = L.x1 - bw - inset;
      by = L.y1 - bh - inset;
      break;
    case LegendPosition::kOutsideRight:
      bx = L.x1 + 14.0;
      by = L.y0;
      break;
    default:
      break;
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
        cairo_move_to(cr, sx0 + 2, cy);
        cairo_line_to(cr, sx1 - 2, cy);
        cairo_move_to(cr, sx0 + 2, cy - 4);
        cairo_line_to(cr, sx0 + 2, cy + 4);
        cairo_move_to(cr, sx1 - 2, cy - 4);
        cairo_line_to(cr, sx1 - 2, cy + 4);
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

}  // namespace armcal::plot
