#include "plot_internal.hpp"

#include <cairo-svg.h>

#include <string>

#include "armcal/core/error.hpp"
#include "armcal/core/markup_escape.hpp"
#include "armcal/report/table.hpp"

namespace armcal::plot {

namespace {

std::string tickLabel(const AxisSpec& a, const NiceTicks& t, double v, bool categorical) {
  if (categorical) {
    const long i = std::lround(v);
    return (i >= 0 && i < static_cast<long>(a.categories.size())) ? a.categories[i] : std::string();
  }
  return t.format(v);
}

}  // namespace

// The grid at the ticks and the zero lines inside a value axis (not with hidden axes).
void Figure::Impl::drawGrid(cairo_t* cr, const Layout& L) const {
  if (grid && !hide_axes) {
    setColor(cr, kGrid);
    cairo_set_line_width(cr, 0.8);
    for (double v : L.xt.values) {
      const double x = std::round(L.X(v)) + 0.5;
      cairo_move_to(cr, x, L.y0);
      cairo_line_to(cr, x, L.y1);
    }
    for (double v : L.yt.values) {
      const double y = std::round(L.Y(v)) + 0.5;
      cairo_move_to(cr, L.x0, y);
      cairo_line_to(cr, L.x1, y);
    }
    cairo_stroke(cr);
    // Zero line slightly darker when zero is inside a value axis.
    setColor(cr, Color::hex(0xC4C4C4));
    if (!L.y_categorical && L.ylo < 0 && L.yhi > 0) {
      cairo_move_to(cr, L.x0, std::round(L.Y(0)) + 0.5);
      cairo_line_to(cr, L.x1, std::round(L.Y(0)) + 0.5);
    }
    if (!L.x_categorical && L.xlo < 0 && L.xhi > 0) {
      cairo_move_to(cr, std::round(L.X(0)) + 0.5, L.y0);
      cairo_line_to(cr, std::round(L.X(0)) + 0.5, L.y1);
    }
    cairo_stroke(cr);
  }
}

// The plot frame, the ticks with their labels and the axis labels (not with hidden axes).
void Figure::Impl::drawAxes(cairo_t* cr, const Layout& L) const {
  if (!hide_axes) {
    setColor(cr, kFrame);
    cairo_set_line_width(cr, 1.0);
    cairo_rectangle(cr, std::round(L.x0) + 0.5, std::round(L.y0) + 0.5, std::round(L.x1 - L.x0),
                    std::round(L.y1 - L.y0));
    cairo_stroke(cr);
    setFont(cr, kTickSize);
    for (double v : L.xt.values) {
      const double x = std::round(L.X(v)) + 0.5;
      setColor(cr, kFrame);
      cairo_move_to(cr, x, L.y1);
      cairo_line_to(cr, x, L.y1 + 4.0);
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
      cairo_move_to(cr, L.x0 - 4.0, y);
      cairo_line_to(cr, L.x0, y);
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
}

// The title (top centre) and the note (bottom left).
void Figure::Impl::drawTitleAndNote(cairo_t* cr) const {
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
}

// Quiver scale arrow (lower right, inside the plot).
void Figure::Impl::drawQuiverKey(cairo_t* cr, const Layout& L) const {
  for (const Series& s : series) {
    if (const auto* q = std::get_if<QuiverSeries>(&s)) {
      const double len_px = std::abs(L.X(L.quiver_ref * L.quiver_scale) - L.X(0.0));
      char label[96];
      const std::string unit = xaxis.unit.empty() ? "" : " " + xaxis.unit;
      const NiceTicks fmt = niceTicks(0.0, L.quiver_ref, 2);
      std::snprintf(label, sizeof label, "%s%s (arrows \u00d7%g)", fmt.format(L.quiver_ref).c_str(), unit.c_str(),
                    L.quiver_scale);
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
}

// Colour bar of the (first) heat map.
void Figure::Impl::drawColourBar(cairo_t* cr, const Layout& L) const {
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
        cairo_move_to(cr, bx + bw, y);
        cairo_line_to(cr, bx + bw + 4.0, y);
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
}

// Axes triad (lower left).
void Figure::Impl::drawTriad(cairo_t* cr, const Layout& L) const {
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
}

// Scale bar (lower right).
void Figure::Impl::drawScaleBar(cairo_t* cr, const Layout& L) const {
  if (scale_bar_unit) {
    const double target = 0.2 * (L.xhi - L.xlo);
    const double len = niceNumber(target, true);
    const double len_px = std::abs(L.X(len) - L.X(0.0));
    const double xr = L.x1 - 14.0, y = L.y1 - 16.0;
    setColor(cr, kInk);
    cairo_set_line_width(cr, 2.0);
    cairo_move_to(cr, xr - len_px, y);
    cairo_line_to(cr, xr, y);
    cairo_move_to(cr, xr - len_px, y - 4);
    cairo_line_to(cr, xr - len_px, y + 4);
    cairo_move_to(cr, xr, y - 4);
    cairo_line_to(cr, xr, y + 4);
    cairo_stroke(cr);
    setFont(cr, kSmallSize);
    const NiceTicks fmt = niceTicks(0.0, len, 2);
    drawText(cr, fmt.format(len) + (scale_bar_unit->empty() ? "" : " " + *scale_bar_unit), xr - 0.5 * len_px, y - 7.0,
             0.5, 1.0);
  }
}

void Figure::Impl::render(cairo_t* cr) const {
  const Layout L = layout(cr);
  cairo_save(cr);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  drawGrid(cr, L);
  // Series, clipped to the plot area.
  cairo_save(cr);
  cairo_rectangle(cr, L.x0, L.y0, L.x1 - L.x0, L.y1 - L.y0);
  cairo_clip(cr);
  drawSeries(cr, L);
  cairo_restore(cr);

  drawAxes(cr, L);
  drawTitleAndNote(cr);
  drawQuiverKey(cr, L);
  drawColourBar(cr, L);
  drawTriad(cr, L);
  drawScaleBar(cr, L);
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
    throw Error(std::string("plot '") + impl_->title +
                "': cairo SVG rendering failed: " + cairo_status_to_string(status));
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
    if (!impl_->title.empty()) svg.insert(after, "\n<title>" + escapeMarkup(impl_->title) + "</title>");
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
    writeAtomically(
        path,
        [&](const std::filesystem::path& tmp) {
          const cairo_status_t st = cairo_surface_write_to_png(surface, tmp.string().c_str());
          if (st != CAIRO_STATUS_SUCCESS) {
            throw Error(path.string() + ": cannot write PNG: " + cairo_status_to_string(st));
          }
        },
        policy);
  } catch (...) {
    cairo_surface_destroy(surface);
    throw;
  }
  cairo_surface_destroy(surface);
}

}  // namespace armcal::plot
