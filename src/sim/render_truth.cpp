#include "armcal/sim/render_truth.hpp"

#include "armcal/core/error.hpp"
#include "armcal/core/json_document.hpp"

namespace armcal {

namespace {
constexpr const char* kFormat = "armcal.render_truth";
constexpr int kVersion = 2;  // 2 added "image_formation"; version 1 files read as before

nlohmann::json vec(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

template <int N>
Eigen::Matrix<double, N, 1> readVec(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array() || j.size() != N) {
    throw InputError(where + ": expected an array of " + std::to_string(N) + " numbers");
  }
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) {
    if (!j[i].is_number()) throw InputError(where + ": expected numbers");
    v[i] = j[i].get<double>();
  }
  return v;
}

const nlohmann::json& field(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw InputError(where + ": missing field '" + key + "'");
  return j.at(key);
}
}  // namespace

RenderTruth computeRenderTruth(const CameraModel& camera, const Pose& cam_T_target,
                               const std::vector<Eigen::Vector3d>& target_p, const std::vector<int>& ids,
                               PrintedFace face) {
  if (!ids.empty() && ids.size() != target_p.size()) {
    throw InputError("render truth: " + std::to_string(ids.size()) + " ids for " + std::to_string(target_p.size()) +
                     " points");
  }
  RenderTruth truth;
  truth.camera = camera;
  truth.cam_T_target = cam_T_target;
  // The printed face is seen when the camera centre is on the printed side of the plane.
  const Eigen::Vector3d target_cam = cam_T_target.inverse().translation();
  const bool facing = face == PrintedFace::kNegativeZ ? target_cam.z() < 0 : target_cam.z() > 0;
  for (std::size_t i = 0; i < target_p.size(); ++i) {
    PointTruth p;
    p.id = ids.empty() ? static_cast<int>(i) : ids[i];
    p.target_p = target_p[i];
    p.cam_p = cam_T_target * target_p[i];
    p.in_front = p.cam_p.z() > 0;
    p.facing = facing;
    if (p.in_front) {
      p.q_px = camera.project(p.cam_p);
      p.in_image = p.q_px.x() >= -0.5 && p.q_px.x() <= camera.width - 0.5 && p.q_px.y() >= -0.5 &&
                   p.q_px.y() <= camera.height - 0.5;
      const Eigen::Vector2d xy(p.cam_p.x() / p.cam_p.z(), p.cam_p.y() / p.cam_p.z());
      const Unprojection un = camera.unproject(p.q_px);
      p.unfolded = un.converged && (un.xy - xy).norm() < 1e-9;
    }
    p.visible = p.in_front && p.in_image && p.facing && p.unfolded;
    truth.points.push_back(p);
  }
  return truth;
}

nlohmann::json renderTruthJson(const RenderTruth& t) {
  nlohmann::json doc = jsonDocument(kFormat, kVersion);
  doc["image"] = t.image_file;
  doc["pixel_convention"] = "integer coordinates are pixel centres; the image spans [-0.5, w-0.5] x [-0.5, h-0.5]";
  const CameraModel& c = t.camera;
  doc["camera"] = {
      {"image_width", c.width},  {"image_height", c.height}, {"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy},
      {"dist", c.coefficients()}};
  if (c.lens != LensModel::kBrown) doc["camera"]["distortion_model"] = lensModelName(c.lens);
  cv::Vec3d rvec, tvec;
  toRvecTvec(t.cam_T_target, rvec, tvec);
  doc["cam_T_target"] = {{"matrix", poseToRowMajor(t.cam_T_target)},
                         {"rvec", {rvec[0], rvec[1], rvec[2]}},
                         {"tvec", {tvec[0], tvec[1], tvec[2]}},
                         {"roll_pitch_yaw", vec(rollPitchYaw(t.cam_T_target.linear()))}};
  const RenderOptions& o = t.options;
  doc["render"] = {{"black_level", o.black_level},     {"white_level", o.white_level}, {"background", o.background},
                   {"blur_sigma_px", o.blur_sigma_px}, {"noise_sigma", o.noise_sigma}, {"noise_seed", o.noise_seed},
                   {"edge_samples", o.edge_samples}};
  doc["image_formation"] = {{"sampling", toString(o.sampling)},
                            {"raster_texel_m", o.raster_texel_m},
                            {"psf",
                             {{"kind", toString(o.psf.kind)},
                              {"sigma_px", o.psf.sigma_px},
                              {"radius_px", o.psf.radius_px},
                              {"length_px", o.psf.length_px},
                              {"angle_rad", o.psf.angle_rad}}},
                            {"vignetting", o.vignetting.strength},
                            {"bayer",
                             {{"pattern", toString(o.bayer.pattern)},
                              {"demosaic", toString(o.bayer.demosaic)},
                              {"gains", {o.bayer.gains[0], o.bayer.gains[1], o.bayer.gains[2]}}}},
                            {"shot_noise", {{"gain", o.shot_noise.gain}, {"read_noise_e", o.shot_noise.read_noise_e}}},
                            {"response",
                             {{"gain", o.response.gain},
                              {"offset", o.response.offset},
                              {"gamma", o.response.gamma},
                              {"saturation", o.response.saturation}}},
                            {"jpeg_quality", o.jpeg.quality},
                            {"shift_px", {o.shift_u_px, o.shift_v_px}}};
  doc["target"] = t.target;
  nlohmann::json pts = nlohmann::json::array();
  for (const PointTruth& p : t.points) {
    nlohmann::json j = {{"id", p.id},
                        {"target_p", vec(p.target_p)},
                        {"cam_p", vec(p.cam_p)},
                        {"in_front", p.in_front},
                        {"in_image", p.in_image},
                        {"facing", p.facing},
                        {"unfolded", p.unfolded},
                        {"visible", p.visible}};
    j["q_px"] = p.in_front ? vec(p.q_px) : nlohmann::json(nullptr);
    pts.push_back(j);
  }
  doc["points"] = pts;
  return doc;
}

void writeRenderTruth(const std::filesystem::path& path, const RenderTruth& truth, Overwrite policy) {
  writeJsonAtomically(path, renderTruthJson(truth), policy);
}

namespace {

std::string readName(const nlohmann::json& j, const char* key, const std::string& where, const std::string& fallback) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_string()) throw InputError(where + ": field '" + key + "': expected a name");
  return j[key].get<std::string>();
}

