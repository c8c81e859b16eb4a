#include "armcal/camera/image_file.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "armcal/core/error.hpp"
#include "armcal/core/output_set.hpp"
#include "armcal/core/resource_limits.hpp"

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

unsigned be16(const std::vector<uchar>& b, std::size_t i) { return (unsigned(b[i]) << 8) | b[i + 1]; }
unsigned long be32(const std::vector<uchar>& b, std::size_t i) {
  return (static_cast<unsigned long>(be16(b, i)) << 16) | be16(b, i + 2);
}

// Width and height from a PNG (IHDR) or JPEG (SOFn) header, so that an image beyond the pixel limit
// is refused before it is decoded; {0, 0} when the header says nothing (the decoded size is checked).
std::pair<long long, long long> headerSize(const std::vector<uchar>& b) {
  if (startsWith(b, {0x89, 'P', 'N', 'G'}) && b.size() >= 24) return {be32(b, 16), be32(b, 20)};
  if (!startsWith(b, {0xFF, 0xD8})) return {0, 0};
  std::size_t i = 2;
  while (i + 9 < b.size()) {
    if (b[i] != 0xFF) return {0, 0};
    const uchar m = b[i + 1];
    if (m == 0xFF) {  // fill byte
      ++i;
      continue;
    }
    const bool sof = m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC;
    if (sof) return {be16(b, i + 7), be16(b, i + 5)};
    if (m == 0xD8 || (m >= 0xD0 && m <= 0xD7)) {
      i += 2;
      continue;
    }
    i += 2 + be16(b, i + 2);
  }
  return {0, 0};
}

}  // namespace

cv::Mat readGrayImage(const fs::path& path) { return readImage(path, ImageChannels::kGray); }

cv::Mat readImage(const fs::path& path, ImageChannels channels) {
  const std::string where = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(where + ": no such file");
  if (!fs::is_regular_file(path, ec)) throw InputError(where + ": not a regular file");
  if (OutputSet* set = OutputSet::active()) set->addInput(path);  // no output of this command may replace it
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(where + ": cannot open for reading (permission denied?)");
  std::vector<uchar> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(where + ": read error");
  if (bytes.empty()) throw InputError(where + ": empty file");
  const std::string problem = truncationProblem(bytes);
  if (!problem.empty()) throw InputError(where + ": " + problem);
  const auto [w, h] = headerSize(bytes);
  if (w > 0 || h > 0) checkImagePixels(where, w, h);
  cv::Mat img;
  try {
    const int flags =
        channels == ImageChannels::kGray ? cv::IMREAD_GRAYSCALE : (cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
    img = cv::imdecode(bytes, flags);
  } catch (const cv::Exception& e) {
    throw InputError(where + ": cannot decode image (" + e.err + ")");
  }
  if (img.empty()) throw InputError(where + ": not a readable image (unknown format or corrupt data)");
  checkImagePixels(where, img.cols, img.rows);
  if (channels == ImageChannels::kGray && img.depth() != CV_8U) img.convertTo(img, CV_8U);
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
          throw InputError(path.string() + ": cannot encode image (" + e.err + ")");
        }
        if (!ok) throw InputError(path.string() + ": cannot write image (unsupported extension or I/O error)");
      },
      policy);
}

}  // namespace armcal
