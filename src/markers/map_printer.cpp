// Printable marker maps: page layout, decorations that avoid the markers, cairo PDF/SVG/PNG output.
#include "armcal/markers/map_printer.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iterator>
#include <memory>
#include <set>
#include <sstream>

#include "armcal/core/error.hpp"
#include "armcal/markers/dictionary.hpp"

namespace armcal {
namespace fs = std::filesystem;
namespace {

constexpr double kMetrePerInch = 0.0254;
constexpr double kPtPerMetre = 72.0 / kMetrePerInch;
constexpr double kInset = 0.005;  // printers cannot print this close to the edge
constexpr double kQuiet = 0.002;  // white zone kept around every marker
constexpr double kGap = 0.0005;   // between two decorations
constexpr double kFont = 0.002;   // text height (em size), metres
constexpr double kRulerFont = 0.0016;
constexpr double kLineWidth = 0.00012;
constexpr double kTickCm = 0.0025, kTick5 = 0.00175, kTickMm = 0.001;
constexpr double kScaleBar = 0.05;
constexpr double kStep = 0.00025;  // layout search step

struct Box {
  Eigen::Vector2d lo, hi;
  bool intersects(const Box& o) const {
    return lo.x() < o.hi.x() && o.lo.x() < hi.x() && lo.y() < o.hi.y() && o.lo.y() < hi.y();
  }
  Box grown(double d) const { return {lo.array() - d, hi.array() + d}; }
  Box shifted(const Eigen::Vector2d& t) const { return {lo + t, hi + t}; }
};

/// Text in sans-serif with unhinted metrics, so that extents scale exactly with the font size
/// (hinting would round them to whole device units, which are metres here).
void setFont(cairo_t* cr) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_font_options_t* fo = cairo_font_options_create();
  cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
  cairo_set_font_options(cr, fo);
  cairo_font_options_destroy(fo);
}

/// A cairo context used only to measure text in metres.
struct TextMeasure {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_A8, 1, 1);
  cairo_t* cr = cairo_create(surface);
  TextMeasure() { setFont(cr); }
  ~TextMeasure() {
    cairo_destroy(cr);
    cairo_surface_destroy(surface);
  }
  /// Width and height of the ink of `text` at font size `size` (metres), and the bearings.
  cairo_text_extents_t extents(const std::string& text, double size) const {
    cairo_set_font_size(cr, size);
    cairo_text_extents_t e;
    cairo_text_extents(cr, text.c_str(), &e);
    return e;
  }
};

/// Layout-time state: page size, obstacles (markers' quiet zones and placed items).
struct Planner {
  double w, h;
  std::vector<Box> obstacles;
  bool free(const Box& b) const {
    if (b.lo.x() < kInset || b.lo.y() < kInset || b.hi.x() > w - kInset || b.hi.y() > h - kInset) return false;
    for (const Box& o : obstacles) {
      if (b.intersects(o)) return false;
    }
    return true;
  }
  /// Boxes a decoration should stay out of when it can (the map's extent: gaps between markers).
  std::vector<Box> avoid;
  bool clear(const Box& b, bool outside_only) const {
    if (!free(b)) return false;
    if (outside_only) {
      for (const Box& o : avoid) {
        if (b.intersects(o)) return false;
      }
    }
    return true;
  }
  /// The free translate of `shape` (given at offset 0) nearest to `preferred`; false when none.
  bool place(const Box& shape, const Eigen::Vector2d& preferred, Eigen::Vector2d& at, bool outside_only = false) const {
    double best = std::numeric_limits<double>::infinity();
    for (double y = 0; y <= h; y += kStep * 2) {
      for (double x = 0; x <= w; x += kStep * 2) {
        const Eigen::Vector2d t(x, y);
        const double d = (t - preferred).squaredNorm();
        if (d >= best) continue;
        if (clear(shape.shifted(t), outside_only)) {
          best = d;
          at = t;
        }
      }
    }
    return std::isfinite(best);
  }
};

std::string mm(double metres, int decimals = 2) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f mm", decimals, metres * 1000);
  return buf;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