// The models of version 2 (absent fields keep their defaults; names and ranges are checked).
void readImageFormation(const nlohmann::json& f, const std::string& where, RenderOptions* o) {
  if (!f.is_object()) throw InputError(where + ": expected an object");
  o->sampling = parseTextureSampling(readName(f, "sampling", where, "area"), where + ": field 'sampling'");
  o->raster_texel_m = f.value("raster_texel_m", 0.0);
  if (f.contains("psf")) {
    const auto& p = f["psf"];
    if (!p.is_object()) throw InputError(where + ": field 'psf': expected an object");
    o->psf.kind = parsePsfKind(readName(p, "kind", where + ".psf", "none"), where + ": psf: field 'kind'");
    o->psf.sigma_px = p.value("sigma_px", 0.0);
    o->psf.radius_px = p.value("radius_px", 0.0);
    o->psf.length_px = p.value("length_px", 0.0);
    o->psf.angle_rad = p.value("angle_rad", 0.0);
  }
  o->vignetting.strength = f.value("vignetting", 0.0);
  if (f.contains("bayer")) {
    const auto& b = f["bayer"];
    if (!b.is_object()) throw InputError(where + ": field 'bayer': expected an object");
    o->bayer.pattern =
        parseBayerPattern(readName(b, "pattern", where + ".bayer", "none"), where + ": bayer: field 'pattern'");
    o->bayer.demosaic =
        parseDemosaic(readName(b, "demosaic", where + ".bayer", "bilinear"), where + ": bayer: field 'demosaic'");
    if (b.contains("gains")) {
      const auto g = readVec<3>(b["gains"], where + ": bayer.gains");
      o->bayer.gains = {g[0], g[1], g[2]};
    }
  }
  if (f.contains("shot_noise")) {
    const auto& n = f["shot_noise"];
    o->shot_noise.gain = n.value("gain", 0.0);
    o->shot_noise.read_noise_e = n.value("read_noise_e", 0.0);
  }
  if (f.contains("response")) {
    const auto& r = f["response"];
    o->response.gain = r.value("gain", 1.0);
    o->response.offset = r.value("offset", 0.0);
    o->response.gamma = r.value("gamma", 1.0);
    o->response.saturation = r.value("saturation", 255.0);
  }
  if (f.contains("jpeg_quality"))
    o->jpeg.quality = jsonInt(f["jpeg_quality"], where + ": field 'jpeg_quality'", 0, 100);
  if (f.contains("shift_px")) {
    const auto s = readVec<2>(f["shift_px"], where + ": shift_px");
    o->shift_u_px = s[0];
    o->shift_v_px = s[1];
  }
}

}  // namespace

