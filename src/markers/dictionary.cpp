// ArUco dictionaries: OpenCV predefined names and custom dictionary files (OpenCV YAML format).
#include "armcal/markers/dictionary.hpp"

#include <filesystem>

#include "armcal/core/atomic_file.hpp"
#include "armcal/core/error.hpp"
#include "armcal/markers/marker_map.hpp"

namespace armcal {
namespace {

struct NamedDictionary {
  const char* name;
  cv::aruco::PREDEFINED_DICTIONARY_NAME value;
};

const NamedDictionary kPredefined[] = {
    {"DICT_4X4_50", cv::aruco::DICT_4X4_50},
    {"DICT_4X4_100", cv::aruco::DICT_4X4_100},
    {"DICT_4X4_250", cv::aruco::DICT_4X4_250},
    {"DICT_4X4_1000", cv::aruco::DICT_4X4_1000},
    {"DICT_5X5_50", cv::aruco::DICT_5X5_50},
    {"DICT_5X5_100", cv::aruco::DICT_5X5_100},
    {"DICT_5X5_250", cv::aruco::DICT_5X5_250},
    {"DICT_5X5_1000", cv::aruco::DICT_5X5_1000},
    {"DICT_6X6_50", cv::aruco::DICT_6X6_50},
    {"DICT_6X6_100", cv::aruco::DICT_6X6_100},
    {"DICT_6X6_250", cv::aruco::DICT_6X6_250},
    {"DICT_6X6_1000", cv::aruco::DICT_6X6_1000},
    {"DICT_7X7_50", cv::aruco::DICT_7X7_50},
    {"DICT_7X7_100", cv::aruco::DICT_7X7_100},
    {"DICT_7X7_250", cv::aruco::DICT_7X7_250},
    {"DICT_7X7_1000", cv::aruco::DICT_7X7_1000},
    {"DICT_ARUCO_ORIGINAL", cv::aruco::DICT_ARUCO_ORIGINAL},
    {"DICT_APRILTAG_16h5", cv::aruco::DICT_APRILTAG_16h5},
    {"DICT_APRILTAG_25h9", cv::aruco::DICT_APRILTAG_25h9},
    {"DICT_APRILTAG_36h10", cv::aruco::DICT_APRILTAG_36h10},
    {"DICT_APRILTAG_36h11", cv::aruco::DICT_APRILTAG_36h11},
};

std::string knownNames() {
  std::string s;
  for (const auto& d : kPredefined) s += (s.empty() ? "" : ", ") + std::string(d.name);
  return s;
}

cv::Ptr<cv::aruco::Dictionary> readCustomDictionary(const std::filesystem::path& path) {
  const std::string where = path.string();
  // Read by us and parsed from memory: OpenCV 4.6's XML parser dereferences NULL on a NUL byte in
  // the header (fuzz/regressions/dictionary/), so binary content is refused before it gets there.
  const std::string text = readPlainTextFile(path);
  // OpenCV 4.6's YAML parser loops forever on a %-directive after "---" on one line
  // (fuzz/regressions/camera/); a file of armcal's or OpenCV's has one, at the start.
  if (hasLateYamlDirective(text)) {
    throw InputError(where + ": a %-directive after the first line (a dictionary file is one YAML document)");
  }
  cv::FileStorage fs;
  try {
    if (!fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_AUTO)) {
      throw InputError(where + ": cannot read dictionary file");
    }
  } catch (const cv::Exception& e) {
    throw InputError(where + ": not an OpenCV YAML/XML dictionary file: " + e.err);
  } catch (const std::exception&) {
    // OpenCV 4.6's YAML parser lets std::length_error out on some malformed text (fuzz/regressions/camera/).
    throw InputError(where + ": not an OpenCV YAML/XML dictionary file (malformed YAML/XML)");
  }
  const cv::FileNode root = fs.root();
  if (!root.isMap()) {
    throw InputError(where + ": expected a map of fields (nmarkers, markersize, marker_0, ...) at the top level");
  }
  auto intField = [&](const char* key, bool required, int fallback) {
    const cv::FileNode n = root[key];
    if (n.empty()) {
      if (required) throw InputError(where + ": missing field '" + key + "'");
      return fallback;
    }
    if (!n.isInt()) throw InputError(where + ": field '" + std::string(key) + "': expected an integer");
    return static_cast<int>(n);
  };
  const int nmarkers = intField("nmarkers", true, 0);
  const int markersize = intField("markersize", true, 0);
  const int max_correction = intField("maxCorrectionBits", false, 0);
  if (nmarkers <= 0) throw InputError(where + ": field 'nmarkers': expected a positive count");
  if (markersize < 2 || markersize > 16) {
    throw InputError(where + ": field 'markersize': expected 2..16 bits, got " + std::to_string(markersize));
  }
  if (max_correction < 0) throw InputError(where + ": field 'maxCorrectionBits': expected >= 0");
  const int nbits = markersize * markersize;
  cv::Mat bytes;
  for (int i = 0; i < nmarkers; ++i) {
    const std::string key = "marker_" + std::to_string(i);
    const cv::FileNode n = root[key];
    if (n.empty())
      throw InputError(where + ": missing field '" + key + "' (nmarkers is " + std::to_string(nmarkers) + ")");
    if (!n.isString())
      throw InputError(where + ": field '" + key + "': expected a string of " + std::to_string(nbits) + " bits");
    const std::string bits_text = static_cast<std::string>(n);
    if (static_cast<int>(bits_text.size()) != nbits || bits_text.find_first_not_of("01") != std::string::npos) {
      throw InputError(where + ": field '" + key + "': expected " + std::to_string(nbits) +
                       " characters '0'/'1', got '" + bits_text + "'");
    }
    cv::Mat bits(markersize, markersize, CV_8UC1);
    for (int b = 0; b < nbits; ++b) bits.at<uchar>(b / markersize, b % markersize) = bits_text[b] == '1' ? 1 : 0;
    bytes.push_back(cv::aruco::Dictionary::getByteListFromBits(bits));
  }
  return cv::makePtr<cv::aruco::Dictionary>(bytes, markersize, max_correction);
}

}  // namespace

