#include "armcal/report/table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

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

std::string Table::toText() const {
  std::vector<std::size_t> width(columns_.size());
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    width[c] = headerText(c).size();
    for (std::size_t r = 0; r < rows_.size(); ++r) width[c] = std::max(width[c], cellText(r, c).size());
  }
  std::ostringstream o;
  if (!title_.empty()) o << title_ << "\n";
  auto line = [&](auto cellOf) {
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      const std::string s = cellOf(c);
      const bool numeric_col = !rows_.empty() && std::holds_alternative<double>(rows_[0][c]);
      if (c) o << "  ";
      if (numeric_col) {
        o << std::string(width[c] - s.size(), ' ') << s;
      } else {
        o << s << std::string(width[c] - s.size(), ' ');
      }
    }
    o << "\n";
  };
  line([&](std::size_t c) { return headerText(c); });
  std::size_t total = 0;
  for (std::size_t c = 0; c < width.size(); ++c) total += width[c] + (c ? 2 : 0);
  o << std::string(total, '-') << "\n";
  for (std::size_t r = 0; r < rows_.size(); ++r) line([&](std::size_t c) { return cellText(r, c); });
  for (const auto& n : notes_) o << "  " << n << "\n";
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

std::string htmlEscape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char ch : s) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += ch;
    }
  }
  return out;
}

std::string Table::toHtml() const {
  std::ostringstream o;
  o << "<table>";
  if (!title_.empty()) o << "<caption>" << htmlEscape(title_) << "</caption>";
  o << "<thead><tr>";
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    const bool numeric = !rows_.empty() && std::holds_alternative<double>(rows_[0][c]);  // as toText
    o << (numeric ? "<th class=\"num\">" : "<th>") << htmlEscape(headerText(c)) << "</th>";
  }
  o << "</tr></thead><tbody>";
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    o << "<tr>";
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      const bool numeric = std::holds_alternative<double>(rows_[r][c]);
      o << (numeric ? "<td class=\"num\">" : "<td>") << htmlEscape(cellText(r, c)) << "</td>";
    }
    o << "</tr>";
  }
  o << "</tbody></table>";
  for (const auto& n : notes_) o << "<p class=\"note\">" << htmlEscape(n) << "</p>";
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