/// Unique values (to 0.01 mm) joined as "113.50, 113.40 mm".
std::string uniqueLengths(const std::vector<double>& values) {
  std::set<long> seen;
  std::string out;
  for (double v : values) {
    const long key = std::lround(v * 1e5);
    if (!seen.insert(key).second) continue;
    if (seen.size() > 3) {
      out += ", ...";
      break;
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", v * 1000);
    out += (out.empty() ? "" : ", ") + std::string(buf);
  }
  return out + " mm";
}

std::string idList(const MarkerMap& map) {
  std::vector<int> ids;
  for (const auto& m : map.markers) ids.push_back(m.id);
  std::sort(ids.begin(), ids.end());
  bool contiguous = true;
  for (std::size_t i = 1; i < ids.size(); ++i) contiguous = contiguous && ids[i] == ids[i - 1] + 1;
  if (ids.size() > 1 && contiguous) return "ids " + std::to_string(ids.front()) + "-" + std::to_string(ids.back());
  if (ids.size() > 8) return std::to_string(ids.size()) + " markers";
  std::string s = ids.size() == 1 ? "id " : "ids ";
  for (std::size_t i = 0; i < ids.size(); ++i) s += (i ? "," : "") + std::to_string(ids[i]);
  return s;
}

/// Page-frame corners of markers[i].
std::array<Eigen::Vector2d, 4> pageCorners(const MarkerMap& map, std::size_t i, const Eigen::Vector2d& origin) {
  const auto c = map.cornersInMap(i);
  std::array<Eigen::Vector2d, 4> out;
  for (int k = 0; k < 4; ++k) out[k] = Eigen::Vector2d(origin.x() + c[k].x(), origin.y() - c[k].y());
  return out;
}

Box pageBox(const MarkerMap& map, std::size_t i, const Eigen::Vector2d& origin) {
  Box b{Eigen::Vector2d::Constant(1e9), Eigen::Vector2d::Constant(-1e9)};
  for (const auto& p : pageCorners(map, i, origin)) {
    b.lo = b.lo.cwiseMin(p);
    b.hi = b.hi.cwiseMax(p);
  }
  return b;
}

struct PaperChoice {
  double w, h;
  std::string name;
};

PaperChoice choosePaper(const std::string& paper, double map_w, double map_h) {
  const std::string p = lower(paper);
  double pw = 0, ph = 0;
  std::string base;
  if (p.rfind("a4", 0) == 0) {
    pw = 0.210;
    ph = 0.297;
    base = "A4";
  } else if (p.rfind("letter", 0) == 0) {
    pw = 0.2159;
    ph = 0.2794;
    base = "Letter";
  }
  const std::string suffix = base.empty() ? "" : p.substr(base.size());
  if (base.empty() || (suffix != "" && suffix != "-portrait" && suffix != "-landscape")) {
    throw InputError("paper '" + paper +
                     "': expected a4, a4-portrait, a4-landscape, letter, letter-portrait, letter-landscape or fit");
  }
  const double portrait = std::min(pw - map_w, ph - map_h) / 2;
  const double landscape = std::min(ph - map_w, pw - map_h) / 2;
  bool land = suffix == "-landscape";
  if (suffix.empty()) land = portrait < kInset && landscape > portrait;
  const double margin = land ? landscape : portrait;
  if (margin < 0) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "the map (%.1f x %.1f mm) does not fit on %s %s (%.1f x %.1f mm)", map_w * 1000,
                  map_h * 1000, base.c_str(), land ? "landscape" : "portrait", (land ? ph : pw) * 1000,
                  (land ? pw : ph) * 1000);
    throw InputError(std::string(buf) + "; use --paper fit" + (suffix.empty() ? "" : " or the other orientation"));
  }
  return land ? PaperChoice{ph, pw, base + " landscape"} : PaperChoice{pw, ph, base + " portrait"};
}

// ---- drawing ------------------------------------------------------------------------------------

