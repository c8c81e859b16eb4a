// armcal/devices/pixel_formats.hpp — GenICam pixel formats: names, sizes, and conversion to the
// 8-bit grey image detection uses (plus a BGR colour image for overlays).
//
// A GenICam camera sends its pixels in the format its `PixelFormat` feature names (PFNC names:
// "Mono8", "Mono12", "BayerRG8", "RGB8", ...). armcal detects markers on 8-bit grey, so every
// frame is decoded once on arrival:
//   * Mono8                       → grey as is; no colour.
//   * Mono10 / Mono12 / Mono16    → 16-bit little-endian containers (unpacked), shifted down to
//                                    8 bits (Mono12: value >> 4); no colour.
//   * Bayer{RG,GR,GB,BG}8 and 16-bit Bayer{..}10/12/16
//                                 → demosaiced to BGR (OpenCV's bilinear demosaic, shifted to
//                                    8 bits first), grey = BGR → grey (ITU-R 601 weights).
//   * RGB8 / BGR8                 → BGR colour, grey from it.
// Packed formats (Mono12Packed, Mono12p, YUV, ...) are not supported: parsePixelFormat names the
// formats armcal reads. PFNC Bayer names give the colour of the top-left pixel then its right
// neighbour ("BayerRG": R at (0,0), G at (1,0)).
//
// `encodePixels` is the inverse used by the fake camera (FakeGigECamera): it turns a grey or BGR
// image into the bytes a camera would send in the given format (a Bayer mosaic samples the BGR
// image's channel at each site; Mono12 stores grey << 4).
//
//   armcal::PixelFormat f = armcal::parsePixelFormat("BayerRG8", "camera 'rig'");
//   armcal::DecodedImage d = armcal::decodePixels(f, data, size, 2430, 1984);
//   detect(d.grey); overlay(d.colour);
#pragma once

#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace armcal {

/// The pixel formats armcal decodes (see the header comment).
enum class PixelFormat {
  kMono8,
  kMono10,
  kMono12,
  kMono16,
  kBayerRG8,
  kBayerGR8,
  kBayerGB8,
  kBayerBG8,
  kBayerRG12,
  kBayerGR12,
  kBayerGB12,
  kBayerBG12,
  kBayerRG16,
  kBayerGR16,
  kBayerGB16,
  kBayerBG16,
  kRGB8,
  kBGR8,
};

/// PFNC name of `f` ("Mono8", "BayerRG12", ...).
std::string toString(PixelFormat f);

/// PFNC code of `f` (the value a camera's PixelFormat feature takes, e.g. 0x01080001 for Mono8).
std::uint32_t pfncCode(PixelFormat f);

/// The format named `name` (PFNC name, case-sensitive as cameras spell it). Throws InputError
/// "<what>: pixel format 'X' is not supported (armcal reads Mono8, Mono10, ...)" otherwise.
PixelFormat parsePixelFormat(const std::string& name, const std::string& what);

/// The format whose PFNC code is `code`, or false when armcal does not read it.
bool pixelFormatFromCode(std::uint32_t code, PixelFormat& f);

/// Every format armcal reads, in the order of the enum.
const std::vector<PixelFormat>& supportedPixelFormats();

/// Bytes per pixel of `f` as sent (1, 2 or 3).
int bytesPerPixel(PixelFormat f);

/// True for the Bayer and RGB/BGR formats (the decoded frame has a colour image).
bool isColour(PixelFormat f);

/// A decoded frame.
struct DecodedImage {
  cv::Mat grey;    ///< 8-bit grey, for detection (CV_8UC1).
  cv::Mat colour;  ///< BGR (CV_8UC3) when the format is colour, else empty.
};

/// Decodes `size` bytes of `f` pixels, `width` × `height`, rows without padding. The result owns
/// its pixels (the input may be reused at once). Throws InputError naming `what` when `size` is
/// smaller than width × height × bytesPerPixel(f).
DecodedImage decodePixels(PixelFormat f, const void* data, std::size_t size, int width, int height,
                          const std::string& what = "frame");

/// Encodes `image` (CV_8UC1 grey, CV_8UC3 BGR, or CV_16UC1 holding values in the format's bit
/// depth for Mono10/12/16) as `f` pixels into `out` (width × height × bytesPerPixel(f) bytes).
/// A grey image given for a colour format is used for every channel. Throws InputError when the
/// image type does not fit.
void encodePixels(PixelFormat f, const cv::Mat& image, std::vector<std::uint8_t>& out);

}  // namespace armcal
