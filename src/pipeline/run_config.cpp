#include "armcal/pipeline/run_config.hpp"

#include <algorithm>
#include <cmath>

#include "armcal/core/error.hpp"
#include "armcal/core/number_check.hpp"
#include "armcal/core/units.hpp"
#include "armcal/core/yaml_keys.hpp"
#include "armcal/core/yaml_util.hpp"
#include "armcal/kinematics/robot_model.hpp"
#include "armcal/markers/marker_map.hpp"

namespace armcal {
namespace fs = std::filesystem;

namespace {

// Non-throwing file tests: a name the system refuses (too long, a folder without permission) is
// reported as "not found" by the caller, naming the field, instead of a filesystem_error.
bool pathExists(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}
bool isFolder(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

// The regular files of `dir` (empty when it cannot be listed).
std::vector<fs::path> regularFiles(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code ec2;
    if (it->is_regular_file(ec2)) files.push_back(it->path());
  }
  return files;
}

bool isImageFile(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" || ext == ".tiff";
}

// Shell-style match of `*` and `?` (no character classes).
bool wildcardMatch(const std::string& pattern, const std::string& name) {
  std::size_t p = 0, n = 0, star = std::string::npos, mark = 0;
  while (n < name.size()) {
    if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == name[n])) {
      ++p, ++n;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++, mark = n;
    } else if (star != std::string::npos) {
      p = star + 1, n = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

/// `image_size: [W, H]` (1 to 100000 px each).
cv::Size imageSizeField(const YAML::Node& node, const std::string& where) {
  const std::string fw = where + ": field 'image_size'";
  const YAML::Node n = node["image_size"];
  if (!n.IsSequence() || n.size() != 2) throw InputError(fw + ": expected [width, height] in pixels");
  int wh[2] = {0, 0};
  for (std::size_t i = 0; i < 2; ++i) {
    const std::string text = n[i].IsScalar() ? n[i].Scalar() : std::string("a non-scalar");
    try {
      wh[i] = n[i].as<int>();
    } catch (const YAML::Exception&) {
      throw InputError(fw + ": expected [width, height] as integers, got '" + text + "'");
    }
    if (wh[i] < 1 || wh[i] > 100000) throw InputError(fw + ": expected 1 to 100000 px each, got " + text);
  }
  return cv::Size(wh[0], wh[1]);
}

/// `model: NAME`, a lens model armcal knows (lensModelFromName).
LensModel lensModelField(const YAML::Node& node, const std::string& where) {
  const std::string name = yamlString(node, "model", where);
  const std::optional<LensModel> m = lensModelFromName(name);
  if (!m) {
    throw InputError(where + ": field 'model': unknown lens model '" + name +
                     "'; expected brown, rational, rational+prism or fisheye");
  }
  return *m;
}

std::vector<std::string> stringList(const YAML::Node& node, const std::string& key, const std::string& where) {
  const YAML::Node v = node[key];
  std::vector<std::string> out;
  if (!v) return out;
  try {
    if (v.IsScalar()) {
      out.push_back(v.as<std::string>());
    } else if (v.IsSequence()) {
      for (const auto& e : v) out.push_back(e.as<std::string>());
    } else {
      throw InputError(where + ": field '" + key + "': expected a file name or a list of them");
    }
  } catch (const YAML::Exception&) {
    throw InputError(where + ": field '" + key + "': expected a file name or a list of them");
  }
  return out;
}

fs::path existingPath(const fs::path& folder, const std::string& value, const std::string& where) {
  const fs::path p = fs::path(value).is_absolute() ? fs::path(value) : folder / value;
  if (!pathExists(p)) throw InputError(where + ": file not found: " + p.string());
  return fs::absolute(p).lexically_normal();
}

// A file (relative to the config) or a preset name from `presets`.
std::string fileOrPreset(const fs::path& folder, const std::string& value, const std::vector<std::string>& presets,
                         const std::string& where) {
  const fs::path p = fs::path(value).is_absolute() ? fs::path(value) : folder / value;
  if (pathExists(p)) return fs::absolute(p).lexically_normal().string();
  if (std::find(presets.begin(), presets.end(), value) != presets.end()) return value;
  std::string list;
  for (const auto& n : presets) list += (list.empty() ? "" : ", ") + n;
  throw InputError(where + ": '" + value + "' is neither an existing file (" + p.string() + ") nor a built-in name (" +
                   list + ")");
}

void checkKeys(const YAML::Node& node, const std::vector<std::string>& allowed, const std::string& where) {
  requireKnownKeys(node, allowed, where);
}

}  // namespace

std::vector<fs::path> expandImageList(const std::vector<std::string>& entries, const fs::path& folder,
                                      const std::string& where) {
  std::vector<fs::path> out;
  for (const std::string& e : entries) {
    const fs::path p = fs::path(e).is_absolute() ? fs::path(e) : folder / e;
    std::vector<fs::path> found;
    const std::string leaf = p.filename().string();
    if (leaf.find_first_of("*?") != std::string::npos) {
      const fs::path dir = p.parent_path();
      if (!isFolder(dir)) throw InputError(where + ": folder not found: " + dir.string() + " (in '" + e + "')");
      for (const auto& f : regularFiles(dir)) {
        if (wildcardMatch(leaf, f.filename().string())) found.push_back(f);
      }
    } else if (isFolder(p)) {
      for (const auto& f : regularFiles(p)) {
        if (isImageFile(f)) found.push_back(f);
      }
    } else if (pathExists(p)) {
      found.push_back(p);
    } else {
      throw InputError(where + ": file not found: " + p.string());
    }
    if (found.empty()) throw InputError(where + ": '" + e + "' matches no image file");
    std::sort(found.begin(), found.end());
    for (auto& f : found) out.push_back(fs::absolute(f).lexically_normal());
  }
  return out;
}

static RunConfig loadRunConfigBody(const fs::path& path) {
  if (!pathExists(path)) throw InputError(path.string() + ": config file not found");
  const YAML::Node root = loadYamlFile(path);
  const std::string where = path.string();
  if (!root.IsMap()) throw InputError(where + ": expected a YAML mapping (format: " + kRunConfigFormat + ")");
  const std::string format = yamlString(root, "format", where);
  if (format != kRunConfigFormat) {
    throw InputError(where + ": field 'format': expected '" + std::string(kRunConfigFormat) + "', got '" + format +
                     "'");
  }
  const int version = yamlInt(root, "format_version", where);
  if (version < 1 || version > kRunConfigFormatVersion) {
    throw InputError(where + ": field 'format_version': this armcal reads version 1, got " + std::to_string(version));
  }
  checkKeys(root,
            {"format", "format_version", "name", "camera", "map", "robot", "dataset", "validation", "identification",
             "ik", "report"},
            where);

  RunConfig cfg;
  cfg.file = fs::absolute(path).lexically_normal();
  cfg.folder = cfg.file.parent_path();
  cfg.name = root["name"] ? yamlString(root, "name", where) : cfg.file.stem().string();
  nlohmann::json resolved = {
      {"format", kRunConfigFormat}, {"format_version", kRunConfigFormatVersion}, {"name", cfg.name}};

  // camera
  const YAML::Node cam = yamlRequire(root, "camera", where);
  const std::string cw = where + ": camera";
  checkKeys(cam, {"file", "chessboard", "truth", "image_size"}, cw);
  if (cam["image_size"] && !cam["file"])
    throw InputError(cw + ": field 'image_size' is for a camera 'file' without one");
  if (cam["file"] && cam["chessboard"]) throw InputError(cw + ": give either 'file' or 'chessboard', not both");
  if (cam["file"]) {
    cfg.camera.file = existingPath(cfg.folder, yamlString(cam, "file", cw), cw + ": field 'file'");
    resolved["camera"]["file"] = cfg.camera.file.string();
    if (cam["image_size"]) {
      cfg.camera.image_size = imageSizeField(cam, cw);
      resolved["camera"]["image_size"] = {cfg.camera.image_size->width, cfg.camera.image_size->height};
    }
  } else if (cam["chessboard"]) {
    const YAML::Node cb = cam["chessboard"];
    const std::string bw = cw + ": chessboard";
    checkKeys(cb, {"images", "cols", "rows", "square", "model"}, bw);
    const auto entries = stringList(cb, "images", bw);
    if (entries.empty()) throw InputError(bw + ": missing field 'images' (files, folders or patterns)");
    cfg.camera.chessboard_images = expandImageList(entries, cfg.folder, bw + ": field 'images'");
    if (cb["cols"]) cfg.camera.cols = yamlInt(cb, "cols", bw);
    if (cb["rows"]) cfg.camera.rows = yamlInt(cb, "rows", bw);
    cfg.camera.square = yamlDoubleOr(cb, "square", cfg.camera.square, bw);
    if (cfg.camera.cols < 2 || cfg.camera.rows < 2) {
      throw InputError(bw + ": 'cols' and 'rows' are inner corners and must be >= 2");
    }
    if (!(cfg.camera.square > 0)) throw InputError(bw + ": field 'square': must be positive metres");
    if (cfg.camera.chessboard_images.size() < 3) {
      throw InputError(bw + ": field 'images': need at least 3 chessboard images, found " +
                       std::to_string(cfg.camera.chessboard_images.size()));
    }
    if (cb["model"]) cfg.camera.model = lensModelField(cb, bw);
    auto& j = resolved["camera"]["chessboard"];
    j["cols"] = cfg.camera.cols, j["rows"] = cfg.camera.rows, j["square"] = cfg.camera.square;
    if (cb["model"]) j["model"] = lensModelName(cfg.camera.model);
    for (const auto& f : cfg.camera.chessboard_images) j["images"].push_back(f.string());
  } else {
    throw InputError(cw + ": give 'file' (an existing camera file) or 'chessboard' (images to calibrate from)");
  }
  if (cam["truth"]) {
    cfg.camera.truth_file = existingPath(cfg.folder, yamlString(cam, "truth", cw), cw + ": field 'truth'");
    resolved["camera"]["truth"] = cfg.camera.truth_file.string();
  }

  // dataset, map, robot
  const fs::path ds = existingPath(cfg.folder, yamlString(root, "dataset", where), where + ": field 'dataset'");
  if (isFolder(ds) && !pathExists(ds / "dataset.yaml")) {
    throw InputError(where + ": field 'dataset': " + ds.string() + " has no dataset.yaml (docs/formats/dataset.md)");
  }
  cfg.dataset_dir = ds;
  resolved["dataset"] = ds.string();
  if (root["map"]) {
    cfg.map = fileOrPreset(cfg.folder, yamlString(root, "map", where), markerMapPresetNames(), where + ": field 'map'");
  }
  if (root["robot"]) {
    cfg.robot =
        fileOrPreset(cfg.folder, yamlString(root, "robot", where), robotPresetNames(), where + ": field 'robot'");
  }
  resolved["map"] = cfg.map;
  resolved["robot"] = cfg.robot;

  // validation
  if (const YAML::Node v = root["validation"]) {
    const std::string vw = where + ": validation";
    checkKeys(v, {"images", "true_distance", "max_dataset_images"}, vw);
    const auto entries = stringList(v, "images", vw);
    if (!entries.empty()) cfg.validation.images = expandImageList(entries, cfg.folder, vw + ": field 'images'");
    if (v["true_distance"]) {
      const double d = yamlDouble(v, "true_distance", vw);
      if (!(d > 0)) throw InputError(vw + ": field 'true_distance': must be positive metres");
      cfg.validation.true_distance = d;
    }
    if (v["max_dataset_images"]) cfg.validation.max_dataset_images = yamlInt(v, "max_dataset_images", vw);
    if (cfg.validation.max_dataset_images < 1) throw InputError(vw + ": field 'max_dataset_images': must be >= 1");
  }
  for (const auto& f : cfg.validation.images) resolved["validation"]["images"].push_back(f.string());
  if (cfg.validation.true_distance) resolved["validation"]["true_distance"] = *cfg.validation.true_distance;
  resolved["validation"]["max_dataset_images"] = cfg.validation.max_dataset_images;

  // identification
  auto& id = cfg.identification;
  if (const YAML::Node n = root["identification"]) {
    const std::string iw = where + ": identification";
    checkKeys(n,
              {"loss", "loss_scale_px", "pixel_sigma", "joint_sigma", "joint_sigma_deg", "refine_intrinsics", "fixed",
               "max_iterations"},
              iw);
    if (n["loss"]) id.loss = yamlString(n, "loss", iw);
    if (id.loss != "none" && id.loss != "huber" && id.loss != "cauchy") {
      throw InputError(iw + ": field 'loss': expected none, huber or cauchy, got '" + id.loss + "'");
    }
    id.loss_scale_px = yamlDoubleOr(n, "loss_scale_px", id.loss_scale_px, iw);
    id.pixel_sigma = yamlDoubleOr(n, "pixel_sigma", id.pixel_sigma, iw);
    if (n["joint_sigma"] && n["joint_sigma_deg"])
      throw InputError(iw + ": give joint_sigma or joint_sigma_deg, not both");
    if (n["joint_sigma"]) {
      id.joint_sigma = yamlDouble(n, "joint_sigma", iw);
      requireNumber(iw + ": field 'joint_sigma'", id.joint_sigma, NumberRange::between(0, M_PI / 2, "rad"));
    }
    if (n["joint_sigma_deg"]) {
      const double deg = yamlDouble(n, "joint_sigma_deg", iw);
      requireNumber(iw + ": field 'joint_sigma_deg'", deg, NumberRange::between(0, 90, "deg"));
      id.joint_sigma = units::radiansFromDegrees(deg);
    }
    if (n["refine_intrinsics"]) {
      try {
        id.refine_intrinsics = n["refine_intrinsics"].as<bool>();
      } catch (const YAML::Exception&) {
        throw InputError(iw + ": field 'refine_intrinsics': expected true or false");
      }
    }
    id.fixed = stringList(n, "fixed", iw);
    if (n["max_iterations"]) id.max_iterations = yamlInt(n, "max_iterations", iw);
    requireNumber(iw + ": field 'loss_scale_px'", id.loss_scale_px, NumberRange::positive("px").upTo(1000));
    requireNumber(iw + ": field 'pixel_sigma'", id.pixel_sigma, NumberRange::between(1e-3, 100, "px"));
    if (id.max_iterations < 1) throw InputError(iw + ": field 'max_iterations': must be >= 1");
  }
  resolved["identification"] = {{"loss", id.loss},
                                {"loss_scale_px", id.loss_scale_px},
                                {"pixel_sigma", id.pixel_sigma},
                                {"joint_sigma", id.joint_sigma},
                                {"refine_intrinsics", id.refine_intrinsics},
                                {"fixed", id.fixed},
                                {"max_iterations", id.max_iterations}};
  if (const YAML::Node n = root["ik"]) {
    checkKeys(n, {"paper_target"}, where + ": ik");
    cfg.paper_ik_target = n["paper_target"] ? n["paper_target"].as<bool>() : true;
  }
  resolved["ik"]["paper_target"] = cfg.paper_ik_target;
  if (const YAML::Node n = root["report"]) {
    checkKeys(n, {"thumbnails"}, where + ": report");
    if (n["thumbnails"]) cfg.report_thumbnails = yamlInt(n, "thumbnails", where + ": report");
    if (cfg.report_thumbnails < 0) throw InputError(where + ": report: field 'thumbnails': must be >= 0");
  }
  resolved["report"]["thumbnails"] = cfg.report_thumbnails;
  cfg.resolved = resolved;
  return cfg;
}

RunConfig loadRunConfig(const fs::path& path) {
  return withYamlErrors(path.string(), [&] { return loadRunConfigBody(path); });
}

}  // namespace armcal
