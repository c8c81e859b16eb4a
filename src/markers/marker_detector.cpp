#include "armcal/markers/marker_detector.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "armcal/core/error.hpp"
#include "armcal/markers/free_markers.hpp"

namespace armcal {
namespace {

// Bilinear sample of an 8-bit image at (x, y) (pixel centres at integers); caller keeps it inside.
inline double sampleBilinear(const cv::Mat& g, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x));
  const int y0 = static_cast<int>(std::floor(y));
  const double ax = x - x0, ay = y - y0;
  const uchar* r0 = g.ptr<uchar>(y0) + x0;
  const uchar* r1 = r0 + g.step[0];
  const double top = r0[0] + ax * (r0[1] - r0[0]);
  const double bot = r1[0] + ax * (r1[1] - r1[0]);
  return top + ay * (bot - top);
}

inline bool insideForSampling(const cv::Mat& g, double x, double y) {
  return x >= 0 && y >= 0 && x < g.cols - 1 && y < g.rows - 1;
}

// A line n·x = c in undistorted normalised coordinates (|n| = 1).
struct Line {
  Eigen::Vector2d n;
  double c;
};

struct EdgePoint {
  Eigen::Vector2d xy;  // undistorted normalised
  double w;            // weight (contrast)
};

// Weighted total-least-squares line through points (indices `use`).
bool fitLine(const std::vector<EdgePoint>& pts, const std::vector<char>& use, Line* line) {
  double sw = 0;
  Eigen::Vector2d mean(0, 0);
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (use[i]) {
      sw += pts[i].w;
      mean += pts[i].w * pts[i].xy;
    }
  if (sw <= 0) return false;
  mean /= sw;
  Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
  int n = 0;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (use[i]) {
      const Eigen::Vector2d d = pts[i].xy - mean;
      C += pts[i].w * d * d.transpose();
      ++n;
    }
  if (n < 3) return false;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(C);
  line->n = es.eigenvectors().col(0);  // smallest eigenvalue: the normal
  line->c = line->n.dot(mean);
  return true;
}

// Finds the white→black step along the inward normal of the edge a→b (undistorted normalised
// end points) and returns the undistorted edge points. A `coarse` pass searches ±search_px for the
// strongest step (1-px steps, fewer samples); a fine pass starts at the current line (the previous
// pass put it within a fraction of a pixel) and only runs the area locator.
bool sampleEdge(const cv::Mat& g, const CameraModel& cam, const Eigen::Vector2d& xa, const Eigen::Vector2d& xb,
                const Eigen::Vector2d& inward_px, double search_px, bool coarse, double window_px,
                const MarkerDetectorOptions& o, std::vector<EdgePoint>* out) {
  out->clear();
  const int n_samples = coarse ? std::max(12, o.edge_samples / 3) : o.edge_samples;
  const double step = 0.5;         // area-locator sampling step, px
  const double search_step = 1.0;  // coarse search step, px
  const int half = std::max(2, static_cast<int>(std::ceil(search_px / search_step)));
  const int m = 2 * half + 1;
  double prof[512];
  if (m + 2 > 512) return false;
  for (int k = 0; k < n_samples; ++k) {
    const double t = o.edge_margin + (1 - 2 * o.edge_margin) * (k + 0.5) / n_samples;
    const Eigen::Vector2d x0 = xa + t * (xb - xa);  // on the undistorted edge
    const Eigen::Vector2d p0 = cam.projectNormalized(x0);
    double s = 0;
    if (coarse) {
      // Near the image border the band is narrowed to what is inside the image.
      int h = half;
      while (h >= 3) {
        const Eigen::Vector2d first = p0 - (h + 1) * search_step * inward_px;
        const Eigen::Vector2d last = p0 + (h + 1) * search_step * inward_px;
        if (insideForSampling(g, first.x(), first.y()) && insideForSampling(g, last.x(), last.y())) break;
        --h;
      }
      if (h < 3) continue;
      const int mh = 2 * h + 1;
      const Eigen::Vector2d first = p0 - (h + 1) * search_step * inward_px;
      for (int j = 0; j < mh + 2; ++j) {
        const Eigen::Vector2d p = first + (j * search_step) * inward_px;
        prof[j] = sampleBilinear(g, p.x(), p.y());
      }
      // Derivative at offset (j − h)·search_step, j = 0..mh−1 (central difference).
      int jmin = -1;
      double dmin = 0;
      for (int j = 0; j < mh; ++j) {
        const double d = prof[j + 2] - prof[j];
        if (d < dmin) {
          dmin = d;
          jmin = j;
        }
      }
      if (jmin <= 0 || jmin >= mh - 1 || dmin > -8.0) continue;  // no step, or at the band's end
      s = (jmin - h) * search_step;
    }
    // Area (first-moment) locator: within a window of ±w around the step, the edge is where a
    // perfect step between the window's end levels would have the same integral. It is exact for
    // any symmetric blur and for area-sampled pixels, unlike a peak fit of the derivative.
    const double w = window_px;
    const int kw = static_cast<int>(std::ceil(w / step));
    bool ok = true;
    double contrast = 0;
    for (int it = 0; it < 2 && ok; ++it) {
      double vals[256];
      if (2 * kw + 1 > 256) return false;
      for (int j = 0; j <= 2 * kw; ++j) {
        const Eigen::Vector2d p = p0 + (s + (j - kw) * step) * inward_px;
        if (!insideForSampling(g, p.x(), p.y())) {
          ok = false;
          break;
        }
        vals[j] = sampleBilinear(g, p.x(), p.y());
      }
      if (!ok) break;
      const double hi = 0.5 * (vals[0] + vals[1]);                // outside: white paper
      const double lo = 0.5 * (vals[2 * kw] + vals[2 * kw - 1]);  // inside: black border
      contrast = hi - lo;
      if (contrast < 8) {
        ok = false;
        break;
      }
      double area = 0;  // ∫ (I − lo) ds over the window, trapezoid rule
      for (int j = 0; j < 2 * kw; ++j) area += 0.5 * (vals[j] + vals[j + 1] - 2 * lo) * step;
      const double a = s - kw * step;
      const double e = a + area / contrast;
      if (std::abs(e - s) > w) {
        ok = false;
        break;
      }
      s = e;
    }
    if (!ok) continue;
    const double d0 = contrast;
    // Undistort p0 + s·n by linearising the projection at x0 (|s| is a few pixels): ∂q/∂xy is
    // diag(fx, fy) times the distortion Jacobian.
    Eigen::Matrix2d J = cam.distortionJacobian(x0);
    J.row(0) *= cam.fx;
    J.row(1) *= cam.fy;
    const Eigen::Vector2d dxy = J.inverse() * (s * inward_px);
    out->push_back({x0 + dxy, d0});
  }
  return static_cast<int>(out->size()) >= std::max(4, n_samples / 4);
}

