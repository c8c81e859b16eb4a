#include "armcal/sim/jpeg_compression.hpp"

#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "armcal/core/error.hpp"

namespace armcal {

bool JpegCompression::isValid(std::string* error) const {
  if (quality >= 0 && quality <= 100) return true;
  if (error) *error = "JPEG quality must be in 0..100 (0 = no compression)";
  return false;
}

cv::Mat jpegRoundTrip(const cv::Mat& image, const JpegCompression& jpeg) {
  std::string why;
  if (!jpeg.isValid(&why)) throw InputError("JPEG compression: " + why);
  if (image.type() != CV_8UC1) throw InputError("JPEG compression: the image must be 8-bit single-channel");
  if (!jpeg.enabled()) return image.clone();
  std::vector<uchar> bytes;
  bool ok = false;
  try {
    ok = cv::imencode(".jpg", image, bytes, {cv::IMWRITE_JPEG_QUALITY, jpeg.quality});
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok)
    throw InputError("JPEG compression: the encoder failed on a " + std::to_string(image.cols) + "x" +
                     std::to_string(image.rows) + " image");
  cv::Mat decoded = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
  if (decoded.empty() || decoded.size() != image.size())
    throw InputError("JPEG compression: the decoder did not give the image back");
  return decoded;
}

}  // namespace armcal
