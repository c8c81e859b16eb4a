// buildMarkerMap: graph, initialisation across views, bundle adjustment, covariance
// (include/armcal/markers/map_builder.hpp).
#include "armcal/markers/map_builder.hpp"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <numeric>
#include <sstream>

#include "armcal/camera/pixel_residual.hpp"
#include "armcal/core/error.hpp"
#include "armcal/markers/dictionary.hpp"
#include "armcal/markers/map_pose.hpp"

namespace armcal {
namespace {

using Clock = std::chrono::steady_clock;
using Params = std::array<double, 6>;  // (rvec, t) of a pose

Params toParams(const Pose& T) {
  cv::Vec3d r, t;
  toRvecTvec(T, r, t);
  return {r[0], r[1], r[2], t[0], t[1], t[2]};
}

Pose fromParams(const double* p) { return fromRvecTvec(cv::Vec3d(p[0], p[1], p[2]), cv::Vec3d(p[3], p[4], p[5])); }

// Reprojection residual of one marker corner: body_p (the corner in its body's frame: a free
// marker's own frame, or its rigid sheet's) through map_T_body (params `body`) and cam_T_map
// (params `view`) into the camera.
struct BuildCornerCost {
  BuildCornerCost(const Eigen::Vector2d& q_px, const Eigen::Vector3d& body_p, const CameraModel& cam)
      : q_px_(q_px), body_p_(body_p), cam_(cam) {}

  template <typename T>
  bool operator()(const T* view, const T* body, T* residual) const {
    const T body_p[3] = {T(body_p_.x()), T(body_p_.y()), T(body_p_.z())};
    T map_p[3], cam_p[3];
    ceres::AngleAxisRotatePoint(body, body_p, map_p);
    for (int i = 0; i < 3; ++i) map_p[i] += body[3 + i];
    ceres::AngleAxisRotatePoint(view, map_p, cam_p);
    for (int i = 0; i < 3; ++i) cam_p[i] += view[3 + i];
    pixelResidual(cam_, cam_p, q_px_, residual);
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector2d& q_px, const Eigen::Vector3d& body_p,
                                     const CameraModel& cam) {
    return new ceres::AutoDiffCostFunction<BuildCornerCost, 2, 6, 6>(new BuildCornerCost(q_px, body_p, cam));
  }

  Eigen::Vector2d q_px_;
  Eigen::Vector3d body_p_;
  CameraModel cam_;
};

// One marker seen in one image.
struct Obs {
  int view, marker;  // indices into views and markers
  const FreeMarker* det;
  bool used = true;
};

struct MarkerInfo {
  int id = 0;
  double side = 0;
  int body = -1;  // index into bodies
  Pose body_T_marker = Pose::Identity();
  std::vector<int> obs;  // indices into observations
};

struct Body {
  std::string sheet;  // rigid sheet name, empty for a free marker
  std::vector<int> markers;
  bool placed = false;
  Params params{};
};

int findRoot(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i)
    i = parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
  return i;
}

// The angle between a detected marker's normal and the line of sight, radians (the same for both
// IPPE candidates, mirror images about the line of sight).
double viewAngle(const FreeMarker& d) {
  const Pose& T = d.pose.cam_T_marker[0];
  return std::acos(std::min(1.0, std::abs(T.linear().col(2).dot(T.translation().normalized()))));
}

double obsRms(const CameraModel& cam, const Pose& cam_T_marker, const MarkerInfo& m, const FreeMarker& d) {
  const auto obj = markerCornersInMarker(m.side);
  return reprojectionRms(cam, cam_T_marker, obj.data(), d.corners_px.data(), 4);
}

// A placed marker none of whose observations survived the outlier rounds has nothing left to
// determine its pose: it is left out of the map (and of the covariance), with a warning.
void leaveOutUnobserved(const std::vector<MarkerInfo>& markers, const std::vector<Obs>& obs, int ref,
                        const std::vector<MapBuildView>& views, std::vector<char>& connected, MapBuildResult& out) {
  for (std::size_t k = 0; k < markers.size(); ++k) {
    if (!connected[k] || static_cast<int>(k) == ref) continue;
    std::vector<std::string> images;
    bool any = false;
    for (int oi : markers[k].obs) {
      const Obs& ob = obs[static_cast<std::size_t>(oi)];
      any = any || ob.used;
      images.push_back(views[static_cast<std::size_t>(ob.view)].image);
    }
    if (any) continue;
    connected[k] = 0;
    out.unused_ids.push_back(markers[k].id);
    std::ostringstream w;
    w << "marker " << markers[k].id << " disagrees with the other markers in every image that shows it (";
    for (std::size_t i = 0; i < images.size(); ++i) w << (i ? ", " : "") << images[i];
    w << "): left out of the map";
    out.warnings.push_back(w.str());
  }
}

}  // namespace

