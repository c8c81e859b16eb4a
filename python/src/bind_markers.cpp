// python/src/bind_markers.cpp — armcal's markers module in Python: marker maps (load, make, save,
// presets), detection with sub-pixel corners, both IPPE poses per marker and the map pose.
#include <optional>

#include "armcal/core/error.hpp"
#include "armcal/markers/map_detection.hpp"
#include "armcal/markers/map_pose.hpp"
#include "armcal/markers/marker_detector.hpp"
#include "armcal/markers/marker_map.hpp"
#include "armcal/markers/marker_pose.hpp"
#include "convert.hpp"

namespace armcal::py {

namespace {

Eigen::Matrix<double, 4, 2, Eigen::RowMajor> cornersArray(const MarkerCorners& c) {
  Eigen::Matrix<double, 4, 2, Eigen::RowMajor> m;
  for (int i = 0; i < 4; ++i) m.row(i) = c[static_cast<std::size_t>(i)].transpose();
  return m;
}

MarkerCorners cornersFrom(const Eigen::Matrix<double, 4, 2, Eigen::RowMajor>& m) {
  MarkerCorners c;
  for (int i = 0; i < 4; ++i) c[static_cast<std::size_t>(i)] = m.row(i).transpose();
  return c;
}

MarkerDetectorOptions checked(const std::optional<MarkerDetectorOptions>& o) {
  const MarkerDetectorOptions opt = o.value_or(MarkerDetectorOptions{});
  std::string why;
  if (!opt.IsValid(&why)) throw InputError("detector options: " + why);
  return opt;
}

}  // namespace

void bindMarkers(pyb::module_& m) {
  using namespace pybind11::literals;

  pyb::class_<MarkerPlacement>(m, "MarkerPlacement", "One marker of a map: id, centre (x, y) in the map frame "
                                                     "(metres), in-plane rotation about map z (radians), side (metres).")
      .def(pyb::init([](int id, double x, double y, double size, double rotation) {
             return MarkerPlacement{id, x, y, rotation, size};
           }),
           "id"_a, "x"_a, "y"_a, "size"_a, "rotation"_a = 0.0)
      .def_readwrite("id", &MarkerPlacement::id, "Marker id in the map's dictionary.")
      .def_readwrite("x", &MarkerPlacement::x, "Centre x in the map frame, metres.")
      .def_readwrite("y", &MarkerPlacement::y, "Centre y in the map frame, metres.")
      .def_readwrite("rotation", &MarkerPlacement::rotation, "In-plane rotation about map z, radians (counter-clockwise).")
      .def_readwrite("size", &MarkerPlacement::size, "Side length of the black square, metres.");

  pyb::class_<MarkerMap>(m, "MarkerMap", "A printed ArUco marker map: markers of one dictionary on a flat sheet "
                                         "(docs/formats/marker_map.md). SI units.")
      .def(pyb::init([](const std::string& name, const std::string& dictionary, const std::vector<MarkerPlacement>& markers) {
             MarkerMap map;
             map.name = name;
             map.dictionary_name = dictionary;
             map.dictionary = loadDictionary(dictionary);
             map.markers = markers;
             map.validate("MarkerMap");
             return map;
           }),
           "name"_a, "dictionary"_a, "markers"_a,
           "A map from its markers; InputError for duplicate ids, ids outside the dictionary, overlaps.")
      .def_readonly("name", &MarkerMap::name, "Map name.")
      .def_readonly("dictionary_name", &MarkerMap::dictionary_name, "Dictionary name or custom dictionary file.")
      .def_readonly("markers", &MarkerMap::markers, "The markers, in file order.")
      .def("index_of", &MarkerMap::indexOf, "id"_a, "Index of marker `id` in markers, or -1.")
      .def("map_T_marker", &MarkerMap::mapTMarker, "index"_a, "map_T_marker of markers[index] (4×4).")
      .def("corners_in_map", [](const MarkerMap& map, std::size_t i) {
             if (i >= map.markers.size()) throw InputError("corners_in_map: index " + std::to_string(i) + " out of range");
             const auto c = map.cornersInMap(i);
             return fromVector3(std::vector<Eigen::Vector3d>(c.begin(), c.end()));
           },
           "index"_a, "The 4 corners (4×3) of markers[index] in the map frame, conventions' order, metres.")
      .def("validate", &MarkerMap::validate, "where"_a = "map", "InputError naming `where` for an unusable map.")
      .def("__repr__", [](const MarkerMap& map) {
        return "MarkerMap('" + map.name + "', " + map.dictionary_name + ", " + std::to_string(map.markers.size()) + " markers)";
      });

  pyb::class_<MarkerNeighbour>(m, "MarkerNeighbour", "Two neighbouring markers and the true distance between their centres.")
      .def_readonly("id_a", &MarkerNeighbour::id_a, "Marker id a.")
      .def_readonly("id_b", &MarkerNeighbour::id_b, "Marker id b, right of (horizontal) or below (vertical) a.")
      .def_readonly("horizontal", &MarkerNeighbour::horizontal, "Same row (True) or same column.")
      .def_readonly("dx", &MarkerNeighbour::dx, "map_p(b) − map_p(a) along x, metres.")
      .def_readonly("dy", &MarkerNeighbour::dy, "map_p(b) − map_p(a) along y, metres.")
      .def_readonly("distance", &MarkerNeighbour::distance, "Centre distance, metres.");

  m.def("load_marker_map", [](const std::filesystem::path& p) { return loadMarkerMap(p); }, "path"_a,
        "Loads a map file (YAML); errors name the file and the field. The map is validated.");
  m.def("save_marker_map",
        [](const std::filesystem::path& p, const MarkerMap& map, bool overwrite) {
          saveMarkerMap(p, map, overwrite ? Overwrite::kAllow : Overwrite::kRefuse);
        },
        "path"_a, "map"_a, "overwrite"_a = false, "Writes a map file atomically (refused if it exists, unless overwrite).");
  m.def("marker_map_yaml", &markerMapYaml, "map"_a, "out_dir"_a = std::filesystem::path("."),
        "The map file text save_marker_map writes (a custom dictionary referenced relative to out_dir).");
  m.def("make_grid_map", &makeGridMap, "name"_a, "dictionary"_a, "cols"_a, "rows"_a, "first_id"_a, "size"_a,
        "pitch_x"_a, "pitch_y"_a, "column_major"_a = false,
        "A cols × rows grid of markers of side `size` (m), centre pitch (pitch_x, pitch_y) (m), ids from first_id, "
        "origin at the grid's centre; column_major numbers ids down each column first (as the paper's map a).");
  m.def("marker_map_preset", &markerMapPreset, "name"_a,
        "Built-in maps: \"paper_a\" (2×3, ids 14–19, 8 cm), \"paper_b\" (2×3, ids 20–25, 8 cm), \"paper_c\" (3×3, ids 1–9, 6 cm).");
  m.def("marker_map_preset_names", &markerMapPresetNames, "Names of the built-in maps.");
  m.def("marker_map_file_or_preset", &markerMapFileOrPreset, "name_or_path"_a,
        "The map file at that path when it exists, otherwise the built-in map of that name (InputError when neither).");
  m.def("marker_neighbours", &markerNeighbours, "map"_a,
        "For every marker its nearest neighbour to the right and below, with the true distances (paper Table 2).");

  pyb::class_<MarkerDetectorOptions>(m, "DetectorOptions", "Parameters of marker detection (defaults suit 640×480 photos and 2430×1984 frames).")
      .def(pyb::init<>())
      .def_property("refinement", [](const MarkerDetectorOptions& o) { return toString(o.refinement); },
                    [](MarkerDetectorOptions& o, const std::string& s) { o.refinement = parseCornerRefinement(s, "refinement"); },
                    "Corner refinement: \"edges\" (sub-pixel edge-line fits, default), \"subpix\" (cv2.cornerSubPix) or \"none\".")
      .def_readwrite("coarse_size", &MarkerDetectorOptions::coarse_size, "Fast search level: larger side ≥ this (px); 0 disables it. Default 256.")
      .def_readwrite("coarse_min_marker_px", &MarkerDetectorOptions::coarse_min_marker_px, "Smallest marker side the fast search accepts, coarse px. Default 20.")
      .def_readwrite("max_candidate_width", &MarkerDetectorOptions::max_candidate_width, "Thorough search image width limit, px (0: full resolution). Default 640.")
      .def_readwrite("full_resolution_fallback", &MarkerDetectorOptions::full_resolution_fallback, "Search again at full resolution when nothing is found. Default True.")
      .def_readwrite("aruco3_candidates", &MarkerDetectorOptions::aruco3_candidates, "Use OpenCV's ArUco3 candidate search. Default False.")
      .def_readwrite("min_marker_ratio", &MarkerDetectorOptions::min_marker_ratio, "Smallest marker side as a fraction of the searched image's larger side. Default 0.03.")
      .def_readwrite("edge_samples", &MarkerDetectorOptions::edge_samples, "Edge samples per marker edge. Default 32.")
      .def_readwrite("refine_iterations", &MarkerDetectorOptions::refine_iterations, "Edge refinement passes. Default 2.")
      .def_readwrite("edge_window_px", &MarkerDetectorOptions::edge_window_px, "Half-width of the edge locator window, px. Default 2.5.")
      .def_readwrite("max_edge_rms_px", &MarkerDetectorOptions::max_edge_rms_px, "Edges fitting worse than this keep unrefined corners, px. Default 1.")
      .def_readwrite("hint_search_px", &MarkerDetectorOptions::hint_search_px, "Search half-width around hinted corners, px. Default 20.");

  pyb::class_<MapPoseOptions>(m, "MapPoseOptions", "Parameters of the map pose.")
      .def(pyb::init<>())
      .def_readwrite("outlier_threshold_px", &MapPoseOptions::outlier_threshold_px, "Reject a marker whose corner RMS exceeds this, px. Default 2.")
      .def_readwrite("huber_px", &MapPoseOptions::huber_px, "Huber loss scale, px. Default 1.")
      .def_readwrite("max_iterations", &MapPoseOptions::max_iterations, "Levenberg–Marquardt iterations. Default 50.")
      .def_readwrite("compute_covariance", &MapPoseOptions::compute_covariance, "Compute the 6×6 covariance. Default True.");

  pyb::class_<SingleMarkerPose>(m, "SingleMarkerPose", "The two IPPE pose candidates of one marker, best first.")
      .def_property_readonly("cam_T_marker", [](const SingleMarkerPose& p) { return std::make_pair(p.cam_T_marker[0], p.cam_T_marker[1]); },
                             "Candidate poses cam_T_marker (4×4 each), best first.")
      .def_property_readonly("reprojection_rms_px", [](const SingleMarkerPose& p) {
             return std::make_pair(p.reprojection_rms_px[0], p.reprojection_rms_px[1]);
           }, "RMS corner reprojection error of each candidate, px.")
      .def_readonly("ambiguous", &SingleMarkerPose::ambiguous, "The second candidate explains the corners nearly as well.");
  m.def("estimate_marker_pose",
        [](const Eigen::Matrix<double, 4, 2, Eigen::RowMajor>& corners, double side, const CameraModel& camera) {
          return estimateSingleMarkerPose(cornersFrom(corners), side, camera);
        },
        "corners_px"_a, "side"_a, "camera"_a,
        "Both IPPE candidates of the pose of a square marker of side `side` (m) from its 4 corners (4×2 px, conventions' order).");

  pyb::class_<MarkerDetection>(m, "MarkerDetection", "One detected map marker.")
      .def_readonly("id", &MarkerDetection::id, "Marker id.")
      .def_readonly("map_index", &MarkerDetection::map_index, "Index into MarkerMap.markers.")
      .def_property_readonly("corners_px", [](const MarkerDetection& d) { return cornersArray(d.corners_px); },
                             "Corners (4×2), px, conventions' order (top-left, top-right, bottom-right, bottom-left).")
      .def_readonly("edge_rms_px", &MarkerDetection::edge_rms_px, "RMS of the edge samples from their lines, px; −1 when not edge-refined.")
      .def_readonly("pose", &MarkerDetection::pose, "Both IPPE candidates of cam_T_marker.");
  pyb::class_<RejectedDetection>(m, "RejectedDetection", "A detection that was dropped, with the reason.")
      .def_readonly("id", &RejectedDetection::id, "Marker id.")
      .def_property_readonly("corners_px", [](const RejectedDetection& d) { return cornersArray(d.corners_px); }, "Its corners (4×2), px.")
      .def_readonly("reason", &RejectedDetection::reason, "Why it was dropped.");
  pyb::class_<MarkerHint>(m, "MarkerHint", "Predicted corners of one map marker, used to skip the search.")
      .def(pyb::init([](int id, const Eigen::Matrix<double, 4, 2, Eigen::RowMajor>& c) { return MarkerHint{id, cornersFrom(c)}; }),
           "id"_a, "corners_px"_a)
      .def_readonly("id", &MarkerHint::id, "Map marker id.")
      .def_property_readonly("corners_px", [](const MarkerHint& h) { return cornersArray(h.corners_px); }, "Predicted corners (4×2), px.");
  m.def("predict_marker_hints", &predictMarkerHints, "map"_a, "camera"_a, "cam_T_map"_a,
        "Predicted corners of every map marker that projects inside the image at cam_T_map.");

  pyb::class_<RejectedMarker>(m, "RejectedMarker", "A marker left out of the map pose, and why.")
      .def_readonly("id", &RejectedMarker::id, "Marker id.")
      .def_readonly("rms_px", &RejectedMarker::rms_px, "Its corner RMS under the final pose, px.")
      .def_readonly("reason", &RejectedMarker::reason, "Human-readable reason.");
  pyb::class_<MapPose>(m, "MapPose", "The camera's pose w.r.t. a marker map, with its covariance.")
      .def_readonly("cam_T_map", &MapPose::cam_T_map, "Map frame → camera frame (4×4).")
      .def_readonly("covariance", &MapPose::covariance, "6×6 covariance of (rvec, tvec) of cam_T_map (rad², m²).")
      .def_readonly("map_p_cam", &MapPose::map_p_cam, "Camera centre in the map frame, P_c = −Rᵀt, metres.")
      .def_readonly("map_p_cam_covariance", &MapPose::map_p_cam_covariance, "3×3 covariance of map_p_cam, m².")
      .def_readonly("map_rpy_cam", &MapPose::map_rpy_cam, "Roll, pitch, yaw of map_T_cam's rotation, radians.")
      .def_readonly("sigma_px", &MapPose::sigma_px, "Corner noise σ estimated from the residuals, px.")
      .def_readonly("rms_px", &MapPose::rms_px, "RMS residual of the used corners, px.")
      .def_readonly("max_px", &MapPose::max_px, "Largest residual norm of the used corners, px.")
      .def_readonly("used_ids", &MapPose::used_ids, "Markers the pose rests on, ascending.")
      .def_readonly("rejected", &MapPose::rejected, "Markers rejected as inconsistent.")
      .def_property_readonly("residuals_px", [](const MapPose& p) {
             std::vector<Eigen::Vector2d> r;
             for (const auto& c : p.residuals) r.push_back(c.residual_px);
             return fromVector2(r);
           }, "Every detected corner's residual, detected − projected (N×2, px), in residual_ids order.")
      .def_property_readonly("residual_ids", [](const MapPose& p) {
             std::vector<std::pair<int, int>> r;
             for (const auto& c : p.residuals) r.emplace_back(c.id, c.corner);
             return r;
           }, "(marker id, corner index) of each row of residuals_px.")
      .def_readonly("iterations", &MapPose::iterations, "LM iterations of the last refinement.");
  m.def("estimate_map_pose",
        [](const std::vector<MarkerDetection>& markers, const MarkerMap& map, const CameraModel& camera,
           const std::optional<MapPoseOptions>& options) {
          return estimateMapPose(markers, map, camera, options.value_or(MapPoseOptions{}));
        },
        "markers"_a, "map"_a, "camera"_a, "options"_a = pyb::none(), nogil(),
        "cam_T_map from the detected markers: robust seed over markers, Levenberg–Marquardt on every inlier corner, "
        "6×6 covariance. NotFoundError when markers is empty, NotConvergedError when the refinement fails.");

  pyb::class_<MapDetection>(m, "Detections", "The markers of one map found in one image, and the map pose.")
      .def_property_readonly("markers", [](const MapDetection& r) { return r.detections.markers; }, "Found map markers, sorted by id.")
      .def_property_readonly("rejected", [](const MapDetection& r) { return r.detections.rejected; }, "Dropped detections (duplicated ids).")
      .def_property_readonly("foreign_ids", [](const MapDetection& r) { return r.detections.foreign_ids; }, "Decoded ids not in the map.")
      .def_property_readonly("downscale", [](const MapDetection& r) { return r.detections.downscale; }, "Downscale factor of the candidate search.")
      .def_property_readonly("used_hints", [](const MapDetection& r) { return r.detections.used_hints; }, "The hints were verified and the search skipped.")
      .def_property_readonly("used_coarse_search", [](const MapDetection& r) { return r.detections.used_coarse_search; }, "The fast coarse search accounted for every marker in view.")
      .def_readonly("map_pose", &MapDetection::map_pose, "The map pose (None without markers, or when it did not converge).")
      .def_readonly("map_pose_error", &MapDetection::map_pose_error, "Why there is no map pose although markers were found (else \"\").")
      .def("__len__", [](const MapDetection& r) { return r.detections.markers.size(); });

  m.def("detect",
        [](const pyb::array& image, const CameraModel& camera, const MarkerMap& map,
           const std::optional<MarkerDetectorOptions>& detector, const std::optional<MapPoseOptions>& pose,
           const std::vector<MarkerHint>& hints) {
          const cv::Mat view = imageView(image, "image");
          const MarkerDetectorOptions dopt = checked(detector);
          const MapPoseOptions popt = pose.value_or(MapPoseOptions{});
          std::string why;
          if (!popt.IsValid(&why)) throw InputError("map pose options: " + why);
          pyb::gil_scoped_release release;
          return detectMapWithPose(view, map, camera, dopt, popt, hints);
        },
        "image"_a, "camera"_a, "map"_a, "detector"_a = pyb::none(), "pose"_a = pyb::none(),
        "hints"_a = std::vector<MarkerHint>{},
        "Finds the markers of `map` in `image` (uint8 H×W grey or H×W×3 BGR, the camera's size), with sub-pixel "
        "corners and both IPPE poses per marker, then the map pose with its covariance (as `armcal detect`). "
        "InputError when the image is not 8-bit or not the camera's size; finding nothing is not an error.");
}

}  // namespace armcal::py
