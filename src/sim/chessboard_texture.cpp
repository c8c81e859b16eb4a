#include "armcal/sim/chessboard_texture.hpp"

#include <cmath>
#include <string>

#include "armcal/core/error.hpp"

namespace armcal {

ChessboardTexture::ChessboardTexture(int cols, int rows, double square, double margin)
    : cols_(cols), rows_(rows), square_(square), margin_(margin) {
  if (cols < 2 || rows < 2) {
    throw InputError("chessboard: need at least 2x2 inner corners, got " + std::to_string(cols) + "x" +
                     std::to_string(rows));
  }
  if (!(square > 0) || !std::isfinite(square)) {
    throw InputError("chessboard: square size must be positive, got " + std::to_string(square) + " m");
  }
  if (!(margin >= 0) || !std::isfinite(margin)) {
    throw InputError("chessboard: margin must be zero or positive, got " + std::to_string(margin) + " m");
  }
}

double ChessboardTexture::reflectance(double x, double y) const {
  const double sx = std::floor(x / square_) + 1;                 // square column, 0 .. cols
  const double sy = std::floor(y / square_) + 1;                 // square row, 0 .. rows
  if (sx < 0 || sy < 0 || sx > cols_ || sy > rows_) return 1.0;  // white margin
  const long parity = static_cast<long>(sx) + static_cast<long>(sy);
  return (parity % 2 == 0) ? 0.0 : 1.0;
}

PlaneBounds ChessboardTexture::bounds() const {
  return {-square_ - margin_, -square_ - margin_, cols_ * square_ + margin_, rows_ * square_ + margin_};
}

std::vector<Eigen::Vector3d> ChessboardTexture::corners() const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(cols_) * rows_);
  for (int r = 0; r < rows_; ++r)
    for (int c = 0; c < cols_; ++c) out.emplace_back(c * square_, r * square_, 0.0);
  return out;
}

}  // namespace armcal