std::vector<std::string> predefinedDictionaryNames() {
  std::vector<std::string> names;
  for (const auto& d : kPredefined) names.emplace_back(d.name);
  return names;
}

std::optional<cv::aruco::PREDEFINED_DICTIONARY_NAME> predefinedDictionary(const std::string& name) {
  for (const auto& d : kPredefined) {
    if (name == d.name) return d.value;
  }
  return std::nullopt;
}

int dictionarySize(const cv::aruco::Dictionary& dictionary) { return dictionary.bytesList.rows; }

cv::Mat markerBits(const cv::aruco::Dictionary& dictionary, int id) {
  if (id < 0 || id >= dictionarySize(dictionary)) {
    throw InputError("marker id " + std::to_string(id) + " is outside the dictionary (ids 0.." +
                     std::to_string(dictionarySize(dictionary) - 1) + ")");
  }
  // Channel 0 of the packed row is rotation 0, the marker as cv::aruco::drawMarker draws it.
  return cv::aruco::Dictionary::getBitsFromByteList(dictionary.bytesList.row(id), dictionary.markerSize);
}

cv::Ptr<cv::aruco::Dictionary> loadDictionary(const std::string& name_or_path) {
  if (const auto predefined = predefinedDictionary(name_or_path)) {
    return cv::aruco::getPredefinedDictionary(*predefined);
  }
  const std::filesystem::path path(name_or_path);
  std::error_code ec;
  if (path.filename().string().rfind("DICT_", 0) == 0 && !std::filesystem::exists(path, ec)) {
    throw InputError("unknown dictionary '" + path.filename().string() + "' (known: " + knownNames() + ")");
  }
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError("dictionary '" + name_or_path + "': neither a predefined dictionary (" + knownNames() +
                     ") nor an existing dictionary file");
  }
  return readCustomDictionary(path);
}

}  // namespace armcal
