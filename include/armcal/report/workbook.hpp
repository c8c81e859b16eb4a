// armcal/report/workbook.hpp — every table of a run in one .xlsx workbook (libxlsxwriter).
//
// The paper kept its tables in Excel; armcal writes the same tables as worksheets of one workbook so
// they can be opened, compared and re-plotted without parsing CSV. Each Table becomes a worksheet:
// row 1 holds the table's title, row 2 the bold header ("estimate [px]"), then the rows — numbers as
// numbers (full precision stored, shown with the column's decimals), text as text, non-finite values
// as the text "nan"/"inf" — and the table's notes below. Panes are frozen under the header and
// columns are sized to their content.
//
// Sheet names follow Excel's rules: at most 31 characters, none of : \ / ? * [ ], not starting or
// ending with an apostrophe, not "History", unique ignoring case. `excelSheetName` turns a table title
// into such a name ("Table 2: distances [cm]" → "Table 2 distances (cm)"), adding " (2)", " (3)"…
// to repeats.
//
//   armcal::Workbook wb;
//   wb.add(intrinsics_table).add(distances_table, "Table 2");
//   wb.write("out/report.xlsx", armcal::Overwrite::kRefuse);
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "armcal/core/atomic_file.hpp"
#include "armcal/report/table.hpp"

namespace armcal {

/// A valid, unique Excel worksheet name for `wanted` (see the header comment), given the names
/// already `taken`; an empty `wanted` becomes "Sheet".
std::string excelSheetName(const std::string& wanted, const std::vector<std::string>& taken);

/// An ordered list of tables to be written as the worksheets of one .xlsx file.
class Workbook {
 public:
  /// Adds `table` as a worksheet named `sheet_name` (default: the table's title), sanitised and
  /// made unique. Returns *this.
  Workbook& add(const Table& table, const std::string& sheet_name = {});

  /// The worksheet names, in order, as they will be written.
  const std::vector<std::string>& sheetNames() const { return names_; }
  std::size_t size() const { return tables_.size(); }

  /// Writes the workbook to `path` atomically. Throws InputError when the destination is not
  /// writable or exists under kRefuse, Error when libxlsxwriter fails (its message included).
  void write(const std::filesystem::path& path, Overwrite policy) const;

 private:
  std::vector<Table> tables_;
  std::vector<std::string> names_;
};

}  // namespace armcal