void drawMarker(cairo_t* cr, const MarkerMap& map, std::size_t i, const Eigen::Vector2d& origin) {
  const MarkerPlacement& m = map.markers[i];
  const int cells = map.dictionary->markerSize + 2;
  const double cell = map.cellSize(i), h = m.size / 2;
  const cv::Mat bits = markerBits(*map.dictionary, m.id);
  const auto black = [&](int r, int c) {
    if (r == 0 || c == 0 || r == cells - 1 || c == cells - 1) return true;
    return bits.at<uchar>(r - 1, c - 1) == 0;
  };
  cairo_save(cr);
  cairo_translate(cr, origin.x() + m.x, origin.y() - m.y);
  cairo_rotate(cr, -m.rotation);  // map rotation is counter-clockwise with y up; the page has y down
  cairo_new_path(cr);
  // One path, the union of the black cells merged into runs along each row, filled once: adjacent
  // cells share exact edges and no anti-aliasing seam can appear between them.
  for (int r = 0; r < cells; ++r) {
    for (int c = 0; c < cells;) {
      if (!black(r, c)) {
        ++c;
        continue;
      }
      int end = c;
      while (end < cells && black(r, end)) ++end;
      cairo_rectangle(cr, -h + c * cell, -h + r * cell, (end - c) * cell, cell);
      c = end;
    }
  }
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_fill(cr);
  cairo_restore(cr);
}

void drawText(cairo_t* cr, const PrintItem& item, double size) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, item.text.c_str(), &e);
  cairo_move_to(cr, item.min.x() - e.x_bearing, item.min.y() - e.y_bearing);
  cairo_show_text(cr, item.text.c_str());
}

struct RulerSpec {
  double start, length;  // along the ruler, page metres
  double base;           // baseline position across
};

void drawRuler(cairo_t* cr, bool horizontal, const RulerSpec& r, const TextMeasure& tm) {
  cairo_set_line_width(cr, kLineWidth);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  const auto pt = [&](double along, double across) {
    return horizontal ? Eigen::Vector2d(r.start + along, r.base + across)
                      : Eigen::Vector2d(r.base + across, r.start + along);
  };
  const int n = static_cast<int>(std::floor(r.length * 1000 + 1e-6));
  Eigen::Vector2d a = pt(0, 0), b = pt(n * 0.001, 0);
  cairo_move_to(cr, a.x(), a.y());
  cairo_line_to(cr, b.x(), b.y());
  for (int k = 0; k <= n; ++k) {
    const double len = k % 10 == 0 ? kTickCm : (k % 5 == 0 ? kTick5 : kTickMm);
    a = pt(k * 0.001, 0);
    b = pt(k * 0.001, len);
    cairo_move_to(cr, a.x(), a.y());
    cairo_line_to(cr, b.x(), b.y());
  }
  cairo_stroke(cr);
  cairo_set_font_size(cr, kRulerFont);
  for (int k = 0; k <= n; k += 10) {
    const std::string label = std::to_string(k / 10);
    const auto e = tm.extents(label, kRulerFont);
    const Eigen::Vector2d p = pt(k * 0.001, 0);
    if (horizontal) {
      cairo_move_to(cr, p.x() - e.width / 2 - e.x_bearing, p.y() - 0.0004 - (e.height + e.y_bearing));
    } else {
      cairo_move_to(cr, p.x() - 0.0004 - e.width - e.x_bearing, p.y() - e.height / 2 - e.y_bearing);
    }
    cairo_show_text(cr, label.c_str());
  }
}

void drawScaleBar(cairo_t* cr, const PrintItem& item) {
  const double bar_h = 0.0012, length = item.length;
  const double x0 = item.min.x(), y0 = item.min.y() + (kFont - bar_h) / 2;
  for (int k = 0; k < 5; ++k) {
    cairo_rectangle(cr, x0 + k * length / 5, y0, length / 5, bar_h);
    if (k % 2 == 0)
      cairo_fill(cr);
    else
      cairo_new_path(cr);
  }
  cairo_set_line_width(cr, kLineWidth);
  cairo_rectangle(cr, x0 + kLineWidth / 2, y0 + kLineWidth / 2, length - kLineWidth, bar_h - kLineWidth);
  cairo_stroke(cr);
  PrintItem label = item;
  label.min.x() += item.length + 0.001;
  drawText(cr, label, kFont);
}

struct Layout {
  PrintLayout out;
  bool have_h = false, have_v = false;
  RulerSpec h_ruler{}, v_ruler{};
};

