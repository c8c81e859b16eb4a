#include "armcal/capture/sharpness.hpp"

#include <opencv2/imgproc.hpp>

#include "armcal/core/error.hpp"

namespace armcal {

double imageSharpness(const cv::Mat& image) {
  if (image.empty()) throw InputError("sharpness: the image is empty");
  if (image.depth() != CV_8U) throw InputError("sharpness: expected an 8-bit image");
  cv::Mat gray = image;
  if (image.channels() == 3)
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  else if (image.channels() != 1)
    throw InputError("sharpness: expected a grey or BGR image");
  cv::Mat gx, gy;
  cv::Sobel(gray, gx, CV_32F, 1, 0, 3);
  cv::Sobel(gray, gy, CV_32F, 0, 1, 3);
  cv::Mat mag2 = gx.mul(gx) + gy.mul(gy);
  return cv::mean(mag2)[0];
}

std::size_t sharpestFrame(const std::vector<cv::Mat>& images, std::vector<double>* scores) {
  if (images.empty()) throw InputError("sharpness: no frames to choose from");
  std::size_t best = 0;
  double best_score = -1;
  if (scores) scores->clear();
  for (std::size_t i = 0; i < images.size(); ++i) {
    const double s = imageSharpness(images[i]);
    if (scores) scores->push_back(s);
    if (s > best_score) {
      best_score = s;
      best = i;
    }
  }
  return best;
}

}  // namespace armcal
