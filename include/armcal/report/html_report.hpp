// armcal/report/html_report.hpp — a run's report: one self-contained HTML page, Markdown, CSV, xlsx.
//
// A Report is an ordered list of blocks — section headings, paragraphs, call-outs, tables, plots and
// image thumbnails — that renders to
//   * report.html: a single self-contained page (embedded CSS, plots as inline SVG, thumbnails as
//     base64 JPEG data URIs, each table's CSV as a data-URI download link, a table of contents);
//     it loads nothing from the network or the disk and prints cleanly;
//   * report.md: the same content in Markdown, with plots and thumbnails as files beside it
//     (plots/<name>.png + .svg, images/<name>.jpg);
//   * tables/<name>.csv for every table and report.xlsx with one worksheet per table.
// `write` creates the folder, checks every destination first (nothing is written when one would be
// refused), then writes each file atomically.
//
//   armcal::Report r("armcal run — arm calibration");
//   r.meta("date", "2026-12-13").meta("input", "data/run1");
//   r.section("Camera calibration").paragraph("12 views, 2 rejected.");
//   r.table(intrinsics_table, "intrinsics");
//   r.figure(reprojection_figure, "reprojection", "RMS and worst reprojection error per view.");
//   r.image(overlay_bgr, "view-03", "view 3: detected markers");   // thumbnail, 360 px wide
//   r.write("out/report", armcal::Overwrite::kRefuse);
//
// Headings are numbered ("2.1 Residuals"); figures and tables are numbered in the captions.
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "armcal/core/atomic_file.hpp"
#include "armcal/report/plot.hpp"
#include "armcal/report/table.hpp"

namespace armcal {

/// Standard base64 (RFC 4648, with padding) of `bytes`.
std::string base64Encode(const std::string& bytes);

/// The report format's identity, written into report.html (meta tags) and report.md (a comment).
inline constexpr const char* kReportFormat = "armcal.report";
inline constexpr int kReportFormatVersion = 1;

/// Severity of a call-out box.
enum class Callout { kInfo, kSuccess, kWarning, kError };

/// A report under construction (see the header comment).
class Report {
 public:
  /// @param title page title and top heading.
  explicit Report(std::string title);

  /// A key/value line under the title (date, armcal version, inputs, command line).
  Report& meta(const std::string& key, const std::string& value);
  /// A numbered top-level section heading (listed in the table of contents).
  Report& section(const std::string& heading);
  /// A numbered subsection heading under the current section.
  Report& subsection(const std::string& heading);
  /// A paragraph of plain text (escaped; blank lines are not interpreted).
  Report& paragraph(const std::string& text);
  /// A highlighted box, e.g. a failed acceptance check.
  Report& callout(Callout level, const std::string& text);
  /// A table: HTML table with a CSV download link, Markdown table, tables/<file_stem>.csv and a
  /// worksheet of report.xlsx. `file_stem` defaults to a slug of the title; it is made unique.
  Report& table(const Table& table, const std::string& file_stem = {});
  /// A plot: inline SVG in HTML, plots/<file_stem>.png and .svg for Markdown. `caption` is shown
  /// as "Figure N: caption".
  Report& figure(const plot::Figure& figure, const std::string& file_stem = {}, const std::string& caption = {});
  /// An image thumbnail (e.g. a detection overlay): `image` (8-bit BGR, BGRA or grey) is scaled
  /// down with area interpolation to at most `max_width_px` wide (never up) and JPEG-encoded
  /// (quality 85). Consecutive images form one gallery. Throws InputError for an empty or
  /// non-8-bit image.
  Report& image(const cv::Mat& image, const std::string& file_stem, const std::string& caption, int max_width_px = 360);

  /// The whole page (self-contained HTML5).
  std::string toHtml() const;
  /// The Markdown document (refers to files under plots/, images/, tables/).
  std::string toMarkdown() const;
  /// Writes report.html, report.md, report.xlsx (when there are tables), tables/*.csv,
  /// plots/*.png|svg and images/*.jpg into `folder` (created if missing). Returns the paths
  /// written. Throws InputError before writing anything when a destination exists under kRefuse.
  std::vector<std::filesystem::path> write(const std::filesystem::path& folder, Overwrite policy) const;

  const std::string& title() const { return title_; }

 private:
  struct Block {
    enum Kind { kSection, kSubsection, kParagraph, kCallout, kTable, kFigure, kImage } kind;
    std::string text;    // heading, paragraph, caption
    std::string number;  // "2", "2.1", figure/table number
    std::string anchor;  // HTML id
    std::string stem;    // file stem
    Callout level = Callout::kInfo;
    std::size_t index = 0;  // into tables_ / figures_ / images_
  };
  struct Thumbnail {
    std::string jpeg;  // encoded bytes
    int width = 0, height = 0;
    int source_width = 0, source_height = 0;
  };
  std::string uniqueStem(const std::string& wanted, const std::string& fallback, const std::string& kind);

  std::string title_;
  std::vector<std::pair<std::string, std::string>> meta_;
  std::vector<Block> blocks_;
  std::vector<Table> tables_;
  std::vector<plot::Figure> figures_;
  std::vector<Thumbnail> images_;
  std::vector<std::string> stems_;  // "kind/stem", for uniqueness
  int sections_ = 0, subsections_ = 0;
};

}  // namespace armcal