// Maps with sheets (3-D maps) print sheet by sheet; a map itself prints only when it is flat.
void checkPrintable(const MarkerMap& map, const PrintOptions& options) {
  const std::string bad = options.validate();
  if (!bad.empty()) throw InputError(bad);
  map.validate("marker map '" + map.name + "'");
  for (const auto& m : map.markers) {
    if (m.sheet >= 0) {
      throw InputError("marker map '" + map.name + "' has sheets (a 3-D map): print each sheet on its own (marker " +
                       std::to_string(m.id) + " is on one; armcal map print prints every sheet)");
    }
  }
}

// The map's extent on the page: left/top corner and size, metres.
struct MapOnPage {
  double left, top, w, h;
};

// The sheet (the paper asked for, or the map plus margins for "fit"), the map centred on it (or
// at the fit margins), and a warning when the markers come closer to the edge than printers print.
MapOnPage placeMapOnPage(const MarkerMap& map, const PrintOptions& options, PrintLayout& out) {
  const Eigen::AlignedBox2d ext = map.extent();
  const double map_w = ext.sizes().x(), map_h = ext.sizes().y();
  double left = 0, top = 0;
  if (lower(options.paper) == "fit") {
    const double side = options.decorations ? 0.02 : 0.01;
    out.page_width = map_w + 2 * side;
    out.page_height = map_h + side + (options.decorations ? 0.045 : side);
    out.paper = "fit";
    left = side;
    top = side;
  } else {
    const PaperChoice p = choosePaper(options.paper, map_w, map_h);
    out.page_width = p.w;
    out.page_height = p.h;
    out.paper = p.name;
    left = (p.w - map_w) / 2;
    top = (p.h - map_h) / 2;
  }
  out.map_origin = Eigen::Vector2d(left - ext.min().x(), top + ext.max().y());
  out.min_margin =
      std::min(std::min(left, top), std::min(out.page_width - left - map_w, out.page_height - top - map_h));
  if (out.min_margin < kInset) {
    out.warnings.push_back(
        "markers come within " + mm(out.min_margin, 1) +
        " of the sheet edge; many printers cannot print closer than 5 mm (try --paper fit or the other orientation)");
  }
  return {left, top, map_w, map_h};
}

// The printed instructions, one (kind, text) per line: "text" lines and the "scale_bar".
std::vector<std::pair<std::string, std::string>> instructionLines(const MarkerMap& map) {
  std::vector<double> sides, hpitch, vpitch;
  for (const auto& m : map.markers) sides.push_back(m.size);
  for (const auto& n : markerNeighbours(map)) (n.horizontal ? hpitch : vpitch).push_back(n.distance);
  std::string pitch_text;
  if (!hpitch.empty()) pitch_text = "horizontal " + uniqueLengths(hpitch);
  if (!vpitch.empty())
    pitch_text += (pitch_text.empty() ? "" : ", ") + std::string("vertical ") + uniqueLengths(vpitch);
  std::vector<std::pair<std::string, std::string>> lines = {
      {"text", "armcal marker map " + map.name + " - " +
                   (map.dictionary_file.empty() ? map.dictionary_name : map.dictionary_file.filename().string()) +
                   ", " + idList(map)},
      {"text", "PRINT AT 100 % (\"actual size\", no fit-to-page)."},
      {"text", "Check with a vernier: marker side " + uniqueLengths(sides) + (pitch_text.empty() ? "" : ",")},
  };
  if (!pitch_text.empty()) lines.push_back({"text", "centre pitch " + pitch_text + "."});
  lines.push_back({"scale_bar", ""});
  return lines;
}

