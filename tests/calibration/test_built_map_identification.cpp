// Identification from a rendered arm study that uses a *built* 3-D map (issue 14's last criterion):
// the box on the floor (test::boxOnFloorMap, 10 markers of 5 cm on four planes) is photographed
// from mapping views through the paper's camera binned 2x2 with blur and noise, its map is built
// from those images by buildMarkerMap (what `armcal map build` runs), and the arm study of
// `armcal simulate` (the same one as CliIdentify's 3-D map test) is identified twice — with the true
// map and with the built one — from the same images, each the way `armcal identify` does it
// (observeDataset, hand-eye start, identifyKinematics). The built map lies in its own frame (its
// reference marker's; the scale from the marker sides); identify estimates base_T_map, so that frame
// only moves base_T_map. The errors against the truth are compared:
//  - the identified DH and ee_T_cam parameters against the identifiable truth (frame-free);
//  - held-out camera positions predicted by each identified model, each in its map's frame;
//  - held-out camera poses from the images alone (the map pose), from each map.
// The two frames are compared through the rigid transform that best aligns the built map's corners
// with the true ones (no scale is fitted: the built map's scale is its own).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <iostream>

#include "armcal/calibration/dataset.hpp"
#include "armcal/calibration/dataset_observation.hpp"
#include "armcal/calibration/hand_eye.hpp"
#include "armcal/calibration/identification.hpp"
#include "armcal/calibration/identification_truth.hpp"
#include "armcal/calibration/simulation.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"
#include "armcal/markers/map_builder.hpp"
#include "armcal/markers/marker_map_scene.hpp"
#include "estimation/estimation_study.hpp"
#include "support/marker_scenes.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

constexpr int kMappingViews = 40;

// (a) + (b): the box photographed from kMappingViews places at 0.7-1.3 m (blur 1 px, noise 2 grey
// levels, as the map-build tests), detected without a map and built with marker 8 (a side face:
// its frame is turned 90° from the floor's and 8.5 cm from its origin) as the reference.
MapBuildResult buildBoxMap(const CameraModel& cam, const MarkerMap& truth) {
  const MarkerMapScene scene(truth);
  const auto dict = loadDictionary(truth.dictionary_name);
  MarkerSizes sizes;
  sizes.default_side = 0.05;
  RenderOptions ro;
  ro.blur_sigma_px = 1.0;
  ro.noise_sigma = 2.0;
  ro.edge_samples = 8;
  std::vector<MapBuildView> views;
  const auto poses = test::boxOnFloorViews(kMappingViews, 17);
  for (std::size_t v = 0; v < poses.size(); ++v) {
    ro.noise_seed = 7000 + v;
    const cv::Mat img = scene.render(cam, poses[v], ro);
    views.push_back({"map_" + std::to_string(v) + ".png", detectFreeMarkers(img, *dict, sizes, cam)});
  }
  MapBuildOptions o;
  o.reference_id = 8;
  return buildMarkerMap(views, cam, truth.dictionary_name, "built_box", o);
}

// true_map_T_built: the rigid transform that best aligns every corner of `built` with the same
// corner of `truth` (Kabsch); *scale receives the scale a similarity alignment would add.
Pose alignRigidly(const MarkerMap& built, const MarkerMap& truth, double* scale) {
  Eigen::Matrix3Xd a(3, 4 * built.markers.size()), b(3, 4 * built.markers.size());
  for (std::size_t i = 0; i < built.markers.size(); ++i) {
    const auto cb = built.cornersInMap(i);
    const auto ct = truth.cornersInMap(static_cast<std::size_t>(truth.indexOf(built.markers[i].id)));
    for (int k = 0; k < 4; ++k) {
      a.col(static_cast<Eigen::Index>(4 * i) + k) = cb[static_cast<std::size_t>(k)];
      b.col(static_cast<Eigen::Index>(4 * i) + k) = ct[static_cast<std::size_t>(k)];
    }
  }
  *scale = Eigen::umeyama(a, b, true).topLeftCorner<3, 3>().col(0).norm();
  Pose T = Pose::Identity();
  T.matrix() = Eigen::umeyama(a, b, false);
  return T;
}

// One identification of the study with one map, as `armcal identify` does it, and its errors.
struct StudyFit {
  IdentificationResult result;
  double parameter_error = 0;  // RMS of (estimate − identifiable truth) / target over DH and ee_T_cam
  double ee_position_m = 0;    // |ee_T_cam translation error| against the identifiable truth
  double held_out_m = 0;       // mean held-out camera position error of the model at the readings
  double map_pose_m = 0;       // RMS held-out camera position error of the images' map poses
  int map_poses = 0;           // held-out images posed from both maps (see `posed`)
};

