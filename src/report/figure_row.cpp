#include "armcal/report/figure_row.hpp"

#include <cairo-svg.h>

#include <algorithm>

#include "armcal/core/error.hpp"
#include "plot_internal.hpp"

namespace armcal::plot {

namespace {

constexpr double kTitleBand = 28.0, kFooterBand = 20.0;

void drawRow(cairo_t* cr, const std::vector<Figure>& panels, const std::string& title, const std::string& footer,
             int height) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const double top = title.empty() ? 0.0 : kTitleBand;
  if (!title.empty()) {
    setFont(cr, kTitleSize, true);
    setColor(cr, kInk);
    drawText(cr, title, 10.0, 0.5 * kTitleBand, 0.0, 0.5);
  }
  double x = 0;
  for (const Figure& f : panels) {
    cairo_save(cr);
    cairo_translate(cr, x, top);
    cairo_rectangle(cr, 0, 0, f.width(), f.height());
    cairo_clip(cr);  // a Figure paints its background over the whole surface
    f.draw(cr);
    cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
    cairo_set_line_width(cr, 1);
    cairo_rectangle(cr, 0.5, 0.5, f.width() - 1, f.height() - 1);
    cairo_stroke(cr);
    cairo_restore(cr);
    x += f.width();
  }
  if (!footer.empty()) {
    setFont(cr, kSmallSize);
    setColor(cr, kMuted);
    drawText(cr, footer, 10.0, height - 6.0, 0.0, 1.0);
  }
}

}  // namespace

void writeFigureRow(const std::filesystem::path& path, const std::vector<Figure>& panels, const std::string& title,
                    const std::string& footer, Overwrite policy) {
  const std::string ext = path.extension().string();
  if (ext != ".svg" && ext != ".png") throw InputError(path.string() + ": expected a file ending in .svg or .png");
  if (panels.empty()) throw InputError(path.string() + ": no figure to draw");
  int width = 0, panel_h = 0;
  for (const Figure& f : panels) {
    width += f.width();
    panel_h = std::max(panel_h, f.height());
  }
  const int height =
      panel_h + static_cast<int>((title.empty() ? 0.0 : kTitleBand) + (footer.empty() ? 0.0 : kFooterBand));
  writeAtomically(
      path,
      [&](const std::filesystem::path& tmp) {
        cairo_surface_t* surface = nullptr;
        if (ext == ".svg") {
          surface = cairo_svg_surface_create(tmp.string().c_str(), width, height);
          cairo_svg_surface_set_document_unit(surface, CAIRO_SVG_UNIT_PX);
        } else {
          surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
        }
        cairo_t* cr = cairo_create(surface);
        drawRow(cr, panels, title, footer, height);
        cairo_status_t st = cairo_status(cr);
        cairo_destroy(cr);
        if (st == CAIRO_STATUS_SUCCESS && ext == ".png") st = cairo_surface_write_to_png(surface, tmp.string().c_str());
        cairo_surface_finish(surface);
        if (st == CAIRO_STATUS_SUCCESS) st = cairo_surface_status(surface);
        cairo_surface_destroy(surface);
        if (st != CAIRO_STATUS_SUCCESS) {
          throw Error(path.string() + ": cairo could not write the figures: " + cairo_status_to_string(st));
        }
      },
      policy);
}

}  // namespace armcal::plot
