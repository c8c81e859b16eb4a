#include "armcal/report/table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "armcal/core/markup_escape.hpp"

namespace armcal {

Table& Table::addColumn(const std::string& header, const std::string& unit, int precision) {
  columns_.push_back({header, unit, precision});
  return *this;
}

Table& Table::addRow(std::vector<Cell> row) {
  if (row.size() != columns_.size()) {
    throw std::invalid_argument("Table '" + title_ + "': row has " + std::to_string(row.size()) + " cells, table has " +
                                std::to_string(columns_.size()) + " columns");
  }
  rows_.push_back(std::move(row));
  return *this;
}

Table& Table::addNote(const std::string& note) {
  notes_.push_back(note);
  return *this;
}

std::string Table::headerText(std::size_t i) const {
  const Column& c = columns_.at(i);
  return c.unit.empty() ? c.header : c.header + " [" + c.unit + "]";
}

namespace {
std::string formatNumber(double v, int precision) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  if (precision >= 0) {
    std::snprintf(buf, sizeof buf, "%.*f", precision, v);
    // A value that rounds to zero prints as "0.00", not "-0.00".
    if (buf[0] == '-' && std::string(buf + 1).find_first_not_of("0.") == std::string::npos) return buf + 1;
  } else {
    std::snprintf(buf, sizeof buf, "%.6g", v);
  }
  return buf;
}
std::string fullNumber(double v) {
  if (!std::isfinite(v)) return formatNumber(v, -1);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
std::string csvQuote(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"') out += '"';
    out += ch;
  }
  return out + "\"";
}
}  // namespace

std::string Table::cellText(std::size_t row, std::size_t col) const {
  const Cell& c = rows_.at(row).at(col);
  if (std::holds_alternative<std::string>(c)) return std::get<std::string>(c);
  if (std::holds_alternative<double>(c)) return formatNumber(std::get<double>(c), columns_[col].precision);
  return "";
}