// `truth_map_T_map`: the map's frame in the true map's (identity for the true map). `posed`: the
// held-out samples whose image both maps pose (the same set for both fits).
StudyFit identifyWith(const Dataset& ds, const MarkerMap& map, const Pose& truth_map_T_map,
                      const SimulationTruth& truth, const RobotModel& true_robot, const CameraModel& cam,
                      const std::vector<DatasetSampleView>& views, const std::vector<bool>& posed) {
  const RobotModel nominal = loadRobotModel(ds.robotPath());
  IdentificationProblem p;
  p.nominal = nominal;
  p.camera = cam;
  std::vector<Pose> base_T_ee, cam_T_map;
  std::vector<std::size_t> used;
  for (const DatasetSampleView& v : views) {
    const DatasetSample& s = ds.samples[v.index];
    if (!v.usable() || s.held_out) continue;
    const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(s.q.data(), static_cast<Eigen::Index>(s.q.size()));
    p.samples.push_back({s.name, q, v.observation});
    base_T_ee.push_back(forwardKinematics(nominal, q));
    cam_T_map.push_back(v.cam_T_map);
    used.push_back(v.index);
  }
  const HandEyeResult he = solveHandEye(base_T_ee, cam_T_map);
  p.ee_T_cam = he.best().ee_T_cam;
  p.base_T_map = he.best().base_T_map;
  IdentificationOptions o;
  o.joint_sigma = ds.joint_resolution / std::sqrt(12.0);
  StudyFit f;
  f.result = identifyKinematics(p, o);
  const IdentificationResult& r = f.result;
  EXPECT_TRUE(r.converged) << r.message;

  // The truth in the identification's terms: the map lies at truth.base_T_map · true_map_T_map.
  SimulationTruth placed = truth;
  placed.base_T_map = truth.base_T_map * truth_map_T_map;
  const IdentificationTruth t = identificationTruth(p, o, r, ds, placed, true_robot, map, used);
  EXPECT_EQ(t.identifiable.size(), r.parameters.size());
  double e2 = 0;
  int n = 0;
  Eigen::Vector3d ee_err = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < r.parameters.size() && k < t.identifiable.size(); ++k) {
    const IdentifiedParameter& q = r.parameters[k];
    if (!q.estimated || q.name.rfind("base_T_map.", 0) == 0) continue;
    const double err = q.estimate - t.identifiable[k];
    e2 += (err / q.target) * (err / q.target);
    ++n;
    for (int axis = 0; axis < 3; ++axis) {
      if (q.name == std::string("ee_T_cam.") + "xyz"[axis]) ee_err(axis) = err;
    }
  }
  f.parameter_error = std::sqrt(e2 / std::max(n, 1));
  f.ee_position_m = ee_err.norm();

  // Held-out camera positions in the map's frame: predicted at the readings, and from the images.
  std::vector<Eigen::VectorXd> q;
  std::vector<Pose> ref;
  double p2 = 0;
  for (const DatasetSampleView& v : views) {
    const DatasetSample& s = ds.samples[v.index];
    if (!s.held_out) continue;
    const Pose map_T_cam = (truth.base_T_map * truth_map_T_map).inverse() * *s.base_T_cam_true;
    q.push_back(Eigen::Map<const Eigen::VectorXd>(s.q.data(), static_cast<Eigen::Index>(s.q.size())));
    ref.push_back(map_T_cam);
    if (!posed[v.index]) continue;
    p2 += (v.cam_T_map.inverse().translation() - map_T_cam.translation()).squaredNorm();
    ++f.map_poses;
  }
  f.held_out_m = predictionErrors(r.model, r.ee_T_cam, r.base_T_map, q, ref).mean_position_m();
  f.map_pose_m = std::sqrt(p2 / std::max(f.map_poses, 1));
  return f;
}

