#include "armcal/camera/camera_io.hpp"

#include <iomanip>
#include <opencv2/core/persistence.hpp>
#include <regex>
#include <sstream>

#include "armcal/core/error.hpp"
#include "armcal/core/yaml_util.hpp"

namespace armcal {
namespace fs = std::filesystem;

namespace {

bool looksLikeRosCameraInfo(const fs::path& path, const std::string& text) {
  // ROS camera_info YAML has "camera_matrix:\n  rows: 3" without the !!opencv-matrix tag and no
  // %YAML:1.0 header; cv::FileStorage cannot read it.
  return text.find("!!opencv-matrix") == std::string::npos && text.find("camera_matrix") != std::string::npos &&
         text.find("%YAML:1.0") == std::string::npos && path.extension() != ".xml" && path.extension() != ".json";
}

// The image size from the file or, when the file has none (OpenCV's tutorial files), from the caller
// (--image-size); a file's size that differs from the caller's is refused.
cv::Size resolveImageSize(const std::string& where, std::optional<cv::Size> in_file,
                          const std::optional<cv::Size>& given) {
  if (in_file && given && *in_file != *given) {
    throw InputError(where + ": fields 'image_width'/'image_height' say " + std::to_string(in_file->width) + "x" +
                     std::to_string(in_file->height) + " but --image-size gives " + std::to_string(given->width) + "x" +
                     std::to_string(given->height));
  }
  if (in_file) return *in_file;
  if (given) return *given;
  throw InputError(where +
                   ": no image size (fields 'image_width'/'image_height' are missing); give the size the "
                   "calibration was made at with --image-size WxH");
}

// ROS camera_info's distortion_model: plumb_bob, rational_polynomial or equidistant (absent: plumb_bob,
// as camera_calibration_parsers reads it); anything else is refused, naming the model.
LensModel rosLensModel(const YAML::Node& root, const std::string& where) {
  if (!root["distortion_model"]) return LensModel::kBrown;
  const std::string name = yamlString(root, "distortion_model", where);
  if (name == "plumb_bob") return LensModel::kBrown;
  if (name == "rational_polynomial") return LensModel::kRational;
  if (name == "equidistant") return LensModel::kFisheye;
  throw InputError(where + ": field 'distortion_model': '" + name +
                   "' is not supported (expected plumb_bob, rational_polynomial or equidistant)");
}

static CameraModel loadRosBody(const fs::path& path, CameraFileInfo* info, const std::optional<cv::Size>& image_size) {
  const std::string where = path.string();
  YAML::Node root = loadYamlFile(path);
  std::optional<cv::Size> in_file;
  if (root["image_width"] || root["image_height"]) {
    in_file = cv::Size(yamlInt(root, "image_width", where), yamlInt(root, "image_height", where));
  }
  const cv::Size size = resolveImageSize(where, in_file, image_size);
  const LensModel model = rosLensModel(root, where);
  auto K = yamlDoubles(yamlRequire(root, "camera_matrix", where), "data", 9, where + ": camera_matrix");
  auto D =
      yamlDoubles(yamlRequire(root, "distortion_coefficients", where), "data", -1, where + ": distortion_coefficients");
  // ROS writes plumb_bob with 5 values and rational_polynomial with 8; an empty D is no distortion.
  if (D.empty()) D.assign(static_cast<std::size_t>(lensCoefficientCount(model)), 0.0);
  cv::Mat Km(3, 3, CV_64F, K.data());
  cv::Mat Dm(1, static_cast<int>(D.size()), CV_64F, D.data());
  CameraModel cam = CameraModel::fromOpenCV(Km.clone(), Dm.clone(), model, size.width, size.height,
                                            where + " (distortion_model " + lensModelName(model) + ")");
  if (info && root["camera_name"]) info->camera_name = root["camera_name"].as<std::string>();
  return cam;
}

CameraModel loadRos(const fs::path& path, CameraFileInfo* info, const std::optional<cv::Size>& image_size) {
  return withYamlErrors(path.string(), [&] { return loadRosBody(path, info, image_size); });
}

// A FileStorage matrix node checked before OpenCV reads it: OpenCV allocates rows x cols as the file
// says (a garbled `rows:` asked for 80 GB) and reads `data` into it. Camera matrices are small.
cv::Mat readSmallMatrix(const cv::FileNode& n, const char* key, const std::string& where) {
  const std::string field = where + ": field '" + key + "'";
  if (!n.isMap()) throw InputError(field + ": expected an opencv-matrix {rows, cols, dt, data}");
  const cv::FileNode rows = n["rows"], cols = n["cols"], data = n["data"];
  if (!rows.isInt() || !cols.isInt() || static_cast<int>(rows) < 1 || static_cast<int>(cols) < 1 ||
      static_cast<int>(rows) > 16 || static_cast<int>(cols) > 16) {
    throw InputError(field + ": expected 'rows' and 'cols' between 1 and 16");
  }
  const std::string dt = n["dt"].isString() ? static_cast<std::string>(n["dt"]) : std::string();
  if (dt.size() != 1 || std::string("ucwsifd").find(dt[0]) == std::string::npos) {
    throw InputError(field + ": field 'dt': expected one element type (d, f, i, ...), got '" + dt + "'");
  }
  if (!data.isSeq() || data.size() != static_cast<std::size_t>(static_cast<int>(rows) * static_cast<int>(cols))) {
    throw InputError(field + ": expected 'data' with rows x cols = " +
                     std::to_string(static_cast<int>(rows) * static_cast<int>(cols)) + " numbers");
  }
  cv::Mat m;
  n >> m;
  return m;
}

}  // namespace

// OpenCV's parser silently wraps integers beyond 32 bits (99999999999 -> 1215752191): read the
// digits of image_width / image_height from the text and refuse values beyond the size limit.
void checkSizeDigits(const fs::path& path, const std::string& where) {
  const std::string text = readTextFile(path);
  for (const char* key : {"image_width", "image_height"}) {
    const std::regex re(std::string(key) + R"([\s"']*[:>]\s*(-?[0-9]+))");
    std::smatch m;
    if (!std::regex_search(text, m, re)) continue;
    const std::string digits = m[1].str();
    if (digits.size() > 6 || std::stol(digits) > 100000 || std::stol(digits) < 1) {
      throw InputError(where + ": field '" + key + "': expected 1 to 100000 px, got " + digits);
    }
  }
}

// The model of an OpenCV FileStorage camera: armcal's `distortion_model` key, else OpenCV's tutorial
// `fisheye_model: 1`, else none (the count of coefficients decides, as in OpenCV).
std::optional<LensModel> fileLensModel(const cv::FileStorage& fs, const std::string& where) {
  const cv::FileNode m = fs["distortion_model"];
  if (!m.empty() && !m.isNone()) {
    const std::string name = m.isString() ? static_cast<std::string>(m) : std::string("(not a string)");
    const auto model = lensModelFromName(name);
    if (!model) {
      throw InputError(where + ": field 'distortion_model': '" + name +
                       "' is not supported (expected brown, rational, rational+prism or fisheye; or the ROS "
                       "names plumb_bob, rational_polynomial, equidistant)");
    }
    return model;
  }
  const cv::FileNode f = fs["fisheye_model"];
  if (!f.empty() && f.isInt() && static_cast<int>(f) != 0) return LensModel::kFisheye;
  return std::nullopt;
}

CameraModel loadCamera(const fs::path& path, CameraFileInfo* info) { return loadCamera(path, info, std::nullopt); }

CameraModel loadCamera(const fs::path& path, CameraFileInfo* info, const std::optional<cv::Size>& image_size) {
  const std::string where = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(where + ": no such file");
  // Read by us, parsed from memory: binary content never reaches OpenCV's parsers (its XML parser
  // dereferences NULL on a NUL byte, see fuzz/regressions/).
  const std::string text = readPlainTextFile(path);
  // OpenCV 4.6's YAML parser loops forever on a %-directive after "---" on one line
  // (fuzz/regressions/camera/); a file of armcal's or OpenCV's has one, at the start.
  if (hasLateYamlDirective(text)) {
    throw InputError(where + ": a %-directive after the first line (a camera file is one YAML document)");
  }
  if (looksLikeRosCameraInfo(path, text)) return loadRos(path, info, image_size);

  cv::FileStorage fs;
  try {
    if (!fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY)) throw InputError(where + ": cannot open");
  } catch (const cv::Exception& e) {
    throw InputError(where + ": not a readable OpenCV YAML/XML camera file (" + e.err + ")");
  } catch (const std::exception&) {
    // OpenCV 4.6's YAML parser lets std::length_error out on some malformed text (fuzz/regressions/camera/).
    throw InputError(where + ": not a readable OpenCV YAML/XML camera file (malformed YAML/XML)");
  }
  auto requireNode = [&](const char* key) {
    cv::FileNode n = fs[key];
    if (n.empty() || n.isNone()) throw InputError(where + ": missing field '" + key + "'");
    return n;
  };
  cv::Mat K, D;
  cv::Size size;
  std::optional<LensModel> model;
  try {
    cv::FileNode wn = fs["image_width"];
    cv::FileNode hn = fs["image_height"];
    std::optional<cv::Size> in_file;
    if (!wn.empty() || !hn.empty()) {
      if (!wn.isInt() || !hn.isInt()) {
        throw InputError(where + ": fields 'image_width'/'image_height': expected integers");
      }
      in_file = cv::Size(static_cast<int>(wn), static_cast<int>(hn));
      checkSizeDigits(path, where);
    }
    size = resolveImageSize(where, in_file, image_size);
    model = fileLensModel(fs, where);
    K = readSmallMatrix(requireNode("camera_matrix"), "camera_matrix", where);
    D = readSmallMatrix(requireNode("distortion_coefficients"), "distortion_coefficients", where);
  } catch (const cv::Exception& e) {
    throw InputError(where +
                     ": fields 'camera_matrix' / 'distortion_coefficients': expected !!opencv-matrix "
                     "entries with rows, cols, dt and rows x cols numbers in data");
  }
  if (K.empty()) throw InputError(where + ": field 'camera_matrix': expected a 3x3 matrix");
  CameraModel cam = model ? CameraModel::fromOpenCV(K, D, *model, size.width, size.height,
                                                    where + " (distortion_model " + lensModelName(*model) + ")")
                          : CameraModel::fromOpenCV(K, D, size.width, size.height, where);
  if (info) {
    cv::FileNode e = fs["avg_reprojection_error"];
    if (!e.empty() && e.isReal()) info->avg_reprojection_error = static_cast<double>(e);
    cv::FileNode n = fs["nr_of_frames"];
    if (!n.empty() && n.isInt()) info->views_used = static_cast<int>(n);
  }
  return cam;
}

void saveCamera(const fs::path& path, const CameraModel& camera, const CameraFileInfo& info, Overwrite policy) {
  camera.validate("camera to save as " + path.string());
  writeAtomically(
      path,
      [&](const fs::path& tmp) {
        cv::FileStorage fs(tmp.string(), cv::FileStorage::WRITE);
        if (!fs.isOpened()) throw InputError(path.string() + ": cannot open for writing");
        fs << "armcal_format"
           << "armcal.camera";
        fs << "armcal_format_version" << 2;
        fs << "camera_name" << info.camera_name;
        fs << "image_width" << camera.width;
        fs << "image_height" << camera.height;
        if (info.views_used) fs << "nr_of_frames" << *info.views_used;
        fs << "distortion_model" << lensModelName(camera.lens);
        // OpenCV's calibration sample: fisheye_model 0/1, the coefficients as its calibration returns
        // them (brown 1x5 as armcal always wrote it; rational 8x1, with thin prism 12x1, fisheye 4x1).
        fs << "fisheye_model" << (camera.lens == LensModel::kFisheye ? 1 : 0);
        fs << "camera_matrix" << camera.cameraMatrix();
        const cv::Mat D = camera.distCoeffs();
        fs << "distortion_coefficients" << (camera.lens == LensModel::kBrown ? D : cv::Mat(D.t()));
        if (info.avg_reprojection_error) fs << "avg_reprojection_error" << *info.avg_reprojection_error;
        fs.release();
      },
      policy);
}

std::string rosDistortionModel(LensModel model) {
  switch (model) {
    case LensModel::kBrown:
      return "plumb_bob";
    case LensModel::kRational:
      return "rational_polynomial";
    case LensModel::kFisheye:
      return "equidistant";
    case LensModel::kRationalPrism:
      break;
  }
  throw InputError(
      "ROS camera_info has no distortion_model for the rational+prism lens (its thin prism terms "
      "s1..s4); write the OpenCV YAML camera file instead");
}

std::string rosCameraInfoYaml(const CameraModel& c, const CameraFileInfo& info) {
  const std::string model = rosDistortionModel(c.lens);
  std::ostringstream o;
  o << std::setprecision(17);
  o << "# ROS sensor_msgs/CameraInfo (camera_calibration_parsers format), written by armcal\n";
  o << "image_width: " << c.width << "\n";
  o << "image_height: " << c.height << "\n";
  o << "camera_name: " << info.camera_name << "\n";
  o << "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [" << c.fx << ", 0, " << c.cx << ", 0, " << c.fy << ", " << c.cy
    << ", 0, 0, 1]\n";
  o << "distortion_model: " << model << "\n";
  const std::vector<double> d = c.coefficients();
  o << "distortion_coefficients:\n  rows: 1\n  cols: " << d.size() << "\n  data: [";
  for (std::size_t i = 0; i < d.size(); ++i) o << (i ? ", " : "") << d[i];
  o << "]\n";
  o << "rectification_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n";
  o << "projection_matrix:\n  rows: 3\n  cols: 4\n  data: [" << c.fx << ", 0, " << c.cx << ", 0, 0, " << c.fy << ", "
    << c.cy << ", 0, 0, 0, 1, 0]\n";
  return o.str();
}

}  // namespace armcal
