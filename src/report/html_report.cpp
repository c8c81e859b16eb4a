#include "armcal/report/html_report.hpp"

#include <algorithm>
#include <cctype>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "armcal/core/error.hpp"
#include "armcal/core/markup_escape.hpp"
#include "armcal/report/workbook.hpp"

namespace armcal {

std::string base64Encode(const std::string& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += kAlphabet[v >> 6 & 63];
    out += kAlphabet[v & 63];
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += kAlphabet[v >> 6 & 63];
    out += '=';
  }
  return out;
}

namespace {

// A file-name slug: lower-case ASCII letters, digits and '-'.
std::string fileSlug(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    if (std::isalnum(c))
      out += static_cast<char>(std::tolower(c));
    else if (!out.empty() && out.back() != '-')
      out += '-';
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  if (out.size() > 60) out.resize(60);
  return out;
}

// GitHub's heading anchor: lower case, punctuation dropped, spaces to '-'.
std::string markdownAnchor(const std::string& heading) {
  std::string out;
  for (unsigned char c : heading) {
    if (std::isalnum(c))
      out += static_cast<char>(std::tolower(c));
    else if (c == ' ')
      out += '-';
    else if (c == '-' || c == '_' || c >= 0x80)
      out += static_cast<char>(c);
  }
  return out;
}

// Markdown text: escape the characters that would start markup mid-paragraph.
std::string markdownEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '*' || c == '_' || c == '`' || c == '[' || c == ']' || c == '<' || c == '>' || c == '|') out += '\\';
    out += c;
  }
  return out;
}