bool MapBuildOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(huber_px > 0)) return fail("huber_px must be > 0");
  if (!(outlier_px > 0)) return fail("outlier_px must be > 0");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (threads < 1) return fail("threads must be >= 1");
  if (!(max_view_angle_deg > 0 && max_view_angle_deg <= 90)) return fail("max_view_angle_deg must be in (0, 90]");
  return true;
}

MapBuildResult buildMarkerMap(const std::vector<MapBuildView>& views, const CameraModel& cam,
                              const std::string& dictionary_name, const std::string& name, const MapBuildOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError("map build options: " + why);
  const auto t0 = Clock::now();
  MapBuildResult out;
  out.views.resize(views.size());
  for (std::size_t v = 0; v < views.size(); ++v) {
    out.views[v].image = views[v].image;
    for (const auto& r : views[v].detections.rejected) out.warnings.push_back(views[v].image + ": " + r.reason);
  }

  // Markers and observations.
  std::vector<MarkerInfo> markers;
  std::map<int, int> index_of;  // id -> markers index
  std::vector<Obs> obs;
  std::map<int, int> oblique;  // id -> images where it is too oblique
  for (std::size_t v = 0; v < views.size(); ++v) {
    for (const FreeMarker& d : views[v].detections.markers) {
      if (!d.has_pose) continue;
      if (viewAngle(d) > o.max_view_angle_deg * M_PI / 180) {
        out.views[v].oblique_ids.push_back(d.id);
        ++oblique[d.id];
        continue;
      }
      auto it = index_of.find(d.id);
      if (it == index_of.end()) {
        it = index_of.emplace(d.id, static_cast<int>(markers.size())).first;
        MarkerInfo m;
        m.id = d.id;
        m.side = d.side;
        markers.push_back(m);
      }
      MarkerInfo& m = markers[static_cast<std::size_t>(it->second)];
      if (m.side != d.side) {
        throw InputError(views[v].image + ": marker " + std::to_string(d.id) + " has side " + std::to_string(d.side) +
                         " m here but " + std::to_string(m.side) + " m in another image");
      }
      m.obs.push_back(static_cast<int>(obs.size()));
      obs.push_back({static_cast<int>(v), it->second, &d});
    }
  }
  for (const auto& [id, n] : oblique) {
    if (index_of.count(id)) continue;
    out.unused_ids.push_back(id);
    std::ostringstream w;
    w << "marker " << id << " is seen only more than " << o.max_view_angle_deg << " deg off its normal (in " << n
      << (n == 1 ? " image" : " images") << "): left out of the map; take images that face it more";
    out.warnings.push_back(w.str());
  }
  if (markers.empty())
    throw NotFoundError("map build: no marker of known side was found in any of the " + std::to_string(views.size()) +
                        " images");

  // Bodies: one per free marker, one per rigid sheet of the layout.
  std::vector<Body> bodies;
  std::map<int, int> sheet_body;  // layout sheet index (-1: its map plane) -> body
  for (std::size_t k = 0; k < markers.size(); ++k) {
    MarkerInfo& m = markers[k];
    int sheet = -2;
    if (o.rigid_sheets) {
      const int li = o.rigid_sheets->indexOf(m.id);
      const MarkerPlacement* p = li >= 0 ? &o.rigid_sheets->markers[static_cast<std::size_t>(li)] : nullptr;
      // A marker the layout places alone (an unnamed sheet of its own) has nothing to be rigid
      // with: it stays free, as a marker the layout does not list.
      if (p && p->sheet >= 0 && o.rigid_sheets->sheets[static_cast<std::size_t>(p->sheet)].name.empty()) p = nullptr;
      if (p) {
        if (std::abs(p->size - m.side) > 1e-9) {
          throw InputError("--sheets layout: marker " + std::to_string(m.id) + " is " + std::to_string(p->size) +
                           " m there but " + std::to_string(m.side) + " m in the detections");
        }
        sheet = p->sheet;
        // The marker's pose on its sheet, as printed.
        const MarkerMap sheet_map = o.rigid_sheets->sheetMap(sheet);
        m.body_T_marker = sheet_map.mapTMarker(static_cast<std::size_t>(sheet_map.indexOf(m.id)));
      }
    }
    if (sheet == -2) {
      bodies.push_back({});
      m.body = static_cast<int>(bodies.size()) - 1;
    } else {
      auto it = sheet_body.find(sheet);
      if (it == sheet_body.end()) {
        Body b;
        b.sheet = sheet < 0 ? std::string("(plane)") : o.rigid_sheets->sheets[static_cast<std::size_t>(sheet)].name;
        bodies.push_back(b);
        it = sheet_body.emplace(sheet, static_cast<int>(bodies.size()) - 1).first;
      }
      m.body = it->second;
    }
    bodies[static_cast<std::size_t>(m.body)].markers.push_back(static_cast<int>(k));
  }

  // Reference marker and connectivity (co-observation, and shared rigid sheets).
  int ref = -1;
  if (o.reference_id >= 0) {
    const auto it = index_of.find(o.reference_id);
    if (it == index_of.end()) {
      throw InputError("map build: the reference marker " + std::to_string(o.reference_id) +
                       " is not seen in any image");
    }
    ref = it->second;
  } else {
    for (std::size_t k = 0; k < markers.size(); ++k)
      if (ref < 0 || markers[k].obs.size() > markers[static_cast<std::size_t>(ref)].obs.size())
        ref = static_cast<int>(k);
  }
  out.reference_id = markers[static_cast<std::size_t>(ref)].id;
  std::vector<int> parent(markers.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto unite = [&](int a, int b) { parent[static_cast<std::size_t>(findRoot(parent, a))] = findRoot(parent, b); };
  {
    std::vector<int> first_in_view(views.size(), -1);
    for (const Obs& ob : obs) {
      int& f = first_in_view[static_cast<std::size_t>(ob.view)];
      if (f < 0)
        f = ob.marker;
      else
        unite(f, ob.marker);
    }
    for (const Body& b : bodies)
      for (int k : b.markers) unite(b.markers.front(), k);
  }
  const int ref_root = findRoot(parent, ref);
  std::vector<char> connected(markers.size(), 0);
  for (std::size_t k = 0; k < markers.size(); ++k) connected[k] = findRoot(parent, static_cast<int>(k)) == ref_root;
  if (std::count(connected.begin(), connected.end(), 1) < 2) {
    throw NotFoundError("map build: no image shows marker " + std::to_string(out.reference_id) +
                        " together with another marker; a map needs images that see two or more markers at once");
  }

  // Initialisation.
  std::vector<char> view_posed(views.size(), 0);
  std::vector<Pose> cam_T_map(views.size(), Pose::Identity());
  std::vector<char> placed(markers.size(), 0);
  std::vector<Pose> map_T_marker(markers.size(), Pose::Identity());
  auto placeBody = [&](int k, const Pose& map_T_m) {
    Body& b = bodies[static_cast<std::size_t>(markers[static_cast<std::size_t>(k)].body)];
    const Pose map_T_body = map_T_m * markers[static_cast<std::size_t>(k)].body_T_marker.inverse();
    b.placed = true;
    b.params = toParams(map_T_body);
    for (int j : b.markers) {
      placed[static_cast<std::size_t>(j)] = 1;
      map_T_marker[static_cast<std::size_t>(j)] = map_T_body * markers[static_cast<std::size_t>(j)].body_T_marker;
    }
  };
  placeBody(ref, Pose::Identity());
  // The gauge is the reference marker's frame: its body pose is held at map_T_body = body_T_marker⁻¹.
  const int ref_body = markers[static_cast<std::size_t>(ref)].body;
  std::vector<std::vector<int>> view_obs(views.size());
  for (std::size_t i = 0; i < obs.size(); ++i)
    view_obs[static_cast<std::size_t>(obs[i].view)].push_back(static_cast<int>(i));

  for (int round = 0; round < 10000; ++round) {
    bool changed = false;
    // (a) Pose images from the markers already placed; a single ambiguous marker only when nothing
    // better is left.
    for (int pass = 0; pass < 2 && !changed; ++pass) {
      for (std::size_t v = 0; v < views.size(); ++v) {
        if (view_posed[v]) continue;
        MarkerMap partial;
        partial.name = name;
        std::vector<MarkerDetection> dets;
        bool unambiguous = false;
        for (int oi : view_obs[v]) {
          const Obs& ob = obs[static_cast<std::size_t>(oi)];
          if (!placed[static_cast<std::size_t>(ob.marker)]) continue;
          const MarkerInfo& m = markers[static_cast<std::size_t>(ob.marker)];
          partial.sheets.push_back({"", map_T_marker[static_cast<std::size_t>(ob.marker)]});
          MarkerPlacement p;
          p.id = m.id;
          p.size = m.side;
          p.sheet = static_cast<int>(partial.sheets.size()) - 1;
          partial.markers.push_back(p);
          MarkerDetection d;
          d.id = m.id;
          d.map_index = static_cast<int>(partial.markers.size()) - 1;
          d.corners_px = ob.det->corners_px;
          d.pose = ob.det->pose;
          unambiguous = unambiguous || !d.pose.ambiguous;
          dets.push_back(d);
        }
        if (dets.empty() || (pass == 0 && dets.size() < 2 && !unambiguous)) continue;
        try {
          MapPoseOptions po;
          po.compute_covariance = false;
          po.outlier_threshold_px = std::max(o.outlier_px, 2.0);
          cam_T_map[v] = estimateMapPose(dets, partial, cam, po).cam_T_map;
          view_posed[v] = 1;
          changed = true;
        } catch (const Error&) {
          // Not posable from these markers (yet): try again when more are placed.
        }
      }
    }
    // (b) Place every marker seen in a posed image: of its IPPE candidates in all posed images, the
    // one that reprojects best over all of them.
    for (std::size_t k = 0; k < markers.size(); ++k) {
      if (placed[k] || !connected[k]) continue;
      const MarkerInfo& m = markers[k];
      std::vector<const Obs*> seen;
      for (int oi : m.obs)
        if (view_posed[static_cast<std::size_t>(obs[static_cast<std::size_t>(oi)].view)])
          seen.push_back(&obs[static_cast<std::size_t>(oi)]);
      if (seen.empty()) continue;
      double best = std::numeric_limits<double>::infinity();
      Pose best_pose = Pose::Identity();
      for (const Obs* a : seen) {
        for (int c = 0; c < 2; ++c) {
          const Pose cand = cam_T_map[static_cast<std::size_t>(a->view)].inverse() *
                            a->det->pose.cam_T_marker[static_cast<std::size_t>(c)];
          double score = 0;
          for (const Obs* b : seen) {
            const double e = obsRms(cam, cam_T_map[static_cast<std::size_t>(b->view)] * cand, m, *b->det);
            score += std::min(e * e, 100.0);  // robust: a badly posed image counts at most (10 px)²
          }
          if (score < best) {
            best = score;
            best_pose = cand;
          }
        }
      }
      placeBody(static_cast<int>(k), best_pose);
      changed = true;
    }
    if (!changed) break;
  }
  for (std::size_t k = 0; k < markers.size(); ++k) {
    if (!placed[k]) {
      out.disconnected_ids.push_back(markers[k].id);
      connected[k] = 0;
    }
  }
  out.init_seconds = std::chrono::duration<double>(Clock::now() - t0).count();

  // Bundle adjustment, with outlier rounds.
  const auto t1 = Clock::now();
  std::vector<Params> view_params(views.size());
  for (std::size_t v = 0; v < views.size(); ++v) view_params[v] = toParams(cam_T_map[v]);
  for (Obs& ob : obs)
    ob.used = view_posed[static_cast<std::size_t>(ob.view)] && placed[static_cast<std::size_t>(ob.marker)];
  auto cornerBodyP = [&](const MarkerInfo& m, int k) {
    return Eigen::Vector3d(m.body_T_marker * markerCornersInMarker(m.side)[static_cast<std::size_t>(k)]);
  };
  for (int round = 0; round < 4; ++round) {
    ceres::Problem::Options po;
    ceres::Problem problem(po);
    ceres::ParameterBlockOrdering* ordering = new ceres::ParameterBlockOrdering;
    for (const Obs& ob : obs) {
      if (!ob.used) continue;
      const MarkerInfo& m = markers[static_cast<std::size_t>(ob.marker)];
      double* vp = view_params[static_cast<std::size_t>(ob.view)].data();
      double* bp = bodies[static_cast<std::size_t>(m.body)].params.data();
      for (int k = 0; k < 4; ++k) {
        problem.AddResidualBlock(
            BuildCornerCost::Create(ob.det->corners_px[static_cast<std::size_t>(k)], cornerBodyP(m, k), cam),
            new ceres::HuberLoss(o.huber_px), vp, bp);
      }
      ordering->AddElementToGroup(vp, 0);
      ordering->AddElementToGroup(bp, 1);
    }
    problem.SetParameterBlockConstant(bodies[static_cast<std::size_t>(ref_body)].params.data());
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_SCHUR;
    so.linear_solver_ordering.reset(ordering);
    so.max_num_iterations = o.max_iterations;
    so.num_threads = o.threads;
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;
    so.function_tolerance = 1e-12;
    so.gradient_tolerance = 1e-14;
    so.parameter_tolerance = 1e-12;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    out.iterations += static_cast<int>(summary.iterations.size());
    if (!summary.IsSolutionUsable())
      throw NotConvergedError("map build: the bundle adjustment failed: " + summary.message);
    // Outliers: a marker in an image whose corner RMS exceeds outlier_px.
    bool dropped = false;
    for (Obs& ob : obs) {
      if (!ob.used) continue;
      const MarkerInfo& m = markers[static_cast<std::size_t>(ob.marker)];
      const Pose T = fromParams(view_params[static_cast<std::size_t>(ob.view)].data()) *
                     fromParams(bodies[static_cast<std::size_t>(m.body)].params.data()) * m.body_T_marker;
      if (obsRms(cam, T, m, *ob.det) > o.outlier_px) {
        ob.used = false;
        dropped = true;
        out.views[static_cast<std::size_t>(ob.view)].dropped_ids.push_back(m.id);
      }
    }
    if (!dropped) break;
  }
  out.solve_seconds = std::chrono::duration<double>(Clock::now() - t1).count();
  leaveOutUnobserved(markers, obs, ref, views, connected, out);
  std::sort(out.unused_ids.begin(), out.unused_ids.end());

  // Residuals, per marker and per view; the normal equations for the covariance.
  std::vector<int> free_index(bodies.size(), -1);
  int n_free = 0;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    bool any = false;
    for (int k : bodies[b].markers) any = any || connected[static_cast<std::size_t>(k)];
    if (any && static_cast<int>(b) != ref_body) free_index[b] = n_free++;
  }
  std::vector<Eigen::Matrix<double, 6, 6>> Hvv(views.size(), Eigen::Matrix<double, 6, 6>::Zero());
  std::vector<Eigen::MatrixXd> Hvb(views.size());
  Eigen::MatrixXd Hbb = Eigen::MatrixXd::Zero(6 * n_free, 6 * n_free);
  std::vector<double> m_sum2(markers.size(), 0), v_sum2(views.size(), 0);
  std::vector<int> m_views(markers.size(), 0), v_markers(views.size(), 0);
  double sum2 = 0;
  long n_res = 0;
  for (const Obs& ob : obs) {
    if (!ob.used) continue;
    const std::size_t v = static_cast<std::size_t>(ob.view);
    const MarkerInfo& m = markers[static_cast<std::size_t>(ob.marker)];
    const int fb = free_index[static_cast<std::size_t>(m.body)];
    if (Hvb[v].size() == 0) Hvb[v] = Eigen::MatrixXd::Zero(6, 6 * n_free);
    ++m_views[static_cast<std::size_t>(ob.marker)];
    ++v_markers[v];
    for (int k = 0; k < 4; ++k) {
      std::unique_ptr<ceres::CostFunction> f(
          BuildCornerCost::Create(ob.det->corners_px[static_cast<std::size_t>(k)], cornerBodyP(m, k), cam));
      double r[2], jv[12], jb[12];
      double* jacs[2] = {jv, jb};
      const double* params[2] = {view_params[v].data(), bodies[static_cast<std::size_t>(m.body)].params.data()};
      f->Evaluate(params, r, jacs);
      const double e2 = r[0] * r[0] + r[1] * r[1];
      sum2 += e2;
      m_sum2[static_cast<std::size_t>(ob.marker)] += e2;
      v_sum2[v] += e2;
      ++n_res;
      const Eigen::Map<const Eigen::Matrix<double, 2, 6, Eigen::RowMajor>> Jv(jv), Jb(jb);
      Hvv[v] += Jv.transpose() * Jv;
      if (fb >= 0) {
        Hvb[v].middleCols(6 * fb, 6) += Jv.transpose() * Jb;
        Hbb.block(6 * fb, 6 * fb, 6, 6) += Jb.transpose() * Jb;
      }
    }
  }
  const long n_params = 6L * std::count(view_posed.begin(), view_posed.end(), 1) + 6L * n_free;
  const long dof = 2 * n_res - n_params;
  out.rms_px = n_res ? std::sqrt(sum2 / static_cast<double>(n_res)) : 0;  // per corner (2-D residual norm)
  const double s2 = dof > 0 ? sum2 / static_cast<double>(dof) : 0;
  out.sigma_px = std::sqrt(s2);
  Eigen::MatrixXd S = Hbb;
  for (std::size_t v = 0; v < views.size(); ++v) {
    if (Hvb[v].size() == 0) continue;
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(Hvv[v]);
    S -= Hvb[v].transpose() * ldlt.solve(Hvb[v]);
  }
  Eigen::MatrixXd cov;
  if (n_free > 0) {
    Eigen::FullPivLU<Eigen::MatrixXd> lu(S);
    if (lu.isInvertible()) cov = s2 * lu.inverse();
  }

  // The map and the per-marker report.
  out.map.name = name;
  out.map.dictionary_name = dictionary_name;
  out.map.dictionary = loadDictionary(dictionary_name);
  if (!predefinedDictionary(dictionary_name))
    out.map.dictionary_file = std::filesystem::absolute(dictionary_name).lexically_normal();
  std::map<int, int> body_sheet;  // body -> sheet index in out.map
  std::vector<std::size_t> order(markers.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return markers[a].id < markers[b].id; });
  for (const std::size_t k : order) {
    if (!connected[k]) continue;
    const MarkerInfo& m = markers[k];
    const Body& body = bodies[static_cast<std::size_t>(m.body)];
    const Pose map_T_body = fromParams(body.params.data());
    BuiltMarker bm;
    bm.id = m.id;
    bm.side = m.side;
    bm.map_T_marker = map_T_body * m.body_T_marker;
    bm.views = m_views[k];
    bm.rms_px = m_views[k] ? std::sqrt(m_sum2[k] / (4.0 * m_views[k])) : 0;
    bm.reference = static_cast<int>(k) == ref;
    bm.sheet = body.sheet;
    const int fb = free_index[static_cast<std::size_t>(m.body)];
    if (fb >= 0 && cov.size() > 0) {
      // Propagate the body's covariance to the marker's centre and orientation.
      Eigen::Matrix<double, 6, 6> G;
      const Eigen::Matrix3d R0 = bm.map_T_marker.linear();
      for (int j = 0; j < 6; ++j) {
        Params a = body.params, b = body.params;
        const double h = 1e-7;
        a[static_cast<std::size_t>(j)] += h;
        b[static_cast<std::size_t>(j)] -= h;
        const Pose Ta = fromParams(a.data()) * m.body_T_marker, Tb = fromParams(b.data()) * m.body_T_marker;
        G.block<3, 1>(0, j) = (Ta.translation() - Tb.translation()) / (2 * h);
        const Eigen::AngleAxisd da(R0.transpose() * Ta.linear()), db(R0.transpose() * Tb.linear());
        G.block<3, 1>(3, j) = (da.angle() * da.axis() - db.angle() * db.axis()) / (2 * h);
      }
      const Eigen::Matrix<double, 6, 6> C = G * cov.block(6 * fb, 6 * fb, 6, 6) * G.transpose();
      bm.position_sigma = C.topLeftCorner<3, 3>().diagonal().cwiseMax(0).cwiseSqrt();
      bm.orientation_sigma = std::sqrt(std::max(0.0, C.bottomRightCorner<3, 3>().trace() / 3));
    }
    if (bm.views == 1) {
      out.single_view_ids.push_back(m.id);
      std::string where;
      for (int oi : m.obs)
        if (obs[static_cast<std::size_t>(oi)].used)
          where = views[static_cast<std::size_t>(obs[static_cast<std::size_t>(oi)].view)].image;
      out.warnings.push_back("marker " + std::to_string(m.id) + " is seen in only one image (" + where +
                             "): its pose rests on that image alone; take more images that show it with other markers");
    }
    int dropped = 0;
    for (int oi : m.obs)
      dropped += view_posed[static_cast<std::size_t>(obs[static_cast<std::size_t>(oi)].view)] &&
                 !obs[static_cast<std::size_t>(oi)].used;
    if (dropped > 0 && dropped * 2 >= static_cast<int>(m.obs.size())) {
      std::ostringstream w;
      w << "marker " << m.id << " disagrees with the others in " << dropped << " of " << m.obs.size()
        << " images (corner RMS above " << o.outlier_px << " px): is its side really " << m.side * 1e3
        << " mm, and is it flat and fixed?";
      out.warnings.push_back(w.str());
    }
    // The map: a rigid sheet keeps its name and layout, a free marker is a sheet of its own.
    MarkerPlacement p;
    p.id = m.id;
    p.size = m.side;
    if (body.sheet.empty()) {
      out.map.sheets.push_back({"", bm.map_T_marker});
      p.sheet = static_cast<int>(out.map.sheets.size()) - 1;
    } else {
      auto it = body_sheet.find(m.body);
      if (it == body_sheet.end()) {
        out.map.sheets.push_back({body.sheet, map_T_body});
        it = body_sheet.emplace(m.body, static_cast<int>(out.map.sheets.size()) - 1).first;
      }
      p.sheet = it->second;
      const Eigen::Vector3d t = m.body_T_marker.translation();
      p.x = t.x();
      p.y = t.y();
      p.rotation = std::atan2(m.body_T_marker.linear()(1, 0), m.body_T_marker.linear()(0, 0));
    }
    out.map.markers.push_back(p);
    out.markers.push_back(bm);
  }
  for (const int id : out.disconnected_ids) {
    out.warnings.push_back("marker " + std::to_string(id) +
                           " is never seen together with the markers connected to marker " +
                           std::to_string(out.reference_id) + " (directly or through others): left out of the map");
  }
  for (std::size_t v = 0; v < views.size(); ++v) {
    BuiltView& bv = out.views[v];
    bv.markers = v_markers[v];
    bv.used = view_posed[v] && v_markers[v] > 0;
    if (bv.used) {
      bv.cam_T_map = fromParams(view_params[v].data());
      bv.rms_px = std::sqrt(v_sum2[v] / (4.0 * v_markers[v]));
    }
  }
  out.map.validate("built map '" + name + "'");
  return out;
}

