// armcal/calibration/pattern_spec.hpp — a chessboard or ChArUco board named by its fields.
//
// One vocabulary names a board wherever one is the target of a command: the fields of
// CalibrationPattern under the names `armcal calibrate` gives its options (--cols → cols,
// --squares-x → squares_x, ...), sizes in metres, the dictionary by OpenCV's name (or a dictionary
// file, loadDictionary):
//
//   chessboard: type=chessboard, cols, rows (inner corners), square
//   charuco:    type=charuco, squares_x, squares_y (squares), square, marker, dictionary
//
// as a spec string (`armcal simulate --target`):
//
//   chessboard:cols=9,rows=6,square=0.025
//   charuco:squares_x=5,squares_y=7,square=0.04,marker=0.02,dictionary=DICT_6X6_250
//
// or as the same fields in a YAML mapping (a dataset's `target:`, docs/formats/dataset.md). Every
// field is required, none may repeat, an unknown one is refused; errors name `where` and the field.
//
//   armcal::CalibrationPattern b = armcal::parsePatternSpec("charuco:squares_x=5,...", "--target");
//   std::string spec = armcal::patternSpec(b);   // parses back to the same board
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "armcal/camera/calibration_pattern.hpp"

namespace armcal {

/// A board's fields as (name, value) text pairs, `type` first, in the order of the header comment.
using PatternFields = std::vector<std::pair<std::string, std::string>>;

/// The board the fields name, validated (CalibrationPattern::validate with `where`). Throws
/// InputError naming `where` and the field for a missing, repeated, unknown or malformed field (an
/// integer that is not one, a size that is not a finite number), an unknown type or dictionary.
CalibrationPattern patternFromFields(const PatternFields& fields, const std::string& where);

/// Parses "TYPE:name=value,name=value,..." (see the header comment). Errors as patternFromFields,
/// plus a spec without "TYPE:" or an item without '='.
CalibrationPattern parsePatternSpec(const std::string& spec, const std::string& where);

/// The fields of `pattern` (sizes with the fewest of 15–17 significant digits that read back exactly).
PatternFields patternFields(const CalibrationPattern& pattern);

/// The spec string of `pattern`: parsePatternSpec(patternSpec(p)) is the same board.
std::string patternSpec(const CalibrationPattern& pattern);

}  // namespace armcal
