#include "armcal/report/table_units.hpp"

#include <algorithm>
#include <cmath>

namespace armcal {

namespace {

/// Metres per `unit`, for the lengths a table may have.
std::optional<double> metresPer(const std::string& unit) {
  if (unit == "m") return 1.0;
  if (unit == "cm") return 0.01;
  if (unit == "mm") return 1.0 / units::kMmPerM;
  return std::nullopt;
}

/// Radians per `unit`, for the angles a table may have.
std::optional<double> radiansPer(const std::string& unit) {
  if (unit == "rad") return 1.0;
  if (unit == "deg") return units::kRadPerDeg;
  return std::nullopt;
}

}  // namespace

std::optional<double> displayFactor(const std::string& unit, const DisplayUnits& units) {
  if (unit == units.lengthName() || unit == units.angleName()) return 1.0;
  if (const auto m = metresPer(unit)) return *m / *metresPer(units.lengthName());
  if (const auto r = radiansPer(unit)) return *r / *radiansPer(units.angleName());
  return std::nullopt;
}

Table tableInUnits(const Table& table, const DisplayUnits& units) {
  Table out(table.title());
  std::vector<double> factor;
  for (const Column& c : table.columns()) {
    const std::optional<double> f = displayFactor(c.unit, units);
    factor.push_back(f.value_or(1.0));
    if (!f || *f == 1.0) {
      out.addColumn(c.header, c.unit, c.precision);
      continue;
    }
    const std::string unit = metresPer(c.unit) ? units.lengthName() : units.angleName();
    const int shift = static_cast<int>(std::lround(-std::log10(*f)));
    out.addColumn(c.header, unit, c.precision < 0 ? c.precision : std::max(0, c.precision + shift));
  }
  for (const auto& row : table.rows()) {
    std::vector<Cell> cells = row;
    for (std::size_t i = 0; i < cells.size() && i < factor.size(); ++i) {
      if (const double* v = std::get_if<double>(&cells[i])) cells[i] = *v * factor[i];
    }
    out.addRow(std::move(cells));
  }
  for (const auto& n : table.notes()) out.addNote(n);
  return out;
}

}  // namespace armcal