std::size_t displayWidth(const std::string& s) {
  return static_cast<std::size_t>(
      std::count_if(s.begin(), s.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

std::string wrapText(const std::string& text, std::size_t width, const std::string& indent) {
  std::string out;
  for (std::size_t start = 0; start <= text.size();) {  // every line, the empty ones too
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string paragraph = text.substr(start, end - start);
    if (start) out += "\n";
    start = end + 1;
    if (displayWidth(paragraph) <= width) {  // fits: kept as written (its own spacing)
      out += paragraph;
      continue;
    }
    // The paragraph's own leading blanks are kept; its continuation lines start with `indent`.
    std::string line = paragraph.substr(0, paragraph.find_first_not_of(' '));
    std::istringstream words(paragraph);
    bool fresh = true;  // nothing but blanks on the line yet
    for (std::string word; words >> word;) {
      if (!fresh && displayWidth(line) + 1 + displayWidth(word) > width) {
        out += line + "\n";
        line = indent;
        fresh = true;
      }
      line += (fresh ? "" : " ") + word;
      fresh = false;
    }
    out += line;
  }
  return out;
}

namespace {

/// Columns [first, last) of the blocks a table of `width`s is cut into: column 0 is repeated in
/// every block; a block takes as many of the next columns as fit in `max_columns`.
std::vector<std::pair<std::size_t, std::size_t>> columnBlocks(const std::vector<std::size_t>& width,
                                                              std::size_t max_columns) {
  std::vector<std::pair<std::size_t, std::size_t>> blocks;
  std::size_t c = 1;
  while (c < width.size()) {
    std::size_t used = width[0] + 2 + width[c], last = c + 1;
    while (last < width.size() && used + 2 + width[last] <= max_columns) used += 2 + width[last++];
    blocks.emplace_back(c, last);
    c = last;
  }
  if (blocks.empty()) blocks.emplace_back(1, 1);
  return blocks;
}

}  // namespace

std::vector<std::size_t> Table::textWidths(bool units_below) const {
  std::vector<std::size_t> width(columns_.size());
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    const Column& col = columns_[c];
    width[c] = units_below ? std::max(displayWidth(col.header), col.unit.empty() ? 0 : displayWidth(col.unit) + 2)
                           : displayWidth(headerText(c));
    for (std::size_t r = 0; r < rows_.size(); ++r) width[c] = std::max(width[c], displayWidth(cellText(r, c)));
  }
  return width;
}

void Table::textBlock(std::ostream& o, const std::vector<std::size_t>& cols, const TextLayout& layout) const {
  auto numeric = [&](std::size_t c) { return !rows_.empty() && std::holds_alternative<double>(rows_[0][c]); };
  const std::vector<std::size_t>& width = layout.width;
  std::size_t offset = 0;  // where the last column starts
  for (std::size_t k = 0; k + 1 < cols.size(); ++k) offset += width[cols[k]] + 2;
  auto line = [&](auto cellOf) {
    std::string text;
    for (std::size_t k = 0; k < cols.size(); ++k) {
      const std::size_t c = cols[k];
      const bool last = k + 1 == cols.size();
      const std::string s = last && layout.wrap_last ? wrapText(cellOf(c), layout.wrap_last) : cellOf(c);
      if (k) text += "  ";
      if (last && !numeric(c)) {  // wrapped lines start under the column
        for (char ch : s) text += ch == '\n' ? "\n" + std::string(offset, ' ') : std::string(1, ch);
      } else {
        const std::string pad(width[c] - displayWidth(s), ' ');
        text += numeric(c) ? pad + s : s + pad;
      }
    }
    o << text.substr(0, text.find_last_not_of(' ') + 1) << "\n";  // no trailing blanks
  };
  const bool any_unit = std::any_of(cols.begin(), cols.end(), [&](std::size_t c) { return !columns_[c].unit.empty(); });
  if (layout.units_below) {
    line([&](std::size_t c) { return columns_[c].header; });
    if (any_unit)
      line([&](std::size_t c) { return columns_[c].unit.empty() ? std::string() : "[" + columns_[c].unit + "]"; });
  } else {
    line([&](std::size_t c) { return headerText(c); });
  }
  const std::size_t last_width = layout.wrap_last ? layout.wrap_last : width[cols.back()];
  o << std::string(offset + last_width, '-') << "\n";
  for (std::size_t r = 0; r < rows_.size(); ++r) line([&](std::size_t c) { return cellText(r, c); });
}

Table::TextLayout Table::textLayout(std::size_t max_columns) const {
  // Narrowest a wrapped last text column may be (narrower, the table is cut into blocks instead).
  constexpr std::size_t kMinWrappedColumn = 24;
  TextLayout layout;
  for (const bool below : {false, true}) {  // units on the header line, then on a line of their own
    layout.units_below = below;
    layout.width = textWidths(below);
    std::size_t total = 0;
    for (std::size_t c = 0; c < layout.width.size(); ++c) total += layout.width[c] + (c ? 2 : 0);
    if (total <= max_columns) return layout;
    const std::size_t last = columns_.size() - 1;
    const std::size_t before_last = total - layout.width[last];  // with the gap before the last column
    const bool text_last = last > 0 && !(!rows_.empty() && std::holds_alternative<double>(rows_[0][last]));
    const std::size_t header_last = displayWidth(below ? columns_[last].header : headerText(last));
    if (below && text_last && before_last + std::max(kMinWrappedColumn, header_last) <= max_columns) {
      layout.wrap_last = max_columns - before_last;  // the last (text) column word-wrapped
      return layout;
    }
  }
  layout.blocks = columnBlocks(layout.width, max_columns);
  return layout;
}

std::string Table::toText(std::size_t max_columns) const {
  std::ostringstream o;
  if (!title_.empty()) o << wrapText(title_, max_columns, "  ") << "\n";
  if (columns_.empty()) return o.str();
  const TextLayout layout = textLayout(max_columns);
  if (layout.blocks.empty()) {
    std::vector<std::size_t> all(columns_.size());
    for (std::size_t c = 0; c < all.size(); ++c) all[c] = c;
    textBlock(o, all, layout);
  }
  for (std::size_t b = 0; b < layout.blocks.size(); ++b) {
    std::vector<std::size_t> cols{0};
    for (std::size_t c = layout.blocks[b].first; c < layout.blocks[b].second; ++c) cols.push_back(c);
    if (b) o << "\n";
    textBlock(o, cols, layout);
  }
  for (const auto& n : notes_) o << "  " << wrapText(n, max_columns - 2, "    ") << "\n";
  return o.str();
}

namespace {

// The symbols armcal's own headers and messages use, spelt in ASCII for CSV readers that assume a
// legacy code page (Excel on Windows opens a UTF-8 CSV without a BOM as cp1252).
constexpr std::pair<const char*, const char*> kAsciiSpelling[] = {
    {"σ", "sigma"}, {"Δ", "d"}, {"θ", "theta"}, {"α", "alpha"}, {"β", "beta"}, {"γ", "gamma"},
    {"−", "-"},     {"–", "-"}, {"—", "-"},     {"→", "->"},    {"≥", ">="},   {"≤", "<="},
    {"±", "+/-"},   {"×", "x"}, {"·", "*"},     {"°", " deg"},  {"²", "^2"},   {"³", "^3"},
    {"µ", "u"},     {"μ", "u"}, {"≈", "~"},     {"…", "..."}};

std::string asciiSpelling(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    bool replaced = false;
    if (static_cast<unsigned char>(s[i]) >= 0x80) {
      for (const auto& [u, a] : kAsciiSpelling) {
        const std::size_t n = std::char_traits<char>::length(u);
        if (s.compare(i, n, u) == 0) {
          out += a;
          i += n;
          replaced = true;
          break;
        }
      }
    }
    if (!replaced) out += s[i++];
  }
  return out;
}

bool isAscii(const std::string& s) {
  return std::all_of(s.begin(), s.end(), [](char c) { return static_cast<unsigned char>(c) < 0x80; });
}

}  // namespace

std::string Table::toCsv() const {
  std::ostringstream o;
  for (std::size_t c = 0; c < columns_.size(); ++c) o << (c ? "," : "") << csvQuote(asciiSpelling(headerText(c)));
  o << "\n";
  for (const auto& row : rows_) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c) o << ",";
      if (std::holds_alternative<double>(row[c])) {
        o << fullNumber(std::get<double>(row[c]));
      } else if (std::holds_alternative<std::string>(row[c])) {
        o << csvQuote(asciiSpelling(std::get<std::string>(row[c])));
      }
    }
    o << "\n";
  }
  // What is still not ASCII is the user's own text (file names, sample names): then a UTF-8 BOM,
  // which Excel needs to read it and other CSV readers skip (pandas, LibreOffice, utf-8-sig).
  const std::string text = o.str();
  return isAscii(text) ? text : "\xEF\xBB\xBF" + text;
}

