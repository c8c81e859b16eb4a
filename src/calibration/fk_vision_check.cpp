#include "armcal/calibration/fk_vision_check.hpp"

#include <algorithm>

#include "armcal/core/error.hpp"
#include "armcal/kinematics/forward_kinematics.hpp"

namespace armcal {

FkVisionCheck checkFkAgainstVision(const RobotModel& model, const HandEyeResult& hand_eye,
                                   const std::vector<FkVisionInput>& samples) {
  if (samples.empty()) throw InputError("the forward-kinematics check needs at least one sample with a map pose");
  FkVisionCheck check;
  check.hand_eye = hand_eye;
  const HandEyeSolution& best = hand_eye.best();
  double sum = 0;
  for (const FkVisionInput& s : samples) {
    if (s.q.size() != model.dof()) {
      throw InputError("sample " + s.name + ": " + std::to_string(s.q.size()) + " joint readings, the robot model " +
                       model.name + " has " + std::to_string(model.dof()) + " joints");
    }
    const Pose base_T_cam_fk = forwardKinematics(model, s.q) * best.ee_T_cam;
    const Pose base_T_cam_vis = best.base_T_map * s.cam_T_map.inverse();
    FkVisionSample r;
    r.name = s.name;
    r.held_out = s.held_out;
    r.base_p_cam_fk = base_T_cam_fk.translation();
    r.base_p_cam_vision = base_T_cam_vis.translation();
    r.position_error_m = (base_T_cam_fk.translation() - base_T_cam_vis.translation()).norm();
    r.rotation_error_rad = rotationAngleBetween(base_T_cam_fk.linear(), base_T_cam_vis.linear());
    sum += r.position_error_m;
    check.max_error_m = std::max(check.max_error_m, r.position_error_m);
    check.samples.push_back(std::move(r));
  }
  check.mean_error_m = sum / static_cast<double>(samples.size());
  return check;
}

}  // namespace armcal
