#include "plot_internal.hpp"

namespace armcal::plot {

namespace {

// An axis's range before layout (equal aspect may widen it later): the categories, the range
// asked for (fixed), or the data padded by 3 % (not past an anchoring zero).
void resolveRange(const AxisSpec& a, const Bounds& b, bool categorical, double& lo, double& hi, bool& fixed) {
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
    if (!b.valid()) {
      lo = 0.0;
      hi = 1.0;
      return;
    }
    lo = b.lo;
    hi = b.hi;
    const double pad = 0.03 * (hi - lo);
    if (!(b.anchor_zero && lo == 0.0)) lo -= pad;
    if (!(b.anchor_zero && hi == 0.0)) hi += pad;
  }
}

// Ticks for an axis `span_px` long, about one per `px_per_tick`: one per category, nice ticks
// within a fixed range, or nice ticks around a free one.
NiceTicks ticksFor(double lo, double hi, bool fixed, bool categorical, std::size_t ncat, double span_px,
                   double px_per_tick) {
  if (categorical) {
    NiceTicks t;
    t.lo = lo;
    t.hi = hi;
    t.step = 1.0;
    t.decimals = 0;
    for (std::size_t i = 0; i < ncat; ++i) t.values.push_back(static_cast<double>(i));
    return t;
  }
  const int target = std::clamp(static_cast<int>(span_px / px_per_tick), 3, 10);
  return fixed ? niceTicksWithin(lo, hi, target) : niceTicks(lo, hi, target);
}

std::string tickLabel(const AxisSpec& a, const NiceTicks& t, double v, bool categorical) {
  if (categorical) {
    const long i = std::lround(v);
    return (i >= 0 && i < static_cast<long>(a.categories.size())) ? a.categories[i] : std::string();
  }
  return t.format(v);
}

// Follow-the-data axes end at the outermost ticks when that costs little space (≤ 15 % more
// than the padded data span); otherwise they keep the padded span with the ticks inside it.
void settleTicks(NiceTicks& t, double& lo, double& hi, bool fixed, bool categorical, double span_px, double per) {
  if (fixed || categorical) return;
  if (t.hi - t.lo <= 1.15 * (hi - lo)) {
    lo = t.lo;
    hi = t.hi;
  } else {
    t = niceTicksWithin(lo, hi, std::clamp(static_cast<int>(span_px / per), 3, 10));
  }
}

// Equal aspect: widen a free axis (which then counts as fixed); shrink the plot when both are fixed.
void applyEqualAspect(Layout& L, bool& xfixed, bool& yfixed) {
  const double w = L.x1 - L.x0, h = L.y1 - L.y0;
  const double sx = w / (L.xhi - L.xlo), sy = h / (L.yhi - L.ylo);
  if (!xfixed && sx > sy) {
    const double c = 0.5 * (L.xlo + L.xhi), half = 0.5 * w / sy;
    L.xlo = c - half;
    L.xhi = c + half;
    xfixed = true;
  } else if (!yfixed && sy > sx) {
    const double c = 0.5 * (L.ylo + L.yhi), half = 0.5 * h / sx;
    L.ylo = c - half;
    L.yhi = c + half;
    yfixed = true;
  } else if (sx > sy) {
    const double nw = sy * (L.xhi - L.xlo);
    L.x0 += 0.5 * (w - nw);
    L.x1 = L.x0 + nw;
  } else if (sy > sx) {
    const double nh = sx * (L.yhi - L.ylo);
    L.y0 += 0.5 * (h - nh);
    L.y1 = L.y0 + nh;
  }
}

}  // namespace

