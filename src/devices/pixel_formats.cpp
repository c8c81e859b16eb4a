#include "armcal/devices/pixel_formats.hpp"

#include <algorithm>
#include <cstring>
#include <opencv2/imgproc.hpp>

#include "armcal/core/error.hpp"

namespace armcal {

namespace {

struct FormatInfo {
  PixelFormat format;
  const char* name;
  std::uint32_t code;
  int bytes;
  int bits;       // significant bits per sample
  char bayer[3];  // PFNC colour order of the top-left 2 pixels, "" for non-Bayer
};

// PFNC codes (GenICam Pixel Format Naming Convention 2.x).
const FormatInfo kFormats[] = {
    {PixelFormat::kMono8, "Mono8", 0x01080001u, 1, 8, ""},
    {PixelFormat::kMono10, "Mono10", 0x01100003u, 2, 10, ""},
    {PixelFormat::kMono12, "Mono12", 0x01100005u, 2, 12, ""},
    {PixelFormat::kMono16, "Mono16", 0x01100007u, 2, 16, ""},
    {PixelFormat::kBayerRG8, "BayerRG8", 0x01080009u, 1, 8, "RG"},
    {PixelFormat::kBayerGR8, "BayerGR8", 0x01080008u, 1, 8, "GR"},
    {PixelFormat::kBayerGB8, "BayerGB8", 0x0108000Au, 1, 8, "GB"},
    {PixelFormat::kBayerBG8, "BayerBG8", 0x0108000Bu, 1, 8, "BG"},
    {PixelFormat::kBayerRG12, "BayerRG12", 0x01100011u, 2, 12, "RG"},
    {PixelFormat::kBayerGR12, "BayerGR12", 0x01100010u, 2, 12, "GR"},
    {PixelFormat::kBayerGB12, "BayerGB12", 0x01100012u, 2, 12, "GB"},
    {PixelFormat::kBayerBG12, "BayerBG12", 0x01100013u, 2, 12, "BG"},
    {PixelFormat::kBayerRG16, "BayerRG16", 0x0110002Fu, 2, 16, "RG"},
    {PixelFormat::kBayerGR16, "BayerGR16", 0x0110002Eu, 2, 16, "GR"},
    {PixelFormat::kBayerGB16, "BayerGB16", 0x01100030u, 2, 16, "GB"},
    {PixelFormat::kBayerBG16, "BayerBG16", 0x01100031u, 2, 16, "BG"},
    {PixelFormat::kRGB8, "RGB8", 0x02180014u, 3, 8, ""},
    {PixelFormat::kBGR8, "BGR8", 0x02180015u, 3, 8, ""},
};

const FormatInfo& info(PixelFormat f) {
  for (const FormatInfo& i : kFormats)
    if (i.format == f) return i;
  return kFormats[0];
}

bool isBayer(PixelFormat f) { return info(f).bayer[0] != '\0'; }

// OpenCV names a Bayer pattern by the 2×2 block that starts at pixel (1,1), PFNC by the one at
// (0,0): PFNC RG (R G / G B) seen from (1,1) is B G / G R, OpenCV's "BG".
int demosaicCode(PixelFormat f) {
  const std::string p = info(f).bayer;
  if (p == "RG") return cv::COLOR_BayerBG2BGR;
  if (p == "GR") return cv::COLOR_BayerGB2BGR;
  if (p == "GB") return cv::COLOR_BayerGR2BGR;
  return cv::COLOR_BayerRG2BGR;
}

// Colour at (x, y) of a Bayer mosaic whose first row starts with pattern[0], pattern[1]: the
// second row holds the two colours swapped into the other pair (RG/GB, GR/BG).
char bayerColour(const char* pattern, int x, int y) {
  if (y % 2 == 0) return pattern[x % 2];
  // Row 1: where row 0 has G, row 1 has the colour that is not in row 0; where row 0 has R or B, G.
  const char other = (pattern[0] == 'R' || pattern[1] == 'R') ? 'B' : 'R';
  return pattern[x % 2] == 'G' ? other : 'G';
}

// The top 8 of `bits` significant bits (a shift: truncation, as the camera's 8-bit mode would).
cv::Mat to8Bit(const cv::Mat& m16, int bits) {
  const int shift = bits - 8;
  cv::Mat out(m16.size(), CV_8UC1);
  for (int y = 0; y < m16.rows; ++y) {
    const std::uint16_t* in = m16.ptr<std::uint16_t>(y);
    unsigned char* o = out.ptr<unsigned char>(y);
    for (int x = 0; x < m16.cols; ++x) o[x] = static_cast<unsigned char>(std::min<int>(in[x] >> shift, 255));
  }
  return out;
}

}  // namespace

std::string toString(PixelFormat f) { return info(f).name; }

std::uint32_t pfncCode(PixelFormat f) { return info(f).code; }

const std::vector<PixelFormat>& supportedPixelFormats() {
  static const std::vector<PixelFormat> all = [] {
    std::vector<PixelFormat> v;
    for (const FormatInfo& i : kFormats) v.push_back(i.format);
    return v;
  }();
  return all;
}

PixelFormat parsePixelFormat(const std::string& name, const std::string& what) {
  for (const FormatInfo& i : kFormats)
    if (name == i.name) return i.format;
  std::string list;
  for (const FormatInfo& i : kFormats) list += std::string(list.empty() ? "" : ", ") + i.name;
  throw InputError(what + ": pixel format '" + name + "' is not supported (armcal reads " + list + ")");
}

bool pixelFormatFromCode(std::uint32_t code, PixelFormat& f) {
  for (const FormatInfo& i : kFormats) {
    if (i.code == code) {
      f = i.format;
      return true;
    }
  }
  return false;
}

int bytesPerPixel(PixelFormat f) { return info(f).bytes; }

bool isColour(PixelFormat f) { return isBayer(f) || f == PixelFormat::kRGB8 || f == PixelFormat::kBGR8; }

DecodedImage decodePixels(PixelFormat f, const void* data, std::size_t size, int width, int height,
                          const std::string& what) {
  const FormatInfo& fi = info(f);
  const std::size_t need = static_cast<std::size_t>(width) * height * fi.bytes;
  if (width <= 0 || height <= 0 || size < need) {
    throw InputError(what + ": " + std::to_string(size) + " bytes for a " + std::to_string(width) + "x" +
                     std::to_string(height) + " " + fi.name + " frame (expected " + std::to_string(need) + ")");
  }
  void* p = const_cast<void*>(data);  // wrapped read-only: every path below copies
  DecodedImage d;
  if (fi.bytes == 3) {
    const cv::Mat raw(height, width, CV_8UC3, p);
    if (f == PixelFormat::kRGB8) {
      cv::cvtColor(raw, d.colour, cv::COLOR_RGB2BGR);
    } else {
      d.colour = raw.clone();
    }
    cv::cvtColor(d.colour, d.grey, cv::COLOR_BGR2GRAY);
    return d;
  }
  cv::Mat eight;
  if (fi.bytes == 2) {
    eight = to8Bit(cv::Mat(height, width, CV_16UC1, p), fi.bits);
  } else {
    eight = cv::Mat(height, width, CV_8UC1, p);
  }
  if (!isBayer(f)) {
    d.grey = fi.bytes == 1 ? eight.clone() : eight;
    return d;
  }
  cv::cvtColor(eight, d.colour, demosaicCode(f));
  cv::cvtColor(d.colour, d.grey, cv::COLOR_BGR2GRAY);
  return d;
}

void encodePixels(PixelFormat f, const cv::Mat& image, std::vector<std::uint8_t>& out) {
  const FormatInfo& fi = info(f);
  const int w = image.cols, h = image.rows;
  out.assign(static_cast<std::size_t>(w) * h * fi.bytes, 0);
  const int type = image.type();
  if (type != CV_8UC1 && type != CV_8UC3 && !(type == CV_16UC1 && fi.bytes == 2 && !isBayer(f))) {
    throw InputError(std::string("fake camera image: expected 8-bit grey or BGR") +
                     (fi.bytes == 2 ? " (or 16-bit grey for " + std::string(fi.name) + ")" : "") +
                     ", got OpenCV type " + std::to_string(type));
  }
  cv::Mat bgr;
  if (type == CV_8UC3) {
    bgr = image;
  } else if (type == CV_8UC1) {
    cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  }
  if (fi.bytes == 3) {
    cv::Mat dst(h, w, CV_8UC3, out.data());
    if (f == PixelFormat::kRGB8) {
      cv::cvtColor(bgr, dst, cv::COLOR_BGR2RGB);
    } else {
      bgr.copyTo(dst);
    }
    return;
  }
  const int shift = fi.bits - 8;
  if (!isBayer(f)) {
    cv::Mat grey;
    if (type == CV_16UC1) {
      grey = image;
    } else if (type == CV_8UC3) {
      cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    } else {
      grey = image;
    }
    if (fi.bytes == 1) {
      grey.copyTo(cv::Mat(h, w, CV_8UC1, out.data()));
    } else if (type == CV_16UC1) {
      grey.copyTo(cv::Mat(h, w, CV_16UC1, out.data()));
    } else {
      grey.convertTo(cv::Mat(h, w, CV_16UC1, out.data()), CV_16U, static_cast<double>(1 << shift));
    }
    return;
  }
  for (int y = 0; y < h; ++y) {
    const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(y);
    for (int x = 0; x < w; ++x) {
      const char c = bayerColour(fi.bayer, x, y);
      const int v = row[x][c == 'B' ? 0 : (c == 'G' ? 1 : 2)];
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      if (fi.bytes == 1) {
        out[i] = static_cast<std::uint8_t>(v);
      } else {
        const std::uint16_t s = static_cast<std::uint16_t>(v << shift);
        std::memcpy(&out[2 * i], &s, 2);
      }
    }
  }
}

}  // namespace armcal