// The instruction lines word-wrapped to `limit` (metres): (text, width) per line, the scale bar as
// ("", its length) — 50 mm, or 30 / 20 mm for a narrow block.
std::vector<std::pair<std::string, double>> wrapLines(const std::vector<std::pair<std::string, std::string>>& lines,
                                                      double limit, const TextMeasure& tm) {
  std::vector<std::pair<std::string, double>> out_lines;
  for (const auto& [kind, text] : lines) {
    if (kind == "scale_bar") {
      const double bar = limit >= 0.075 ? kScaleBar : (limit >= 0.055 ? 0.03 : 0.02);
      out_lines.push_back({"", bar});
      continue;
    }
    std::istringstream words(text);
    std::string word, current;
    while (words >> word) {
      const std::string trial = current.empty() ? word : current + " " + word;
      if (!current.empty() && tm.extents(trial, kFont).x_advance > limit) {
        out_lines.push_back({current, tm.extents(current, kFont).x_advance});
        current = word;
      } else {
        current = trial;
      }
    }
    if (!current.empty()) out_lines.push_back({current, tm.extents(current, kFont).x_advance});
  }
  return out_lines;
}

// Places the decorations — rulers, instructions, id labels — around the map's markers, each where
// there is room, and warns about what found none.
class Decorator {
 public:
  Decorator(const MarkerMap& map, const MapOnPage& page, Layout& L)
      : map_(map), page_(page), L_(L), out_(L.out), planner_{out_.page_width, out_.page_height, {}, {}} {
    for (std::size_t i = 0; i < map.markers.size(); ++i)
      planner_.obstacles.push_back(pageBox(map, i, out_.map_origin).grown(kQuiet));
  }

  void run() {
    placeRuler(true);
    placeRuler(false);
    std::vector<std::pair<std::string, std::string>> lines = instructionLines(map_);
    column_top_ = Eigen::Vector2d(page_.left, page_.top + page_.h + kQuiet + kGap);
    below_ = column_top_;
    planner_.avoid = {Box{{page_.left, page_.top}, {page_.left + page_.w, page_.top + page_.h}}};
    if (!placeBlock(lines)) flowLines(lines);
    placeIdLabels();
  }

 private:
  void addItem(PrintItem item) {
    planner_.obstacles.push_back(Box{item.min, item.max}.grown(kGap));
    out_.items.push_back(std::move(item));
  }

  // A ruler along the map's top (horizontal) or left (vertical) side, zero at the map's corner:
  // only offsets across it are searched, so it stays aligned with the map's edge.
  void placeRuler(bool horizontal) {
    const auto xy = [&](double along, double across) {
      return horizontal ? Eigen::Vector2d(along, across) : Eigen::Vector2d(across, along);
    };
    const double label =
        horizontal ? tm_.extents("0123456789", kRulerFont).height : tm_.extents("00", kRulerFont).width;
    const double len = std::floor((horizontal ? page_.w : page_.h) * 1000 + 1e-6) / 1000;
    const double start = horizontal ? page_.left : page_.top;
    const Box shape{xy(-0.001, -0.0004 - label), xy(len + 0.001, kTickCm)};
    const double preferred = (horizontal ? page_.top : page_.left) - kQuiet - kTickCm - kGap;
    const double page_across = horizontal ? out_.page_height : out_.page_width;
    Eigen::Vector2d at = Eigen::Vector2d::Zero();
    double best = std::numeric_limits<double>::infinity();
    for (double c = 0; c <= page_across; c += kStep) {
      if (std::abs(c - preferred) < best && planner_.free(shape.shifted(xy(start, c)))) {
        best = std::abs(c - preferred);
        at = xy(start, c);
      }
    }
    if (!std::isfinite(best)) {
      out_.warnings.push_back(std::string("no room for the ") + (horizontal ? "horizontal" : "vertical") + " ruler");
      return;
    }
    (horizontal ? L_.have_h : L_.have_v) = true;
    (horizontal ? L_.h_ruler : L_.v_ruler) = {start, len, horizontal ? at.y() : at.x()};
    const Box b = shape.shifted(at);
    addItem({horizontal ? "ruler_h" : "ruler_v", "", b.lo, b.hi});
  }

