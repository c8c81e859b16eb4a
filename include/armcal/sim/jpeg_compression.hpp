// armcal/sim/jpeg_compression.hpp — the image saved as a JPEG and read back.
//
// Cameras and capture tools often store JPEG. The renderer's last step can encode the 8-bit image
// with OpenCV's encoder (libjpeg, baseline, 4:2:0 irrelevant for grey) at quality q (1–100) and
// decode it again, so that the image carries the 8×8 block DCT quantisation (ringing along edges,
// blocking) a JPEG-saving camera would. Quality 0 = no compression (the default).
//
//   armcal::JpegCompression jpeg;
//   jpeg.quality = 90;
//   cv::Mat decoded = armcal::jpegRoundTrip(image, jpeg);  // CV_8UC1 in, CV_8UC1 out
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace armcal {

/// JPEG compression of the rendered image.
struct JpegCompression {
  int quality = 0;  ///< libjpeg quality 1–100; 0 = no compression. Default 0.

  /// False with a reason in `*error` when quality is outside 0..100.
  bool isValid(std::string* error) const;
  bool enabled() const { return quality > 0; }
};

/// Encodes `image` (CV_8UC1) as JPEG at the quality and decodes it (CV_8UC1). A copy of the image
/// when compression is off. Throws InputError when the settings are invalid or the codec fails.
cv::Mat jpegRoundTrip(const cv::Mat& image, const JpegCompression& jpeg);

}  // namespace armcal
