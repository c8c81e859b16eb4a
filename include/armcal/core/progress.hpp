// armcal/core/progress.hpp — how long-running library calls report progress without printing.
//
// Library functions that take time accept a ProgressCallback; the CLI passes one that draws a
// progress line on stderr. The callback may be empty.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

namespace armcal {

/// Called as work advances: `done` of `total` items finished; `what` names the current item
/// (e.g. an image file). May be called from worker threads, but never concurrently.
using ProgressCallback = std::function<void(std::size_t done, std::size_t total, const std::string& what)>;

}  // namespace armcal
