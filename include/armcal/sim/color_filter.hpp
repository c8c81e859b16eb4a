// armcal/sim/color_filter.hpp — a Bayer colour-filter array and OpenCV's demosaicing.
//
// A colour camera measures one colour per pixel through a 2×2 filter pattern (RGGB, BGGR, GRBG
// or GBRG: the colours of the pattern's top-left, top-right, bottom-left, bottom-right pixels,
// the top-left of the pattern at pixel (0, 0)). The printed targets are grey, so each site records
// the grey irradiance times its channel's sensitivity (`gains`: R, G, B). After the 8-bit readout
// the camera demosaics (OpenCV's cv::demosaicing: bilinear, VNG or edge-aware), white-balances
// (divides each channel by its gain, so paper is neutral again) and the image is converted to grey
// with OpenCV's BGR→grey weights — exactly what armcal's detector does with a colour image. What
// is left is the demosaic's error at edges (colour fringes that do not cancel in the grey mix).
// OpenCV before 4.12 shifts its VNG output up by 2 rows (opencv issue 27225); demosaicToGrey moves
// it back, so every demosaic keeps edges in place (tests/sim/test_image_formation.cpp).
//
// The renderer forms the mosaic before the sensor noise and response (per channel gains on the
// linear signal) and demosaics after the 8-bit quantisation; JPEG, if any, comes last.
//
//   armcal::ColorFilter cfa;
//   cfa.pattern = armcal::BayerPattern::kRGGB;
//   cfa.demosaic = armcal::Demosaic::kBilinear;
//   cv::Mat1f mosaic = armcal::bayerMosaic(linear, cfa);     // per-site channel gain applied
//   cv::Mat grey = armcal::demosaicToGrey(mosaic_8u, cfa);   // CV_8UC1
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <string>

namespace armcal {

/// The colour of the 2×2 pattern's pixels in reading order (top-left first). kNone: monochrome.
enum class BayerPattern { kNone, kRGGB, kBGGR, kGRBG, kGBRG };

/// OpenCV's demosaicing algorithm.
enum class Demosaic {
  kBilinear,   ///< cv::COLOR_Bayer*2BGR
  kVng,        ///< cv::COLOR_Bayer*2BGR_VNG (variable number of gradients)
  kEdgeAware,  ///< cv::COLOR_Bayer*2BGR_EA
};

/// A colour-filter array and its demosaic.
struct ColorFilter {
  BayerPattern pattern = BayerPattern::kNone;    ///< Default none (monochrome sensor).
  Demosaic demosaic = Demosaic::kBilinear;       ///< Default bilinear.
  std::array<double, 3> gains{0.55, 1.0, 0.75};  ///< Sensitivity of R, G, B sites (0.05–20). Default 0.55, 1, 0.75.

  /// False with a reason in `*error` when a gain is out of range.
  bool isValid(std::string* error) const;
  bool enabled() const { return pattern != BayerPattern::kNone; }
  /// Channel (0 = R, 1 = G, 2 = B) of pixel (u, v).
  int channelAt(int u, int v) const;
};

/// Multiplies each pixel of a CV_32FC1 linear image by its site's channel gain (in place).
void applyBayerMosaic(cv::Mat1f& image, const ColorFilter& cfa);

/// Demosaics an 8-bit mosaic (CV_8UC1), white-balances and converts to grey (CV_8UC1). Throws
/// InputError when the filter is invalid or has no pattern.
cv::Mat demosaicToGrey(const cv::Mat& mosaic, const ColorFilter& cfa);

/// "none", "rggb", "bggr", "grbg", "gbrg".
std::string toString(BayerPattern pattern);
/// "bilinear", "vng", "ea".
std::string toString(Demosaic demosaic);
/// Parse the names toString gives (case-sensitive); InputError naming `what` otherwise.
BayerPattern parseBayerPattern(const std::string& name, const std::string& what);
Demosaic parseDemosaic(const std::string& name, const std::string& what);

}  // namespace armcal