bool intersect(const Line& a, const Line& b, Eigen::Vector2d* x) {
  Eigen::Matrix2d A;
  A << a.n.transpose(), b.n.transpose();
  const double det = A.determinant();
  if (std::abs(det) < 1e-9) return false;
  *x = A.inverse() * Eigen::Vector2d(a.c, b.c);
  return true;
}

double signedArea(const MarkerCorners& c) {
  double a = 0;
  for (int i = 0; i < 4; ++i) {
    const auto& p = c[i];
    const auto& q = c[(i + 1) % 4];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return a / 2;
}

cv::Mat toGray(const cv::Mat& image) {
  if (image.channels() == 1) return image;
  cv::Mat g;
  cv::cvtColor(image, g, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return g;
}

// The homography from the unit square to a quadrilateral, (0,0), (1,0), (1,1), (0,1) → c[0..3]
// (closed form, Heckbert 1989).
struct SquareToQuad {
  double a = 0, b = 0, c = 0, d = 0, e = 0, f = 0, g = 0, h = 0;
  bool set(const MarkerCorners& q) {
    const double x0 = q[0].x(), y0 = q[0].y(), x1 = q[1].x(), y1 = q[1].y();
    const double x2 = q[2].x(), y2 = q[2].y(), x3 = q[3].x(), y3 = q[3].y();
    const double sx = x0 - x1 + x2 - x3, sy = y0 - y1 + y2 - y3;
    const double dx1 = x1 - x2, dx2 = x3 - x2, dy1 = y1 - y2, dy2 = y3 - y2;
    const double den = dx1 * dy2 - dx2 * dy1;
    if (std::abs(den) < 1e-12) return false;
    g = (sx * dy2 - dx2 * sy) / den;
    h = (dx1 * sy - sx * dy1) / den;
    a = x1 - x0 + g * x1;
    b = x3 - x0 + h * x3;
    c = x0;
    d = y1 - y0 + g * y1;
    e = y3 - y0 + h * y3;
    f = y0;
    return true;
  }
  void map(double u, double v, double* x, double* y) const {
    const double w = 1.0 / (g * u + h * v + 1);
    *x = (a * u + b * v + c) * w;
    *y = (d * u + e * v + f) * w;
  }
};

// Reads the marker's bits through the homography of its corners (3×3 samples per cell, or only
// the cell centres when `centres_only`: each sample of a large marker is a cache miss; Otsu
// threshold on the cell means) and identifies them in `dict`: *id and *rotation as OpenCV's
// Dictionary::identify gives them. False when a sample falls outside the image, the cells have no
// contrast, the border is not black or the bits are no dictionary marker.
bool decodeMarker(const cv::Mat& g, const MarkerCorners& c, const cv::aruco::Dictionary& dict, int* id, int* rotation,
                  bool centres_only = false) {
  const int bits = dict.markerSize;
  const int cells = bits + 2;
  SquareToQuad H;
  if (!H.set(c)) return false;
  std::vector<double> mean(cells * cells);
  for (int r = 0; r < cells; ++r)
    for (int col = 0; col < cells; ++col) {
      double s = 0;
      int n = 0;
      for (double dy : {0.3, 0.5, 0.7})
        for (double dx : {0.3, 0.5, 0.7}) {
          if (centres_only && (dx != 0.5 || dy != 0.5)) continue;
          double x, y;
          H.map((col + dx) / cells, (r + dy) / cells, &x, &y);
          if (!insideForSampling(g, x, y)) return false;
          s += sampleBilinear(g, x, y);
          ++n;
        }
      mean[r * cells + col] = s / n;
    }
  // Otsu threshold on the cell means.
  std::vector<double> sorted = mean;
  std::sort(sorted.begin(), sorted.end());
  double best = -1, thr = 0;
  const double total = std::accumulate(sorted.begin(), sorted.end(), 0.0);
  double below = 0;
  for (std::size_t i = 0; i + 1 < sorted.size(); ++i) {
    below += sorted[i];
    const double n0 = double(i + 1), n1 = double(sorted.size() - i - 1);
    const double m0 = below / n0, m1 = (total - below) / n1;
    const double between = n0 * n1 * (m0 - m1) * (m0 - m1);
    if (between > best) {
      best = between;
      thr = (sorted[i] + sorted[i + 1]) / 2;
    }
  }
  if (sorted.back() - sorted.front() < 20) return false;  // no contrast
  int border_white = 0;
  cv::Mat onlyBits(bits, bits, CV_8UC1);
  for (int r = 0; r < cells; ++r)
    for (int col = 0; col < cells; ++col) {
      const bool white = mean[r * cells + col] > thr;
      if (r == 0 || col == 0 || r == cells - 1 || col == cells - 1) {
        border_white += white;
      } else {
        onlyBits.at<uchar>(r - 1, col - 1) = white ? 1 : 0;
      }
    }
  if (border_white > cells / 2) return false;
  return dict.identify(onlyBits, *id, *rotation, 0.6);
}

// True when the marker's bits read as `expected_id` in rotation 0 (so the corner order is right).
bool verifyMarkerId(const cv::Mat& g, const MarkerCorners& c, const cv::aruco::Dictionary& dict, int expected_id) {
  int idx = -1, rotation = -1;
  return decodeMarker(g, c, dict, &idx, &rotation) && idx == expected_id && rotation == 0;
}

MarkerCorners cornersFromCv(const std::vector<cv::Point2f>& c, int factor) {
  MarkerCorners out;
  for (int i = 0; i < 4; ++i) {
    // Pixel-centre convention: small-image pixel centre u maps to (u + 0.5)·f − 0.5.
    out[i] = Eigen::Vector2d((c[i].x + 0.5) * factor - 0.5, (c[i].y + 0.5) * factor - 0.5);
  }
  return out;
}

struct Candidate {
  int id;
  MarkerCorners corners_px;
};

// OpenCV's detector on the image downscaled to a width ≤ max_width (0: full resolution).
// `min_ratio` is the smallest marker side as a fraction of the searched image's larger side.
void candidateSearch(const cv::Mat& g, const MarkerMap& map, const MarkerDetectorOptions& o, int max_width,
                     double min_ratio, std::vector<Candidate>* found, std::vector<int>* foreign, int* factor_out) {
  int factor = 1;
  if (max_width > 0) factor = std::max(1, (g.cols + max_width - 1) / max_width);
  cv::Mat small;
  if (factor > 1) {
    // Crop to a multiple of the factor: OpenCV's area resize then takes its fast integer path
    // (about 4× faster than a fractional scale), and small pixel u still maps to (u + 0.5)·f − 0.5.
    const cv::Mat roi = g(cv::Rect(0, 0, g.cols / factor * factor, g.rows / factor * factor));
    cv::resize(roi, small, cv::Size(g.cols / factor, g.rows / factor), 0, 0, cv::INTER_AREA);
  } else {
    small = g;
  }
  cv::Ptr<cv::aruco::DetectorParameters> params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_NONE;
  if (o.aruco3_candidates) {
    params->useAruco3Detection = true;
    params->minMarkerLengthRatioOriginalImg = static_cast<float>(min_ratio);
  } else {
    params->minMarkerPerimeterRate = 4 * min_ratio;
  }
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::aruco::detectMarkers(small, map.dictionary, corners, ids, params);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (map.indexOf(ids[i]) < 0) {
      foreign->push_back(ids[i]);
      continue;
    }
    found->push_back({ids[i], cornersFromCv(corners[i], factor)});
  }
  *factor_out = factor;
}

void refine(const cv::Mat& g, const CameraModel& cam, const MarkerDetectorOptions& o, double first_search, int cells,
            MarkerDetection* d) {
  switch (o.refinement) {
    case CornerRefinement::kNone:
      return;
    case CornerRefinement::kOpenCvSubpix: {
      std::vector<cv::Point2f> pts(4);
      for (int i = 0; i < 4; ++i) pts[i] = {float(d->corners_px[i].x()), float(d->corners_px[i].y())};
      cv::cornerSubPix(g, pts, cv::Size(5, 5), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::MAX_ITER | cv::TermCriteria::EPS, 30, 0.01));
      for (int i = 0; i < 4; ++i) d->corners_px[i] = {pts[i].x, pts[i].y};
      return;
    }
    case CornerRefinement::kEdgeLines: {
      MarkerCorners c = d->corners_px;
      double rms = -1;
      if (refineCornersByEdges(g, cam, c, first_search, o, &rms, cells) && rms <= o.max_edge_rms_px) {
        d->corners_px = c;
        d->edge_rms_px = rms;
      }
      return;
    }
  }
}