std::string Table::toMarkdown() const {
  std::ostringstream o;
  if (!title_.empty()) o << "**" << title_ << "**\n\n";
  o << "|";
  for (std::size_t c = 0; c < columns_.size(); ++c) o << " " << headerText(c) << " |";
  o << "\n|";
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    const bool numeric = !rows_.empty() && std::holds_alternative<double>(rows_[0][c]);
    o << (numeric ? "---:|" : "---|");
  }
  o << "\n";
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    o << "|";
    for (std::size_t c = 0; c < columns_.size(); ++c) o << " " << cellText(r, c) << " |";
    o << "\n";
  }
  for (const auto& n : notes_) o << "\n" << n << "\n";
  return o.str();
}

std::string Table::toHtml() const {
  std::ostringstream o;
  o << "<table>";
  if (!title_.empty()) o << "<caption>" << escapeMarkup(title_) << "</caption>";
  o << "<thead><tr>";
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    const bool numeric = !rows_.empty() && std::holds_alternative<double>(rows_[0][c]);  // as toText
    o << (numeric ? "<th class=\"num\">" : "<th>") << escapeMarkup(headerText(c)) << "</th>";
  }
  o << "</tr></thead><tbody>";
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    o << "<tr>";
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      const bool numeric = std::holds_alternative<double>(rows_[r][c]);
      o << (numeric ? "<td class=\"num\">" : "<td>") << escapeMarkup(cellText(r, c)) << "</td>";
    }
    o << "</tr>";
  }
  o << "</tbody></table>";
  for (const auto& n : notes_) o << "<p class=\"note\">" << escapeMarkup(n) << "</p>";
  return o.str();
}

nlohmann::json Table::toJson() const {
  nlohmann::json j;
  j["title"] = title_;
  j["columns"] = nlohmann::json::array();
  for (const auto& c : columns_) j["columns"].push_back({{"header", c.header}, {"unit", c.unit}});
  j["rows"] = nlohmann::json::array();
  for (const auto& row : rows_) {
    nlohmann::json jr = nlohmann::json::array();
    for (const auto& cell : row) {
      if (std::holds_alternative<double>(cell)) {
        const double v = std::get<double>(cell);
        jr.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr));
      } else if (std::holds_alternative<std::string>(cell)) {
        jr.push_back(std::get<std::string>(cell));
      } else {
        jr.push_back(nullptr);
      }
    }
    j["rows"].push_back(jr);
  }
  if (!notes_.empty()) j["notes"] = notes_;
  return j;
}

}  // namespace armcal
