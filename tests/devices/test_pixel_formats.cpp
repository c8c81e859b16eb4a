// Pixel formats: names and PFNC codes, decoding to grey + colour, encoding (the fake camera's side).
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "armcal/core/error.hpp"
#include "armcal/devices/pixel_formats.hpp"

namespace armcal {
namespace {

cv::Mat smoothColour(int w, int h) {
  cv::Mat m(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      m.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<unsigned char>(30 + x), static_cast<unsigned char>(220 - y),
                                        static_cast<unsigned char>(90 + (x + y) / 2));
  return m;
}

TEST(PixelFormats, NamesAndCodesRoundTrip) {
  for (PixelFormat f : supportedPixelFormats()) {
    EXPECT_EQ(parsePixelFormat(toString(f), "test"), f);
    PixelFormat back;
    ASSERT_TRUE(pixelFormatFromCode(pfncCode(f), back)) << toString(f);
    EXPECT_EQ(back, f);
    // PFNC: bits 16..23 of the code are the bits per pixel as sent.
    EXPECT_EQ(static_cast<int>((pfncCode(f) >> 16) & 0xff), 8 * bytesPerPixel(f)) << toString(f);
  }
  EXPECT_EQ(pfncCode(PixelFormat::kMono8), 0x01080001u);
  EXPECT_EQ(pfncCode(PixelFormat::kBayerRG8), 0x01080009u);
  PixelFormat f;
  EXPECT_FALSE(pixelFormatFromCode(0x010C0006u, f)) << "Mono12Packed is not read";
  try {
    parsePixelFormat("Mono12Packed", "camera 'x'");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("camera 'x': pixel format 'Mono12Packed' is not supported"),
              std::string::npos);
  }
}

TEST(PixelFormats, GreyFormatsRoundTripExactly) {
  cv::Mat grey(37, 53, CV_8UC1);
  cv::randu(grey, 0, 256);
  for (PixelFormat f : {PixelFormat::kMono8, PixelFormat::kMono10, PixelFormat::kMono12, PixelFormat::kMono16}) {
    std::vector<std::uint8_t> bytes;
    encodePixels(f, grey, bytes);
    ASSERT_EQ(bytes.size(), grey.total() * bytesPerPixel(f));
    const DecodedImage d = decodePixels(f, bytes.data(), bytes.size(), grey.cols, grey.rows);
    EXPECT_EQ(cv::norm(d.grey, grey, cv::NORM_INF), 0) << toString(f);
    EXPECT_TRUE(d.colour.empty());
  }
  // Mono12 holds 12-bit values in 16-bit little-endian words: 0x0ABC → grey 0xAB.
  const std::uint8_t word[2] = {0xBC, 0x0A};
  EXPECT_EQ(decodePixels(PixelFormat::kMono12, word, 2, 1, 1).grey.at<unsigned char>(0, 0), 0xAB);
}

TEST(PixelFormats, ColourFormatsKeepColourAndGiveGrey) {
  const cv::Mat colour = smoothColour(64, 48);
  cv::Mat grey;
  cv::cvtColor(colour, grey, cv::COLOR_BGR2GRAY);
  for (PixelFormat f : {PixelFormat::kRGB8, PixelFormat::kBGR8}) {
    std::vector<std::uint8_t> bytes;
    encodePixels(f, colour, bytes);
    const DecodedImage d = decodePixels(f, bytes.data(), bytes.size(), colour.cols, colour.rows);
    EXPECT_EQ(cv::norm(d.colour, colour, cv::NORM_INF), 0) << toString(f);
    EXPECT_EQ(cv::norm(d.grey, grey, cv::NORM_INF), 0) << toString(f);
  }
  const cv::Rect inner(3, 3, colour.cols - 6, colour.rows - 6);
  for (PixelFormat f : supportedPixelFormats()) {
    const std::string name = toString(f);
    if (name.rfind("Bayer", 0) != 0) continue;
    std::vector<std::uint8_t> bytes;
    encodePixels(f, colour, bytes);
    const DecodedImage d = decodePixels(f, bytes.data(), bytes.size(), colour.cols, colour.rows);
    ASSERT_EQ(d.colour.type(), CV_8UC3) << name;
    EXPECT_LE(cv::norm(d.colour(inner), colour(inner), cv::NORM_INF), 2) << name << ": wrong Bayer layout?";
  }
  // RGB8 sends red first.
  std::vector<std::uint8_t> rgb;
  encodePixels(PixelFormat::kRGB8, cv::Mat(1, 1, CV_8UC3, cv::Scalar(10, 20, 30)), rgb);
  EXPECT_EQ(rgb, (std::vector<std::uint8_t>{30, 20, 10}));
}

TEST(PixelFormats, ShortBuffersAndWrongImageTypesAreRefused) {
  std::vector<std::uint8_t> bytes(100);
  EXPECT_THROW(decodePixels(PixelFormat::kMono8, bytes.data(), bytes.size(), 20, 20, "frame 3"), InputError);
  EXPECT_THROW(decodePixels(PixelFormat::kMono12, bytes.data(), bytes.size(), 10, 10), InputError);
  EXPECT_NO_THROW(decodePixels(PixelFormat::kMono8, bytes.data(), bytes.size(), 10, 10));
  EXPECT_THROW(encodePixels(PixelFormat::kMono8, cv::Mat(4, 4, CV_32FC1), bytes), InputError);
  EXPECT_THROW(encodePixels(PixelFormat::kBayerRG8, cv::Mat(4, 4, CV_16UC1), bytes), InputError);
}

}  // namespace
}  // namespace armcal
