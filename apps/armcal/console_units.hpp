// The console units of a command (docs/cli.md): radians unless --deg, metres unless --mm, whatever
// units the command's files keep.
#pragma once

#include <CLI/CLI.hpp>

#include "armcal/report/display_units.hpp"

namespace armcal::cli {

/// The values of --deg and --mm.
struct ConsoleUnitFlags {
  bool deg = false;  ///< --deg: printed angles in degrees.
  bool mm = false;   ///< --mm: printed lengths in millimetres.
  /// The units the console shows.
  DisplayUnits units() const {
    return {mm ? LengthUnit::kMm : LengthUnit::kM, deg ? AngleUnit::kDeg : AngleUnit::kRad};
  }
};

/// Adds --deg and --mm (printed units only; the files keep theirs) to `app`.
inline void addConsoleUnitFlags(CLI::App& app, ConsoleUnitFlags& flags) {
  app.add_flag("--deg", flags.deg, "Printed angles in degrees (default radians; the files keep their units)");
  app.add_flag("--mm", flags.mm, "Printed lengths in millimetres (default metres; the files keep their units)");
}

}  // namespace armcal::cli
