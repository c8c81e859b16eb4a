// MarkerMapTexture: exact reflectance of a printed marker map.
#include "armcal/markers/marker_map_texture.hpp"

#include <algorithm>
#include <cmath>

#include "armcal/core/error.hpp"
#include "armcal/markers/dictionary.hpp"

namespace armcal {

MarkerMapTexture::MarkerMapTexture(const MarkerMap& map, double margin) {
  build(map);
  if (margin < 0) {
    margin = 0;
    for (std::size_t i = 0; i < map.markers.size(); ++i) margin = std::max(margin, map.cellSize(i));
  }
  const Eigen::AlignedBox2d box = map.extent();
  sheet_ = {box.min().x() - margin, box.min().y() - margin, box.max().x() + margin, box.max().y() + margin};
}

MarkerMapTexture::MarkerMapTexture(const MarkerMap& map, const PlaneBounds& sheet) : sheet_(sheet) {
  if (!(sheet.max_x > sheet.min_x) || !(sheet.max_y > sheet.min_y)) {
    throw InputError("marker map texture: the sheet rectangle is empty");
  }
  build(map);
}

PlaneBounds MarkerMapTexture::sheetBounds(double width, double height) {
  return {-width / 2, -height / 2, width / 2, height / 2};
}

void MarkerMapTexture::build(const MarkerMap& map) {
  map.validate("marker map '" + map.name + "'");
  for (const auto& m : map.markers) {
    if (m.sheet >= 0) {
      throw InputError("marker map '" + map.name + "': marker " + std::to_string(m.id) +
                       " is on a sheet of a 3-D map; a texture is one flat sheet (use MarkerMap::sheetMap)");
    }
  }
  const int n = map.dictionary->markerSize;
  for (std::size_t i = 0; i < map.markers.size(); ++i) {
    const MarkerPlacement& m = map.markers[i];
    Square sq;
    sq.cx = m.x;
    sq.cy = m.y;
    sq.cos_r = std::cos(m.rotation);
    sq.sin_r = std::sin(m.rotation);
    sq.half = m.size / 2;
    sq.cells = n + 2;
    sq.cell = m.size / sq.cells;
    const double reach = sq.half * (std::abs(sq.cos_r) + std::abs(sq.sin_r));
    sq.min_x = m.x - reach;
    sq.max_x = m.x + reach;
    sq.min_y = m.y - reach;
    sq.max_y = m.y + reach;
    sq.black.assign(static_cast<std::size_t>(sq.cells * sq.cells), 1);
    const cv::Mat bits = markerBits(*map.dictionary, m.id);
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) sq.black[(r + 1) * sq.cells + (c + 1)] = bits.at<uchar>(r, c) ? 0 : 1;
    }
    squares_.push_back(std::move(sq));
  }
  // Bucket side: about one marker, so each bucket holds a handful of squares.
  double min_x = 1e300, min_y = 1e300, max_x = -1e300, max_y = -1e300, side = 0;
  for (const Square& q : squares_) {
    min_x = std::min(min_x, q.min_x);
    min_y = std::min(min_y, q.min_y);
    max_x = std::max(max_x, q.max_x);
    max_y = std::max(max_y, q.max_y);
    side = std::max(side, q.max_x - q.min_x);
  }
  grid_x0_ = min_x;
  grid_y0_ = min_y;
  grid_inv_ = 1.0 / side;
  grid_nx_ = std::max(1, static_cast<int>(std::ceil((max_x - min_x) * grid_inv_)));
  grid_ny_ = std::max(1, static_cast<int>(std::ceil((max_y - min_y) * grid_inv_)));
  buckets_.assign(static_cast<std::size_t>(grid_nx_ * grid_ny_), {});
  for (std::size_t i = 0; i < squares_.size(); ++i) {
    const Square& q = squares_[i];
    const int i0 = std::clamp(static_cast<int>(std::floor((q.min_x - grid_x0_) * grid_inv_)), 0, grid_nx_ - 1);
    const int i1 = std::clamp(static_cast<int>(std::floor((q.max_x - grid_x0_) * grid_inv_)), 0, grid_nx_ - 1);
    const int j0 = std::clamp(static_cast<int>(std::floor((q.min_y - grid_y0_) * grid_inv_)), 0, grid_ny_ - 1);
    const int j1 = std::clamp(static_cast<int>(std::floor((q.max_y - grid_y0_) * grid_inv_)), 0, grid_ny_ - 1);
    for (int j = j0; j <= j1; ++j) {
      for (int k = i0; k <= i1; ++k)
        buckets_[static_cast<std::size_t>(j * grid_nx_ + k)].push_back(static_cast<int>(i));
    }
  }
}

int MarkerMapTexture::markerAt(double x, double y) const {
  const double gx = (x - grid_x0_) * grid_inv_, gy = (y - grid_y0_) * grid_inv_;
  if (!(gx >= 0 && gy >= 0 && gx <= grid_nx_ && gy <= grid_ny_)) return -1;  // also rejects NaN
  const int bi = std::min(static_cast<int>(gx), grid_nx_ - 1), bj = std::min(static_cast<int>(gy), grid_ny_ - 1);
  for (const int i : buckets_[static_cast<std::size_t>(bj * grid_nx_ + bi)]) {
    const Square& s = squares_[static_cast<std::size_t>(i)];
    if (x < s.min_x || x > s.max_x || y < s.min_y || y > s.max_y) continue;
    const double dx = x - s.cx, dy = y - s.cy;
    const double mx = s.cos_r * dx + s.sin_r * dy;  // marker frame: Rz(-ψ)·(p - c)
    const double my = -s.sin_r * dx + s.cos_r * dy;
    if (mx >= -s.half && mx < s.half && my > -s.half && my <= s.half) return i;
  }
  return -1;
}

double MarkerMapTexture::reflectance(double x, double y) const {
  const int i = markerAt(x, y);
  if (i < 0) return 1.0;
  const Square& s = squares_[static_cast<std::size_t>(i)];
  const double dx = x - s.cx, dy = y - s.cy;
  const double mx = s.cos_r * dx + s.sin_r * dy;
  const double my = -s.sin_r * dx + s.cos_r * dy;
  const int c = std::clamp(static_cast<int>(std::floor((mx + s.half) / s.cell)), 0, s.cells - 1);
  const int r = std::clamp(static_cast<int>(std::floor((s.half - my) / s.cell)), 0, s.cells - 1);
  return s.black[static_cast<std::size_t>(r * s.cells + c)] ? 0.0 : 1.0;
}

}  // namespace armcal
