#include "armcal/camera/image_file.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "armcal/core/error.hpp"

namespace armcal {
namespace fs = std::filesystem;

namespace {

bool startsWith(const std::vector<uchar>& b, std::initializer_list<int> sig) {
  if (b.size() < sig.size()) return false;
  return std::equal(sig.begin(), sig.end(), b.begin(), [](int s, uchar c) { return s == c; });
}

// The problem with a PNG/JPEG byte stream that does not end properly, or "" when it looks complete
// (other formats are left to the decoder).
std::string truncationProblem(const std::vector<uchar>& b) {
  if (startsWith(b, {0x89, 'P', 'N', 'G'})) {
    const std::size_t n = std::min<std::size_t>(b.size(), 64);
    const std::string tail(b.end() - static_cast<long>(n), b.end());
    if (tail.find("IEND") == std::string::npos) return "truncated PNG file (no IEND chunk at the end)";
  } else if (startsWith(b, {0xFF, 0xD8})) {
    // EOI (FF D9) cannot occur inside entropy-coded data; allow a little trailing padding.
    const std::size_t n = std::min<std::size_t>(b.size(), 1024);
    bool found = false;
    for (std::size_t i = b.size() - n; i + 1 < b.size(); ++i) {
      if (b[i] == 0xFF && b[i + 1] == 0xD9) found = true;
    }
    if (!found) return "truncated JPEG file (no end-of-image marker)";
  }
  return "";
}

}  // namespace

cv::Mat readGrayImage(const fs::path& path) {
  const std::string where = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(where + ": no such file");
  if (!fs::is_regular_file(path, ec)) throw InputError(where + ": not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(where + ": cannot open for reading (permission denied?)");
  std::vector<uchar> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(where + ": read error");
  if (bytes.empty()) throw InputError(where + ": empty file");
  const std::string problem = truncationProblem(bytes);
  if (!problem.empty()) throw InputError(where + ": " + problem);
  cv::Mat img;
  try {
    img = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    throw InputError(where + ": cannot decode image (" + e.msg + ")");
  }
  if (img.empty()) throw InputError(where + ": not a readable image (unknown format or corrupt data)");
  if (img.depth() != CV_8U) img.convertTo(img, CV_8U);
  return img;
}

void writeImage(const fs::path& path, const cv::Mat& image, Overwrite policy) {
  if (image.empty()) throw InputError(path.string() + ": refusing to write an empty image");
  writeAtomically(
      path,
      [&](const fs::path& tmp) {
        bool ok = false;
        try {
          ok = cv::imwrite(tmp.string(), image);
        } catch (const cv::Exception& e) {
          throw InputError(path.string() + ": cannot encode image (" + e.msg + ")");
        }
        if (!ok) throw InputError(path.string() + ": cannot write image (unsupported extension or I/O error)");
      },
      policy);
}

}  // namespace armcal
