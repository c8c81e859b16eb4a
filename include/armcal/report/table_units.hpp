// armcal/report/table_units.hpp — a table shown in the console's units.
//
// Some tables keep fixed units in their files (the paper's Tables 1–3 in cm and deg, handeye's
// samples.csv in mm and deg: docs/formats/). On the console every command shows the units of its
// `--deg` / `--mm` choices, SI by default (docs/cli.md). tableInUnits makes the console copy of such
// a table: the same title, rows and text cells, each length column (m, cm, mm) and angle column
// (rad, deg) converted to the chosen units, its header naming them, with as many decimals as keep
// the column's resolution. The file is written from the table itself, so it does not change.
//
//   const armcal::Table t = armcal::validationSummaryTable(v);                    // cm, as the files
//   std::cout << armcal::tableInUnits(t, armcal::DisplayUnits{}).toText();        // m on the console
//   armcal::writeTextAtomically("table3_summary.csv", t.toCsv(), policy);
#pragma once

#include <optional>
#include <string>

#include "armcal/report/display_units.hpp"
#include "armcal/report/table.hpp"

namespace armcal {

/// The factor that turns a value in `unit` into `units`' length or angle unit (1 when `unit` is
/// already theirs), or nullopt when `unit` is neither a length (m, cm, mm) nor an angle (rad, deg).
std::optional<double> displayFactor(const std::string& unit, const DisplayUnits& units);

/// `table` with its length and angle columns in `units` (displayFactor): numbers multiplied by the
/// factor, the unit renamed (units.lengthName() / angleName()), the decimals moved by
/// round(−log10(factor)) (cm with 2 decimals → m with 4, mm with 1; deg with 2 → rad with 4), never
/// below 0; text cells, empty cells, other columns (px, %), title and notes as they are.
Table tableInUnits(const Table& table, const DisplayUnits& units);

}  // namespace armcal