RenderTruth readRenderTruth(const std::filesystem::path& path) {
  const std::string where = path.string();
  const nlohmann::json doc = readJsonDocument(path, kFormat, kVersion);
  RenderTruth t;
  try {
    if (doc.contains("image") && doc["image"].is_string()) t.image_file = doc["image"].get<std::string>();
    const auto& c = field(doc, "camera", where);
    t.camera.width =
        jsonInt(field(c, "image_width", where + ": camera"), where + ": camera: field 'image_width'", 1, 1 << 20);
    t.camera.height =
        jsonInt(field(c, "image_height", where + ": camera"), where + ": camera: field 'image_height'", 1, 1 << 20);
    t.camera.fx = field(c, "fx", where + ": camera").get<double>();
    t.camera.fy = field(c, "fy", where + ": camera").get<double>();
    t.camera.cx = field(c, "cx", where + ": camera").get<double>();
    t.camera.cy = field(c, "cy", where + ": camera").get<double>();
    if (c.contains("distortion_model")) {
      const std::string name = c["distortion_model"].is_string() ? c["distortion_model"].get<std::string>() : "";
      const auto model = lensModelFromName(name);
      if (!model) {
        throw InputError(where +
                         ": camera: field 'distortion_model': expected brown, rational, rational+prism or "
                         "fisheye, got '" +
                         name + "'");
      }
      t.camera.lens = *model;
    }
    const nlohmann::json& d = field(c, "dist", where + ": camera");
    const std::size_t n = static_cast<std::size_t>(lensCoefficientCount(t.camera.lens));
    if (!d.is_array() || d.size() != n) {
      throw InputError(where + ": camera.dist: expected an array of " + std::to_string(n) + " numbers (" +
                       lensModelName(t.camera.lens) + " model)");
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!d[i].is_number()) throw InputError(where + ": camera.dist: expected numbers");
      t.camera.dist[i] = d[i].get<double>();
    }
    t.camera.validate(where + ": camera");
    const auto m = readVec<16>(field(field(doc, "cam_T_target", where), "matrix", where + ": cam_T_target"),
                               where + ": cam_T_target.matrix");
    t.cam_T_target = poseFromRowMajor({m.data(), m.data() + 16}, where + ": cam_T_target.matrix");
    if (doc.contains("render")) {
      const auto& r = doc["render"];
      t.options.black_level = r.value("black_level", t.options.black_level);
      t.options.white_level = r.value("white_level", t.options.white_level);
      t.options.background = r.value("background", t.options.background);
      t.options.blur_sigma_px = r.value("blur_sigma_px", t.options.blur_sigma_px);
      t.options.noise_sigma = r.value("noise_sigma", t.options.noise_sigma);
      if (r.contains("noise_seed")) {
        if (!r["noise_seed"].is_number_unsigned() &&
            !(r["noise_seed"].is_number_integer() && r["noise_seed"].get<long long>() >= 0)) {
          throw InputError(where + ": render: field 'noise_seed': expected a non-negative integer");
        }
        t.options.noise_seed = r["noise_seed"].get<std::uint64_t>();
      }
      if (r.contains("edge_samples"))
        t.options.edge_samples = jsonInt(r["edge_samples"], where + ": render: field 'edge_samples'");
    }
    if (doc.contains("image_formation"))
      readImageFormation(doc["image_formation"], where + ": image_formation", &t.options);
    std::string why;
    if (!t.options.isValid(&why)) throw InputError(where + ": render settings: " + why);
    if (doc.contains("target")) t.target = doc["target"];
    const auto& pts = field(doc, "points", where);
    if (!pts.is_array()) throw InputError(where + ": field 'points': expected an array");
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const std::string pw = where + ": points[" + std::to_string(i) + "]";
      PointTruth p;
      p.id = jsonInt(field(pts[i], "id", pw), pw + ": field 'id'");
      p.target_p = readVec<3>(field(pts[i], "target_p", pw), pw + ".target_p");
      p.cam_p = readVec<3>(field(pts[i], "cam_p", pw), pw + ".cam_p");
      p.in_front = field(pts[i], "in_front", pw).get<bool>();
      p.in_image = field(pts[i], "in_image", pw).get<bool>();
      p.facing = field(pts[i], "facing", pw).get<bool>();
      p.unfolded = field(pts[i], "unfolded", pw).get<bool>();
      p.visible = field(pts[i], "visible", pw).get<bool>();
      if (p.in_front) p.q_px = readVec<2>(field(pts[i], "q_px", pw), pw + ".q_px");
      t.points.push_back(p);
    }
  } catch (const nlohmann::json::exception& e) {
    // nlohmann's text is not for users: the type mismatch is all it says.
    (void)e;
    throw InputError(where +
                     ": malformed render truth: a field has the wrong type (numbers, booleans and "
                     "arrays as docs/formats/render_truth.md describes)");
  }
  return t;
}

}  // namespace armcal