// The coarse level's downscale factor: the largest power of two ≥ 2 that keeps the image's larger
// side ≥ o.coarse_size px; 0 (no coarse level) when that is off or the image is too small.
int coarseFactor(const cv::Mat& g, const MarkerDetectorOptions& o) {
  if (o.coarse_size <= 0) return 0;
  const int side = std::max(g.cols, g.rows);
  int f = 1;
  while (side / (2 * f) >= o.coarse_size) f *= 2;
  return f >= 2 ? f : 0;
}

// Coarse pixel u is the mean of the 2×2 full-resolution pixels at the centre of its f×f block, so
// it sits at (u + 0.5)·f − 0.5 like an area downscale's, for 4 of the f² reads (noise σ is halved;
// aliasing only jitters the coarse contours, which are refined at full resolution anyway).
cv::Mat downsampleBlockCentres(const cv::Mat& g, int f) {
  cv::Mat small(g.rows / f, g.cols / f, CV_8UC1);
  const int o = f / 2 - 1;
  for (int r = 0; r < small.rows; ++r) {
    const uchar* a = g.ptr<uchar>(r * f + o);
    const uchar* b = a + g.step[0];
    uchar* d = small.ptr<uchar>(r);
    for (int c = 0, x = o; c < small.cols; ++c, x += f) {
      d[c] = static_cast<uchar>((a[x] + a[x + 1] + b[x] + b[x + 1] + 2) >> 2);
    }
  }
  return small;
}

