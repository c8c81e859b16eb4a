#include "armcal/sim/psf.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "armcal/core/error.hpp"

namespace armcal {

namespace {

bool inRange(double v, double hi) { return std::isfinite(v) && v > 0 && v <= hi; }

}  // namespace

bool PointSpreadFunction::isValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  switch (kind) {
    case PsfKind::kNone:
      return true;
    case PsfKind::kGaussian:
      return inRange(sigma_px, 50) ? true : fail("psf sigma_px must be in (0, 50] px");
    case PsfKind::kDisk:
      return inRange(radius_px, 50) ? true : fail("psf radius_px must be in (0, 50] px");
    case PsfKind::kMotion:
      if (!inRange(length_px, 100)) return fail("psf length_px must be in (0, 100] px");
      return std::isfinite(angle_rad) ? true : fail("psf angle_rad must be finite");
  }
  return fail("psf kind is unknown");
}

int PointSpreadFunction::radius() const {
  switch (kind) {
    case PsfKind::kNone:
      return 0;
    case PsfKind::kGaussian:
      return static_cast<int>(std::ceil(4 * sigma_px)) + 1;
    case PsfKind::kDisk:
      return static_cast<int>(std::ceil(radius_px + 0.5));
    case PsfKind::kMotion:
      return static_cast<int>(std::ceil(0.5 * length_px + 0.5));
  }
  return 0;
}

cv::Mat1d psfKernel(const PointSpreadFunction& psf) {
  std::string why;
  if (!psf.isValid(&why)) throw InputError("point-spread function: " + why);
  const int r = psf.radius();
  cv::Mat1d k = cv::Mat1d::zeros(2 * r + 1, 2 * r + 1);
  switch (psf.kind) {
    case PsfKind::kNone:
      k(0, 0) = 1;
      return k;
    case PsfKind::kGaussian: {
      // The impulse response of cv::GaussianBlur on a float image (what applyPsf runs): its kernel
      // size rule for CV_32F, sampled and normalised per axis.
      const int ksize = cvRound(psf.sigma_px * 4 * 2 + 1) | 1;
      const cv::Mat g = cv::getGaussianKernel(ksize, psf.sigma_px, CV_64F);
      const cv::Mat1d g2 = g * g.t();
      const int h = ksize / 2;
      g2.copyTo(k(cv::Rect(r - h, r - h, ksize, ksize)));
      return k;
    }
    case PsfKind::kDisk: {
      constexpr int kSub = 32;
      const double r2 = psf.radius_px * psf.radius_px;
      for (int i = 0; i < k.rows; ++i)
        for (int j = 0; j < k.cols; ++j) {
          int inside = 0;
          for (int a = 0; a < kSub; ++a)
            for (int b = 0; b < kSub; ++b) {
              const double y = i - r - 0.5 + (a + 0.5) / kSub, x = j - r - 0.5 + (b + 0.5) / kSub;
              inside += x * x + y * y <= r2;
            }
          k(i, j) = inside;
        }
      break;
    }
    case PsfKind::kMotion: {
      constexpr int kPoints = 4096;
      const double cu = std::cos(psf.angle_rad), sv = std::sin(psf.angle_rad);
      for (int n = 0; n < kPoints; ++n) {
        const double t = ((n + 0.5) / kPoints - 0.5) * psf.length_px;
        const int j = static_cast<int>(std::floor(t * cu + 0.5)) + r;
        const int i = static_cast<int>(std::floor(t * sv + 0.5)) + r;
        k(std::clamp(i, 0, 2 * r), std::clamp(j, 0, 2 * r)) += 1;
      }
      break;
    }
  }
  k /= cv::sum(k)[0];
  return k;
}

void applyPsf(cv::Mat1f& image, const PointSpreadFunction& psf, const cv::Rect& region) {
  std::string why;
  if (!psf.isValid(&why)) throw InputError("point-spread function: " + why);
  if (psf.kind == PsfKind::kNone || region.empty()) return;
  const int pad = psf.radius();
  const cv::Rect grown = cv::Rect(region.x - pad, region.y - pad, region.width + 2 * pad, region.height + 2 * pad) &
                         cv::Rect(0, 0, image.cols, image.rows);
  cv::Mat1f roi = image(grown);
  cv::Mat1f blurred;
  if (psf.kind == PsfKind::kGaussian) {
    cv::GaussianBlur(roi, blurred, cv::Size(0, 0), psf.sigma_px, psf.sigma_px, cv::BORDER_REPLICATE);
  } else {
    cv::Mat1f k;
    psfKernel(psf).convertTo(k, CV_32F);
    // filter2D correlates; the kernels are point-symmetric, so correlation is convolution.
    cv::filter2D(roi, blurred, CV_32F, k, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  }
  blurred.copyTo(roi);
}

std::string toString(PsfKind kind) {
  switch (kind) {
    case PsfKind::kNone:
      return "none";
    case PsfKind::kGaussian:
      return "gaussian";
    case PsfKind::kDisk:
      return "disk";
    case PsfKind::kMotion:
      return "motion";
  }
  return "none";
}

PsfKind parsePsfKind(const std::string& name, const std::string& what) {
  for (PsfKind k : {PsfKind::kNone, PsfKind::kGaussian, PsfKind::kDisk, PsfKind::kMotion})
    if (name == toString(k)) return k;
  throw InputError(what + ": unknown point-spread function '" + name + "' (expected none, gaussian, disk or motion)");
}

}  // namespace armcal
