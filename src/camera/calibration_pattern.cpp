#include "armcal/camera/calibration_pattern.hpp"

#include <cmath>
#include <sstream>

#include "armcal/core/error.hpp"

namespace armcal {

CalibrationPattern CalibrationPattern::chessboard(int cols, int rows, double square) {
  CalibrationPattern p;
  p.kind = PatternKind::kChessboard;
  p.cols = cols;
  p.rows = rows;
  p.square = square;
  return p;
}

CalibrationPattern CalibrationPattern::charuco(int squares_x, int squares_y, double square, double marker,
                                               cv::Ptr<cv::aruco::Dictionary> dictionary,
                                               const std::string& dictionary_name) {
  CalibrationPattern p;
  p.kind = PatternKind::kCharuco;
  p.squares_x = squares_x;
  p.squares_y = squares_y;
  p.square = square;
  p.marker = marker;
  p.dictionary = std::move(dictionary);
  p.dictionary_name = dictionary_name;
  return p;
}

void CalibrationPattern::validate(const std::string& where) const {
  auto num = [](double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  };
  // The command-line option, or the field of a target spec / dataset file.
  auto name = [&](const char* option, const char* field) {
    return where.empty() ? std::string(option) : where + ": field '" + field + "'";
  };
  if (!(square > 0) || !std::isfinite(square)) {
    throw InputError(name("--square", "square") + ": the square size must be positive (metres), got " + num(square));
  }
  if (kind == PatternKind::kChessboard) {
    if (cols < 2 || rows < 2) {
      throw InputError(name("--cols/--rows", "cols/rows") + ": a chessboard needs at least 2x2 inner corners, got " +
                       std::to_string(cols) + "x" + std::to_string(rows));
    }
    return;
  }
  if (squares_x < 2 || squares_y < 2) {
    throw InputError(name("--squares-x/--squares-y", "squares_x/squares_y") +
                     ": a ChArUco board needs at least 2x2 squares, got " + std::to_string(squares_x) + "x" +
                     std::to_string(squares_y));
  }
  if (!(marker > 0) || !std::isfinite(marker)) {
    throw InputError(name("--marker", "marker") + ": the marker size must be positive (metres), got " + num(marker));
  }
  if (marker >= square) {
    throw InputError(name("--marker", "marker") + ": the marker (" + num(marker) +
                     " m) must be smaller than the square (" + num(square) + " m)");
  }
  if (!dictionary) throw InputError(name("--dictionary", "dictionary") + ": no dictionary given");
  const int needed = (squares_x * squares_y) / 2;
  if (dictionary->bytesList.rows < needed) {
    throw InputError(name("--dictionary", "dictionary") + ": " + dictionary_name + " has " +
                     std::to_string(dictionary->bytesList.rows) + " markers, the board needs " +
                     std::to_string(needed));
  }
}

std::vector<cv::Point3f> CalibrationPattern::chessboardPoints() const {
  std::vector<cv::Point3f> out;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      out.emplace_back(static_cast<float>(c * square), static_cast<float>(r * square), 0.f);
  return out;
}

cv::Ptr<cv::aruco::CharucoBoard> CalibrationPattern::charucoBoard() const {
  return cv::aruco::CharucoBoard::create(squares_x, squares_y, static_cast<float>(square), static_cast<float>(marker),
                                         dictionary);
}

int CalibrationPattern::cornerCount() const {
  return kind == PatternKind::kChessboard ? cols * rows : (squares_x - 1) * (squares_y - 1);
}

std::string CalibrationPattern::describe() const {
  std::ostringstream s;
  if (kind == PatternKind::kChessboard) {
    s << "chessboard " << cols << "x" << rows << " inner corners, square " << square << " m";
  } else {
    s << "ChArUco " << squares_x << "x" << squares_y << " squares, square " << square << " m, marker " << marker
      << " m, " << dictionary_name;
  }
  return s.str();
}

}  // namespace armcal