// Dark convex quadrilaterals of the coarse image (candidate marker borders): adaptive mean
// threshold (window ≈ a tenth of the image), contours, polygon approximation. Corners in
// full-resolution pixels, clockwise in the image (the conventions' order up to a rotation).
std::vector<MarkerCorners> coarseQuads(const cv::Mat& small, int f, const MarkerDetectorOptions& o) {
  const int window = 2 * std::max(3, std::max(small.cols, small.rows) / 20) + 1;
  cv::Mat bin;
  cv::adaptiveThreshold(small, bin, 255, cv::ADAPTIVE_THRESH_MEAN_C, cv::THRESH_BINARY_INV, window, 7);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(bin, contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
  std::vector<MarkerCorners> quads;
  const double min_side = o.coarse_min_marker_px;
  std::vector<cv::Point> poly;
  for (const auto& contour : contours) {
    if (static_cast<double>(contour.size()) < 4 * min_side) continue;
    cv::approxPolyDP(contour, poly, 0.03 * static_cast<double>(contour.size()), true);
    if (poly.size() != 4 || !cv::isContourConvex(poly)) continue;
    bool ok = true;
    for (int i = 0; i < 4 && ok; ++i) {
      const cv::Point d = poly[(i + 1) % 4] - poly[i];
      ok = std::hypot(d.x, d.y) >= min_side && poly[i].x >= 1 && poly[i].y >= 1 && poly[i].x < small.cols - 2 &&
           poly[i].y < small.rows - 2;
    }
    if (!ok) continue;
    MarkerCorners c;
    for (int i = 0; i < 4; ++i) c[i] = {(poly[i].x + 0.5) * f - 0.5, (poly[i].y + 0.5) * f - 0.5};
    if (signedArea(c) < 0) std::swap(c[1], c[3]);
    quads.push_back(c);
  }
  return quads;
}

// Refines one map marker from approximate corners (first pass ±search_px) and, when `verify`,
// checks that its bits read as `id` in rotation 0 (corners from a prediction; corners whose bits
// were just decoded need no second reading); on success fills *d (then refined as o.refinement asks).
bool detectAt(const cv::Mat& g, const MarkerMap& map, const CameraModel& cam, const MarkerDetectorOptions& o, int cells,
              int id, const MarkerCorners& corners, double search_px, bool verify, MarkerDetection* d) {
  double rms = -1;
  MarkerCorners c = corners;
  if (!refineCornersByEdges(g, cam, c, search_px, o, &rms, cells) || rms > o.max_edge_rms_px ||
      (verify && !verifyMarkerId(g, c, *map.dictionary, id))) {
    return false;
  }
  d->id = id;
  d->map_index = map.indexOf(id);
  d->corners_px = c;
  d->edge_rms_px = rms;
  if (o.refinement != CornerRefinement::kEdgeLines) refine(g, cam, o, 0, cells, d);
  return true;
}

bool nearBorder(const cv::Mat& g, const MarkerCorners& corners, double margin) {
  for (const auto& q : corners) {
    if (q.x() < margin || q.y() < margin || q.x() > g.cols - 1 - margin || q.y() > g.rows - 1 - margin) return true;
  }
  return false;
}

// Looks for the map markers `missing` (ids) at the corners predicted from the largest found marker
// (its first IPPE candidate re-anchors the map) and appends those verified to *found. False when one
// predicted inside the image, away from its border, fails there (the prediction is wrong, or the
// marker is occluded): the caller then searches the whole image. Markers predicted outside the
// image or within hint_search_px of its border are taken to be out of view.
bool recoverFromAnchor(const cv::Mat& g, const MarkerMap& map, const CameraModel& cam, const MarkerDetectorOptions& o,
                       int cells, const std::vector<int>& missing, std::vector<MarkerDetection>* found) {
  if (missing.empty()) return true;
  if (found->empty()) return false;
  const MarkerDetection* anchor = &(*found)[0];
  for (const auto& d : *found)
    if (std::abs(signedArea(d.corners_px)) > std::abs(signedArea(anchor->corners_px))) anchor = &d;
  const SingleMarkerPose ap =
      estimateSingleMarkerPose(anchor->corners_px, map.markers[anchor->map_index].size, cam, o.pose);
  const Pose cam_T_map = ap.cam_T_marker[0] * map.mapTMarker(static_cast<std::size_t>(anchor->map_index)).inverse();
  const std::vector<MarkerHint> again = predictMarkerHints(map, cam, cam_T_map);
  for (const int id : missing) {
    auto it = std::find_if(again.begin(), again.end(), [&](const MarkerHint& x) { return x.id == id; });
    if (it == again.end()) continue;
    MarkerDetection d;
    if (detectAt(g, map, cam, o, cells, id, it->corners_px, o.hint_search_px, true, &d)) {
      found->push_back(d);
      continue;
    }
    if (nearBorder(g, it->corners_px, o.hint_search_px)) continue;
    return false;
  }
  return true;
}

// The search without hints, fast path: quadrilaterals on the coarse level, bits read from the
// full-resolution image through each quadrilateral, corners refined at full resolution, then the
// map's other markers at the places the found ones predict. False (outputs untouched) when the
// coarse level does not account for every map marker in view; the caller then runs the thorough
// search.
bool coarseSearch(const cv::Mat& g, const MarkerMap& map, const CameraModel& cam, const MarkerDetectorOptions& o,
                  int cells, std::vector<MarkerDetection>* found, std::vector<int>* foreign, int* factor_out) {
  const int f = coarseFactor(g, o);
  if (f == 0 || o.refinement != CornerRefinement::kEdgeLines) return false;
  const double search = o.first_search_px > 0 ? o.first_search_px : 1.5 * f + 1.5;
  std::vector<MarkerDetection> got;
  std::vector<int> foreign_here;
  // Largest first, and quadrilaterals inside a decoded marker (clusters of its bits) are skipped.
  std::vector<MarkerCorners> quads = coarseQuads(downsampleBlockCentres(g, f), f, o);
  std::sort(quads.begin(), quads.end(),
            [](const MarkerCorners& x, const MarkerCorners& y) { return signedArea(x) > signedArea(y); });
  std::vector<MarkerCorners> decoded;
  auto inside = [](const MarkerCorners& quad, const Eigen::Vector2d& p) {
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d e = quad[(i + 1) % 4] - quad[i], w = p - quad[i];
      if (e.x() * w.y() - e.y() * w.x() < 0) return false;  // clockwise in y-down pixels
    }
    return true;
  };
  for (const MarkerCorners& q : quads) {
    const Eigen::Vector2d centre = (q[0] + q[1] + q[2] + q[3]) / 4;
    if (std::any_of(decoded.begin(), decoded.end(), [&](const MarkerCorners& m) { return inside(m, centre); }))
      continue;
    int id = -1, rotation = 0;
    if (!decodeMarker(g, q, *map.dictionary, &id, &rotation, true)) continue;
    decoded.push_back(q);
    if (map.indexOf(id) < 0) {
      foreign_here.push_back(id);
      continue;
    }
    MarkerCorners c;  // OpenCV's identify: the marker's first corner is quad corner (4 − rotation) mod 4
    for (int i = 0; i < 4; ++i) c[i] = q[(i + 4 - rotation) % 4];
    const bool seen = std::any_of(got.begin(), got.end(), [&](const MarkerDetection& d) {
      return d.id == id && (d.corners_px[0] - c[0]).norm() < search;
    });
    MarkerDetection d;
    if (!seen && detectAt(g, map, cam, o, cells, id, c, search, false, &d)) got.push_back(d);
  }
  std::vector<int> missing;
  for (const auto& m : map.markers)
    if (std::none_of(got.begin(), got.end(), [&](const MarkerDetection& d) { return d.id == m.id; }))
      missing.push_back(m.id);
  if (got.empty() || !recoverFromAnchor(g, map, cam, o, cells, missing, &got)) return false;
  *found = std::move(got);
  foreign->insert(foreign->end(), foreign_here.begin(), foreign_here.end());
  *factor_out = f;
  return true;
}

