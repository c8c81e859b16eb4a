#include "plot_internal.hpp"

#include <cstdio>
#include <stdexcept>

namespace armcal::plot::detail {

void setFont(cairo_t* cr, double size, bool bold) {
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
  if (va == 0.0)
    by = y + cap;
  else if (va == 0.5)
    by = y + cap / 2.0;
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
    case Marker::kNone:
      break;
    case Marker::kCircle:
      cairo_new_sub_path(cr);
      cairo_arc(cr, cx, cy, r, 0, 2 * M_PI);
      break;
    case Marker::kSquare:
      cairo_rectangle(cr, cx - r * 0.9, cy - r * 0.9, 1.8 * r, 1.8 * r);
      break;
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
      cairo_move_to(cr, cx - r, cy - r);
      cairo_line_to(cr, cx + r, cy + r);
      cairo_move_to(cr, cx - r, cy + r);
      cairo_line_to(cr, cx + r, cy - r);
      break;
    case Marker::kPlus:
      cairo_move_to(cr, cx - r, cy);
      cairo_line_to(cr, cx + r, cy);
      cairo_move_to(cr, cx, cy - r);
      cairo_line_to(cr, cx, cy + r);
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

}  // namespace armcal::plot::detail