nlohmann::json mapBuildReportJson(const MapBuildResult& r) {
  auto vec = [](const Eigen::Vector3d& v) { return nlohmann::json{v.x(), v.y(), v.z()}; };
  nlohmann::json markers = nlohmann::json::array();
  for (const BuiltMarker& m : r.markers) {
    const Pose& T = m.map_T_marker;
    markers.push_back({{"id", m.id},
                       {"side", m.side},
                       {"sheet", m.sheet},
                       {"reference", m.reference},
                       {"map_T_marker", poseToRowMajor(T)},
                       {"position", vec(T.translation())},
                       {"rpy", vec(rollPitchYaw(T.linear()))},
                       {"views", m.views},
                       {"rms_px", m.rms_px},
                       {"position_sigma", vec(m.position_sigma)},
                       {"orientation_sigma", m.orientation_sigma}});
  }
  nlohmann::json views = nlohmann::json::array();
  for (const BuiltView& v : r.views) {
    nlohmann::json j = {{"image", v.image},
                        {"used", v.used},
                        {"markers", v.markers},
                        {"dropped_ids", v.dropped_ids},
                        {"oblique_ids", v.oblique_ids}};
    if (v.used) {
      j["cam_T_map"] = poseToRowMajor(v.cam_T_map);
      j["map_p_cam"] = vec(v.cam_T_map.inverse().translation());
      j["rms_px"] = v.rms_px;
    }
    views.push_back(j);
  }
  return {{"reference_id", r.reference_id},
          {"rms_px", r.rms_px},
          {"sigma_px", r.sigma_px},
          {"iterations", r.iterations},
          {"seconds", {{"initialisation", r.init_seconds}, {"adjustment", r.solve_seconds}}},
          {"markers", markers},
          {"views", views},
          {"disconnected_ids", r.disconnected_ids},
          {"single_view_ids", r.single_view_ids},
          {"unused_ids", r.unused_ids},
          {"warnings", r.warnings}};
}

}  // namespace armcal