// The data extent of every series (bars and histograms anchored at zero, error bars with their
// ±σ), and zero too when the y axis starts from it.
void Figure::Impl::dataBounds(Bounds& bx, Bounds& by) const {
  for (const Series& s : series) {
    if (const auto* l = std::get_if<LineSeries>(&s)) {
      for (std::size_t i = 0; i < l->x.size(); ++i) {
        if (std::isfinite(l->x[i]) && std::isfinite(l->y[i])) {
          bx.add(l->x[i]);
          by.add(l->y[i]);
        }
      }
    } else if (const auto* b = std::get_if<BarSeries>(&s)) {
      by.add(0.0);
      by.anchor_zero = true;
      for (const BarGroup& g : b->groups)
        for (double v : g.values) by.add(v);
    } else if (const auto* e = std::get_if<ErrorSeries>(&s)) {
      for (std::size_t i = 0; i < e->x.size(); ++i) {
        if (!std::isfinite(e->x[i]) || !std::isfinite(e->y[i])) continue;
        const double sg = std::isfinite(e->sigma[i]) ? std::abs(e->sigma[i]) : 0.0;
        if (e->orientation == Orientation::kVertical) {
          bx.add(e->x[i]);
          by.add(e->y[i] - sg);
          by.add(e->y[i] + sg);
        } else {
          by.add(e->y[i]);
          bx.add(e->x[i] - sg);
          bx.add(e->x[i] + sg);
        }
      }
    } else if (const auto* h = std::get_if<HistSeries>(&s)) {
      if (!h->edges.empty()) {
        bx.add(h->edges.front());
        bx.add(h->edges.back());
        by.add(0.0);
        by.anchor_zero = true;
        for (double c : h->counts) by.add(c);
      }
    } else if (const auto* q = std::get_if<QuiverSeries>(&s)) {
      for (std::size_t i = 0; i < q->x.size(); ++i) {
        if (std::isfinite(q->x[i]) && std::isfinite(q->y[i])) {
          bx.add(q->x[i]);
          by.add(q->y[i]);
        }
      }
    } else if (const auto* hm = std::get_if<HeatSeries>(&s)) {
      bx.add(hm->x_lo);
      bx.add(hm->x_hi);
      by.add(hm->y_lo);
      by.add(hm->y_hi);
    }
  }
  if (y_from_zero && by.valid()) {
    by.add(0.0);
    by.anchor_zero = true;
  }
}

// The margins the title and the note take.
Margins Figure::Impl::titleMargins() const {
  const double pad = 12.0;
  Margins m{pad + (title.empty() ? 4.0 : kTitleSize + 12.0), pad, pad, pad + 6.0};
  if (!note.empty()) m.bottom += kSmallSize + 8.0;
  return m;
}

// Widest tick label of an axis (0 when axes are hidden).
double Figure::Impl::widestTickLabel(cairo_t* cr, const AxisSpec& a, const NiceTicks& t, bool categorical) const {
  double w = 0.0;
  if (!hide_axes)
    for (double v : t.values) w = std::max(w, textWidth(cr, tickLabel(a, t, v, categorical)));
  return w;
}

// Adds the tick and axis labels, a heat map's colour bar (bar, tick labels, rotated label) and a
// legend outside on the right to the margins.
void Figure::Impl::addLabelMargins(cairo_t* cr, double ytick_w, Margins& m) const {
  if (!hide_axes) {
    m.left += ytick_w + 8.0;
    if (!yaxis.text().empty()) m.left += kLabelSize + 8.0;
    m.bottom += kTickSize + 10.0;
    if (!xaxis.text().empty()) m.bottom += kLabelSize + 8.0;
  }
  for (const Series& s : series) {
    if (const auto* hm = std::get_if<HeatSeries>(&s)) {
      setFont(cr, kTickSize);
      const NiceTicks t = niceTicksWithin(hm->v_lo, hm->v_hi, 5);
      double w = 0.0;
      for (double v : t.values) w = std::max(w, textWidth(cr, t.format(v)));
      m.right += 18.0 + 14.0 + 6.0 + w + (hm->label.empty() ? 0.0 : kLabelSize + 10.0);
      break;
    }
  }
  if (legend == LegendPosition::kOutsideRight) {
    setFont(cr, kLegendSize);
    double w = 0.0;
    for (const auto& e : legendEntries()) w = std::max(w, textWidth(cr, e.name));
    if (w > 0) m.right += w + 44.0;
  }
}