  // First choice: all instruction lines as one block outside the map, word-wrapped narrower until
  // it fits; false when it fits nowhere.
  bool placeBlock(const std::vector<std::pair<std::string, std::string>>& lines) {
    const double line_h = kFont * 1.3;
    for (double limit = 1.0; limit >= 0.03; limit = limit > 0.5 ? 0.12 : limit - 0.01) {
      const auto block = wrapLines(lines, limit, tm_);
      double width = 0;
      for (const auto& [text, w] : block) {
        const double full = text.empty() ? w + 0.001 + tm_.extents("scale bar " + mm(w, 0), kFont).x_advance : w;
        width = std::max(width, full);
      }
      const Box shape{{0, 0}, {width, block.size() * (line_h + kGap)}};
      Eigen::Vector2d at = Eigen::Vector2d::Zero();
      if (!planner_.place(shape, column_top_, at, true)) continue;
      for (std::size_t k = 0; k < block.size(); ++k) {
        const auto& [text, w] = block[k];
        const Eigen::Vector2d p = at + Eigen::Vector2d(0, k * (line_h + kGap));
        PrintItem item;
        if (text.empty()) {
          item = {"scale_bar", "scale bar " + mm(w, 0), p, {}};
          item.length = w;
          item.max = p + Eigen::Vector2d(w + 0.001 + tm_.extents(item.text, kFont).x_advance, line_h);
        } else {
          item = {"text", text, p, p + Eigen::Vector2d(w, line_h)};
        }
        addItem(item);
      }
      return true;
    }
    return false;
  }

  // Otherwise: the lines flow down a column; when the next line does not fit below the previous
  // one, a new column starts to the right of the current one (or wherever is nearest), and a line
  // that fits nowhere is split at a space and retried.
  void flowLines(std::vector<std::pair<std::string, std::string>> lines) {
    for (std::size_t li = 0; li < lines.size(); ++li) {
      const auto [kind, text] = lines[li];
      bool placed = false;
      for (const bool outside_only : {true, false}) {
        if (placeLine(kind, text, outside_only)) {
          placed = true;
          break;
        }
        // Wrap a long line at a space near its middle and retry the halves outside the map first.
        const std::size_t c = text.find(' ', text.size() / 2) != std::string::npos ? text.find(' ', text.size() / 2)
                                                                                   : text.rfind(' ', text.size() / 2);
        if (outside_only && kind == "text" && text.size() > 16 && c != std::string::npos && c > 0) {
          lines.insert(lines.begin() + static_cast<long>(li) + 1, {"text", text.substr(c + 1)});
          lines[li].second = text.substr(0, c);
          --li;
          placed = true;  // retried as two lines
          break;
        }
      }
      if (!placed)
        out_.warnings.push_back("no room for the " +
                                (kind == "scale_bar" ? std::string("scale bar") : "text '" + text + "'"));
    }
  }

  // One flowed line below the previous one or at the head of a new column; a scale bar of 50 mm,
  // or 30 / 20 mm where that is all the room there is.
  bool placeLine(const std::string& kind, const std::string& text, bool outside_only) {
    const double line_h = kFont * 1.3;
    std::vector<double> bar_lengths = {0.0};
    if (kind == "scale_bar") bar_lengths = {kScaleBar, 0.03, 0.02};
    for (const double bar : bar_lengths) {
      const std::string shown = kind == "scale_bar" ? "scale bar " + mm(bar, 0) : text;
      const double width = (bar > 0 ? bar + 0.001 : 0.0) + tm_.extents(shown, kFont).x_advance;
      const Box shape{{0, 0}, {width, line_h}};
      Eigen::Vector2d at = below_;
      bool ok = !first_ && planner_.clear(shape.shifted(at), outside_only);
      if (!ok) {
        const Eigen::Vector2d preferred =
            first_ ? column_top_ : Eigen::Vector2d(column_top_.x() + column_w_ + 0.003, column_top_.y());
        ok = planner_.place(shape, preferred, at, outside_only);
        if (ok) {
          column_top_ = at;
          column_w_ = 0;
        }
      }
      if (!ok) continue;
      first_ = false;
      column_w_ = std::max(column_w_, width);
      PrintItem item{kind, shown, at, at + Eigen::Vector2d(width, line_h)};
      item.length = bar;
      addItem(item);
      below_ = at + Eigen::Vector2d(0, line_h + kGap);
      return true;
    }
    return false;
  }

