#include "armcal/calibration/hand_eye.hpp"

#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "armcal/core/error.hpp"

namespace armcal {

namespace {

void split(const Pose& T, std::vector<cv::Mat>& R, std::vector<cv::Mat>& t) {
  cv::Mat r(3, 3, CV_64F), tv(3, 1, CV_64F);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r.at<double>(i, j) = T.linear()(i, j);
    tv.at<double>(i) = T.translation()(i);
  }
  R.push_back(r);
  t.push_back(tv);
}

bool toPose(const cv::Mat& R, const cv::Mat& t, Pose& out) {
  if (R.rows != 3 || R.cols != 3 || t.total() != 3) return false;
  Eigen::Matrix3d Re;
  Eigen::Vector3d te;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) Re(i, j) = R.at<double>(i, j);
    te(i) = t.at<double>(static_cast<int>(i));
  }
  if (!Re.allFinite() || !te.allFinite()) return false;
  // Re-orthonormalise (closed-form solvers return nearly orthonormal matrices).
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(Re, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d Rn = svd.matrixU() * svd.matrixV().transpose();
  if (Rn.determinant() < 0) return false;
  out = Pose::Identity();
  out.linear() = Rn;
  out.translation() = te;
  return true;
}

void score(HandEyeSolution& s, const std::vector<Pose>& base_T_ee, const std::vector<Pose>& cam_T_map) {
  double sp = 0, sr = 0;
  for (std::size_t i = 0; i < base_T_ee.size(); ++i) {
    const Pose base_T_map_i = base_T_ee[i] * s.ee_T_cam * cam_T_map[i];
    sp += (base_T_map_i.translation() - s.base_T_map.translation()).squaredNorm();
    const double a = rotationAngleBetween(base_T_map_i.linear(), s.base_T_map.linear());
    sr += a * a;
  }
  s.rms_position = std::sqrt(sp / static_cast<double>(base_T_ee.size()));
  s.rms_rotation = std::sqrt(sr / static_cast<double>(base_T_ee.size()));
}

}  // namespace