// The checks every detection entry point makes on its input (throws InputError).
void checkDetectionInput(const cv::Mat& image, const CameraModel& camera, const MarkerDetectorOptions& o,
                         const char* who) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError("marker detector options: " + why);
  if (image.empty()) throw InputError(std::string(who) + ": empty image");
  if (image.depth() != CV_8U) throw InputError(std::string(who) + ": expected an 8-bit image");
  if (image.cols != camera.width || image.rows != camera.height) {
    std::ostringstream m;
    m << "image is " << image.cols << "x" << image.rows << " px but the camera calibration is for " << camera.width
      << "x" << camera.height << " px";
    throw InputError(m.str());
  }
}

}  // namespace

CornerRefinement parseCornerRefinement(const std::string& name, const std::string& what) {
  if (name == "none") return CornerRefinement::kNone;
  if (name == "subpix") return CornerRefinement::kOpenCvSubpix;
  if (name == "edges") return CornerRefinement::kEdgeLines;
  throw InputError(what + ": unknown corner refinement '" + name + "' (expected none, subpix or edges)");
}

std::string toString(CornerRefinement r) {
  switch (r) {
    case CornerRefinement::kNone:
      return "none";
    case CornerRefinement::kOpenCvSubpix:
      return "subpix";
    case CornerRefinement::kEdgeLines:
      return "edges";
  }
  return "?";
}

