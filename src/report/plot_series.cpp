#include "plot_internal.hpp"

namespace armcal::plot {

void Figure::Impl::drawSeries(cairo_t* cr, const Layout& L) const {
  for (const Series& s : series) {
    cairo_save(cr);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    if (const auto* l = std::get_if<LineSeries>(&s); l && l->fill) {
      bool pen = false;
      for (std::size_t i = 0; i < l->x.size(); ++i) {
        if (!std::isfinite(l->x[i]) || !std::isfinite(l->y[i])) continue;
        if (pen)
          cairo_line_to(cr, L.X(l->x[i]), L.Y(l->y[i]));
        else
          cairo_move_to(cr, L.X(l->x[i]), L.Y(l->y[i]));
        pen = true;
      }
      cairo_close_path(cr);
      setColor(cr, l->color);
      cairo_fill(cr);
    } else if (l) {
      if (l->style.round_caps) cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      if (!l->markers_only && l->style.line_width > 0) {
        bool pen = false;
        for (std::size_t i = 0; i < l->x.size(); ++i) {
          if (!std::isfinite(l->x[i]) || !std::isfinite(l->y[i])) {
            pen = false;
            continue;
          }
          if (pen)
            cairo_line_to(cr, L.X(l->x[i]), L.Y(l->y[i]));
          else
            cairo_move_to(cr, L.X(l->x[i]), L.Y(l->y[i]));
          pen = true;
        }
        setColor(cr, l->color);
        cairo_set_line_width(cr, l->style.line_width);
        applyDash(cr, l->style.dash, l->style.line_width);
        cairo_stroke(cr);
      }
      for (std::size_t i = 0; i < l->x.size(); ++i) {
        if (std::isfinite(l->x[i]) && std::isfinite(l->y[i]))
          drawMarker(cr, l->style, l->color, L.X(l->x[i]), L.Y(l->y[i]));
      }
    } else if (const auto* b = std::get_if<BarSeries>(&s)) {
      const std::size_t m = std::max<std::size_t>(1, b->groups.size());
      const double bw = 0.8 / static_cast<double>(m);
      for (std::size_t j = 0; j < b->groups.size(); ++j) {
        const BarGroup& g = b->groups[j];
        for (std::size_t i = 0; i < g.values.size(); ++i) {
          const double v = g.values[i];
          if (!std::isfinite(v)) continue;
          const double xa = L.X(static_cast<double>(i) - 0.4 + j * bw),
                       xb = L.X(static_cast<double>(i) - 0.4 + (j + 1) * bw);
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
            cairo_move_to(cr, cx, ya);
            cairo_line_to(cr, cx, yb);
            cairo_move_to(cr, cx - cap, ya);
            cairo_line_to(cr, cx + cap, ya);
            cairo_move_to(cr, cx - cap, yb);
            cairo_line_to(cr, cx + cap, yb);
          } else {
            const double xa = L.X(e->x[i] - sg), xb = L.X(e->x[i] + sg);
            cairo_move_to(cr, xa, cy);
            cairo_line_to(cr, xb, cy);
            cairo_move_to(cr, xa, cy - cap);
            cairo_line_to(cr, xa, cy + cap);
            cairo_move_to(cr, xb, cy - cap);
            cairo_line_to(cr, xb, cy + cap);
          }
          cairo_stroke(cr);
        }
      }
      for (std::size_t i = 0; i < e->x.size(); ++i) {
        if (std::isfinite(e->x[i]) && std::isfinite(e->y[i]))
          drawMarker(cr, e->style, e->color, L.X(e->x[i]), L.Y(e->y[i]));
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
        if (!std::isfinite(q->x[i]) || !std::isfinite(q->y[i]) || !std::isfinite(q->dx[i]) || !std::isfinite(q->dy[i]))
          continue;
        const double xa = L.X(q->x[i]), ya = L.Y(q->y[i]);
        const double xb = L.X(q->x[i] + L.quiver_scale * q->dx[i]), yb = L.Y(q->y[i] + L.quiver_scale * q->dy[i]);
        cairo_arc(cr, xa, ya, 1.3, 0, 2 * M_PI);
        cairo_fill(cr);
        drawArrow(cr, xa, ya, xb, yb, q->style.line_width);
      }
    } else if (const auto* hm = std::get_if<HeatSeries>(&s)) {
      const double cw = (hm->x_hi - hm->x_lo) / std::max(1, hm->cols),
                   ch = (hm->y_hi - hm->y_lo) / std::max(1, hm->rows);
      for (int r = 0; r < hm->rows; ++r) {
        for (int c = 0; c < hm->cols; ++c) {
          const double v = hm->values[static_cast<std::size_t>(r) * hm->cols + c];
          if (!std::isfinite(v)) continue;
          const double xa = L.X(hm->x_lo + c * cw), xb = L.X(hm->x_lo + (c + 1) * cw);
          const double ya = L.Y(hm->y_lo + r * ch), yb = L.Y(hm->y_lo + (r + 1) * ch);
          // 0.3 px overlap hides anti-aliasing seams between cells.
          cairo_rectangle(cr, std::min(xa, xb) - 0.3, std::min(ya, yb) - 0.3, std::abs(xb - xa) + 0.6,
                          std::abs(yb - ya) + 0.6);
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

}  // namespace armcal::plot
