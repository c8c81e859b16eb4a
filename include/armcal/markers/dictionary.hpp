// armcal/markers/dictionary.hpp — ArUco dictionaries: names, custom files, and marker bit patterns.
//
// A dictionary is OpenCV's cv::aruco::Dictionary: `bytesList` holds each marker's n×n bits (packed,
// four rotations), `markerSize` is n, `maxCorrectionBits` the detector's error-correction budget.
// armcal names a dictionary either by OpenCV's predefined name ("DICT_6X6_250", "DICT_ARUCO_ORIGINAL",
// "DICT_APRILTAG_36h11", ...) or by the path of a custom dictionary file in OpenCV's own YAML format
//
//   %YAML:1.0
//   nmarkers: 35
//   markersize: 6
//   maxCorrectionBits: 0        # optional, 0 when absent (as OpenCV's readDictionary)
//   marker_0: "101011111011111001001001101100000000"   # n*n bits, row-major, 1 = white
//
// loadDictionary (declared in marker_map.hpp) reads both.
//
//   auto dict = armcal::loadDictionary("DICT_6X6_250");
//   cv::Mat bits = armcal::markerBits(*dict, 14);   // 6x6 CV_8U, 1 = white, row 0 = top
#pragma once

#include <opencv2/aruco.hpp>
#include <optional>
#include <string>
#include <vector>

namespace armcal {

/// The names of OpenCV's predefined dictionaries that armcal accepts ("DICT_4X4_50" ... ).
std::vector<std::string> predefinedDictionaryNames();

/// OpenCV's enum value for a predefined dictionary name, or nullopt when the name is not one.
std::optional<cv::aruco::PREDEFINED_DICTIONARY_NAME> predefinedDictionary(const std::string& name);

/// The n×n data bits (CV_8U, 1 = white cell, 0 = black) of marker `id`, unrotated: row 0 is the
/// marker's top row, column 0 its left column. Throws InputError when `id` is not in the dictionary.
cv::Mat markerBits(const cv::aruco::Dictionary& dictionary, int id);

/// Number of markers in the dictionary.
int dictionarySize(const cv::aruco::Dictionary& dictionary);

}  // namespace armcal
