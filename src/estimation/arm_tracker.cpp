#include "armcal/estimation/arm_tracker.hpp"

#include <time.h>

#include <chrono>

#include "armcal/core/error.hpp"

namespace armcal {

namespace {
double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

ArmTracker::ArmTracker(CameraOnArm setup, TrackerOptions options) : setup_(std::move(setup)), options_(options) {
  setup_.validate("tracker setup");
  std::string why;
  if (!options_.detector.IsValid(&why)) throw InputError("tracker: detector options: " + why);
  if (!options_.estimator.IsValid(&why)) throw InputError("tracker: estimator options: " + why);
}

void ArmTracker::reset() {
  last_cam_T_map_.reset();
  last_q_.resize(0);
  prev_q_.resize(0);
}

std::optional<Pose> ArmTracker::predictCamTMap(double t) const {
  if (!last_cam_T_map_) return std::nullopt;
  if (last_q_.size() == 0 || prev_q_.size() == 0 || !(last_t_ > prev_t_) || !(t > last_t_)) return last_cam_T_map_;
  const double f = (t - last_t_) / (last_t_ - prev_t_);
  if (f > 3) return last_cam_T_map_;  // a long gap: velocity no longer meaningful
  const Eigen::VectorXd q_hat = last_q_ + (last_q_ - prev_q_) * f;
  return camTMapAt(setup_, q_hat) * camTMapAt(setup_, last_q_).inverse() * *last_cam_T_map_;
}

TrackedFrame ArmTracker::process(const cv::Mat& image, std::size_t index, double timestamp_s,
                                 const Eigen::VectorXd& q_reading) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const double cpu0 = threadCpuSeconds();
  TrackedFrame out;
  out.index = index;
  out.timestamp_s = timestamp_s;
  std::vector<MarkerHint> hints;
  if (options_.use_hints) {
    if (const auto predicted = predictCamTMap(timestamp_s))
      hints = predictMarkerHints(setup_.map, setup_.camera, *predicted);
  }
  out.detections = detectMapMarkers(image, setup_.map, setup_.camera, options_.detector, hints);
  out.hinted = out.detections.used_hints;
  const auto t1 = Clock::now();
  out.detect_seconds = std::chrono::duration<double>(t1 - t0).count();

  const Eigen::VectorXd& reference = last_q_.size() ? last_q_ : q_reading;
  out.estimate = estimateJoints(out.detections.markers, setup_, reference, options_.estimator);
  out.pose_seconds = out.estimate.pose_seconds;
  out.ik_seconds = out.estimate.ik_seconds;

  ++counters_.frames;
  if (out.hinted) ++counters_.hinted;
  switch (out.estimate.status) {
    case EstimateStatus::kOk:
      ++counters_.estimated;
      // Velocity only across consecutive good frames.
      if (last_cam_T_map_ && last_q_.size()) {
        prev_q_ = last_q_;
        prev_t_ = last_t_;
      } else {
        prev_q_.resize(0);
      }
      last_q_ = out.estimate.q;
      last_t_ = timestamp_s;
      last_cam_T_map_ = out.estimate.map_pose.cam_T_map;
      break;
    case EstimateStatus::kMapNotFound:
      ++counters_.map_missing;
      last_cam_T_map_.reset();
      prev_q_.resize(0);
      break;
    case EstimateStatus::kUnreachable:
      ++counters_.unreachable;
      last_cam_T_map_ = out.estimate.map_pose.cam_T_map;  // the map is there: keep seeding detection
      prev_q_.resize(0);                                  // but not with a velocity
      break;
    case EstimateStatus::kSingular:
      ++counters_.singular;
      last_cam_T_map_ = out.estimate.map_pose.cam_T_map;  // the map is there: keep seeding detection
      prev_q_.resize(0);
      break;
    case EstimateStatus::kNotConverged:
      ++counters_.failed;
      last_cam_T_map_.reset();
      prev_q_.resize(0);
      break;
  }
  out.total_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  out.cpu_seconds = threadCpuSeconds() - cpu0;
  return out;
}

}  // namespace armcal