TEST(BuiltMapIdentification, ArmStudyWithABuiltBoxMapIsAsAccurateAsWithTheTrueMap) {
  const MarkerMap truth_map = test::boxOnFloorMap();
  const CameraModel cam = test::scaledPaperCamera(0.5);

  // (a), (b): the map built from its photographs, and its frame in the true map's.
  const MapBuildResult built = buildBoxMap(cam, truth_map);
  ASSERT_EQ(built.markers.size(), truth_map.markers.size());
  EXPECT_TRUE(built.disconnected_ids.empty());
  double scale = 0;
  const Pose truth_T_built = alignRigidly(built.map, truth_map, &scale);
  double c2 = 0;
  for (std::size_t i = 0; i < built.map.markers.size(); ++i) {
    const auto cb = built.map.cornersInMap(i);
    const auto ct = truth_map.cornersInMap(static_cast<std::size_t>(truth_map.indexOf(built.map.markers[i].id)));
    for (std::size_t k = 0; k < 4; ++k) c2 += (truth_T_built * cb[k] - ct[k]).squaredNorm();
  }
  const double corner_rms = std::sqrt(c2 / (4.0 * built.map.markers.size()));
  std::cout << "[ built map ] " << built.markers.size() << " markers from " << kMappingViews << " views, rms "
            << built.rms_px << " px; corners within " << corner_rms * 1e3
            << " mm RMS of the truth after a rigid alignment (a similarity would scale by " << (scale - 1) * 1e6
            << " ppm); its frame is " << truth_T_built.translation().norm() * 1e3 << " mm and "
            << rotationAngleBetween(truth_T_built.linear(), Eigen::Matrix3d::Identity()) * 180 / M_PI
            << " deg from the true map's\n";
  EXPECT_LT(corner_rms, 0.1e-3);

  // (c): the arm study of CliIdentify's 3-D test (`simulate --camera-scale 0.5 --poses 40
  // --held-out 20 --seed 3` on the box), rendered and written by the simulator.
  SimulationOptions so;
  so.nominal = phantomxReactor();
  so.camera = cam;
  so.map = truth_map;
  so.poses = 40;
  so.held_out = 20;
  so.seed = 3;
  const SimulationPlan plan = planSimulation(so);
  const auto dir = test::scratchDir("study");
  writeSimulatedDataset(dir, so, plan, Overwrite::kAllow, {});
  const Dataset ds = loadDataset(dir);
  const SimulationTruth truth = loadSimulationTruth(ds.resolve(ds.truth_file));
  const RobotModel true_robot = loadRobotModel(ds.resolve(truth.robot_file));

  // (d): the images seen through each map; identified with each.
  const std::vector<DatasetSampleView> seen_true = observeDataset(ds, truth_map, cam);
  const std::vector<DatasetSampleView> seen_built = observeDataset(ds, built.map, cam);
  ASSERT_EQ(seen_true.size(), seen_built.size());
  std::vector<bool> posed(ds.samples.size(), false);
  int usable_true = 0, usable_built = 0;
  for (std::size_t i = 0; i < seen_true.size(); ++i) {
    usable_true += seen_true[i].usable();
    usable_built += seen_built[i].usable();
    posed[seen_true[i].index] = seen_true[i].usable() && seen_built[i].usable();
  }
  EXPECT_EQ(usable_built, usable_true);
  const StudyFit with_true = identifyWith(ds, truth_map, Pose::Identity(), truth, true_robot, cam, seen_true, posed);
  const StudyFit with_built = identifyWith(ds, built.map, truth_T_built, truth, true_robot, cam, seen_built, posed);
  ASSERT_TRUE(with_true.result.converged && with_built.result.converged);
  // The same parameters are estimated (the map's frame does not change what is identifiable).
  ASSERT_EQ(with_true.result.parameters.size(), with_built.result.parameters.size());
  for (std::size_t k = 0; k < with_true.result.parameters.size(); ++k) {
    EXPECT_EQ(with_true.result.parameters[k].estimated, with_built.result.parameters[k].estimated)
        << with_true.result.parameters[k].name;
  }
  std::cout << "[ built map ] " << usable_true << " usable samples; true map / built map: RMS parameter error "
            << with_true.parameter_error << " / " << with_built.parameter_error << " targets, ee_T_cam position error "
            << with_true.ee_position_m * 1e3 << " / " << with_built.ee_position_m * 1e3
            << " mm, held-out camera position " << with_true.held_out_m * 1e3 << " / " << with_built.held_out_m * 1e3
            << " mm mean (quantisation floor " << plan.floor_mean_m * 1e3 << " mm), held-out map poses "
            << with_true.map_pose_m * 1e3 << " / " << with_built.map_pose_m * 1e3 << " mm RMS over "
            << with_true.map_poses << " images\n";
  EXPECT_LE(with_built.parameter_error, 1.25 * with_true.parameter_error);
  EXPECT_LE(with_built.held_out_m, 1.25 * with_true.held_out_m);
  ASSERT_GE(with_true.map_poses, 15);
  EXPECT_LE(with_built.map_pose_m, 1.25 * with_true.map_pose_m);
}

}  // namespace
}  // namespace armcal