  // Each marker's id beside it: below, above, right or left, in that order of preference.
  void placeIdLabels() {
    std::vector<int> unlabelled;
    for (std::size_t i = 0; i < map_.markers.size(); ++i) {
      const std::string text = "id " + std::to_string(map_.markers[i].id);
      const auto e = tm_.extents(text, kFont);
      const Box mb = pageBox(map_, i, out_.map_origin);
      const double d = kQuiet + kGap, cx = (mb.lo.x() + mb.hi.x()) / 2, cy = (mb.lo.y() + mb.hi.y()) / 2;
      const Eigen::Vector2d sz(e.width, kFont);
      const Eigen::Vector2d tries[] = {{cx - sz.x() / 2, mb.hi.y() + d}, {cx - sz.x() / 2, mb.lo.y() - d - sz.y()},
                                       {mb.hi.x() + d, cy - sz.y() / 2}, {mb.lo.x() - d - sz.x(), cy - sz.y() / 2},
                                       {mb.lo.x(), mb.hi.y() + d},       {mb.hi.x() - sz.x(), mb.lo.y() - d - sz.y()}};
      bool placed = false;
      for (const auto& t : tries) {
        const Box b{t, t + sz};
        if (planner_.free(b)) {
          addItem({"id_label", text, b.lo, b.hi});
          placed = true;
          break;
        }
      }
      if (!placed) unlabelled.push_back(map_.markers[i].id);
    }
    if (unlabelled.empty()) return;
    std::string list;
    for (std::size_t k = 0; k < unlabelled.size() && k < 10; ++k)
      list += (k ? ", " : "") + std::to_string(unlabelled[k]);
    if (unlabelled.size() > 10) list += ", ...";
    out_.warnings.push_back("no room beside " + std::to_string(unlabelled.size()) + " of " +
                            std::to_string(map_.markers.size()) + " markers for their id labels (ids " + list +
                            "); `armcal map show` lists them");
  }

  const MarkerMap& map_;
  const MapOnPage page_;
  Layout& L_;
  PrintLayout& out_;
  Planner planner_;
  const TextMeasure tm_;
  Eigen::Vector2d column_top_ = Eigen::Vector2d::Zero(), below_ = Eigen::Vector2d::Zero();
  double column_w_ = 0;
  bool first_ = true;
};

Layout computeLayout(const MarkerMap& map, const PrintOptions& options) {
  checkPrintable(map, options);
  Layout L;
  const MapOnPage page = placeMapOnPage(map, options, L.out);
  if (options.decorations) Decorator(map, page, L).run();
  return L;
}

void render(cairo_t* cr, const MarkerMap& map, const Layout& L) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  for (std::size_t i = 0; i < map.markers.size(); ++i) drawMarker(cr, map, i, L.out.map_origin);
  cairo_set_source_rgb(cr, 0, 0, 0);
  setFont(cr);
  const TextMeasure tm;
  if (L.have_h) drawRuler(cr, true, L.h_ruler, tm);
  if (L.have_v) drawRuler(cr, false, L.v_ruler, tm);
  for (const PrintItem& item : L.out.items) {
    if (item.kind == "text" || item.kind == "id_label") drawText(cr, item, kFont);
    if (item.kind == "scale_bar") drawScaleBar(cr, item);
  }
}

void check(cairo_status_t status, const fs::path& path) {
  if (status != CAIRO_STATUS_SUCCESS) {
    throw Error(path.string() + ": cannot write: cairo: " + cairo_status_to_string(status));
  }
}