bool MarkerDetectorOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (max_candidate_width < 0) return fail("max_candidate_width must be >= 0");
  if (coarse_size < 0) return fail("coarse_size must be >= 0");
  if (!(coarse_min_marker_px >= 8 && coarse_min_marker_px <= 1000))
    return fail("coarse_min_marker_px must be in [8, 1000]");
  if (!(min_marker_ratio > 0 && min_marker_ratio < 1)) return fail("min_marker_ratio must be in (0, 1)");
  if (edge_samples < 8 || edge_samples > 4096) return fail("edge_samples must be in [8, 4096]");
  if (!(edge_margin >= 0 && edge_margin < 0.45)) return fail("edge_margin must be in [0, 0.45)");
  if (refine_iterations < 1 || refine_iterations > 10) return fail("refine_iterations must be in [1, 10]");
  if (!(first_search_px >= 0 && first_search_px <= 100)) return fail("first_search_px must be in [0, 100]");
  if (!(hint_search_px >= 1 && hint_search_px <= 100)) return fail("hint_search_px must be in [1, 100]");
  if (!(edge_window_px >= 1 && edge_window_px <= 50)) return fail("edge_window_px must be in [1, 50]");
  if (!(max_edge_rms_px > 0)) return fail("max_edge_rms_px must be > 0");
  if (!(duplicate_tolerance_px > 0)) return fail("duplicate_tolerance_px must be > 0");
  return true;
}

bool refineCornersByEdges(const cv::Mat& gray, const CameraModel& cam, MarkerCorners& corners_px, double search_px,
                          const MarkerDetectorOptions& o, double* edge_rms_px, int cells_per_side) {
  MarkerCorners c = corners_px;
  if (signedArea(c) < 0) return false;  // not clockwise in the image: not a marker seen from the front
  double rms_px = 0;
  // The locator's window must stay inside the black border (one bit cell wide): on small markers
  // it is narrowed to 0.4 cell, at least 1 px.
  double perimeter = 0;
  for (int i = 0; i < 4; ++i) perimeter += (c[(i + 1) % 4] - c[i]).norm();
  const double cell_px = perimeter / 4 / (cells_per_side > 0 ? cells_per_side : 8);
  const double window = std::max(1.0, std::min(o.edge_window_px, 0.4 * cell_px));
  for (int pass = 0; pass < o.refine_iterations; ++pass) {
    const double search = search_px;  // used by the first (coarse) pass only
    std::array<Eigen::Vector2d, 4> xy;
    for (int i = 0; i < 4; ++i) {
      const Unprojection u = cam.unproject(c[i]);
      if (!u.converged) return false;
      xy[i] = u.xy;
    }
    std::array<Line, 4> lines;
    double sum2 = 0;
    int count = 0;
    std::vector<EdgePoint> pts;
    for (int e = 0; e < 4; ++e) {
      const int a = e, b = (e + 1) % 4;
      Eigen::Vector2d dir = c[b] - c[a];
      const double len = dir.norm();
      if (len < 4) return false;
      dir /= len;
      const Eigen::Vector2d inward(-dir.y(), dir.x());  // clockwise corners in y-down pixels
      if (!sampleEdge(gray, cam, xy[a], xy[b], inward, search, pass == 0, window, o, &pts)) return false;
      std::vector<char> use(pts.size(), 1);
      if (!fitLine(pts, use, &lines[e])) return false;
      // One round of outlier rejection at 3 robust sigmas (at least 0.1 px).
      std::vector<double> r(pts.size());
      for (std::size_t i = 0; i < pts.size(); ++i) r[i] = std::abs(lines[e].n.dot(pts[i].xy) - lines[e].c);
      std::vector<double> rs = r;
      std::nth_element(rs.begin(), rs.begin() + rs.size() / 2, rs.end());
      const double sigma = 1.4826 * rs[rs.size() / 2];
      const double limit = std::max(3 * sigma, 0.1 / cam.fx);
      int kept = 0;
      for (std::size_t i = 0; i < pts.size(); ++i) kept += (use[i] = r[i] <= limit);
      if (kept < 4 || !fitLine(pts, use, &lines[e])) return false;
      for (std::size_t i = 0; i < pts.size(); ++i)
        if (use[i]) {
          const double d = (lines[e].n.dot(pts[i].xy) - lines[e].c) * cam.fx;
          sum2 += d * d;
          ++count;
        }
    }
    MarkerCorners next;
    for (int i = 0; i < 4; ++i) {
      Eigen::Vector2d x;
      if (!intersect(lines[(i + 3) % 4], lines[i], &x)) return false;
      next[i] = cam.projectNormalized(x);
      if ((next[i] - c[i]).norm() > 2 * search + 2) return false;  // ran away: not this marker's edge
    }
    c = next;
    rms_px = std::sqrt(sum2 / std::max(1, count));
  }
  corners_px = c;
  if (edge_rms_px) *edge_rms_px = rms_px;
  return true;
}

