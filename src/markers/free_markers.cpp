// Markers without a map: sizes and the JSON of one image's result (docs/formats/markers.md).
#include "armcal/markers/free_markers.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "armcal/core/error.hpp"

#include "armcal/core/transform.hpp"

namespace armcal {

double MarkerSizes::sideOf(int id) const {
  const auto it = per_id.find(id);
  return it != per_id.end() ? it->second : default_side;
}

bool MarkerSizes::IsValid(std::string* error) const {
  auto bad = [](double s) { return !std::isfinite(s) || s <= 0 || s > 10; };
  if (default_side != 0 && bad(default_side)) {
    if (error) *error = "the marker side must be in (0, 10] m, got " + std::to_string(default_side);
    return false;
  }
  for (const auto& [id, s] : per_id) {
    if (id < 0 || bad(s)) {
      if (error)
        *error = "id " + std::to_string(id) + ": expected an id >= 0 and a side in (0, 10] m, got " + std::to_string(s);
      return false;
    }
  }
  return true;
}

MarkerSizes MarkerSizes::parse(double default_side, const std::string& list, const std::string& what) {
  MarkerSizes sizes;
  sizes.default_side = default_side;
  std::stringstream items(list);
  std::string item;
  while (std::getline(items, item, ',')) {
    const auto eq = item.find('=');
    try {
      if (eq == std::string::npos) throw std::invalid_argument(item);
      std::size_t used = 0;
      const int id = std::stoi(item.substr(0, eq), &used);
      if (used != eq) throw std::invalid_argument(item);
      const std::string side = item.substr(eq + 1);
      const double s = std::stod(side, &used);
      if (used != side.size()) throw std::invalid_argument(item);
      sizes.per_id[id] = s;
    } catch (const std::exception&) {
      throw InputError(what + ": expected ID=SIDE pairs (metres) separated by ',', got '" + item + "'");
    }
  }
  std::string why;
  if (!sizes.IsValid(&why)) throw InputError(what + ": " + why);
  if (sizes.default_side == 0 && sizes.per_id.empty()) throw InputError(what + ": no marker side given");
  return sizes;
}

namespace {

nlohmann::json vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

nlohmann::json freeMarkerDetectionsJson(const FreeMarkerDetections& d) {
  nlohmann::json markers = nlohmann::json::array();
  auto corners = [](const MarkerCorners& c) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& q : c) a.push_back({q.x(), q.y()});
    return a;
  };
  for (const FreeMarker& m : d.markers) {
    nlohmann::json mj;
    mj["id"] = m.id;
    mj["corners_px"] = corners(m.corners_px);
    mj["edge_rms_px"] = m.edge_rms_px;
    mj["side"] = m.side;
    if (m.has_pose) {
      nlohmann::json cands = nlohmann::json::array();
      for (int k = 0; k < 2; ++k) {
        const Pose& T = m.pose.cam_T_marker[static_cast<std::size_t>(k)];
        cv::Vec3d r, t;
        toRvecTvec(T, r, t);
        const Pose marker_T_cam = T.inverse();
        cands.push_back({{"matrix", poseToRowMajor(T)},
                         {"rvec", {r[0], r[1], r[2]}},
                         {"tvec", {t[0], t[1], t[2]}},
                         {"reprojection_rms_px", m.pose.reprojection_rms_px[static_cast<std::size_t>(k)]},
                         {"marker_p_cam", vec3(m.marker_p_cam[static_cast<std::size_t>(k)])},
                         {"marker_rpy_cam", vec3(rollPitchYaw(marker_T_cam.rotation()))}});
      }
      mj["cam_T_marker"] = cands;
      mj["ambiguous"] = m.pose.ambiguous;
    } else {
      mj["cam_T_marker"] = nullptr;
    }
    markers.push_back(mj);
  }
  nlohmann::json rejected = nlohmann::json::array();
  for (const auto& x : d.rejected)
    rejected.push_back({{"id", x.id}, {"corners_px", corners(x.corners_px)}, {"reason", x.reason}});
  return {{"markers", markers}, {"dropped_detections", rejected}, {"candidate_downscale", d.downscale}};
}

}  // namespace armcal