Pose meanPose(const std::vector<Pose>& poses) {
  Eigen::Matrix3d Rsum = Eigen::Matrix3d::Zero();
  Eigen::Vector3d tsum = Eigen::Vector3d::Zero();
  for (const auto& T : poses) {
    Rsum += T.linear();
    tsum += T.translation();
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(Rsum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  Pose out = Pose::Identity();
  out.linear() = svd.matrixU() * D * svd.matrixV().transpose();
  out.translation() = tsum / static_cast<double>(std::max<std::size_t>(1, poses.size()));
  return out;
}

HandEyeResult solveHandEye(const std::vector<Pose>& base_T_ee, const std::vector<Pose>& cam_T_map) {
  if (base_T_ee.size() != cam_T_map.size()) {
    throw InputError("solveHandEye: " + std::to_string(base_T_ee.size()) + " arm poses but " +
                     std::to_string(cam_T_map.size()) + " camera poses");
  }
  if (base_T_ee.size() < 3) {
    throw InputError("solveHandEye: need at least 3 samples, got " + std::to_string(base_T_ee.size()));
  }
  HandEyeResult result;

  // Robot-world/hand-eye: A = cam_T_map ("world2cam"), B = ee_T_base ("base2gripper");
  // outputs map_T_base ("base2world") and cam_T_ee ("gripper2cam").
  {
    std::vector<cv::Mat> R_w2c, t_w2c, R_b2g, t_b2g;
    for (std::size_t i = 0; i < base_T_ee.size(); ++i) {
      split(cam_T_map[i], R_w2c, t_w2c);
      split(base_T_ee[i].inverse(), R_b2g, t_b2g);
    }
    const std::pair<const char*, cv::RobotWorldHandEyeCalibrationMethod> methods[] = {
        {"SHAH", cv::CALIB_ROBOT_WORLD_HAND_EYE_SHAH}, {"LI", cv::CALIB_ROBOT_WORLD_HAND_EYE_LI}};
    for (const auto& [name, method] : methods) {
      HandEyeSolution s;
      s.method = name;
      try {
        cv::Mat R_b2w, t_b2w, R_g2c, t_g2c;
        cv::calibrateRobotWorldHandEye(R_w2c, t_w2c, R_b2g, t_b2g, R_b2w, t_b2w, R_g2c, t_g2c, method);
        Pose map_T_base, cam_T_ee;
        if (toPose(R_b2w, t_b2w, map_T_base) && toPose(R_g2c, t_g2c, cam_T_ee)) {
          s.base_T_map = map_T_base.inverse();
          s.ee_T_cam = cam_T_ee.inverse();
          s.valid = true;
        }
      } catch (const cv::Exception&) {
        s.valid = false;
      }
      result.solutions.push_back(s);
    }
  }
  // Hand-eye: gripper2base = base_T_ee, target2cam = cam_T_map, output cam2gripper = ee_T_cam.
  {
    std::vector<cv::Mat> R_g2b, t_g2b, R_t2c, t_t2c;
    for (std::size_t i = 0; i < base_T_ee.size(); ++i) {
      split(base_T_ee[i], R_g2b, t_g2b);
      split(cam_T_map[i], R_t2c, t_t2c);
    }
    const std::pair<const char*, cv::HandEyeCalibrationMethod> methods[] = {
        {"TSAI", cv::CALIB_HAND_EYE_TSAI},
        {"PARK", cv::CALIB_HAND_EYE_PARK},
        {"HORAUD", cv::CALIB_HAND_EYE_HORAUD},
        {"ANDREFF", cv::CALIB_HAND_EYE_ANDREFF},
        {"DANIILIDIS", cv::CALIB_HAND_EYE_DANIILIDIS}};
    for (const auto& [name, method] : methods) {
      HandEyeSolution s;
      s.method = name;
      try {
        cv::Mat R_c2g, t_c2g;
        cv::calibrateHandEye(R_g2b, t_g2b, R_t2c, t_t2c, R_c2g, t_c2g, method);
        if (toPose(R_c2g, t_c2g, s.ee_T_cam)) {
          std::vector<Pose> maps;
          for (std::size_t i = 0; i < base_T_ee.size(); ++i) maps.push_back(base_T_ee[i] * s.ee_T_cam * cam_T_map[i]);
          s.base_T_map = meanPose(maps);
          s.valid = true;
        }
      } catch (const cv::Exception&) {
        s.valid = false;
      }
      result.solutions.push_back(s);
    }
  }

  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < result.solutions.size(); ++k) {
    auto& s = result.solutions[k];
    if (!s.valid) continue;
    score(s, base_T_ee, cam_T_map);
    if (s.rms_position < best) {
      best = s.rms_position;
      result.best_index = k;
    }
  }
  if (!std::isfinite(best)) throw NotConvergedError("hand-eye: no method returned a finite solution");
  double best_rotation = std::numeric_limits<double>::infinity();
  for (const auto& s : result.solutions) {
    if (s.valid) best_rotation = std::min(best_rotation, s.rms_rotation);
  }
  for (auto& s : result.solutions) {
    s.consistent = s.valid && s.rms_position <= std::max(kHandEyeConsistencyFactor * best, kHandEyeConsistencyFloorM) &&
                   s.rms_rotation <= std::max(kHandEyeConsistencyFactor * best_rotation, kHandEyeConsistencyFloorRad);
  }
  for (std::size_t a = 0; a < result.solutions.size(); ++a) {
    for (std::size_t b = a + 1; b < result.solutions.size(); ++b) {
      const auto& sa = result.solutions[a];
      const auto& sb = result.solutions[b];
      if (!sa.consistent || !sb.consistent) continue;
      result.ee_T_cam_spread_m =
          std::max(result.ee_T_cam_spread_m, (sa.ee_T_cam.translation() - sb.ee_T_cam.translation()).norm());
      result.ee_T_cam_spread_rad =
          std::max(result.ee_T_cam_spread_rad, rotationAngleBetween(sa.ee_T_cam.linear(), sb.ee_T_cam.linear()));
      result.base_T_map_spread_m =
          std::max(result.base_T_map_spread_m, (sa.base_T_map.translation() - sb.base_T_map.translation()).norm());
      result.base_T_map_spread_rad =
          std::max(result.base_T_map_spread_rad, rotationAngleBetween(sa.base_T_map.linear(), sb.base_T_map.linear()));
    }
  }
  return result;
}

std::string HandEyeResult::inconsistentMethods() const {
  std::string names;
  for (const auto& s : solutions) {
    if (s.valid && !s.consistent) names += (names.empty() ? "" : ", ") + s.method;
  }
  return names;
}

}  // namespace armcal