std::uint32_t crc32(const unsigned char* data, std::size_t n, std::uint32_t crc = 0xFFFFFFFFu) {
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= data[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return crc;
}

/// Inserts a pHYs chunk (pixels per metre) after the IHDR chunk so viewers print at the real size.
void addPngResolution(const fs::path& png, double dpi) {
  std::ifstream in(png, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  constexpr std::size_t kAfterIhdr = 8 + 8 + 13 + 4;
  if (bytes.size() < kAfterIhdr || bytes.compare(12, 4, "IHDR") != 0)
    throw Error(png.string() + ": unexpected PNG layout");
  const auto ppm = static_cast<std::uint32_t>(std::lround(dpi / kMetrePerInch));
  unsigned char chunk[4 + 4 + 9 + 4] = {0, 0, 0, 9, 'p', 'H', 'Y', 's'};
  for (int k = 0; k < 2; ++k) {
    for (int b = 0; b < 4; ++b) chunk[8 + 4 * k + b] = static_cast<unsigned char>(ppm >> (24 - 8 * b));
  }
  chunk[16] = 1;  // unit: metre
  const std::uint32_t crc = crc32(chunk + 4, 4 + 9) ^ 0xFFFFFFFFu;
  for (int b = 0; b < 4; ++b) chunk[17 + b] = static_cast<unsigned char>(crc >> (24 - 8 * b));
  bytes.insert(kAfterIhdr, reinterpret_cast<const char*>(chunk), sizeof chunk);
  std::ofstream out(png, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw Error(png.string() + ": cannot write");
}

}  // namespace

std::string PrintOptions::validate() const {
  if (!std::isfinite(dpi) || dpi < 50 || dpi > 2400) return "--dpi: expected 50..2400, got " + std::to_string(dpi);
  return {};
}

PrintLayout layoutMarkerMap(const MarkerMap& map, const PrintOptions& options) {
  return computeLayout(map, options).out;
}

PrintLayout printMarkerMap(const MarkerMap& map, const fs::path& path, const PrintOptions& options, Overwrite policy) {
  const std::string ext = lower(path.extension().string());
  if (ext != ".pdf" && ext != ".svg" && ext != ".png") {
    throw InputError(path.string() + ": unknown output format '" + path.extension().string() +
                     "' (expected .pdf, .svg or .png)");
  }
  const Layout L = computeLayout(map, options);
  if (ext == ".png") {
    constexpr double kMaxSide = 32767;  // cairo's image surface limit
    const double longest = std::max(L.out.page_width, L.out.page_height) * options.dpi / kMetrePerInch;
    if (longest > kMaxSide) {
      throw InputError(path.string() + ": a PNG of this " + mm(std::max(L.out.page_width, L.out.page_height), 0) +
                       " page at " + std::to_string(static_cast<int>(options.dpi)) + " dpi would be " +
                       std::to_string(static_cast<long>(longest)) + " px long (at most 32767): use --dpi " +
                       std::to_string(static_cast<int>(
                           std::floor(kMaxSide * kMetrePerInch / std::max(L.out.page_width, L.out.page_height)))) +
                       " or less, or a PDF");
    }
  }
  checkWritable(path, policy);
  writeAtomically(
      path,
      [&](const fs::path& tmp) {
        const double wpt = L.out.page_width * kPtPerMetre, hpt = L.out.page_height * kPtPerMetre;
        cairo_surface_t* surface = nullptr;
        double scale = kPtPerMetre;
        if (ext == ".pdf") {
          surface = cairo_pdf_surface_create(tmp.c_str(), wpt, hpt);
          cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_TITLE, ("armcal marker map " + map.name).c_str());
          cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATOR, "armcal map print");
        } else if (ext == ".svg") {
          surface = cairo_svg_surface_create(tmp.c_str(), wpt, hpt);
          cairo_svg_surface_set_document_unit(surface, CAIRO_SVG_UNIT_PT);  // width/height in pt = exact size
        } else {
          scale = options.dpi / kMetrePerInch;
          const int wpx = static_cast<int>(std::lround(L.out.page_width * scale));
          const int hpx = static_cast<int>(std::lround(L.out.page_height * scale));
          surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, wpx, hpx);
        }
        std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> guard(surface, &cairo_surface_destroy);
        check(cairo_surface_status(surface), path);
        cairo_t* cr = cairo_create(surface);
        cairo_scale(cr, scale, scale);  // user units: metres on the page, y down
        render(cr, map, L);
        const cairo_status_t drawn = cairo_status(cr);
        cairo_destroy(cr);
        check(drawn, path);
        if (ext == ".png") {
          check(cairo_surface_write_to_png(surface, tmp.c_str()), path);
          addPngResolution(tmp, options.dpi);
        } else {
          cairo_surface_finish(surface);
          check(cairo_surface_status(surface), path);
        }
      },
      policy);
  return L.out;
}

}  // namespace armcal
