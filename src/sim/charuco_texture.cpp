#include "armcal/sim/charuco_texture.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "armcal/core/error.hpp"

namespace armcal {

CharucoTexture::CharucoTexture(int squares_x, int squares_y, double square, double marker,
                               cv::Ptr<cv::aruco::Dictionary> dictionary, double margin)
    : squares_x_(squares_x), squares_y_(squares_y), square_(square), margin_(margin) {
  if (squares_x < 2 || squares_y < 2) throw InputError("charuco: need at least 2x2 squares");
  if (!(square > 0) || !(marker > 0) || !(marker < square)) {
    throw InputError("charuco: need 0 < marker < square, got marker " + std::to_string(marker) + " m, square " +
                     std::to_string(square) + " m");
  }
  if (!(margin >= 0)) throw InputError("charuco: margin must be zero or positive");
  if (!dictionary) throw InputError("charuco: no dictionary");
  board_ = cv::aruco::CharucoBoard::create(squares_x, squares_y, static_cast<float>(square), static_cast<float>(marker),
                                           dictionary);
  // The squares' extent in the board frame: the bounding box of the markers grown to whole squares
  // (OpenCV places square (0, 0) at the frame origin; derive it rather than assume it).
  double mn_x = 1e300, mn_y = 1e300;
  for (const auto& c4 : board_->objPoints)
    for (const auto& p : c4) {
      mn_x = std::min(mn_x, static_cast<double>(p.x));
      mn_y = std::min(mn_y, static_cast<double>(p.y));
    }
  const double inset = 0.5 * (square - marker);
  x0_ = std::round((mn_x - inset) / square) * square;
  y0_ = std::round((mn_y - inset) / square) * square;
  white_.assign(static_cast<std::size_t>(squares_x * squares_y), 0);
  marker_of_square_.assign(white_.size(), -1);
  const int cells = dictionary->markerSize + 2;
  for (std::size_t m = 0; m < board_->objPoints.size(); ++m) {
    const auto& c = board_->objPoints[m];
    Marker mk;
    mk.x0 = c[0].x;
    mk.y0 = c[0].y;
    mk.ux = (c[1].x - c[0].x) / cells;
    mk.uy = (c[1].y - c[0].y) / cells;
    mk.vx = (c[3].x - c[0].x) / cells;
    mk.vy = (c[3].y - c[0].y) / cells;
    mk.min_x = mk.min_y = 1e300;
    mk.max_x = mk.max_y = -1e300;
    double cx = 0, cy = 0;
    for (const auto& p : c) {
      mk.min_x = std::min(mk.min_x, double(p.x));
      mk.max_x = std::max(mk.max_x, double(p.x));
      mk.min_y = std::min(mk.min_y, double(p.y));
      mk.max_y = std::max(mk.max_y, double(p.y));
      cx += p.x / 4.0;
      cy += p.y / 4.0;
    }
    cv::Mat img;
    cv::aruco::drawMarker(dictionary, board_->ids[m], cells, img, 1);
    mk.cells = img;
    const int sx = static_cast<int>(std::floor((cx - x0_) / square)),
              sy = static_cast<int>(std::floor((cy - y0_) / square));
    if (sx >= 0 && sy >= 0 && sx < squares_x && sy < squares_y) {
      white_[static_cast<std::size_t>(sy * squares_x + sx)] = 1;
      marker_of_square_[static_cast<std::size_t>(sy * squares_x + sx)] = static_cast<int>(markers_.size());
    }
    markers_.push_back(mk);
  }
}

double CharucoTexture::reflectance(double x, double y) const {
  const double fx = (x - x0_) / square_, fy = (y - y0_) / square_;
  const int sx = static_cast<int>(std::floor(fx)), sy = static_cast<int>(std::floor(fy));
  if (sx < 0 || sy < 0 || sx >= squares_x_ || sy >= squares_y_) return 1.0;  // margin
  const std::size_t s = static_cast<std::size_t>(sy * squares_x_ + sx);
  if (!white_[s]) return 0.0;
  const int m = marker_of_square_[s];
  if (m < 0) return 1.0;
  const Marker& mk = markers_[static_cast<std::size_t>(m)];
  if (x < mk.min_x || x > mk.max_x || y < mk.min_y || y > mk.max_y) return 1.0;
  // Solve (x, y) = corner0 + a·u + b·v for the cell coordinates (a, b).
  const double dx = x - mk.x0, dy = y - mk.y0;
  const double det = mk.ux * mk.vy - mk.uy * mk.vx;
  const double a = (dx * mk.vy - dy * mk.vx) / det, b = (mk.ux * dy - mk.uy * dx) / det;
  const int col = static_cast<int>(std::floor(a)), row = static_cast<int>(std::floor(b));
  if (col < 0 || row < 0 || col >= mk.cells.cols || row >= mk.cells.rows) return 1.0;
  return mk.cells(row, col) > 127 ? 1.0 : 0.0;
}

PlaneBounds CharucoTexture::bounds() const {
  return {x0_ - margin_, y0_ - margin_, x0_ + squares_x_ * square_ + margin_, y0_ + squares_y_ * square_ + margin_};
}

std::vector<Eigen::Vector3d> CharucoTexture::corners() const {
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : board_->chessboardCorners) out.emplace_back(p.x, p.y, p.z);
  return out;
}

}  // namespace armcal