std::vector<MarkerHint> predictMarkerHints(const MarkerMap& map, const CameraModel& cam, const Pose& cam_T_map) {
  std::vector<MarkerHint> hints;
  for (std::size_t i = 0; i < map.markers.size(); ++i) {
    // A marker whose printed face looks away from the camera (the back of a box face, a 3-D map)
    // is not in view: the camera must be on the marker's +z side.
    if ((cam_T_map * map.mapTMarker(i)).inverse().translation().z() <= 0) continue;
    const auto corners = map.cornersInMap(i);
    MarkerHint h;
    h.id = map.markers[i].id;
    bool ok = true;
    for (int k = 0; k < 4 && ok; ++k) {
      const Eigen::Vector3d cam_p = cam_T_map * corners[k];
      if (cam_p.z() <= 0) {
        ok = false;
        break;
      }
      h.corners_px[k] = cam.project(cam_p);
      ok = h.corners_px[k].x() > 2 && h.corners_px[k].y() > 2 && h.corners_px[k].x() < cam.width - 3 &&
           h.corners_px[k].y() < cam.height - 3;
    }
    if (ok) hints.push_back(h);
  }
  return hints;
}

MarkerDetections detectMapMarkers(const cv::Mat& image, const MarkerMap& map, const CameraModel& camera,
                                  const MarkerDetectorOptions& o, const std::vector<MarkerHint>& hints) {
  checkDetectionInput(image, camera, o, "detectMapMarkers");
  if (!map.dictionary) throw InputError("detectMapMarkers: map '" + map.name + "' has no dictionary");
  const cv::Mat g = toGray(image);
  const int cells = map.dictionary->markerSize + 2;  // bit cells across a marker, border included
  MarkerDetections out;

  std::vector<MarkerDetection> found;
  // Hinted path: refine at the predicted place, verify the bits. A hint that fails is predicted
  // again from a marker that succeeded (its IPPE pose re-anchors the map) and retried once.
  if (!hints.empty()) {
    std::vector<int> failed;
    for (const MarkerHint& h : hints) {
      if (map.indexOf(h.id) < 0) continue;
      MarkerDetection d;
      if (detectAt(g, map, camera, o, cells, h.id, h.corners_px, o.hint_search_px, true, &d)) {
        found.push_back(d);
      } else {
        failed.push_back(h.id);
      }
    }
    if (!found.empty() && recoverFromAnchor(g, map, camera, o, cells, failed, &found)) {
      out.used_hints = true;
    } else {
      found.clear();
    }
  }
  if (!out.used_hints)
    out.used_coarse_search = coarseSearch(g, map, camera, o, cells, &found, &out.foreign_ids, &out.downscale);
  if (!out.used_hints && !out.used_coarse_search) {
    std::vector<Candidate> cands;
    candidateSearch(g, map, o, o.max_candidate_width, o.min_marker_ratio, &cands, &out.foreign_ids, &out.downscale);
    if (cands.empty() && out.downscale > 1 && o.full_resolution_fallback) {
      // Nothing at the downscaled level: the markers may be too small for it. The smallest side
      // accepted at full resolution is the downscaled level's, in its pixels.
      out.foreign_ids.clear();
      const double ratio = o.min_marker_ratio / out.downscale;
      candidateSearch(g, map, o, 0, ratio, &cands, &out.foreign_ids, &out.downscale);
    }
    const double first = o.first_search_px > 0 ? o.first_search_px : 1.5 * out.downscale + 1.5;
    for (const Candidate& cand : cands) {
      MarkerDetection d;
      d.id = cand.id;
      d.map_index = map.indexOf(cand.id);
      d.corners_px = cand.corners_px;
      if (o.refinement == CornerRefinement::kOpenCvSubpix && out.downscale > 1) {
        // Bring the corners near their full-resolution place first: cornerSubPix's 5x5 window
        // cannot bridge a downscale factor's error.
        MarkerCorners c = d.corners_px;
        double rms;
        if (refineCornersByEdges(g, camera, c, first, o, &rms, cells)) d.corners_px = c;
      }
      refine(g, camera, o, first, cells, &d);
      found.push_back(d);
    }
  }
  for (auto& d : found) {
    d.pose = estimateSingleMarkerPose(d.corners_px, map.markers[d.map_index].size, camera, o.pose);
  }

  // Duplicated ids: keep the copy consistent with the other markers' poses.
  std::map<int, std::vector<std::size_t>> by_id;
  for (std::size_t i = 0; i < found.size(); ++i) by_id[found[i].id].push_back(i);
  std::vector<char> keep(found.size(), 1);
  for (const auto& [id, idxs] : by_id) {
    if (idxs.size() < 2) continue;
    // Votes from every unique marker's best pose.
    std::vector<int> votes(idxs.size(), 0);
    for (const auto& [other_id, others] : by_id) {
      if (others.size() != 1) continue;
      const MarkerDetection& ref = found[others[0]];
      const Pose cam_T_map = ref.pose.cam_T_marker[0] * map.mapTMarker(ref.map_index).inverse();
      const auto obj = map.cornersInMap(found[idxs[0]].map_index);
      for (std::size_t k = 0; k < idxs.size(); ++k) {
        const double e = reprojectionRms(camera, cam_T_map, obj.data(), found[idxs[k]].corners_px.data(), 4);
        if (e < o.duplicate_tolerance_px) ++votes[k];
      }
    }
    int best = -1, best_votes = 0, n_best = 0;
    for (std::size_t k = 0; k < idxs.size(); ++k) {
      if (votes[k] > best_votes) {
        best_votes = votes[k];
        best = static_cast<int>(k);
        n_best = 1;
      } else if (votes[k] == best_votes && votes[k] > 0) {
        ++n_best;
      }
    }
    for (std::size_t k = 0; k < idxs.size(); ++k) {
      if (best >= 0 && n_best == 1 && static_cast<int>(k) == best) continue;
      keep[idxs[k]] = 0;
      std::ostringstream why_rej;
      why_rej << "id " << id << " seen " << idxs.size() << " times; ";
      if (best >= 0 && n_best == 1) {
        why_rej << "this copy is inconsistent with the other markers (kept the consistent one)";
      } else {
        why_rej << "no other marker decides which copy is the map's, so all copies were dropped";
      }
      out.rejected.push_back({id, found[idxs[k]].corners_px, why_rej.str()});
    }
  }
  for (std::size_t i = 0; i < found.size(); ++i)
    if (keep[i]) out.markers.push_back(found[i]);
  std::sort(out.markers.begin(), out.markers.end(),
            [](const MarkerDetection& a, const MarkerDetection& b) { return a.id < b.id; });
  std::sort(out.foreign_ids.begin(), out.foreign_ids.end());
  out.foreign_ids.erase(std::unique(out.foreign_ids.begin(), out.foreign_ids.end()), out.foreign_ids.end());
  return out;
}

}  // namespace armcal

