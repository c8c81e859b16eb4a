// armcal/report/figure_row.hpp — several Figures side by side on one page (SVG or PNG).
//
// Panels that belong together — the same arm in several configurations, drawn at one scale — are
// one picture: the Figures left to right, each at its own size, under an optional title line and
// over an optional footer line (e.g. the view and the colour key), each panel in a light frame.
// Drawn with the Figures' own renderer, so every panel looks as it does alone.
//
//   armcal::plot::writeFigureRow("arm.png", {up, down}, "PhantomX Reactor", "x red, y green, z blue",
//                                armcal::Overwrite::kRefuse);
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "armcal/core/atomic_file.hpp"
#include "armcal/report/plot.hpp"

namespace armcal::plot {

/// Writes `panels` side by side to `path` atomically, as SVG (1 unit = 1 CSS px) or PNG (1 px per
/// CSS px) by the extension; `title` and `footer` are optional lines above and below. Throws
/// InputError for another extension or no panel, Error when cairo cannot write.
void writeFigureRow(const std::filesystem::path& path, const std::vector<Figure>& panels, const std::string& title,
                    const std::string& footer, Overwrite policy);

}  // namespace armcal::plot