const char* kCss = R"CSS(
:root{--ink:#1f2328;--muted:#57606a;--rule:#d0d7de;--accent:#0072B2;--soft:#f6f8fa}
*{box-sizing:border-box}
html{-webkit-text-size-adjust:100%}
body{margin:0;background:#fff;color:var(--ink);font:15px/1.55 "DejaVu Sans","Segoe UI",Helvetica,Arial,sans-serif}
.page{max-width:1040px;margin:0 auto;padding:28px 32px 48px}
header.top{border-bottom:3px solid var(--accent);padding-bottom:12px;margin-bottom:16px}
h1{font-size:26px;line-height:1.25;margin:0 0 8px}
h2{font-size:20px;margin:36px 0 10px;padding-bottom:4px;border-bottom:1px solid var(--rule)}
h3{font-size:16.5px;margin:26px 0 8px}
h2 .no,h3 .no{color:var(--accent);margin-right:.5em}
p{margin:8px 0 10px;max-width:78ch}
a{color:var(--accent)}
dl.meta{display:grid;grid-template-columns:max-content 1fr;gap:2px 18px;margin:0;font-size:13.5px}
dl.meta dt{color:var(--muted)}
dl.meta dd{margin:0;overflow-wrap:anywhere}
nav.toc{background:var(--soft);border:1px solid var(--rule);border-radius:6px;padding:10px 20px 12px;margin:18px 0;font-size:14px}
nav.toc .toc-title{font-weight:bold;margin-bottom:4px}
nav.toc ol{list-style:none;margin:0;padding-left:0}
nav.toc ol ol{padding-left:1.6em}
nav.toc a{color:var(--ink);text-decoration:none}
nav.toc a:hover{text-decoration:underline}
nav.toc .no{color:var(--accent);display:inline-block;min-width:2.2em}
figure{margin:18px 0}
figure.plot{border:1px solid var(--rule);border-radius:6px;padding:10px 10px 8px;background:#fff}
figure.plot svg{display:block;width:100%;height:auto;margin:0 auto}
figcaption{font-size:13.5px;color:var(--muted);margin-top:6px}
figcaption .lbl{color:var(--ink);font-weight:bold;margin-right:.35em}
.table-wrap{overflow-x:auto;margin:18px 0}
table{border-collapse:collapse;font-size:13.5px;min-width:45%}
caption{caption-side:top;text-align:left;font-weight:bold;font-size:14px;padding:0 0 6px}
caption .lbl{color:var(--accent);margin-right:.35em}
th{background:var(--soft);text-align:left;vertical-align:bottom;border-bottom:2px solid #8c959f;padding:5px 12px;white-space:nowrap}
td{padding:4px 12px;border-bottom:1px solid #eaeef2;vertical-align:top}
th.num,td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}
tbody tr:nth-child(even){background:#fafbfc}
p.note{font-size:12.5px;color:var(--muted);margin:4px 0}
p.dl{font-size:12.5px;margin:4px 0 0}
.gallery{display:grid;grid-template-columns:repeat(auto-fill,minmax(220px,1fr));gap:12px;margin:16px 0}
figure.thumb{margin:0;border:1px solid var(--rule);border-radius:6px;padding:6px;background:var(--soft)}
figure.thumb img{display:block;width:100%;height:auto;border-radius:3px;background:#ddd}
figure.thumb figcaption{margin-top:4px;font-size:12.5px}
.callout{border-left:4px solid;border-radius:0 6px 6px 0;padding:8px 14px;margin:14px 0}
.callout.info{border-color:#0072B2;background:#eef6fb}
.callout.success{border-color:#009E73;background:#ecf8f3}
.callout.warning{border-color:#E69F00;background:#fff7e6}
.callout.error{border-color:#D55E00;background:#fdf0ea}
footer{margin-top:44px;border-top:1px solid var(--rule);padding-top:8px;font-size:12px;color:var(--muted)}
@media print{
  body{font-size:10.5pt}
  .page{max-width:none;padding:0}
  figure,.table-wrap,.gallery,.callout{break-inside:avoid}
  h2,h3{break-after:avoid}
  p.dl{display:none}
  a{color:inherit;text-decoration:none}
  nav.toc{break-after:page}
}
)CSS";

const char* calloutClass(Callout c) {
  switch (c) {
    case Callout::kSuccess:
      return "success";
    case Callout::kWarning:
      return "warning";
    case Callout::kError:
      return "error";
    default:
      return "info";
  }
}
const char* calloutWord(Callout c) {
  switch (c) {
    case Callout::kSuccess:
      return "OK";
    case Callout::kWarning:
      return "Warning";
    case Callout::kError:
      return "Error";
    default:
      return "Note";
  }
}

}  // namespace

Report::Report(std::string title) : title_(std::move(title)) {}

Report& Report::meta(const std::string& key, const std::string& value) {
  meta_.emplace_back(key, value);
  return *this;
}

Report& Report::section(const std::string& heading) {
  ++sections_;
  subsections_ = 0;
  Block b{Block::kSection, heading, std::to_string(sections_), "sec-" + std::to_string(sections_), {}, {}, 0};
  blocks_.push_back(std::move(b));
  return *this;
}

Report& Report::subsection(const std::string& heading) {
  ++subsections_;
  const std::string n = std::to_string(sections_) + "." + std::to_string(subsections_);
  Block b{Block::kSubsection,
          heading,
          n,
          "sec-" + std::to_string(sections_) + "-" + std::to_string(subsections_),
          {},
          {},
          0};
  blocks_.push_back(std::move(b));
  return *this;
}

Report& Report::paragraph(const std::string& text) {
  blocks_.push_back({Block::kParagraph, text, {}, {}, {}, {}, 0});
  return *this;
}

Report& Report::callout(Callout level, const std::string& text) {
  blocks_.push_back({Block::kCallout, text, {}, {}, {}, level, 0});
  return *this;
}

std::string Report::uniqueStem(const std::string& wanted, const std::string& fallback, const std::string& kind) {
  std::string base = fileSlug(wanted);
  if (base.empty()) base = fallback;
  std::string stem = base;
  for (int k = 2; std::find(stems_.begin(), stems_.end(), kind + "/" + stem) != stems_.end(); ++k) {
    stem = base + "-" + std::to_string(k);
  }
  stems_.push_back(kind + "/" + stem);
  return stem;
}

Report& Report::table(const Table& table, const std::string& file_stem) {
  const std::size_t n = tables_.size() + 1;
  Block b{Block::kTable,
          table.title(),
          std::to_string(n),
          "table-" + std::to_string(n),
          uniqueStem(file_stem.empty() ? table.title() : file_stem, "table-" + std::to_string(n), "tables"),
          {},
          tables_.size()};
  tables_.push_back(table);
  blocks_.push_back(std::move(b));
  return *this;
}

Report& Report::figure(const plot::Figure& figure, const std::string& file_stem, const std::string& caption) {
  const std::size_t n = figures_.size() + 1;
  Block b{Block::kFigure,
          caption.empty() ? figure.title() : caption,
          std::to_string(n),
          "fig-" + std::to_string(n),
          uniqueStem(file_stem.empty() ? figure.title() : file_stem, "figure-" + std::to_string(n), "plots"),
          {},
          figures_.size()};
  figures_.push_back(figure);
  blocks_.push_back(std::move(b));
  return *this;
}

Report& Report::image(const cv::Mat& image, const std::string& file_stem, const std::string& caption,
                      int max_width_px) {
  if (image.empty()) throw InputError("report image '" + file_stem + "': the image is empty");
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3 && image.channels() != 4)) {
    throw InputError("report image '" + file_stem + "': expected an 8-bit grey, BGR or BGRA image, got type " +
                     std::to_string(image.type()));
  }
  cv::Mat bgr = image;
  if (image.channels() == 4) cv::cvtColor(image, bgr, cv::COLOR_BGRA2BGR);
  const int w = std::max(16, max_width_px);
  cv::Mat thumb = bgr;
  if (bgr.cols > w) {
    const int h = std::max(1, static_cast<int>(std::lround(static_cast<double>(bgr.rows) * w / bgr.cols)));
    cv::resize(bgr, thumb, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  }
  std::vector<unsigned char> buf;
  if (!cv::imencode(".jpg", thumb, buf, {cv::IMWRITE_JPEG_QUALITY, 85})) {
    throw Error("report image '" + file_stem + "': JPEG encoding failed");
  }
  Thumbnail t{std::string(buf.begin(), buf.end()), thumb.cols, thumb.rows, image.cols, image.rows};
  const std::size_t n = images_.size() + 1;
  Block b{Block::kImage,
          caption,
          {},
          "img-" + std::to_string(n),
          uniqueStem(file_stem.empty() ? caption : file_stem, "image-" + std::to_string(n), "images"),
          {},
          images_.size()};
  images_.push_back(std::move(t));
  blocks_.push_back(std::move(b));
  return *this;
}

std::string Report::toHtml() const {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
    << "<meta name=\"generator\" content=\"armcal\">\n"
    << "<meta name=\"armcal-format\" content=\"" << kReportFormat << "\">\n"
    << "<meta name=\"armcal-format-version\" content=\"" << kReportFormatVersion << "\">\n"
    << "<title>" << escapeMarkup(title_) << "</title>\n<style>" << kCss
    << "</style>\n</head>\n<body>\n<div class=\"page\">\n";
  o << "<header class=\"top\">\n<h1>" << escapeMarkup(title_) << "</h1>\n";
  if (!meta_.empty()) {
    o << "<dl class=\"meta\">";
    for (const auto& [k, v] : meta_) o << "<dt>" << escapeMarkup(k) << "</dt><dd>" << escapeMarkup(v) << "</dd>";
    o << "</dl>\n";
  }
  o << "</header>\n";
  // Table of contents.
  const bool has_sections =
      std::any_of(blocks_.begin(), blocks_.end(), [](const Block& b) { return b.kind == Block::kSection; });
  if (has_sections) {
    o << "<nav class=\"toc\" aria-label=\"Contents\">\n<div class=\"toc-title\">Contents</div>\n<ol>";
    bool open_sub = false, open_item = false;
    for (const Block& b : blocks_) {
      if (b.kind == Block::kSection) {
        if (open_sub) {
          o << "</ol>";
          open_sub = false;
        }
        if (open_item) o << "</li>";
        o << "\n<li><a href=\"#" << b.anchor << "\"><span class=\"no\">" << b.number << "</span>"
          << escapeMarkup(b.text) << "</a>";
        open_item = true;
      } else if (b.kind == Block::kSubsection) {
        if (!open_sub) {
          o << "<ol>";
          open_sub = true;
        }
        o << "<li><a href=\"#" << b.anchor << "\"><span class=\"no\">" << b.number << "</span>" << escapeMarkup(b.text)
          << "</a></li>";
      }
    }
    if (open_sub) o << "</ol>";
    if (open_item) o << "</li>";
    o << "\n</ol>\n</nav>\n";
  }
  o << "<main>\n";
  bool in_gallery = false;
  for (const Block& b : blocks_) {
    if (b.kind != Block::kImage && in_gallery) {
      o << "</div>\n";
      in_gallery = false;
    }
    switch (b.kind) {
      case Block::kSection:
        o << "<h2 id=\"" << b.anchor << "\"><span class=\"no\">" << b.number << "</span>" << escapeMarkup(b.text)
          << "</h2>\n";
        break;
      case Block::kSubsection:
        o << "<h3 id=\"" << b.anchor << "\"><span class=\"no\">" << b.number << "</span>" << escapeMarkup(b.text)
          << "</h3>\n";
        break;
      case Block::kParagraph:
        o << "<p>" << escapeMarkup(b.text) << "</p>\n";
        break;
      case Block::kCallout:
        o << "<div class=\"callout " << calloutClass(b.level) << "\"><strong>" << calloutWord(b.level) << ":</strong> "
          << escapeMarkup(b.text) << "</div>\n";
        break;
      case Block::kTable: {
        const Table& t = tables_[b.index];
        std::string html = t.toHtml();
        const std::string label = "<span class=\"lbl\">Table " + b.number + ".</span>";
        const std::size_t cap = html.find("<caption>");
        if (cap != std::string::npos)
          html.insert(cap + 9, label);
        else
          html.insert(html.find("<table>") + 7, "<caption>" + label + "</caption>");
        o << "<div class=\"table-wrap\" id=\"" << b.anchor << "\">" << html << "<p class=\"dl\"><a download=\""
          << b.stem << ".csv\" href=\"data:text/csv;charset=utf-8;base64," << base64Encode(t.toCsv())
          << "\">Download CSV</a> · also <code>tables/" << b.stem
          << ".csv</code> and sheet in <code>report.xlsx</code></p></div>\n";
        break;
      }
      case Block::kFigure: {
        const plot::Figure& f = figures_[b.index];
        // Shown at most at its design width so every plot's text has the same size on the page.
        std::string svg = f.toSvg(b.anchor + "-");
        const std::size_t root = svg.find("<svg ");
        if (root != std::string::npos) svg.insert(root + 5, "style=\"max-width:" + std::to_string(f.width()) + "px\" ");
        o << "<figure class=\"plot\" id=\"" << b.anchor << "\">\n"
          << svg << "\n<figcaption><span class=\"lbl\">Figure " << b.number << ".</span>" << escapeMarkup(b.text)
          << "</figcaption>\n</figure>\n";
        break;
      }
      case Block::kImage: {
        if (!in_gallery) {
          o << "<div class=\"gallery\">\n";
          in_gallery = true;
        }
        const Thumbnail& t = images_[b.index];
        o << "<figure class=\"thumb\" id=\"" << b.anchor << "\"><img src=\"data:image/jpeg;base64,"
          << base64Encode(t.jpeg) << "\" width=\"" << t.width << "\" height=\"" << t.height << "\" alt=\""
          << escapeMarkup(b.text) << "\">"
          << "<figcaption>" << escapeMarkup(b.text) << " <span class=\"dim\">(" << t.source_width << "×"
          << t.source_height << " px)</span></figcaption></figure>\n";
        break;
      }
    }
  }
  if (in_gallery) o << "</div>\n";
  o << "</main>\n<footer>Generated by armcal · " << kReportFormat << " v" << kReportFormatVersion
    << " · self-contained page: plots are inline SVG, thumbnails embedded; tables also as CSV and report.xlsx"
    << "</footer>\n</div>\n</body>\n</html>\n";
  return o.str();
}

std::string Report::toMarkdown() const {
  std::ostringstream o;
  o << "<!-- format: " << kReportFormat << ", format_version: " << kReportFormatVersion << " -->\n";
  o << "# " << title_ << "\n\n";
  for (const auto& [k, v] : meta_) o << "- **" << markdownEscape(k) << ":** " << markdownEscape(v) << "\n";
  if (!meta_.empty()) o << "\n";
  const bool has_sections =
      std::any_of(blocks_.begin(), blocks_.end(), [](const Block& b) { return b.kind == Block::kSection; });
  if (has_sections) {
    o << "## Contents\n\n";
    for (const Block& b : blocks_) {
      const std::string heading = b.number + " " + b.text;
      if (b.kind == Block::kSection) o << "- [" << heading << "](#" << markdownAnchor(heading) << ")\n";
      if (b.kind == Block::kSubsection) o << "  - [" << heading << "](#" << markdownAnchor(heading) << ")\n";
    }
    o << "\n";
  }
  bool in_gallery = false;
  for (const Block& b : blocks_) {
    if (b.kind != Block::kImage && in_gallery) {
      o << "\n";
      in_gallery = false;
    }
    switch (b.kind) {
      case Block::kSection:
        o << "## " << b.number << " " << b.text << "\n\n";
        break;
      case Block::kSubsection:
        o << "### " << b.number << " " << b.text << "\n\n";
        break;
      case Block::kParagraph:
        o << markdownEscape(b.text) << "\n\n";
        break;
      case Block::kCallout:
        o << "> **" << calloutWord(b.level) << ":** " << markdownEscape(b.text) << "\n\n";
        break;
      case Block::kTable: {
        const Table& t = tables_[b.index];
        o << "**Table " << b.number << (t.title().empty() ? "" : ": " + t.title()) << "**\n\n";
        std::string md = t.toMarkdown();
        if (!t.title().empty()) {  // the title is already in the numbered line above
          const std::string head = "**" + t.title() + "**\n\n";
          if (md.rfind(head, 0) == 0) md.erase(0, head.size());
        }
        o << md << "\n[CSV](tables/" << b.stem << ".csv)\n\n";
        break;
      }
      case Block::kFigure:
        o << "![" << markdownEscape(b.text) << "](plots/" << b.stem << ".png)\n\n*Figure " << b.number << ". "
          << markdownEscape(b.text) << "* ([SVG](plots/" << b.stem << ".svg))\n\n";
        break;
      case Block::kImage:
        in_gallery = true;
        o << "![" << markdownEscape(b.text) << "](images/" << b.stem << ".jpg) ";
        break;
    }
  }
  if (in_gallery) o << "\n";
  return o.str();
}

std::vector<std::filesystem::path> Report::write(const std::filesystem::path& folder, Overwrite policy) const {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec || !fs::is_directory(folder)) {
    throw InputError(folder.string() + ": cannot create the report folder: " + (ec ? ec.message() : "not a directory"));
  }
  // Every destination, by kind.
  std::vector<fs::path> csv, svg, png, jpg;
  for (const Block& b : blocks_) {
    if (b.kind == Block::kTable) csv.push_back(folder / "tables" / (b.stem + ".csv"));
    if (b.kind == Block::kFigure) {
      svg.push_back(folder / "plots" / (b.stem + ".svg"));
      png.push_back(folder / "plots" / (b.stem + ".png"));
    }
    if (b.kind == Block::kImage) jpg.push_back(folder / "images" / (b.stem + ".jpg"));
  }
  for (const char* sub : {"tables", "plots", "images"}) {
    const bool needed = (std::string(sub) == "tables" && !csv.empty()) ||
                        (std::string(sub) == "plots" && !svg.empty()) || (std::string(sub) == "images" && !jpg.empty());
    if (needed) {
      fs::create_directories(folder / sub, ec);
      if (ec) throw InputError((folder / sub).string() + ": cannot create: " + ec.message());
    }
  }
  const fs::path html = folder / "report.html", md = folder / "report.md", xlsx = folder / "report.xlsx";
  std::vector<fs::path> all = {html, md};
  if (!tables_.empty()) all.push_back(xlsx);
  for (const auto* v : {&csv, &svg, &png, &jpg}) all.insert(all.end(), v->begin(), v->end());
  for (const fs::path& p : all) checkWritable(p, policy);  // refuse before writing anything

  std::vector<fs::path> written;
  std::size_t ti = 0, fi = 0, ii = 0;
  for (const Block& b : blocks_) {
    if (b.kind == Block::kTable) {
      writeTextAtomically(csv[ti], tables_[b.index].toCsv(), policy);
      written.push_back(csv[ti++]);
    } else if (b.kind == Block::kFigure) {
      figures_[b.index].writeSvg(svg[fi], policy);
      figures_[b.index].writePng(png[fi], policy, 2.0);
      written.push_back(svg[fi]);
      written.push_back(png[fi++]);
    } else if (b.kind == Block::kImage) {
      writeTextAtomically(jpg[ii], images_[b.index].jpeg, policy);
      written.push_back(jpg[ii++]);
    }
  }
  if (!tables_.empty()) {
    Workbook wb;
    for (const Block& b : blocks_) {
      if (b.kind == Block::kTable) wb.add(tables_[b.index], tables_[b.index].title().empty() ? b.stem : std::string());
    }
    wb.write(xlsx, policy);
    written.push_back(xlsx);
  }
  writeTextAtomically(md, toMarkdown(), policy);
  written.push_back(md);
  writeTextAtomically(html, toHtml(), policy);  // last: its presence means the folder is complete
  written.push_back(html);
  return written;
}

}  // namespace armcal