namespace armcal {

FreeMarkerDetections detectFreeMarkers(const cv::Mat& image, const cv::aruco::Dictionary& dictionary,
                                       const MarkerSizes& sizes, const CameraModel& camera,
                                       const MarkerDetectorOptions& o) {
  checkDetectionInput(image, camera, o, "detectFreeMarkers");
  std::string why;
  if (!sizes.IsValid(&why)) throw InputError("marker sizes: " + why);
  // The search machinery looks ids up in a map: one holding every id of the dictionary (placements
  // unused: without a layout nothing is predicted, so only the thorough search runs).
  MarkerMap all;
  all.name = "(dictionary)";
  all.dictionary = cv::makePtr<cv::aruco::Dictionary>(dictionary);
  for (int id = 0; id < dictionary.bytesList.rows; ++id) {
    MarkerPlacement m;
    m.id = id;
    m.size = sizes.sideOf(id);
    all.markers.push_back(m);
  }
  const cv::Mat g = toGray(image);
  const int cells = dictionary.markerSize + 2;
  FreeMarkerDetections out;
  std::vector<Candidate> cands;
  std::vector<int> foreign;
  candidateSearch(g, all, o, o.max_candidate_width, o.min_marker_ratio, &cands, &foreign, &out.downscale);
  if (cands.empty() && out.downscale > 1 && o.full_resolution_fallback) {
    candidateSearch(g, all, o, 0, o.min_marker_ratio / out.downscale, &cands, &foreign, &out.downscale);
  }
  const double first = o.first_search_px > 0 ? o.first_search_px : 1.5 * out.downscale + 1.5;
  std::map<int, std::vector<FreeMarker>> by_id;
  for (const Candidate& cand : cands) {
    MarkerDetection d;
    d.id = cand.id;
    d.map_index = cand.id;
    d.corners_px = cand.corners_px;
    if (o.refinement == CornerRefinement::kOpenCvSubpix && out.downscale > 1) {
      MarkerCorners c = d.corners_px;
      double rms;
      if (refineCornersByEdges(g, camera, c, first, o, &rms, cells)) d.corners_px = c;
    }
    refine(g, camera, o, first, cells, &d);
    FreeMarker f;
    f.id = d.id;
    f.corners_px = d.corners_px;
    f.edge_rms_px = d.edge_rms_px;
    f.side = sizes.sideOf(d.id);
    if (f.side > 0) {
      f.has_pose = true;
      f.pose = estimateSingleMarkerPose(f.corners_px, f.side, camera, o.pose);
      for (int k = 0; k < 2; ++k) f.marker_p_cam[k] = f.pose.cam_T_marker[k].inverse().translation();
    }
    by_id[f.id].push_back(f);
  }
  for (auto& [id, copies] : by_id) {
    if (copies.size() == 1) {
      out.markers.push_back(copies[0]);
      continue;
    }
    for (const FreeMarker& f : copies) {
      out.rejected.push_back({id, f.corners_px,
                              "id " + std::to_string(id) + " seen " + std::to_string(copies.size()) +
                                  " times in the image; without a map nothing tells the copies apart, so all "
                                  "were dropped (each id must be printed once)"});
    }
  }
  return out;
}

}  // namespace armcal
