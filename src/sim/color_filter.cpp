#include "armcal/sim/color_filter.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "armcal/core/error.hpp"

namespace armcal {

namespace {

// Channel (0 R, 1 G, 2 B) of the pattern's four pixels in reading order.
std::array<int, 4> layout(BayerPattern p) {
  switch (p) {
    case BayerPattern::kRGGB:
      return {0, 1, 1, 2};
    case BayerPattern::kBGGR:
      return {2, 1, 1, 0};
    case BayerPattern::kGRBG:
      return {1, 0, 2, 1};
    case BayerPattern::kGBRG:
      return {1, 2, 0, 1};
    case BayerPattern::kNone:
      break;
  }
  return {1, 1, 1, 1};
}

int conversionCode(const ColorFilter& c) {
  const int idx = static_cast<int>(c.pattern) - 1;  // RGGB, BGGR, GRBG, GBRG
  static const int bilinear[4] = {cv::COLOR_BayerRGGB2BGR, cv::COLOR_BayerBGGR2BGR, cv::COLOR_BayerGRBG2BGR,
                                  cv::COLOR_BayerGBRG2BGR};
  static const int vng[4] = {cv::COLOR_BayerRGGB2BGR_VNG, cv::COLOR_BayerBGGR2BGR_VNG, cv::COLOR_BayerGRBG2BGR_VNG,
                             cv::COLOR_BayerGBRG2BGR_VNG};
  static const int ea[4] = {cv::COLOR_BayerRGGB2BGR_EA, cv::COLOR_BayerBGGR2BGR_EA, cv::COLOR_BayerGRBG2BGR_EA,
                            cv::COLOR_BayerGBRG2BGR_EA};
  switch (c.demosaic) {
    case Demosaic::kBilinear:
      return bilinear[idx];
    case Demosaic::kVng:
      return vng[idx];
    case Demosaic::kEdgeAware:
      return ea[idx];
  }
  return bilinear[idx];
}

}  // namespace

bool ColorFilter::isValid(std::string* error) const {
  for (double g : gains)
    if (!std::isfinite(g) || g < 0.05 || g > 20) {
      if (error) *error = "Bayer channel gains must be in 0.05..20";
      return false;
    }
  return true;
}

int ColorFilter::channelAt(int u, int v) const {
  return layout(pattern)[static_cast<std::size_t>(2 * (v & 1) + (u & 1))];
}

void applyBayerMosaic(cv::Mat1f& image, const ColorFilter& cfa) {
  std::string why;
  if (!cfa.isValid(&why)) throw InputError("colour filter: " + why);
  if (!cfa.enabled()) return;
  for (int v = 0; v < image.rows; ++v) {
    float* p = image.ptr<float>(v);
    for (int u = 0; u < image.cols; ++u)
      p[u] = static_cast<float>(p[u] * cfa.gains[static_cast<std::size_t>(cfa.channelAt(u, v))]);
  }
}

cv::Mat demosaicToGrey(const cv::Mat& mosaic, const ColorFilter& cfa) {
  std::string why;
  if (!cfa.isValid(&why)) throw InputError("colour filter: " + why);
  if (!cfa.enabled()) throw InputError("colour filter: no Bayer pattern to demosaic");
  if (mosaic.type() != CV_8UC1) throw InputError("colour filter: the mosaic must be an 8-bit single-channel image");
  cv::Mat bgr;
  cv::cvtColor(mosaic, bgr, conversionCode(cfa));
#if CV_VERSION_MAJOR == 4 && CV_VERSION_MINOR < 12
  // OpenCV's VNG before 4.12 returns its output 2 rows too high (the content of row y at y − 2;
  // opencv issue 27225, fixed by PR 27226): move it back down, repeating the first row at the top,
  // so the demosaic models a camera's and not that bug (test_image_formation checks edge positions).
  if (cfa.demosaic == Demosaic::kVng && bgr.rows > 2) {
    cv::Mat fixed(bgr.size(), bgr.type());
    bgr.rowRange(0, bgr.rows - 2).copyTo(fixed.rowRange(2, bgr.rows));
    bgr.row(0).copyTo(fixed.row(0));
    bgr.row(0).copyTo(fixed.row(1));
    bgr = fixed;
  }
#endif
  // White balance: BGR channel c holds gain·E; divide by the gain (rounded, saturated to 8 bits).
  std::vector<cv::Mat> ch;
  cv::split(bgr, ch);
  for (int c = 0; c < 3; ++c)
    ch[static_cast<std::size_t>(c)].convertTo(ch[static_cast<std::size_t>(c)], CV_8U,
                                              1.0 / cfa.gains[static_cast<std::size_t>(2 - c)]);
  cv::merge(ch, bgr);
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  return grey;
}

std::string toString(BayerPattern p) {
  switch (p) {
    case BayerPattern::kNone:
      return "none";
    case BayerPattern::kRGGB:
      return "rggb";
    case BayerPattern::kBGGR:
      return "bggr";
    case BayerPattern::kGRBG:
      return "grbg";
    case BayerPattern::kGBRG:
      return "gbrg";
  }
  return "none";
}

std::string toString(Demosaic d) {
  switch (d) {
    case Demosaic::kBilinear:
      return "bilinear";
    case Demosaic::kVng:
      return "vng";
    case Demosaic::kEdgeAware:
      return "ea";
  }
  return "bilinear";
}

BayerPattern parseBayerPattern(const std::string& name, const std::string& what) {
  for (BayerPattern p :
       {BayerPattern::kNone, BayerPattern::kRGGB, BayerPattern::kBGGR, BayerPattern::kGRBG, BayerPattern::kGBRG})
    if (name == toString(p)) return p;
  throw InputError(what + ": unknown Bayer pattern '" + name + "' (expected none, rggb, bggr, grbg or gbrg)");
}

Demosaic parseDemosaic(const std::string& name, const std::string& what) {
  for (Demosaic d : {Demosaic::kBilinear, Demosaic::kVng, Demosaic::kEdgeAware})
    if (name == toString(d)) return d;
  throw InputError(what + ": unknown demosaic '" + name + "' (expected bilinear, vng or ea)");
}

}  // namespace armcal
