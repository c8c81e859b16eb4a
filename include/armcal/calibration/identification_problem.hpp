// armcal/calibration/identification_problem.hpp — what a kinematic identification is given.
//
// The problem (samples: joint readings and the map corners seen at them; the nominal model, the
// camera and the hand-eye starting poses) and the solver options (robust loss, noise σ of corners
// and readings, accuracy targets, parameters to hold). identification.hpp solves it;
// identification_result.hpp is what comes back.
//
//   armcal::IdentificationProblem p{nominal, camera, samples, he.best().ee_T_cam, he.best().base_T_map};
//   armcal::IdentificationOptions o;
//   o.joint_sigma = dataset.joint_resolution / std::sqrt(12.0);   // noisy encoder readings
//   std::string why;
//   if (!o.IsValid(&why)) throw armcal::InputError(why);
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "armcal/calibration/map_observation.hpp"
#include "armcal/camera/camera_model.hpp"
#include "armcal/core/transform.hpp"
#include "armcal/core/units.hpp"
#include "armcal/kinematics/robot_model.hpp"

namespace armcal {

/// One sample for the solver: joint readings and the corners seen at them.
struct IdentificationSample {
  std::string name;            ///< Sample name (for messages and tables).
  Eigen::VectorXd q;           ///< Joint readings, radians.
  MapObservation observation;  ///< Detected map corners.
};

/// The data and the starting point.
struct IdentificationProblem {
  RobotModel nominal;                         ///< Nominal model (its DH is the starting point).
  CameraModel camera;                         ///< Calibrated camera.
  std::vector<IdentificationSample> samples;  ///< Samples to fit.
  Pose ee_T_cam = Pose::Identity();           ///< Starting ee_T_cam (e.g. from solveHandEye).
  Pose base_T_map = Pose::Identity();         ///< Starting base_T_map.
};

/// Robust loss on each marker's 8 corner residuals.
enum class RobustLoss { kNone, kHuber, kCauchy };
/// Parses "none", "huber", "cauchy"; InputError naming `what` otherwise.
RobustLoss parseRobustLoss(const std::string& name, const std::string& what);

/// Solver settings.
struct IdentificationOptions {
  RobustLoss loss = RobustLoss::kHuber;  ///< Robust loss. Default Huber.
  double loss_scale_px = 1.0;            ///< Scale of the robust loss, px. Default 1 px.
  bool refine_intrinsics = false;        ///< Also estimate fx, fy, cx, cy. Default false.
  double pixel_sigma = 0.2;              ///< Corner detection noise σ, px (weights pixels). Default 0.2 px.
  double joint_sigma = 0;                ///< Joint reading noise σ, rad; > 0 estimates the true joint
                                         ///< angles too (errors in variables). Default 0 (exact readings).
  /// With joint_sigma > 0: estimate the pixel σ from the residuals (σ̂² = Σr²/(m − L − N·n)) and
  /// solve once more with it when it differs from `pixel_sigma` by more than 25 % — the readings'
  /// σ is known, the corners' is not, and a wrong guess mis-weights one against the other.
  /// Default true.
  bool estimate_pixel_sigma = true;
  double rank_tolerance = 1e-6;    ///< Relative residual below which a column is dependent. Default 1e-6.
  std::vector<std::string> fixed;  ///< More parameter names to hold at their start values.
  /// Accuracy targets of the statistical identifiability test: an estimated parameter is
  /// *identified to the target* when 3σ ≤ its target; directions of the target-normalised
  /// covariance with 3σ > 1 are reported as weakly identifiable combinations.
  double target_length_m = 0.2e-3;                            ///< Lengths. Default 0.2 mm.
  double target_angle_rad = units::radiansFromDegrees(0.05);  ///< Angles. Default 0.05°.
  double target_px = 1.0;                                     ///< Intrinsics. Default 1 px.
  int max_iterations = 100;                                   ///< Levenberg–Marquardt iterations. Default 100.
  int threads = 1;                                            ///< Ceres threads. Default 1.
  /// False with the reason in *error for out-of-range values.
  bool IsValid(std::string* error) const;
};

/// Smallest number of samples for `unknowns` parameters: each image fixes at most the 6 degrees of
/// freedom of a camera pose, and armcal asks for twice the unknowns: ⌈2·unknowns / 6⌉.
std::size_t minimumSamples(std::size_t unknowns);

}  // namespace armcal
