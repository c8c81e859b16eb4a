// python/src/bind_calibration.cpp — armcal's calibration module in Python: camera-on-arm datasets,
// the simulator, map observations, hand-eye initialisation and kinematic identification. The
// dataset-level flow of `armcal identify` (detect → hand-eye → identify → gate → validate) is
// armcal.identify in armcal/_pipeline.py, built from these calls.
#include <optional>

#include "armcal/calibration/dataset.hpp"
#include "armcal/calibration/hand_eye.hpp"
#include "armcal/calibration/hand_eye_file.hpp"
#include "armcal/calibration/identification.hpp"
#include "armcal/calibration/identification_check.hpp"
#include "armcal/calibration/map_observation.hpp"
#include "armcal/calibration/simulation.hpp"
#include "armcal/core/error.hpp"
#include "convert.hpp"

namespace armcal::py {

namespace {

Overwrite policyOf(bool overwrite) { return overwrite ? Overwrite::kAllow : Overwrite::kRefuse; }

}  // namespace

void bindCalibration(pyb::module_& m) {
  using namespace pybind11::literals;

  pyb::class_<DatasetSample>(m, "DatasetSample", "One sample: the arm at one joint configuration, one image of the map.")
      .def(pyb::init<>())
      .def_readwrite("name", &DatasetSample::name, "Sample name (unique in the dataset).")
      .def_readwrite("image", &DatasetSample::image, "Image file, relative to the dataset folder.")
      .def_readwrite("q", &DatasetSample::q, "Joint readings, radians (metres for prismatic joints).")
      .def_readwrite("held_out", &DatasetSample::held_out, "Reserved for validation, not fitted.")
      .def_readwrite("q_true", &DatasetSample::q_true, "Ground-truth joint angles (simulation), radians, or None.")
      .def_readwrite("base_T_cam_true", &DatasetSample::base_T_cam_true, "Ground-truth camera pose (true base frame), or None.");
  pyb::class_<Dataset>(m, "Dataset", "A camera-on-arm dataset folder as described by its dataset.yaml (docs/formats/dataset.md).")
      .def(pyb::init<>())
      .def_readwrite("folder", &Dataset::folder, "The dataset folder.")
      .def_readwrite("robot_file", &Dataset::robot_file, "Robot model file, relative to folder.")
      .def_readwrite("camera_file", &Dataset::camera_file, "Camera file, relative to folder.")
      .def_readwrite("map_file", &Dataset::map_file, "Marker map file, relative to folder.")
      .def_readwrite("truth_file", &Dataset::truth_file, "Simulation truth file (empty for real captures).")
      .def_readwrite("joint_units", &Dataset::joint_units, "Units of joint values in the files: \"rad\" or \"deg\".")
      .def_readwrite("joint_resolution", &Dataset::joint_resolution, "Step of the joint readings, radians (0 = not stated).")
      .def_readwrite("description", &Dataset::description, "Free text.")
      .def_readwrite("samples", &Dataset::samples, "The samples, in capture order.")
      .def("resolve", &Dataset::resolve, "relative"_a, "folder / relative (an absolute path unchanged).")
      .def("calibration_indices", &Dataset::calibrationIndices, "Indices of samples not held out.")
      .def("held_out_indices", &Dataset::heldOutIndices, "Indices of held-out samples.");
  m.def("load_dataset", [](const std::filesystem::path& p) { return loadDataset(p); }, "path"_a,
        "Reads DIR/dataset.yaml (or the given .yaml); joint values in radians. Errors name the file and the field.");
  m.def("save_dataset", [](const Dataset& ds, bool overwrite) { saveDataset(ds, policyOf(overwrite)); }, "dataset"_a,
        "overwrite"_a = false, "Writes dataset.folder/dataset.yaml atomically (joint values in dataset.joint_units).");

  pyb::class_<SimulationTruth>(m, "SimulationTruth", "Ground truth of a simulated dataset (truth.yaml).")
      .def_readonly("robot_file", &SimulationTruth::robot_file, "True robot model file, relative to the dataset folder.")
      .def_readonly("ee_T_cam", &SimulationTruth::ee_T_cam, "True camera mount (4×4).")
      .def_readonly("base_T_map", &SimulationTruth::base_T_map, "True map placement (4×4).")
      .def_readonly("joint_quantum", &SimulationTruth::joint_quantum, "Joint reading step, radians.")
      .def_readonly("floor_mean_m", &SimulationTruth::floor_mean_m, "Quantisation floor on held-out samples (mean), m.")
      .def_readonly("floor_max_m", &SimulationTruth::floor_max_m, "Quantisation floor (max), m.");
  m.def("load_simulation_truth", [](const std::filesystem::path& p) { return loadSimulationTruth(p); }, "path"_a,
        "Reads a simulation truth file; errors name file and field.");

  pyb::class_<SimulationOptions>(m, "SimulationOptions", "What to simulate (as `armcal simulate`).")
      .def(pyb::init<>())
      .def_readwrite("nominal", &SimulationOptions::nominal, "Nominal arm.")
      .def_readwrite("camera", &SimulationOptions::camera, "Camera (exact intrinsics).")
      .def_readwrite("map", &SimulationOptions::map, "The map on the floor.")
      .def_readwrite("poses", &SimulationOptions::poses, "Calibration samples. Default 40.")
      .def_readwrite("held_out", &SimulationOptions::held_out, "Extra held-out samples. Default 0.")
      .def_readwrite("seed", &SimulationOptions::seed, "Seeds the true model, the configurations and the noise. Default 1.")
      .def_readwrite("length_deviation", &SimulationOptions::length_deviation, "True b, a = nominal ± U(this), m. Default 0.002.")
      .def_readwrite("angle_deviation", &SimulationOptions::angle_deviation, "True θ offset, α = nominal ± U(this), rad. Default 1°.")
      .def_readwrite("ee_T_cam", &SimulationOptions::ee_T_cam, "True camera mount (4×4).")
      .def_readwrite("base_T_map", &SimulationOptions::base_T_map, "True map placement (4×4).")
      .def_readwrite("joint_quantum", &SimulationOptions::joint_quantum, "Reading step, rad (AX-12: 0.293°); 0 = none.")
      .def_readwrite("candidates", &SimulationOptions::candidates, "Visible candidates the calibration samples are chosen among by O1. Default 400.")
      .def_property("blur_sigma_px", [](const SimulationOptions& o) { return o.render.blur_sigma_px; },
                    [](SimulationOptions& o, double v) { o.render.blur_sigma_px = v; }, "Render blur σ, px. Default 0.8.")
      .def_property("noise_sigma", [](const SimulationOptions& o) { return o.render.noise_sigma; },
                    [](SimulationOptions& o, double v) { o.render.noise_sigma = v; }, "Render noise σ, grey levels. Default 2.");
  pyb::class_<SimulationPlan>(m, "SimulationPlan", "The simulated world: true arm and samples.")
      .def_readonly("truth", &SimulationPlan::truth, "The true arm.")
      .def_property_readonly("q_true", [](const SimulationPlan& p) {
             std::vector<Eigen::VectorXd> q;
             for (const auto& s : p.samples) q.push_back(s.q_true);
             return q;
           }, "True joint angles per sample, rad.")
      .def_property_readonly("q_read", [](const SimulationPlan& p) {
             std::vector<Eigen::VectorXd> q;
             for (const auto& s : p.samples) q.push_back(s.q_read);
             return q;
           }, "Quantised readings per sample, rad.")
      .def_readonly("trials", &SimulationPlan::trials, "Configurations drawn.")
      .def_readonly("floor_mean_m", &SimulationPlan::floor_mean_m, "Quantisation floor (mean), m.")
      .def_readonly("floor_max_m", &SimulationPlan::floor_max_m, "Quantisation floor (max), m.")
      .def_readonly("planned_o1", &SimulationPlan::planned_o1, "O1 of the chosen calibration samples.");
  m.def("plan_simulation", &planSimulation, "options"_a, nogil(),
        "Builds the true arm and the samples. InputError on invalid options, NotFoundError when not enough "
        "configurations see the map.");
  m.def("write_simulated_dataset",
        [](const std::filesystem::path& dir, const SimulationOptions& o, const SimulationPlan& plan, bool overwrite) {
          writeSimulatedDataset(dir, o, plan, policyOf(overwrite), {});
        },
        "dir"_a, "options"_a, "plan"_a, "overwrite"_a = false, nogil(),
        "Renders every sample and writes the dataset folder (dataset.yaml last, so an interrupted run never leaves "
        "a loadable half dataset).");

  pyb::class_<MapObservation>(m, "MapObservation", "The map corners found in one image, 4 per marker (conventions' order).")
      .def(pyb::init<>())
      .def_readwrite("marker_ids", &MapObservation::marker_ids, "Ids of the detected markers (one per group of 4).")
      .def_property("map_p", [](const MapObservation& o) { return fromVector3(o.map_p); },
                    [](MapObservation& o, const Points3& p) { o.map_p = toVector3(p); }, "Corner positions in the map frame (N×3), m.")
      .def_property("q_px", [](const MapObservation& o) { return fromVector2(o.q_px); },
                    [](MapObservation& o, const Points2& p) { o.q_px = toVector2(p); }, "Detected corner pixels (N×2).")
      .def("markers", &MapObservation::markers, "Number of markers observed.");
  m.def("observe_map",
        [](const pyb::array& image, const MarkerMap& map, const CameraModel& camera) {
          const cv::Mat view = imageView(image, "image");
          pyb::gil_scoped_release release;
          return observeMap(view, map, camera);
        },
        "image"_a, "map"_a, "camera"_a,
        "Detects the map's markers (default detector) and pairs each corner with its map position.");
  m.def("estimate_cam_T_map", &estimateCamTMap, "observation"_a, "camera"_a,
        "cam_T_map from all observed corners (planar PnP + LM). NotFoundError below 4 corners.");
  m.def("observation_of_used_markers", &observationOfUsedMarkers, "markers"_a, "map"_a, "used_ids"_a,
        "The corners of the markers a map pose rests on (MapPose.used_ids), paired with their map positions: "
        "what `armcal identify` fits.");
  m.def("identification_skip_reason", &identificationSkipReason, "markers_detected"_a, "pose_error"_a, "markers_used"_a,
        "Why `armcal identify` leaves a sample out (\"\" when it fits it): no marker, no map pose, fewer than 2 markers used.");

  pyb::class_<HandEyeSolution>(m, "HandEyeSolution", "One method's solution of AX = ZB.")
      .def_readonly("method", &HandEyeSolution::method, "\"SHAH\", \"LI\", \"TSAI\", \"PARK\", \"HORAUD\", \"ANDREFF\", \"DANIILIDIS\".")
      .def_readonly("ee_T_cam", &HandEyeSolution::ee_T_cam, "Camera in the ee frame (4×4).")
      .def_readonly("base_T_map", &HandEyeSolution::base_T_map, "Map in the base frame (4×4).")
      .def_readonly("rms_position", &HandEyeSolution::rms_position, "Consistency: RMS position spread, m.")
      .def_readonly("rms_rotation", &HandEyeSolution::rms_rotation, "Consistency: RMS rotation spread, rad.")
      .def_readonly("valid", &HandEyeSolution::valid, "False when OpenCV failed.");
  pyb::class_<HandEyeResult>(m, "HandEyeResult", "All hand-eye methods' solutions and their agreement.")
      .def_readonly("solutions", &HandEyeResult::solutions, "One per method.")
      .def_readonly("best_index", &HandEyeResult::best_index, "The valid solution with the smallest rms_position.")
      .def("best", &HandEyeResult::best, "solutions[best_index].")
      .def_readonly("ee_T_cam_spread_m", &HandEyeResult::ee_T_cam_spread_m, "Largest ee_T_cam translation difference, m.")
      .def_readonly("base_T_map_spread_m", &HandEyeResult::base_T_map_spread_m, "Largest base_T_map translation difference, m.");
  m.def("solve_hand_eye", &solveHandEye, "base_T_ee"_a, "cam_T_map"_a, nogil(),
        "Solves AX = ZB (robot-world/hand-eye) from ≥ 3 pairs of base_T_ee (FK at the readings) and cam_T_map (vision).");

  pyb::class_<ModelCovariance>(m, "ModelCovariance", "The identification's parameter covariance (names + matrix, SI units).")
      .def(pyb::init<>())
      .def_readwrite("parameters", &ModelCovariance::parameters, "Parameter names (\"q2.a\", \"ee_T_cam.rz\", ...).")
      .def_readwrite("covariance", &ModelCovariance::covariance, "Covariance over parameters.");
  pyb::class_<HandEye>(m, "HandEye", "The camera mount ee_T_cam and the map placement base_T_map.")
      .def(pyb::init<>())
      .def_readwrite("ee_T_cam", &HandEye::ee_T_cam, "Camera frame → ee frame (4×4).")
      .def_readwrite("base_T_map", &HandEye::base_T_map, "Map frame → base frame (4×4).")
      .def_readwrite("model_covariance", &HandEye::model_covariance, "The identification's covariance (may be empty).");
  m.def("load_hand_eye", [](const std::filesystem::path& p) { return loadHandEye(p); }, "path"_a,
        "Reads ee_T_cam and base_T_map (and model_covariance) from identification.yaml, truth.yaml or a hand-eye file.");
  m.def("save_hand_eye", [](const std::filesystem::path& p, const HandEye& he, bool overwrite) { saveHandEye(p, he, policyOf(overwrite)); },
        "path"_a, "hand_eye"_a, "overwrite"_a = false, "Writes a hand-eye file (armcal.hand_eye) atomically.");

  pyb::class_<IdentificationSample>(m, "IdentificationSample", "Joint readings and the map corners seen at them.")
      .def(pyb::init([](const std::string& name, const Eigen::VectorXd& q, const MapObservation& obs) {
             return IdentificationSample{name, q, obs};
           }), "name"_a, "q"_a, "observation"_a)
      .def_readwrite("name", &IdentificationSample::name, "Sample name.")
      .def_readwrite("q", &IdentificationSample::q, "Joint readings, rad.")
      .def_readwrite("observation", &IdentificationSample::observation, "Detected map corners.");
  pyb::class_<IdentificationProblem>(m, "IdentificationProblem", "The data and the starting point of an identification.")
      .def(pyb::init<>())
      .def_readwrite("nominal", &IdentificationProblem::nominal, "Nominal model (its DH is the start).")
      .def_readwrite("camera", &IdentificationProblem::camera, "Calibrated camera.")
      .def_readwrite("samples", &IdentificationProblem::samples, "Samples to fit.")
      .def_readwrite("ee_T_cam", &IdentificationProblem::ee_T_cam, "Starting ee_T_cam (4×4).")
      .def_readwrite("base_T_map", &IdentificationProblem::base_T_map, "Starting base_T_map (4×4).");
  pyb::class_<IdentificationOptions>(m, "IdentificationOptions", "Solver settings of the identification.")
      .def(pyb::init<>())
      .def_property("loss", [](const IdentificationOptions& o) {
             return o.loss == RobustLoss::kNone ? "none" : o.loss == RobustLoss::kHuber ? "huber" : "cauchy";
           }, [](IdentificationOptions& o, const std::string& s) { o.loss = parseRobustLoss(s, "loss"); },
           "Robust loss: \"none\", \"huber\" (default), \"cauchy\".")
      .def_readwrite("loss_scale_px", &IdentificationOptions::loss_scale_px, "Robust loss scale, px. Default 1.")
      .def_readwrite("refine_intrinsics", &IdentificationOptions::refine_intrinsics, "Also estimate fx, fy, cx, cy. Default False.")
      .def_readwrite("pixel_sigma", &IdentificationOptions::pixel_sigma, "Corner noise σ, px. Default 0.2.")
      .def_readwrite("joint_sigma", &IdentificationOptions::joint_sigma, "Joint reading noise σ, rad; > 0 estimates the true angles too. Default 0.")
      .def_readwrite("estimate_pixel_sigma", &IdentificationOptions::estimate_pixel_sigma, "Re-estimate the pixel σ from the residuals. Default True.")
      .def_readwrite("fixed", &IdentificationOptions::fixed, "Parameter names to hold at their start values.")
      .def_readwrite("target_length_m", &IdentificationOptions::target_length_m, "Accuracy target of lengths, m. Default 0.2 mm.")
      .def_readwrite("target_angle_rad", &IdentificationOptions::target_angle_rad, "Accuracy target of angles, rad. Default 0.05°.")
      .def_readwrite("max_iterations", &IdentificationOptions::max_iterations, "LM iterations. Default 100.");

  pyb::class_<IdentifiedParameter>(m, "IdentifiedParameter", "One unknown of the model with its estimate and σ.")
      .def_readonly("name", &IdentifiedParameter::name, "E.g. \"q2.a\", \"ee_T_cam.rz\", \"base_T_map.z\", \"fx\".")
      .def_readonly("unit", &IdentifiedParameter::unit, "\"m\", \"rad\" or \"px\".")
      .def_readonly("start", &IdentifiedParameter::start, "Value at the start.")
      .def_readonly("estimate", &IdentifiedParameter::estimate, "Value at the solution.")
      .def_readonly("sigma", &IdentifiedParameter::sigma, "Standard deviation (0 when not estimated).")
      .def_readonly("estimated", &IdentifiedParameter::estimated, "False when held fixed.")
      .def_readonly("reason", &IdentifiedParameter::reason, "Why it was fixed.")
      .def_readonly("absorbed_into", &IdentifiedParameter::absorbed_into, "For unidentifiable ones: what absorbs them.")
      .def_readonly("within_target", &IdentifiedParameter::within_target, "Estimated and 3σ ≤ target.");
  pyb::class_<WeakDirection>(m, "WeakDirection", "A weakly identifiable combination of parameters.")
      .def_readonly("sigma_target", &WeakDirection::sigma_target, "σ along it, in target units.")
      .def_readonly("direction", &WeakDirection::direction, "Unit vector over covariance_names (target units).")
      .def_readonly("description", &WeakDirection::description, "Largest components.");
  pyb::class_<Observability>(m, "Observability", "Observability at the solution.")
      .def_readonly("singular_values", &Observability::singular_values, "Singular values of the scaled information, descending.")
      .def_readonly("condition_number", &Observability::condition_number, "σ_max / σ_min.")
      .def_readonly("o1", &Observability::o1, "Observability index O1.")
      .def_readonly("weakest_direction", &Observability::weakest_direction, "Largest components of the weakest direction.");
  pyb::class_<IdentificationResult>(m, "IdentificationResult", "What a kinematic identification returns.")
      .def_readonly("converged", &IdentificationResult::converged, "Ceres converged with a usable solution.")
      .def_readonly("message", &IdentificationResult::message, "Ceres' termination message.")
      .def_readonly("iterations", &IdentificationResult::iterations, "LM iterations.")
      .def_readonly("model", &IdentificationResult::model, "Calibrated robot model.")
      .def_readonly("ee_T_cam", &IdentificationResult::ee_T_cam, "Estimated camera mount (4×4).")
      .def_readonly("base_T_map", &IdentificationResult::base_T_map, "Estimated map placement (4×4).")
      .def_readonly("camera", &IdentificationResult::camera, "Camera (refined intrinsics when asked).")
      .def_readonly("parameters", &IdentificationResult::parameters, "Every unknown, in the documented order.")
      .def_readonly("observability", &IdentificationResult::observability, "At the solution.")
      .def_readonly("estimated_count", &IdentificationResult::estimated_count, "Number of estimated parameters.")
      .def_readonly("residual_count", &IdentificationResult::residual_count, "Number of scalar residuals.")
      .def_readonly("rms_px", &IdentificationResult::rms_px, "RMS corner reprojection error at the solution, px.")
      .def_readonly("max_px", &IdentificationResult::max_px, "Largest corner reprojection error, px.")
      .def_readonly("initial_rms_px", &IdentificationResult::initial_rms_px, "RMS at the start, px.")
      .def_readonly("pixel_sigma_used", &IdentificationResult::pixel_sigma_used, "Pixel σ of the final solve, px.")
      .def_readonly("covariance_names", &IdentificationResult::covariance_names, "Names of the estimated parameters, covariance order.")
      .def_readonly("covariance", &IdentificationResult::covariance, "L×L covariance of the estimated parameters (SI, local parametrisation).")
      .def_readonly("weak_directions", &IdentificationResult::weak_directions, "Weakly identifiable combinations, weakest first.")
      .def("model_covariance", [](const IdentificationResult& r) { return ModelCovariance{r.covariance_names, r.covariance}; },
           "The covariance as a ModelCovariance (for HandEye / CameraOnArm).");
  m.def("identify_kinematics",
        [](const IdentificationProblem& p, const std::optional<IdentificationOptions>& o) {
          const IdentificationOptions opt = o.value_or(IdentificationOptions{});
          std::string why;
          if (!opt.IsValid(&why)) throw InputError(why);
          return identifyKinematics(p, opt);
        },
        "problem"_a, "options"_a = pyb::none(), nogil(),
        "Solves the identification (DH corrections, ee_T_cam, base_T_map[, intrinsics]) on every corner's pixel. "
        "InputError on inconsistent input; a solver that does not converge is reported in `converged`.");

  pyb::class_<IdentificationCheck>(m, "IdentificationCheck", "Outcome of the plausibility gate.")
      .def_readonly("corner_noise_px", &IdentificationCheck::corner_noise_px, "Median free (PnP) RMS, px.")
      .def_readonly("typical_rms_px", &IdentificationCheck::typical_rms_px, "Median model RMS, px.")
      .def_readonly("suspects", &IdentificationCheck::suspects, "Samples far off the others, worst first.")
      .def_readonly("plausible", &IdentificationCheck::plausible, "False: do not use the result.")
      .def_readonly("message", &IdentificationCheck::message, "Why not, naming the suspects.");
  m.def("check_identification", &checkIdentification, "problem"_a, "result"_a, nogil(),
        "The plausibility gate of a result (swapped images, wrong readings).");

  pyb::class_<PoseErrors>(m, "PoseErrors", "Per-sample camera pose prediction errors.")
      .def_readonly("position_m", &PoseErrors::position_m, "|Δ position| per sample, m.")
      .def_readonly("rotation_rad", &PoseErrors::rotation_rad, "Rotation angle per sample, rad.")
      .def_property_readonly("mean_position_m", &PoseErrors::mean_position_m, "Mean |Δ position|, m.")
      .def_property_readonly("max_position_m", &PoseErrors::max_position_m, "Max |Δ position|, m.")
      .def_property_readonly("mean_rotation_rad", &PoseErrors::mean_rotation_rad, "Mean rotation error, rad.")
      .def_property_readonly("max_rotation_rad", &PoseErrors::max_rotation_rad, "Max rotation error, rad.");
  m.def("prediction_errors", &predictionErrors, "robot"_a, "ee_T_cam"_a, "base_T_map"_a, "q"_a, "map_T_cam_ref"_a,
        "Camera pose predicted in the map frame by a model at q vs reference map_T_cam per sample.");
  m.def("identification_reprojection_rms",
        [](const RobotModel& r, const CameraModel& c, const Pose& ee_T_cam, const Pose& base_T_map,
           const std::vector<IdentificationSample>& s) { return reprojectionRms(r, c, ee_T_cam, base_T_map, s); },
        "robot"_a, "camera"_a, "ee_T_cam"_a, "base_T_map"_a, "samples"_a,
        "RMS reprojection error (px) of samples under a model (e.g. held-out samples).");
}

}  // namespace armcal::py
