#include "armcal/calibration/simulation.hpp"

#include "armcal/calibration/pose_selection.hpp"

#include "armcal/calibration/board_observation.hpp"

#include <algorithm>
#include <cmath>

#include "armcal/calibration/simulation_scene.hpp"
#include "armcal/camera/camera_io.hpp"
#include "armcal/camera/image_file.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/markers/marker_map_texture.hpp"

namespace armcal {

namespace fs = std::filesystem;

namespace {
using armcal::units::kRadPerDeg;

Pose makePose(double x, double y, double z, double roll_deg, double pitch_deg, double yaw_deg) {
  Pose T = Pose::Identity();
  T.linear() = fromRollPitchYaw(roll_deg * kRadPerDeg, pitch_deg * kRadPerDeg, yaw_deg * kRadPerDeg);
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

}  // namespace

MarkerMapTexture simulationSheet(const MarkerMap& map) {
  double min_x = 1e9, min_y = 1e9, max_x = -1e9, max_y = -1e9;
  for (std::size_t m = 0; m < map.markers.size(); ++m) {
    for (const auto& c : map.cornersInMap(m)) {
      min_x = std::min(min_x, c.x());
      max_x = std::max(max_x, c.x());
      min_y = std::min(min_y, c.y());
      max_y = std::max(max_y, c.y());
    }
  }
  const double margin = 0.01;
  if (min_x > -0.105 + margin && max_x < 0.105 - margin && min_y > -0.1485 + margin && max_y < 0.1485 - margin) {
    return MarkerMapTexture(map, MarkerMapTexture::sheetBounds(0.210, 0.297));
  }
  return MarkerMapTexture(map);
}

Pose defaultEeTCam() { return makePose(0.030, 0.0, 0.015, 1.0, -1.5, 90.0); }

Pose defaultBaseTMap() { return makePose(0.20, 0.0, -0.75, 2.0, -1.0, 15.0); }

Pose defaultBaseTBoard() { return defaultBaseTMap() * makePose(0, 0, 0, 180.0, 0, 0); }

RobotModel perturbRobotModel(const RobotModel& nominal, double length, double angle, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> ul(-length, length), ua(-angle, angle);
  RobotModel truth = nominal;
  truth.name = nominal.name + "_true";
  if (!nominal.isDh()) {
    // Joint origins: each translation by U(±length) per axis, the rotation by Rz·Ry·Rx of U(±angle).
    for (auto& j : truth.joints) {
      const Eigen::Vector3d dt(ul(rng), ul(rng), ul(rng));
      const double r = ua(rng), p = ua(rng), y = ua(rng);
      j.origin.translation() += dt;
      j.origin.linear() = j.origin.linear() * fromRollPitchYaw(r, p, y);
    }
    truth.note = "simulated true arm: nominal joint origins ± U(" + std::to_string(length * 1e3) +
                 " mm) per axis and ± U(" + std::to_string(angle / kRadPerDeg) + " deg) about x, y, z";
    return truth;
  }
  for (auto& j : truth.joints) {
    j.theta_offset += ua(rng);
    j.b += ul(rng);
    j.a += ul(rng);
    j.alpha += ua(rng);
  }
  truth.note = "simulated true arm: nominal ± U(" + std::to_string(length * 1e3) + " mm) on b, a and ± U(" +
               std::to_string(angle / kRadPerDeg) + " deg) on theta offset, alpha";
  return truth;
}

Eigen::VectorXd quantiseJoints(const Eigen::VectorXd& q, double quantum) {
  if (quantum <= 0) return q;
  Eigen::VectorXd r(q.size());
  for (Eigen::Index i = 0; i < q.size(); ++i) r(i) = std::round(q(i) / quantum) * quantum;
  return r;
}

std::vector<Eigen::VectorXd> sampleVisibleConfigurations(const RobotModel& model, const Pose& ee_T_cam,
                                                         const Pose& base_T_target,
                                                         const std::function<bool(const Pose&)>& visible,
                                                         std::size_t count, std::mt19937_64& rng, long max_trials,
                                                         long* trials, const ProgressCallback& progress) {
  std::vector<Eigen::VectorXd> out;
  std::vector<std::uniform_real_distribution<double>> dist;
  for (const auto& j : model.joints) {
    const double lo = std::isfinite(j.q_min) && j.q_min > -1e10 ? j.q_min : -M_PI;
    const double hi = std::isfinite(j.q_max) && j.q_max < 1e10 ? j.q_max : M_PI;
    dist.emplace_back(lo, hi);
  }
  RobotData data(model);
  long t = 0;
  Eigen::VectorXd q(model.dof());
  while (out.size() < count && t < max_trials) {
    ++t;
    for (int i = 0; i < model.dof(); ++i) q(i) = dist[static_cast<std::size_t>(i)](rng);
    const Pose base_T_cam = forwardKinematics(model, data, q) * ee_T_cam;
    if (!visible(base_T_cam.inverse() * base_T_target)) continue;
    out.push_back(q);
    if (progress) progress(out.size(), count, std::to_string(t) + " drawn");
  }
  if (trials) *trials = t;
  return out;
}

std::vector<Eigen::VectorXd> sampleVisibleConfigurations(const RobotModel& model, const CameraModel& camera,
                                                         const MarkerMap& map, const Pose& ee_T_cam,
                                                         const Pose& base_T_map, const ViewCriteria& view,
                                                         std::size_t count, std::mt19937_64& rng, long max_trials,
                                                         long* trials, const ProgressCallback& progress) {
  return sampleVisibleConfigurations(
      model, ee_T_cam, base_T_map,
      [&](const Pose& cam_T_map) { return predictMapView(map, camera, cam_T_map, view).usable; }, count, rng,
      max_trials, trials, progress);
}

SimulationPlan planSimulation(const SimulationOptions& o) {
  o.nominal.validate("nominal robot model");
  o.camera.validate("camera");
  if (o.board) {
    o.board->validate("--target");
    requireOrientableBoard(*o.board, "--target");
  } else {
    o.map.validate("marker map");
  }
  if (o.poses < 1) throw InputError("--poses: expected at least 1, got " + std::to_string(o.poses));
  if (o.held_out < 0) throw InputError("--held-out: expected 0 or more, got " + std::to_string(o.held_out));
  if (o.length_deviation < 0 || o.angle_deviation < 0) throw InputError("deviations must be >= 0");
  if (o.joint_quantum < 0) throw InputError("joint quantum must be >= 0");
  if (o.tool_poses && !(o.tool_position_sigma > 0 && o.tool_rotation_sigma > 0 &&
                        std::isfinite(o.tool_position_sigma) && std::isfinite(o.tool_rotation_sigma))) {
    throw InputError("--tool-poses: expected position and rotation sigma > 0 and finite");
  }
  std::mt19937_64 rng(o.seed);
  SimulationPlan plan;
  plan.truth = perturbRobotModel(o.nominal, o.length_deviation, o.angle_deviation, rng);
  if (o.candidates < 0) throw InputError("--candidates: expected 0 or more, got " + std::to_string(o.candidates));
  // O1 planning uses the DH identification Jacobian: joint-origin (URDF) robots draw their poses.
  const bool planned = o.candidates > o.poses && o.nominal.isDh() && !o.board;
  const std::size_t total = static_cast<std::size_t>(o.poses + o.held_out);
  const std::size_t drawn = planned ? static_cast<std::size_t>(o.candidates + o.held_out) : total;
  const auto visible = [&](const Pose& cam_T_target) {
    return o.board ? predictBoardView(*o.board, o.camera, cam_T_target, o.view).usable
                   : predictMapView(o.map, o.camera, cam_T_target, o.view).usable;
  };
  auto qs = sampleVisibleConfigurations(plan.truth, o.ee_T_cam, o.base_T_map, visible, drawn, rng, o.max_trials,
                                        &plan.trials);
  if (qs.size() < drawn) {
    throw NotFoundError("simulation: only " + std::to_string(qs.size()) + " of " + std::to_string(drawn) +
                        " joint configurations see the " + std::string(o.board ? "board" : "map") + " after " +
                        std::to_string(plan.trials) + " trials; move the map (base_T_map) or relax the view criteria" +
                        (planned ? " (or ask for fewer --candidates)" : ""));
  }
  if (planned) {
    // The user plans with what they know: the nominal model and the readings' resolution.
    std::vector<Eigen::VectorXd> cand(qs.begin(), qs.begin() + o.candidates);
    for (auto& q : cand) q = quantiseJoints(q, o.joint_quantum);
    PoseSelectionOptions so;
    so.count = static_cast<std::size_t>(o.poses);
    so.joint_sigma = o.joint_quantum / std::sqrt(12.0);
    so.random_trials = 0;
    const PoseSelection sel = selectPoses(o.nominal, o.camera, o.map, o.ee_T_cam, o.base_T_map, cand, so);
    std::vector<Eigen::VectorXd> chosen;
    for (std::size_t i : sel.chosen) chosen.push_back(qs[i]);
    for (std::size_t i = static_cast<std::size_t>(o.candidates); i < qs.size(); ++i) chosen.push_back(qs[i]);
    qs = std::move(chosen);
    plan.planned_o1 = sel.o1;
  }
  RobotData data(plan.truth);
  double sum_all = 0, sum_ho = 0, max_ho = 0, max_all = 0;
  for (std::size_t i = 0; i < total; ++i) {
    SimulatedSample s;
    s.q_true = qs[i];
    s.q_read = quantiseJoints(qs[i], o.joint_quantum);
    s.base_T_cam = forwardKinematics(plan.truth, data, s.q_true) * o.ee_T_cam;
    s.held_out = i >= static_cast<std::size_t>(o.poses);
    const Pose at_reading = forwardKinematics(plan.truth, data, s.q_read) * o.ee_T_cam;
    const double e = (at_reading.translation() - s.base_T_cam.translation()).norm();
    sum_all += e;
    max_all = std::max(max_all, e);
    if (s.held_out) {
      sum_ho += e;
      max_ho = std::max(max_ho, e);
    }
    plan.samples.push_back(s);
  }
  plan.floor_all_mean_m = sum_all / static_cast<double>(total);
  if (o.held_out > 0) {
    plan.floor_mean_m = sum_ho / o.held_out;
    plan.floor_max_m = max_ho;
  } else {
    plan.floor_mean_m = plan.floor_all_mean_m;
    plan.floor_max_m = max_all;
  }
  return plan;
}

/// A robot-reported pose: the true base_T_ee with seeded Gaussian noise (SimulationOptions::tool_poses).
static Pose noisyToolPose(const Pose& truth, const SimulationOptions& o, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d dt, dw;
  for (int k = 0; k < 3; ++k) dt(k) = n(rng) * o.tool_position_sigma;
  for (int k = 0; k < 3; ++k) dw(k) = n(rng) * o.tool_rotation_sigma;
  Pose T = truth;
  T.translation() += dt;
  if (dw.norm() > 0) T.linear() = Eigen::AngleAxisd(dw.norm(), dw / dw.norm()).toRotationMatrix() * truth.linear();
  return T;
}

void writeSimulatedDataset(const fs::path& dir, const SimulationOptions& o, const SimulationPlan& plan,
                           Overwrite policy, const ProgressCallback& progress) {
  std::error_code ec;
  fs::create_directories(dir / "images", ec);
  if (ec) throw InputError(dir.string() + ": cannot create the dataset folder: " + ec.message());
  checkWritable(dir / "dataset.yaml", policy);
  std::string why;
  if (!o.render.isValid(&why)) throw InputError("render options: " + why);

  Dataset ds;
  ds.folder = dir;
  ds.robot_file = "robot.yaml";
  ds.camera_file = "camera.yaml";
  if (o.board) {
    ds.target = o.board;
  } else {
    ds.map_file = "map.yaml";
  }
  ds.truth_file = "truth.yaml";
  ds.joint_units = o.nominal.file_units.angle == "deg" ? "deg" : "rad";
  ds.joint_resolution = o.joint_quantum;
  ds.description = "simulated by armcal simulate (seed " + std::to_string(o.seed) + ")";

  if (o.tool_poses) {
    ds.pose_sigma_position = o.tool_position_sigma;
    ds.pose_sigma_rotation = o.tool_rotation_sigma;
  }
  std::mt19937_64 pose_rng(o.seed * 2654435761ULL + 99991ULL);
  const SimulationScene scene = o.board ? SimulationScene(*o.board) : SimulationScene(o.map);
  for (std::size_t i = 0; i < plan.samples.size(); ++i) {
    const auto& s = plan.samples[i];
    char name[32];
    std::snprintf(name, sizeof(name), "s%03zu", i);
    DatasetSample d;
    d.name = name;
    d.image = fs::path("images") / (std::string(name) + ".png");
    d.q.assign(s.q_read.data(), s.q_read.data() + s.q_read.size());
    d.q_true = std::vector<double>(s.q_true.data(), s.q_true.data() + s.q_true.size());
    d.base_T_cam_true = s.base_T_cam;
    d.held_out = s.held_out;
    if (o.tool_poses) d.base_T_tool = noisyToolPose(s.base_T_cam * o.ee_T_cam.inverse(), o, pose_rng);
    RenderOptions ro = o.render;
    ro.noise_seed = o.seed * 1000003ULL + i;
    const cv::Mat img = scene.render(o.camera, s.base_T_cam.inverse() * o.base_T_map, ro);
    writeImage(dir / d.image, img, Overwrite::kAllow);
    ds.samples.push_back(std::move(d));
    if (progress) progress(i + 1, plan.samples.size(), ds.samples.back().image.string());
  }
  saveRobotModel(dir / ds.robot_file, o.nominal, Overwrite::kAllow);
  saveRobotModel(dir / "robot_true.yaml", plan.truth, Overwrite::kAllow);
  CameraFileInfo info;
  saveCamera(dir / ds.camera_file, o.camera, info, Overwrite::kAllow);
  if (!o.board) saveMarkerMap(dir / ds.map_file, o.map, Overwrite::kAllow);
  SimulationTruth truth;
  truth.robot_file = "robot_true.yaml";
  truth.ee_T_cam = o.ee_T_cam;
  truth.base_T_map = o.base_T_map;
  truth.joint_quantum = o.joint_quantum;
  truth.floor_mean_m = plan.floor_mean_m;
  truth.floor_max_m = plan.floor_max_m;
  truth.floor_all_mean_m = plan.floor_all_mean_m;
  saveSimulationTruth(dir / ds.truth_file, truth, Overwrite::kAllow);
  saveDataset(ds, policy);
}

}  // namespace armcal
