// armcal/camera/image_file.hpp — reading and writing images with precise errors.
//
// cv::imread returns an empty matrix for a missing file and silently decodes a truncated JPEG as a
// grey-filled picture. readGrayImage instead checks the file before decoding — it exists, is a
// regular readable file, and a PNG or JPEG file is complete (PNG IEND chunk / JPEG EOI marker) —
// and throws InputError naming the file and the problem. writeImage writes through
// writeAtomically, so a failed write never leaves a partial image.
//
//   cv::Mat gray = armcal::readGrayImage("left01.jpg");                 // CV_8UC1
//   cv::Mat bgr = armcal::readImage("left01.jpg", armcal::ImageChannels::kAsStored);
//   armcal::writeImage("out/view_000.png", gray, armcal::Overwrite::kRefuse);
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>

#include "armcal/core/atomic_file.hpp"

namespace armcal {

/// How readImage decodes the pixels.
enum class ImageChannels {
  kGray,      ///< 8-bit grey: colour images are converted (what detection and calibration use).
  kAsStored,  ///< Grey or BGR as stored, 8 or 16 bits (alpha dropped): what `undistort` keeps.
};

/// Reads an image, checked as readGrayImage checks it, decoded as `channels` says. EXIF
/// orientation is applied in both modes, so both give the same geometry.
cv::Mat readImage(const std::filesystem::path& path, ImageChannels channels);

/// Reads an image as 8-bit grey (colour images are converted). Throws InputError
/// "<file>: <problem>" when the file is missing, not a regular file, unreadable, empty, truncated
/// (PNG without IEND, JPEG without its end-of-image marker) or not decodable.
cv::Mat readGrayImage(const std::filesystem::path& path);

/// Writes `image` (format from the extension, e.g. .png) atomically; throws InputError naming
/// the file when the encoder fails or the destination is not writable / exists under kRefuse.
void writeImage(const std::filesystem::path& path, const cv::Mat& image, Overwrite policy);

}  // namespace armcal
