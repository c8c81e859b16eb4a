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

#include <cstddef>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace armcal {

/// Columns of console text armcal keeps to (docs/cli.md, conventions): Table::toText lays out a
/// wider table into blocks of columns, and the writers of console lines wrap their text at it.
inline constexpr std::size_t kConsoleColumns = 120;

/// Columns a UTF-8 string takes on a terminal: its code points (armcal's symbols σ, Δ, ° are one
/// column each), not its bytes.
std::size_t displayWidth(const std::string& s);

/// `text` word-wrapped to lines of at most `width` columns (displayWidth), each line but the first
/// starting with `indent`; a word longer than a line is kept whole. No trailing newline.
std::string wrapText(const std::string& text, std::size_t width, const std::string& indent = {});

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

  /// Aligned plain text for a terminal (title, header, rule, rows, notes) in lines of at most
  /// `max_columns` columns. A wider table is laid out, in this order of preference, with the units
  /// on a header line of their own ("x" over "[mm]"); also with its last column, when that is text
  /// (a status, a reason), word-wrapped in place; or as consecutive blocks of its columns, each
  /// repeating the first column (the row's name). Every cell is there, only laid out differently;
  /// title and notes are word-wrapped. A single cell wider than the limit is printed whole.
  std::string toText(std::size_t max_columns = kConsoleColumns) const;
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
  /// How toText lays the table out in `max_columns`.
  struct TextLayout {
    std::vector<std::size_t> width;  ///< Display width of every column.
    bool units_below = false;        ///< Units on a header line of their own ("[mm]").
    std::size_t wrap_last = 0;       ///< Width the last (text) column is word-wrapped to; 0 = not.
    std::vector<std::pair<std::size_t, std::size_t>> blocks;  ///< Column ranges after column 0; empty = one block.
  };
  TextLayout textLayout(std::size_t max_columns) const;
  /// Display width of every column: header (with its unit, or over its unit) and cells.
  std::vector<std::size_t> textWidths(bool units_below) const;
  /// Header, rule and rows of the columns `cols` (the first is the row's name).
  void textBlock(std::ostream& o, const std::vector<std::size_t>& cols, const TextLayout& layout) const;

  std::string title_;
  std::vector<Column> columns_;
  std::vector<std::vector<Cell>> rows_;
  std::vector<std::string> notes_;
};

}  // namespace armcal
