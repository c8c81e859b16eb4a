// Boards named by their fields (calibration/pattern_spec.hpp): the spec strings of `armcal simulate
// --target` and the fields of a dataset's `target:` — read, written back exactly, and every kind of
// bad spec refused naming where and the field.
#include <gtest/gtest.h>

#include "armcal/calibration/pattern_spec.hpp"
#include "armcal/core/error.hpp"

namespace armcal {
namespace {

std::string refusal(const std::string& spec) {
  try {
    parsePatternSpec(spec, "--target");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << spec << " was accepted";
  return {};
}

TEST(PatternSpec, ReadsBothKindsAndWritesThemBackExactly) {
  const CalibrationPattern c = parsePatternSpec("chessboard:cols=9,rows=6,square=0.025", "--target");
  EXPECT_EQ(c.kind, PatternKind::kChessboard);
  EXPECT_EQ(c.cols, 9);
  EXPECT_EQ(c.rows, 6);
  EXPECT_EQ(c.square, 0.025);
  EXPECT_EQ(patternSpec(c), "chessboard:cols=9,rows=6,square=0.025");
  // Fields in any order; the dictionary by OpenCV's name.
  const CalibrationPattern b =
      parsePatternSpec("charuco:dictionary=DICT_5X5_100,square=0.03,marker=0.0225,squares_x=7,squares_y=5", "x");
  EXPECT_EQ(b.kind, PatternKind::kCharuco);
  EXPECT_EQ(b.squares_x, 7);
  EXPECT_EQ(b.squares_y, 5);
  EXPECT_EQ(b.marker, 0.0225);
  EXPECT_EQ(b.dictionary_name, "DICT_5X5_100");
  ASSERT_TRUE(b.dictionary);
  EXPECT_EQ(b.dictionary->bytesList.rows, 100);
  const CalibrationPattern again = parsePatternSpec(patternSpec(b), "x");
  EXPECT_EQ(patternSpec(again), patternSpec(b));
  EXPECT_EQ(again.square, b.square);
  EXPECT_EQ(again.marker, b.marker);
  // A size that needs all 17 digits survives the round trip.
  const CalibrationPattern odd = parsePatternSpec("chessboard:cols=5,rows=4,square=0.1", "x");
  CalibrationPattern third = odd;
  third.square = 1.0 / 3.0;
  EXPECT_EQ(parsePatternSpec(patternSpec(third), "x").square, third.square);
}

TEST(PatternSpec, FieldsAreTheSameVocabulary) {
  const PatternFields f = {{"type", "charuco"}, {"squares_x", "5"}, {"squares_y", "7"},
                           {"square", "0.04"},  {"marker", "0.02"}, {"dictionary", "DICT_6X6_250"}};
  const CalibrationPattern b = patternFromFields(f, "ds/dataset.yaml: target");
  EXPECT_EQ(patternFields(b), f);
  EXPECT_EQ(b.describe(), "ChArUco 5x7 squares, square 0.04 m, marker 0.02 m, DICT_6X6_250");
}

TEST(PatternSpec, BadSpecsAreRefusedNamingTheField) {
  EXPECT_NE(refusal("charuco").find("expected 'chessboard:cols="), std::string::npos);
  EXPECT_NE(refusal("board:cols=9,rows=6,square=0.02").find("field 'type': expected 'chessboard' or 'charuco'"),
            std::string::npos);
  EXPECT_NE(refusal("chessboard:cols=9,rows=6").find("missing field 'square'"), std::string::npos);
  EXPECT_NE(refusal("chessboard:cols=9,rows=6,square=0.02,marker=0.01").find("unknown field 'marker'"),
            std::string::npos);
  EXPECT_NE(refusal("chessboard:cols=9,cols=8,rows=6,square=0.02").find("field 'cols' given twice"), std::string::npos);
  EXPECT_NE(refusal("chessboard:cols=9.5,rows=6,square=0.02").find("field 'cols': expected an integer, got '9.5'"),
            std::string::npos);
  EXPECT_NE(refusal("chessboard:cols=9,rows=6,square=2cm").find("field 'square': expected a finite number"),
            std::string::npos);
  EXPECT_NE(refusal("chessboard:cols=9,rows=6,square=nan").find("field 'square'"), std::string::npos);
  EXPECT_NE(refusal("chessboard:cols=9,rows=6,square=-0.02").find("field 'square': the square size must be positive"),
            std::string::npos);
  EXPECT_NE(refusal("chessboard:cols=1,rows=6,square=0.02").find("field 'cols/rows'"), std::string::npos);
  EXPECT_NE(refusal("chessboard:cols=9,rows,square=0.02").find("expected name=value, got 'rows'"), std::string::npos);
  EXPECT_NE(refusal("charuco:squares_x=5,squares_y=7,square=0.04,marker=0.04,dictionary=DICT_6X6_250")
                .find("field 'marker': the marker (0.04 m) must be smaller than the square"),
            std::string::npos);
  EXPECT_NE(refusal("charuco:squares_x=5,squares_y=7,square=0.04,marker=0.02,dictionary=DICT_7X7_9")
                .find("field 'dictionary'"),
            std::string::npos);
  EXPECT_NE(refusal("charuco:squares_x=12,squares_y=12,square=0.04,marker=0.02,dictionary=DICT_4X4_50")
                .find("field 'dictionary': DICT_4X4_50 has 50 markers, the board needs 72"),
            std::string::npos);
  // The spec as given is named.
  EXPECT_NE(refusal("chessboard:cols=9,rows=6").find("--target 'chessboard:cols=9,rows=6'"), std::string::npos);
}

}  // namespace
}  // namespace armcal
