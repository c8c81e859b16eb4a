// armcal/core/plausibility.hpp — results that converged but cannot be right.
//
// A solver can converge on garbage: two swapped images make an identification fit at hundreds of
// pixels, a map file whose marker size is half the printed one puts the camera at half its
// distance. Such results fail a plausibility gate instead of being written as if they were good:
// the library throws ImplausibleError (CLI exit 7) with a message that names the suspects (samples,
// markers) and the likely cause, e.g.
//
//   identification: fit RMS 314 px is 1570x the corner noise (0.2 px); samples s07, s12 carry 92 %
//   of the squared residual: swapped images or wrong joint readings?
#pragma once

#include <string>

#include "armcal/core/error.hpp"

namespace armcal {

/// Exit code of a result that fails a plausibility gate (docs/cli.md).
constexpr int kExitImplausible = 7;

/// A result that fails a plausibility gate; the message names the suspects and the likely cause.
class ImplausibleError : public Error {
 public:
  /// @param message names the suspect samples / files and the likely cause.
  explicit ImplausibleError(const std::string& message) : Error(message, static_cast<ExitCode>(kExitImplausible)) {}
};

}  // namespace armcal
