#include "armcal/capture/image_coverage.hpp"

#include <algorithm>
#include <set>

#include "armcal/core/error.hpp"

namespace armcal {

ImageCoverage::ImageCoverage(cv::Size image, int cols, int rows) : image_(image), cols_(cols), rows_(rows) {
  if (image.width < 1 || image.height < 1) throw InputError("image coverage: the image size must be positive");
  if (cols < 1 || rows < 1) throw InputError("image coverage: the grid needs at least 1x1 cells");
  cells_.assign(static_cast<std::size_t>(cols * rows), false);
}

int ImageCoverage::cellOf(const cv::Point2f& p) const {
  if (!(p.x >= 0 && p.y >= 0 && p.x < image_.width && p.y < image_.height)) return -1;
  const int c = std::min(cols_ - 1, static_cast<int>(p.x * cols_ / image_.width));
  const int r = std::min(rows_ - 1, static_cast<int>(p.y * rows_ / image_.height));
  return r * cols_ + c;
}

int ImageCoverage::newCells(const std::vector<cv::Point2f>& corners) const {
  std::set<int> fresh;
  for (const auto& p : corners) {
    const int k = cellOf(p);
    if (k >= 0 && !cells_[static_cast<std::size_t>(k)]) fresh.insert(k);
  }
  return static_cast<int>(fresh.size());
}

int ImageCoverage::add(const std::vector<cv::Point2f>& corners) {
  int fresh = 0;
  for (const auto& p : corners) {
    const int k = cellOf(p);
    if (k >= 0 && !cells_[static_cast<std::size_t>(k)]) {
      cells_[static_cast<std::size_t>(k)] = true;
      ++fresh;
    }
  }
  return fresh;
}

int ImageCoverage::covered() const { return static_cast<int>(std::count(cells_.begin(), cells_.end(), true)); }

double ImageCoverage::fraction() const { return static_cast<double>(covered()) / cells(); }

bool ImageCoverage::isCovered(int col, int row) const { return cells_.at(static_cast<std::size_t>(row * cols_ + col)); }

std::string ImageCoverage::toText() const {
  std::string s;
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < cols_; ++c) s += isCovered(c, r) ? '#' : '.';
    s += '\n';
  }
  return s;
}

std::string ImageCoverage::uncoveredRegions() const {
  // Name the uncovered cells by the third of the image their centres lie in (top/middle/bottom × left/centre/right).
  static const char* kV[3] = {"top", "middle", "bottom"};
  static const char* kH[3] = {"left", "centre", "right"};
  bool any[3][3] = {};
  for (int r = 0; r < rows_; ++r)
    for (int c = 0; c < cols_; ++c)
      if (!isCovered(c, r))
        any[std::min(2, (2 * r + 1) * 3 / (2 * rows_))][std::min(2, (2 * c + 1) * 3 / (2 * cols_))] = true;
  std::string s;
  for (int v = 0; v < 3; ++v)
    for (int h = 0; h < 3; ++h)
      if (any[v][h]) s += (s.empty() ? "" : ", ") + std::string(kV[v]) + "-" + kH[h];
  return s;
}

bool CoverageStopRule::done(const ImageCoverage& coverage, int views) const {
  return views >= min_views && coverage.fraction() >= min_fraction - 1e-12;
}

void CoverageStopRule::validate() const {
  if (!(min_fraction > 0 && min_fraction <= 1)) {
    throw InputError("--min-coverage: expected a share in (0, 1], got " + std::to_string(min_fraction));
  }
  if (min_views < 1) throw InputError("--min-views: expected at least 1, got " + std::to_string(min_views));
}

}  // namespace armcal
