// python/src/bind_camera.cpp — armcal's camera module in Python: the camera model, camera files,
// undistortion, calibration patterns, pattern detection and calibration.
#include <filesystem>
#include <optional>

#include "armcal/camera/calibration.hpp"
#include "armcal/camera/camera_io.hpp"
#include "armcal/camera/camera_model.hpp"
#include "armcal/camera/image_file.hpp"
#include "armcal/camera/undistort.hpp"
#include "armcal/core/error.hpp"
#include "armcal/markers/marker_map.hpp"
#include "convert.hpp"

namespace armcal::py {

namespace {

Overwrite policyOf(bool overwrite) { return overwrite ? Overwrite::kAllow : Overwrite::kRefuse; }

Points2 projectPoints(const CameraModel& c, const Points3& cam_p) {
  Points2 out(cam_p.rows(), 2);
  for (Eigen::Index i = 0; i < cam_p.rows(); ++i) {
    if (!(cam_p(i, 2) > 0)) {
      throw InputError("project: point " + std::to_string(i) + " has z = " + std::to_string(cam_p(i, 2)) +
                       " m; points must lie in front of the camera (z > 0)");
    }
    out.row(i) = c.project(cam_p.row(i).transpose()).transpose();
  }
  return out;
}

Points2 unprojectPoints(const CameraModel& c, const Points2& q_px) {
  Points2 out(q_px.rows(), 2);
  for (Eigen::Index i = 0; i < q_px.rows(); ++i) {
    const Unprojection u = c.unproject(q_px.row(i).transpose());
    if (!u.converged) {
      throw NotConvergedError("unproject: pixel " + std::to_string(i) + " (" + std::to_string(q_px(i, 0)) + ", " +
                              std::to_string(q_px(i, 1)) + ") did not converge (residual " +
                              std::to_string(u.residual) + " normalised units): outside the lens model's valid range");
    }
    out.row(i) = u.xy.transpose();
  }
  return out;
}

std::vector<double> distOf(const CameraModel& c) { return c.coefficients(); }

/// "k1, k2, p1, p2, k3": the names of the lens's coefficients, for messages.
std::string coefficientList(LensModel lens) {
  std::string s;
  for (const std::string& n : lensCoefficientNames(lens)) s += (s.empty() ? "" : ", ") + n;
  return s;
}

/// Sets the lens's coefficients (lensCoefficientCount(c.lens) of them); the rest of `dist` becomes 0.
void setDist(CameraModel& c, const std::vector<double>& d) {
  const std::size_t n = static_cast<std::size_t>(lensCoefficientCount(c.lens));
  if (d.size() != n) {
    throw InputError("dist: the " + lensModelName(c.lens) + " lens has " + std::to_string(n) + " coefficients (" +
                     coefficientList(c.lens) + "), got " + std::to_string(d.size()));
  }
  std::fill(c.dist.begin(), c.dist.end(), 0.0);
  std::copy(d.begin(), d.end(), c.dist.begin());
}

/// The model named `name` (armcal's or ROS's name); InputError listing the names otherwise.
LensModel lensOf(const std::string& name) {
  const std::optional<LensModel> m = lensModelFromName(name);
  if (!m) {
    throw InputError("lens: unknown lens model '" + name +
                     "'; expected brown, rational, rational+prism or fisheye (or the ROS names plumb_bob, "
                     "rational_polynomial, equidistant)");
  }
  return *m;
}

/// Changes the lens model; the coefficients become 0 (they mean something else in the new model).
void setLens(CameraModel& c, const std::string& name) {
  const LensModel m = lensOf(name);
  if (m != c.lens) std::fill(c.dist.begin(), c.dist.end(), 0.0);
  c.lens = m;
}

std::optional<cv::Size> sizeOf(const std::optional<std::pair<int, int>>& wh) {
  if (!wh) return std::nullopt;
  return cv::Size(wh->first, wh->second);
}

CameraFileInfo infoOr(const std::optional<CameraFileInfo>& info) { return info ? *info : CameraFileInfo{}; }

ViewObservation viewFromCorners(const Points2& image_points, const Points3& object_points, std::pair<int, int> size,
                                const std::string& name, const std::vector<int>& ids) {
  if (image_points.rows() != object_points.rows()) {
    throw InputError("view " + name + ": " + std::to_string(image_points.rows()) + " image points but " +
                     std::to_string(object_points.rows()) + " object points");
  }
  if (!ids.empty() && ids.size() != static_cast<std::size_t>(image_points.rows())) {
    throw InputError("view " + name + ": " + std::to_string(ids.size()) + " ids for " +
                     std::to_string(image_points.rows()) + " points");
  }
  ViewObservation v;
  v.name = name;
  v.image_size = cv::Size(size.first, size.second);
  v.ids = ids;
  for (Eigen::Index i = 0; i < image_points.rows(); ++i) {
    v.image_points.emplace_back(static_cast<float>(image_points(i, 0)), static_cast<float>(image_points(i, 1)));
    v.object_points.emplace_back(static_cast<float>(object_points(i, 0)), static_cast<float>(object_points(i, 1)),
                                 static_cast<float>(object_points(i, 2)));
  }
  v.usable = !v.image_points.empty();
  if (!v.usable) v.rejection = "no corners";
  return v;
}

}  // namespace

void bindCamera(pyb::module_& m) {
  using namespace pybind11::literals;

  pyb::class_<CameraModel>(m, "CameraModel",
                           "A calibrated camera: image size, intrinsics and a lens model with its distortion "
                           "coefficients — brown (OpenCV's default k1, k2, p1, p2, k3), rational (k1…k6, p1, p2), "
                           "rational+prism (+ s1…s4) or fisheye (equidistant k1…k4, cv2.fisheye). Pixel centres at "
                           "integer coordinates; camera axes x right, y down, z forward (docs/conventions.md).")
      .def(pyb::init<>())
      .def(pyb::init([](int width, int height, double fx, double fy, double cx, double cy,
                        const std::optional<std::vector<double>>& dist, const std::string& lens) {
             CameraModel c;
             c.lens = lensOf(lens);
             c.width = width;
             c.height = height;
             c.fx = fx;
             c.fy = fy;
             c.cx = cx;
             c.cy = cy;
             setDist(c, dist.value_or(std::vector<double>(static_cast<std::size_t>(lensCoefficientCount(c.lens)), 0.0)));
             c.validate("CameraModel");
             return c;
           }),
           "width"_a, "height"_a, "fx"_a, "fy"_a, "cx"_a, "cy"_a, "dist"_a = pyb::none(), "lens"_a = "brown",
           "A camera from its size (px), focal lengths and principal point (px), lens model (\"brown\", "
           "\"rational\", \"rational+prism\", \"fisheye\") and that model's distortion coefficients in OpenCV "
           "order (None: all zero).")
      .def_readwrite("width", &CameraModel::width, "Image width, pixels.")
      .def_readwrite("height", &CameraModel::height, "Image height, pixels.")
      .def_readwrite("fx", &CameraModel::fx, "Focal length along x, pixels.")
      .def_readwrite("fy", &CameraModel::fy, "Focal length along y, pixels.")
      .def_readwrite("cx", &CameraModel::cx, "Principal point x, pixels (pixel-centre convention).")
      .def_readwrite("cy", &CameraModel::cy, "Principal point y, pixels (pixel-centre convention).")
      .def_property("lens", [](const CameraModel& c) { return lensModelName(c.lens); }, &setLens,
                    "Lens model: \"brown\", \"rational\", \"rational+prism\" or \"fisheye\". Setting another "
                    "model zeroes the coefficients.")
      .def_property("dist", &distOf, &setDist,
                    "The lens model's distortion coefficients in OpenCV order (brown k1 k2 p1 p2 k3; rational + k4 "
                    "k5 k6; rational+prism + s1 s2 s3 s4; fisheye k1 k2 k3 k4), as many as the model has.")
      .def_property_readonly("dist_names", [](const CameraModel& c) { return lensCoefficientNames(c.lens); },
                             "Names of the coefficients in `dist`, e.g. ['k1', 'k2', 'p1', 'p2', 'k3'].")
      .def("camera_matrix",
           [](const CameraModel& c) {
             Eigen::Matrix3d K;
             K << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1;
             return K;
           },
           "3×3 camera matrix K, as OpenCV expects it.")
      .def("project", &projectPoints, "cam_p"_a,
           "Pixels (N×2) of camera-frame points (N×3, metres, z > 0).")
      .def("project_normalized",
           [](const CameraModel& c, const Points2& xy) {
             Points2 out(xy.rows(), 2);
             for (Eigen::Index i = 0; i < xy.rows(); ++i) out.row(i) = c.projectNormalized(xy.row(i).transpose()).transpose();
             return out;
           },
           "xy"_a, "Distorted pixels (N×2) of undistorted normalised coordinates (x/z, y/z) (N×2).")
      .def("unproject", &unprojectPoints, "q_px"_a,
           "Undistorted normalised coordinates (x/z, y/z) (N×2) of pixels (N×2), by Newton's method on the "
           "distortion to 1e-12; NotConvergedError naming the pixel when one does not converge.")
      .def("undistort_points",
           [](const CameraModel& c, const Points2& q_px) {
             Points2 xy = unprojectPoints(c, q_px);
             for (Eigen::Index i = 0; i < xy.rows(); ++i) {
               xy(i, 0) = c.fx * xy(i, 0) + c.cx;
               xy(i, 1) = c.fy * xy(i, 1) + c.cy;
             }
             return xy;
           },
           "q_px"_a,
           "Pixels (N×2) of the same camera without distortion (same K): what Undistorter moves each pixel to.")
      .def("validate", &CameraModel::validate, "where"_a = "camera",
           "InputError naming `where` if sizes or focal lengths are not positive or a value is not finite.")
      .def("__repr__", [](const CameraModel& c) {
        // Python's shortest round-trip spelling of every number.
        auto f = [](double x) { return pyb::repr(pyb::float_(x)).cast<std::string>(); };
        std::string s = "CameraModel(width=" + std::to_string(c.width) + ", height=" + std::to_string(c.height) +
                        ", fx=" + f(c.fx) + ", fy=" + f(c.fy) + ", cx=" + f(c.cx) + ", cy=" + f(c.cy) + ", dist=[";
        const std::vector<double> d = c.coefficients();
        for (std::size_t i = 0; i < d.size(); ++i) s += (i ? ", " : "") + f(d[i]);
        return s + "], lens='" + lensModelName(c.lens) + "')";
      });

  m.def("paper_camera", &paperBaslerCamera,
        "The camera of the paper (eqs. 9–10): Basler aCA2440-20gc + 12 mm lens at 2430×1984, fx 7567, fy 7590, "
        "cx 1239, cy 1023, distortion (−0.263, −4.48, −2.89e−3, −6.08e−4, 51.3).");

  pyb::class_<CameraFileInfo>(m, "CameraFileInfo", "Optional metadata stored beside the model in a camera file.")
      .def(pyb::init<>())
      .def_readwrite("avg_reprojection_error", &CameraFileInfo::avg_reprojection_error,
                     "RMS reprojection error of the calibration, px (None when absent).")
      .def_readwrite("views_used", &CameraFileInfo::views_used, "Number of views in the calibration (None when absent).")
      .def_readwrite("camera_name", &CameraFileInfo::camera_name, "Name written to ROS camera_info.");

  m.def("load_camera",
        [](const std::filesystem::path& p, const std::optional<std::pair<int, int>>& image_size) {
          return loadCamera(p, nullptr, sizeOf(image_size));
        },
        "path"_a, "image_size"_a = pyb::none(),
        "Loads a camera: OpenCV FileStorage YAML/XML/JSON (any lens model; its distortion_model key or, for "
        "files OpenCV wrote, the coefficient count) or ROS camera_info YAML (plumb_bob, rational_polynomial, "
        "equidistant). image_size=(width, height) px for a file without one (OpenCV's tutorial files). "
        "InputError naming the file and the field that is missing or malformed, or the unsupported model.");
  m.def("load_camera_with_info",
        [](const std::filesystem::path& p, const std::optional<std::pair<int, int>>& image_size) {
          CameraFileInfo info;
          CameraModel c = loadCamera(p, &info, sizeOf(image_size));
          return std::make_pair(c, info);
        },
        "path"_a, "image_size"_a = pyb::none(), "As load_camera, and the file's metadata: (camera, info).");
  m.def("save_camera",
        [](const std::filesystem::path& p, const CameraModel& c, const std::optional<CameraFileInfo>& info,
           bool overwrite) { saveCamera(p, c, infoOr(info), policyOf(overwrite)); },
        "path"_a, "camera"_a, "info"_a = pyb::none(), "overwrite"_a = false,
        "Writes the camera as OpenCV FileStorage YAML (readable by cv2.FileStorage), atomically; an existing file "
        "is refused (InputError) unless overwrite=True.");
  m.def("ros_camera_info_yaml",
        [](const CameraModel& c, const std::optional<CameraFileInfo>& info) { return rosCameraInfoYaml(c, infoOr(info)); },
        "camera"_a, "info"_a = pyb::none(),
        "The ROS sensor_msgs/CameraInfo YAML text (camera_calibration_parsers format).");
  m.def("save_ros_camera_info",
        [](const std::filesystem::path& p, const CameraModel& c, const std::optional<CameraFileInfo>& info,
           bool overwrite) { writeTextAtomically(p, rosCameraInfoYaml(c, infoOr(info)), policyOf(overwrite)); },
        "path"_a, "camera"_a, "info"_a = pyb::none(), "overwrite"_a = false,
        "Writes the ROS camera_info YAML file atomically (load_camera reads it back).");
  m.def("read_gray_image", [](const std::filesystem::path& p) { return matToArray(readGrayImage(p)); }, "path"_a,
        "Reads an image as 8-bit grey (H×W uint8). InputError naming the file when it is missing, unreadable, "
        "truncated or not decodable.");

  pyb::class_<Undistorter>(m, "Undistorter",
                           "Undistorts images of one camera: OpenCV's remap tables computed once, applied to any "
                           "number of images (bilinear).")
      .def(pyb::init<const CameraModel&, std::optional<double>>(), "camera"_a, "alpha"_a = pyb::none(),
           "alpha None keeps K; otherwise free scaling in [0, 1] (0: only valid pixels, 1: every source pixel).")
      .def("apply", [](const Undistorter& u, const pyb::array& image) {
             cv::Mat in = imageView(image, "image");
             cv::Mat out;
             {
               pyb::gil_scoped_release release;
               out = u.apply(in);
             }
             return matToArray(out);
           },
           "image"_a, "The undistorted image (same size and type). InputError when its size differs from the camera's.")
      .def_property_readonly("output_camera", &Undistorter::outputCamera,
                             "The distortion-free camera of the output images.");

  pyb::class_<CalibrationPattern>(m, "CalibrationPattern",
                                  "A calibration target: a chessboard of cols × rows inner corners or a ChArUco "
                                  "board of squares_x × squares_y squares (OpenCV's layout and corner ids).")
      .def_static("chessboard",
                  [](int cols, int rows, double square) {
                    CalibrationPattern p = CalibrationPattern::chessboard(cols, rows, square);
                    p.validate();
                    return p;
                  },
                  "cols"_a, "rows"_a, "square"_a, "A chessboard: inner corners along a row and a column, square side in metres.")
      .def_static("charuco",
                  [](int sx, int sy, double square, double marker, const std::string& dictionary) {
                    CalibrationPattern p = CalibrationPattern::charuco(sx, sy, square, marker, loadDictionary(dictionary), dictionary);
                    p.validate();
                    return p;
                  },
                  "squares_x"_a, "squares_y"_a, "square"_a, "marker"_a, "dictionary"_a = "DICT_6X6_250",
                  "A ChArUco board: squares, square and marker sides (metres), an OpenCV dictionary name or file.")
      .def_property_readonly("kind", [](const CalibrationPattern& p) {
        return p.kind == PatternKind::kChessboard ? "chessboard" : "charuco";
      }, "\"chessboard\" or \"charuco\".")
      .def_readonly("cols", &CalibrationPattern::cols, "Chessboard: inner corners along a row.")
      .def_readonly("rows", &CalibrationPattern::rows, "Chessboard: inner corners along a column.")
      .def_readonly("squares_x", &CalibrationPattern::squares_x, "ChArUco: squares along x.")
      .def_readonly("squares_y", &CalibrationPattern::squares_y, "ChArUco: squares along y.")
      .def_readonly("square", &CalibrationPattern::square, "Square side, metres.")
      .def_readonly("marker", &CalibrationPattern::marker, "ChArUco: marker side, metres.")
      .def_readonly("dictionary_name", &CalibrationPattern::dictionary_name, "ChArUco: dictionary name.")
      .def("corner_count", &CalibrationPattern::cornerCount, "Corners a full view shows.")
      .def("chessboard_points", [](const CalibrationPattern& p) {
             const auto pts = p.chessboardPoints();
             Points3 out(static_cast<Eigen::Index>(pts.size()), 3);
             for (std::size_t i = 0; i < pts.size(); ++i) out.row(static_cast<Eigen::Index>(i)) << pts[i].x, pts[i].y, pts[i].z;
             return out;
           },
           "Chessboard object points (N×3, target frame, metres), OpenCV's corner order.")
      .def("describe", &CalibrationPattern::describe, "One-line description.")
      .def("__repr__", &CalibrationPattern::describe);

  pyb::class_<CameraCalibrationOptions>(m, "CalibrationOptions", "Options of pattern detection and calibration.")
      .def(pyb::init<>())
      .def("__copy__", [](const CameraCalibrationOptions& o) { return o; }, "A copy of these options.")
      .def_readwrite("flags", &CameraCalibrationOptions::flags,
                     "OpenCV calibration flags (cv2.CALIB_FIX_ASPECT_RATIO, ...). Default 0.")
      .def_property("model", [](const CameraCalibrationOptions& o) { return lensModelName(o.model); },
                    [](CameraCalibrationOptions& o, const std::string& name) { o.model = lensOf(name); },
                    "Lens model to calibrate: \"brown\" (default), \"rational\", \"rational+prism\" or "
                    "\"fisheye\" (cv2.fisheye.calibrate; takes no flags).")
      .def_readwrite("lu_solver", &CameraCalibrationOptions::lu_solver,
                     "Solve each Levenberg–Marquardt step with LU (CALIB_USE_LU). Default True.")
      .def_readwrite("refine_markers", &CameraCalibrationOptions::refine_markers,
                     "ChArUco: recover missed markers with refineDetectedMarkers. Default False.")
      .def_readwrite("min_charuco_corners", &CameraCalibrationOptions::min_charuco_corners,
                     "A ChArUco view needs at least this many corners. Default 6.")
      .def_readwrite("min_views", &CameraCalibrationOptions::min_views, "Fewest usable views to solve. Default 3.")
      .def_readwrite("outlier_factor", &CameraCalibrationOptions::outlier_factor,
                     "A view is an outlier when its RMS > factor × median view RMS (and > median + 5 σ_MAD). Default 2.5.")
      .def_readwrite("edge_band", &CameraCalibrationOptions::edge_band,
                     "Width of the image border bands checked for corners, fraction. Default 0.1.")
      .def_readwrite("threads", &CameraCalibrationOptions::threads, "Detection threads; 0 = all cores. Default 0.");

  pyb::class_<ViewObservation>(m, "ViewObservation", "The pattern found (or not) in one image.")
      .def_static("from_corners", &viewFromCorners, "image_points"_a, "object_points"_a, "image_size"_a,
                  "name"_a = "", "ids"_a = std::vector<int>{},
                  "A view from corner arrays: pixels (N×2), target-frame points (N×3, metres), image size "
                  "(width, height) px, and ChArUco corner ids (empty for a chessboard).")
      .def_readonly("name", &ViewObservation::name, "File name or label.")
      .def_property_readonly("image_size", [](const ViewObservation& v) { return std::make_pair(v.image_size.width, v.image_size.height); },
                             "(width, height), px.")
      .def_readonly("usable", &ViewObservation::usable, "Enough corners found.")
      .def_readonly("rejection", &ViewObservation::rejection, "Why not usable (empty when usable).")
      .def_property_readonly("image_points", [](const ViewObservation& v) {
             Points2 out(static_cast<Eigen::Index>(v.image_points.size()), 2);
             for (std::size_t i = 0; i < v.image_points.size(); ++i) out.row(static_cast<Eigen::Index>(i)) << v.image_points[i].x, v.image_points[i].y;
             return out;
           }, "Corners (N×2), px (pixel-centre convention).")
      .def_property_readonly("object_points", [](const ViewObservation& v) {
             Points3 out(static_cast<Eigen::Index>(v.object_points.size()), 3);
             for (std::size_t i = 0; i < v.object_points.size(); ++i) out.row(static_cast<Eigen::Index>(i)) << v.object_points[i].x, v.object_points[i].y, v.object_points[i].z;
             return out;
           }, "The same corners in the target frame (N×3), metres.")
      .def_readonly("ids", &ViewObservation::ids, "ChArUco corner ids (empty for a chessboard).");

  m.def("detect_pattern",
        [](const pyb::array& image, const CalibrationPattern& pattern, const std::string& name,
           const std::optional<CameraCalibrationOptions>& options) {
          cv::Mat gray = grayView(image, "image");
          pyb::gil_scoped_release release;
          return detectPattern(gray, name, pattern, options.value_or(CameraCalibrationOptions{}));
        },
        "image"_a, "pattern"_a, "name"_a = "", "options"_a = pyb::none(),
        "Finds the pattern in one image (uint8 grey or BGR); a view without it comes back unusable with the reason.");
  m.def("detect_pattern_in_files",
        [](const std::vector<std::filesystem::path>& files, const CalibrationPattern& pattern,
           const std::optional<CameraCalibrationOptions>& options) {
          return detectPatternInFiles(files, pattern, options.value_or(CameraCalibrationOptions{}));
        },
        "files"_a, "pattern"_a, "options"_a = pyb::none(), nogil(),
        "Reads and detects every file (in parallel). InputError naming the file when one is missing, unreadable, "
        "truncated or of a different size than the first.");

  pyb::class_<ViewReport>(m, "ViewReport", "One view in the calibration report.")
      .def_readonly("name", &ViewReport::name, "File name or label.")
      .def_readonly("used", &ViewReport::used, "Part of the solve.")
      .def_readonly("rejection", &ViewReport::rejection, "Why it was not used.")
      .def_readonly("corners", &ViewReport::corners, "Corners found.")
      .def_readonly("rms_px", &ViewReport::rms_px, "RMS reprojection error of this view, px.")
      .def_readonly("worst_px", &ViewReport::worst_px, "Largest residual in this view, px.")
      .def_readonly("outlier", &ViewReport::outlier, "RMS far above the other views'.")
      .def_readonly("cam_T_target", &ViewReport::cam_T_target, "Estimated target pose (4×4).");
  pyb::class_<CoverageReport>(m, "CoverageReport", "How much of the image the corners of the used views reach.")
      .def_readonly("fraction", &CoverageReport::fraction, "Share of the image inside the union of the corner hulls, 0–1.")
      .def_readonly("left", &CoverageReport::left, "A corner lies in the left border band.")
      .def_readonly("right", &CoverageReport::right, "A corner lies in the right border band.")
      .def_readonly("top", &CoverageReport::top, "A corner lies in the top border band.")
      .def_readonly("bottom", &CoverageReport::bottom, "A corner lies in the bottom border band.");
  pyb::class_<CameraCalibrationResult>(m, "CalibrationResult", "A calibration and its quality.")
      .def_readonly("camera", &CameraCalibrationResult::camera, "The calibrated camera.")
      .def_readonly("rms_px", &CameraCalibrationResult::rms_px, "RMS reprojection error over every corner, px.")
      .def_readonly("worst_px", &CameraCalibrationResult::worst_px, "Largest single residual, px.")
      .def_readonly("worst_view", &CameraCalibrationResult::worst_view, "View holding the largest residual.")
      .def_property_readonly("std_dev", [](const CameraCalibrationResult& r) {
             return std::vector<double>(r.std_dev.begin(), r.std_dev.end());
           },
           "Standard deviations of fx, fy, cx, cy (px) and dist[0..4] (brown: k1, k2, p1, p2, k3) (Gauss–Newton "
           "covariance at the solution); 0 for a parameter fixed by the flags.")
      .def_readonly("lens_std_dev", &CameraCalibrationResult::lens_std_dev,
                    "Standard deviations of the lens model's coefficients, in `camera.dist` order (5 brown, 8 "
                    "rational, 12 rational+prism, 4 fisheye), same covariance.")
      .def_readonly("views", &CameraCalibrationResult::views, "Every view, in input order.")
      .def_readonly("views_used", &CameraCalibrationResult::views_used, "Views in the solve.")
      .def_readonly("corners_used", &CameraCalibrationResult::corners_used, "Corners in the solve.")
      .def_readonly("coverage", &CameraCalibrationResult::coverage, "Image coverage.")
      .def_readonly("warnings", &CameraCalibrationResult::warnings, "Human-readable warnings.")
      .def_readonly("pattern", &CameraCalibrationResult::pattern, "The pattern's description.")
      .def("file_info", &CameraCalibrationResult::fileInfo, "Metadata for save_camera.");
  m.def("calibrate_from_views",
        [](const std::vector<ViewObservation>& views, const CalibrationPattern& pattern,
           const std::optional<CameraCalibrationOptions>& options) {
          return calibrateCameraFromViews(views, pattern, options.value_or(CameraCalibrationOptions{}));
        },
        "views"_a, "pattern"_a, "options"_a = pyb::none(), nogil(),
        "Solves the calibration from detected views. NotFoundError when fewer than options.min_views views are "
        "usable (the message lists the rejected views), InputError for inconsistent image sizes or unsupported "
        "flags, NotConvergedError for a non-finite result.");
}

}  // namespace armcal::py
