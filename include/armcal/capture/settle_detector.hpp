// armcal/capture/settle_detector.hpp — has the arm come to rest?
//
// A servo reports it has reached its goal long before the arm stops ringing, and an arm posed by
// hand is never perfectly still. A sample is only worth taking when the joint readings have stayed
// within `tolerance_rad` of each other for `stable_s` seconds with no servo reporting it is moving.
// SettleDetector is fed the readings as they come (any rate) and answers kMoving, kSettling,
// kSettled or kTimedOut (no rest within `timeout_s` of start()). It never reads a clock itself:
// the times are the readings' own, so tests and replays are exact.
//
//   armcal::SettleDetector settle({0.2 * armcal::units::kRadPerDeg, 0.5, 10.0});
//   settle.start(t0);
//   while (true) {
//     const auto r = joints.read();
//     const auto s = settle.update(r.q, r.timestamp_s, r.moving);
//     if (s == armcal::SettleState::kSettled) break;
//     if (s == armcal::SettleState::kTimedOut) throw ...;  // settle.describe() says why
//   }
#pragma once

#include <Eigen/Core>
#include <string>

namespace armcal {

/// What counts as settled (defaults in brackets).
struct SettleOptions {
  /// Largest spread of any joint's readings inside the window, radians [0.15° ≈ half an AX-12 step].
  double tolerance_rad = 0.15 * 3.14159265358979323846 / 180;
  /// How long the readings must stay inside the tolerance with no moving flag, seconds [0.5 s].
  double stable_s = 0.5;
  /// Give up when not settled this long after start(), seconds [15 s]; 0 = never.
  double timeout_s = 15.0;
  /// Throws InputError naming `what` (e.g. "--settle-tolerance-deg") for negative or non-finite values.
  void validate() const;
};

/// State of a SettleDetector after an update.
enum class SettleState {
  kMoving,    ///< A servo reports moving, or the readings left the tolerance: the window restarted.
  kSettling,  ///< Inside the tolerance, not yet for stable_s.
  kSettled,   ///< Inside the tolerance for stable_s with no moving flag.
  kTimedOut,  ///< timeout_s elapsed since start() without settling.
};

/// Tracks joint readings until they have been still for a while (see the header comment).
class SettleDetector {
 public:
  /// @param options validated on construction (InputError).
  explicit SettleDetector(const SettleOptions& options = {});
  /// Starts waiting at time `t_s` (seconds, the readings' clock); forgets earlier readings.
  void start(double t_s);
  /// Feeds one reading: joints `q` (radians), its time `t_s` (s), the servos' moving flag.
  SettleState update(const Eigen::VectorXd& q, double t_s, bool moving);
  /// The last state returned by update() (kMoving before any).
  SettleState state() const { return state_; }
  /// Seconds the readings have been still so far (0 while moving).
  double stillFor() const;
  /// Largest per-joint spread inside the current window, radians.
  double spread() const { return spread_; }
  /// "settled: still for 0.52 s (spread 0.03 deg)", "timed out after 15.0 s: joint 2 still moving
  /// (spread 1.20 deg > 0.15 deg)" …
  std::string describe() const;

 private:
  SettleOptions options_;
  double start_s_ = 0, window_s_ = 0, last_s_ = 0, spread_ = 0;
  int worst_joint_ = -1;
  bool last_moving_ = false;
  Eigen::VectorXd lo_, hi_;
  SettleState state_ = SettleState::kMoving;
  void restartWindow(const Eigen::VectorXd& q, double t_s);
};

}  // namespace armcal
