#include "armcal/capture/planned_capture.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>
#include <thread>

#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"

namespace armcal {

namespace {
using armcal::units::kRadPerDeg;

void sleepFor(double s) {
  if (s > 0) std::this_thread::sleep_for(std::chrono::microseconds(static_cast<long>(s * 1e6)));
}

CheckVerdict reachedGoal(const Eigen::VectorXd& q, const Eigen::VectorXd& goal, double tolerance) {
  CheckVerdict v;
  Eigen::Index j = 0;
  const double d = (q - goal).cwiseAbs().maxCoeff(&j);
  char buf[200];
  std::snprintf(buf, sizeof(buf),
                "joint %d settled %.2f deg from its goal (tolerance %.2f deg): blocked or overloaded?",
                static_cast<int>(j) + 1, d / kRadPerDeg, tolerance / kRadPerDeg);
  v.ok = d <= tolerance;
  v.reason = v.ok ? "" : buf;
  return v;
}
}  // namespace

void PlannedCaptureOptions::validate() const {
  if (!(speed_rad_s > 0) || !std::isfinite(speed_rad_s)) {
    throw InputError("--speed-deg: expected a positive speed, got " + std::to_string(speed_rad_s / kRadPerDeg));
  }
  if (!(goal_tolerance_rad >= 0)) throw InputError("--goal-tolerance-deg: expected a value >= 0");
  if (attempts < 1) throw InputError("--attempts: expected at least 1, got " + std::to_string(attempts));
  if (!(poll_s >= 0)) throw InputError("poll interval: expected a value >= 0");
  settle.validate();
  sample.validate();
}

JointReading waitUntilSettled(JointSource& joints, const SettleOptions& settle, double poll_s, const std::string& what,
                              const std::function<bool()>& stop) {
  SettleDetector detector(settle);
  JointReading r = joints.read();
  detector.start(r.timestamp_s);
  for (;;) {
    const SettleState s = detector.update(r.q, r.timestamp_s, r.moving);
    if (s == SettleState::kSettled) return r;
    if (s == SettleState::kTimedOut) throw DeviceError(what + ": " + detector.describe());
    if (stop && stop()) return r;
    sleepFor(poll_s);
    r = joints.read();
  }
}

std::vector<CapturePose> loadCapturePoses(const std::filesystem::path& csv, const std::filesystem::path& held_out_csv,
                                          const std::string& units, std::size_t joints) {
  std::vector<CapturePose> poses;
  std::set<std::string> names;
  auto add = [&](const std::filesystem::path& file, bool held_out) {
    for (const DatasetSample& s : loadJointCsv(file, units)) {
      if (s.q.size() != joints) {
        throw InputError(file.string() + ": sample '" + s.name + "': expected " + std::to_string(joints) +
                         " joint values (the robot's joints), got " + std::to_string(s.q.size()));
      }
      if (!names.insert(s.name).second) {
        throw InputError(file.string() + ": duplicate sample name '" + s.name + "' (names must be unique over " +
                         "the pose list and the held-out list)");
      }
      CapturePose p;
      p.name = s.name;
      p.q = Eigen::Map<const Eigen::VectorXd>(s.q.data(), static_cast<Eigen::Index>(s.q.size()));
      p.held_out = held_out;
      poses.push_back(std::move(p));
    }
  };
  add(csv, false);
  if (!held_out_csv.empty()) add(held_out_csv, true);
  if (poses.empty()) throw InputError(csv.string() + ": no poses");
  return poses;
}

PlannedCaptureSummary runPlannedCapture(JointDriver& arm, FrameSource& source, CaptureDataset& dataset,
                                        const std::vector<CapturePose>& poses, const PlannedCaptureOptions& o,
                                        const std::function<void(const PoseReport&)>& report,
                                        const std::function<bool()>& stop) {
  o.validate();
  const std::size_t n = static_cast<std::size_t>(dataset.robot().dof());
  for (const CapturePose& p : poses) {
    if (static_cast<std::size_t>(p.q.size()) != n) {
      throw InputError("pose '" + p.name + "': expected " + std::to_string(n) + " joint values, got " +
                       std::to_string(p.q.size()));
    }
  }
  PlannedCaptureSummary sum;
  bool torque_on = false;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (stop && stop()) {
      sum.stopped = true;
      break;
    }
    const CapturePose& p = poses[i];
    PoseReport r;
    r.index = i;
    r.total = poses.size();
    r.name = p.name;
    if (dataset.contains(p.name)) {
      r.outcome = PoseOutcome::kAlreadyDone;
      r.reason = "already in the dataset";
      ++sum.already_done;
    } else {
      if (!torque_on) {
        arm.setTorque(true);
        torque_on = true;
      }
      const auto t0 = std::chrono::steady_clock::now();
      arm.moveTo(p.q, o.speed_rad_s);
      const std::string what =
          "pose '" + p.name + "' (" + std::to_string(i + 1) + " of " + std::to_string(poses.size()) + ")";
      JointReading settled = waitUntilSettled(arm, o.settle, o.poll_s, what, stop);
      r.settle_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (stop && stop()) {
        sum.stopped = true;
        break;
      }
      const CheckVerdict goal = reachedGoal(settled.q, p.q, o.goal_tolerance_rad);
      if (!goal.ok) {
        r.reason = goal.reason;
      } else {
        for (int a = 0; a < o.attempts; ++a) {
          const AcquiredSample s = acquireSample(arm, source, dataset.camera(), dataset.map(), o.sample);
          r.reason = s.reason;
          r.markers = s.view.in_view;
          r.sharpness = s.sharpness;
          if (s.ok) {
            dataset.append(s.toDatasetSample(p.name, p.held_out), s.frame.image);
            r.outcome = PoseOutcome::kCaptured;
            break;
          }
          if (a + 1 < o.attempts) waitUntilSettled(arm, o.settle, o.poll_s, what, stop);
        }
      }
      if (r.outcome == PoseOutcome::kCaptured)
        ++sum.captured;
      else
        ++sum.rejected;
    }
    sum.reports.push_back(r);
    if (report) report(r);
  }
  return sum;
}

}  // namespace armcal
