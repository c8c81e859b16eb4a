// armcal/report/table.hpp — one table, many renderings: terminal text, CSV, Markdown, JSON.
//
// Every table armcal prints (the paper's Tables 1–5, calibration summaries, identification results)
// is built once as a Table and rendered to the terminal, to CSV for other tools, to Markdown and
// HTML for the report, and to a worksheet of the .xlsx workbook.
//
//   armcal::Table t("Camera intrinsics");
//   t.addColumn("parameter").addColumn("estimate", "px", 3).addColumn("truth", "px", 3);
//   t.addRow({"fx", 7566.2, 7567.0});
//   std::cout << t.toText();
//   armcal::writeTextAtomically("intrinsics.csv", t.toCsv(), armcal::Overwrite::kAllow);
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <variant>
#include <vector>

namespace armcal {

/// A table cell: text, a number (rendered with the column's precision), or empty.
using Cell = std::variant<std::monostate, std::string, double>;

/// A column: header, unit (shown as "header [unit]"), decimals for numbers (-1 = %g style).
struct Column {
  std::string header;
  std::string unit;
  int precision = -1;
};

/// A titled table of rows of cells; numbers keep full precision in CSV/JSON.
class Table {
 public:
  explicit Table(std::string title = {}) : title_(std::move(title)) {}

  /// Adds a column; returns *this for chaining.
  Table& addColumn(const std::string& header, const std::string& unit = {}, int precision = -1);
  /// Adds a row; throws std::invalid_argument when its size differs from the column count.
  Table& addRow(std::vector<Cell> row);
  /// Adds a free-text note printed under the table.
  Table& addNote(const std::string& note);

  const std::string& title() const { return title_; }
  const std::vector<Column>& columns() const { return columns_; }
  const std::vector<std::vector<Cell>>& rows() const { return rows_; }
  const std::vector<std::string>& notes() const { return notes_; }

  /// Header text of column `i`, with its unit in brackets.
  std::string headerText(std::size_t i) const;
  /// A cell as displayed (numbers at the column's precision; empty cells as "").
  std::string cellText(std::size_t row, std::size_t col) const;

  /// Aligned plain text for a terminal (title, header, rule, rows, notes).
  std::string toText() const;
  /// RFC 4180 CSV: one header line, numbers at full precision (17 significant digits). armcal's
  /// symbols are spelt in ASCII (σ → sigma, Δ → d, θ → theta, − → -, → → ->, ≥ → >=, ...) so that
  /// Excel on Windows reads the file; text that is still not ASCII (the user's file names) makes the
  /// file start with a UTF-8 byte-order mark.
  std::string toCsv() const;
  /// GitHub-flavoured Markdown table with the title as a heading.
  std::string toMarkdown() const;
  /// HTML <table> (escaped), with the title as <caption>; numeric cells and the headers of numeric
  /// columns (first row holds a number) carry class="num" for right alignment.
  std::string toHtml() const;
  /// {"title", "columns": [{"header","unit"}], "rows": [[...]]}, numbers at full precision.
  nlohmann::json toJson() const;

 private:
  std::string title_;
  std::vector<Column> columns_;
  std::vector<std::vector<Cell>> rows_;
  std::vector<std::string> notes_;
};

/// Escapes &, <, >, " for HTML.
std::string htmlEscape(const std::string& s);

}  // namespace armcal