// The plot rectangle inside the margins, lowered for rotated category labels when they do not
// fit side by side, and at least 20 px each way.
void Figure::Impl::placePlotRectangle(const Margins& m, double xtick_w, Layout& L) const {
  L.x0 = m.left;
  L.x1 = width - m.right;
  L.y0 = m.top;
  L.y1 = height - m.bottom;
  if (!hide_axes && L.x_categorical && !xaxis.categories.empty()) {
    const double slot = (L.x1 - L.x0) / static_cast<double>(xaxis.categories.size());
    if (xtick_w > 0.92 * slot) {
      L.rotate_x_labels = true;
      const double extra = std::min(0.5 * height, xtick_w * std::sin(M_PI / 5.0));
      L.y1 -= extra;
    }
  }
  if (L.x1 - L.x0 < 20) L.x1 = L.x0 + 20;
  if (L.y1 - L.y0 < 20) L.y1 = L.y0 + 20;
}

// The first quiver's arrow scale (given, or 6 % of the x span for the 95th-percentile arrow) and
// the nice length its key shows.
void Figure::Impl::setQuiverScale(Layout& L) const {
  for (const Series& s : series) {
    if (const auto* q = std::get_if<QuiverSeries>(&s)) {
      std::vector<double> len;
      for (std::size_t i = 0; i < q->dx.size(); ++i) {
        const double l = std::hypot(q->dx[i], q->dy[i]);
        if (std::isfinite(l) && std::isfinite(q->x[i]) && std::isfinite(q->y[i])) len.push_back(l);
      }
      const double p95 = percentile(len, 0.95);
      L.quiver_ref = p95 > 0 ? niceNumber(p95, true) : 1.0;
      if (q->scale > 0)
        L.quiver_scale = q->scale;
      else
        L.quiver_scale = p95 > 0 ? niceNumber(0.06 * (L.xhi - L.xlo) / p95, true) : 1.0;
      break;
    }
  }
}

Layout Figure::Impl::layout(cairo_t* cr) const {
  Layout L;
  Bounds bx, by;
  dataBounds(bx, by);
  const bool xcat = !xaxis.categories.empty();
  const bool ycat = !yaxis.categories.empty();
  L.x_categorical = xcat;
  L.y_categorical = ycat;
  L.ydown = ydown || ycat;
  bool xfixed = false, yfixed = false;
  resolveRange(xaxis, bx, xcat, L.xlo, L.xhi, xfixed);
  resolveRange(yaxis, by, ycat, L.ylo, L.yhi, yfixed);

  // Margins from text sizes. First pass: rough plot size to choose tick counts, then measure labels.
  Margins m = titleMargins();
  const double approx_w = width - 110.0, approx_h = height - m.top - 60.0;
  L.xt = ticksFor(L.xlo, L.xhi, xfixed, xcat, xaxis.categories.size(), approx_w, 90.0);
  L.yt = ticksFor(L.ylo, L.yhi, yfixed, ycat, yaxis.categories.size(), approx_h, 55.0);
  settleTicks(L.xt, L.xlo, L.xhi, xfixed, xcat, approx_w, 90.0);
  settleTicks(L.yt, L.ylo, L.yhi, yfixed, ycat, approx_h, 55.0);
  setFont(cr, kTickSize);
  const double ytick_w = widestTickLabel(cr, yaxis, L.yt, ycat);
  const double xtick_w = widestTickLabel(cr, xaxis, L.xt, xcat);
  addLabelMargins(cr, ytick_w, m);
  placePlotRectangle(m, xtick_w, L);

  if (equal_aspect) applyEqualAspect(L, xfixed, yfixed);
  // Final ticks inside the final ranges.
  if (xfixed && !xcat) L.xt = niceTicksWithin(L.xlo, L.xhi, std::clamp(static_cast<int>((L.x1 - L.x0) / 90.0), 3, 10));
  if (yfixed && !ycat) L.yt = niceTicksWithin(L.ylo, L.yhi, std::clamp(static_cast<int>((L.y1 - L.y0) / 55.0), 3, 10));
  setQuiverScale(L);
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
      for (const BarGroup& g : b->groups)
        if (!g.name.empty()) out.push_back({g.name, LegendEntry::kBox, {}, *g.color});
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

}  // namespace armcal::plot
