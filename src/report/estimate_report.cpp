#include "armcal/report/estimate_report.hpp"

#include <cmath>

#include "armcal/core/json_document.hpp"
#include "armcal/core/transform.hpp"
#include "armcal/core/units.hpp"

namespace armcal {

namespace {

using armcal::units::kPi;

double wrap(const RobotModel& model, int i, double d) {
  if (model.joints[i].type != JointType::kRevolute) return d;
  d = std::remainder(d, 2 * kPi);
  return d <= -kPi ? d + 2 * kPi : d;
}

std::string jointName(const RobotModel& model, int i) {
  return model.joints[i].name.empty() ? "q" + std::to_string(i + 1) : model.joints[i].name;
}

// Scale and unit of joint i's column.
std::pair<double, std::string> jointScale(const RobotModel& model, int i, AngleUnit unit) {
  if (model.joints[i].type == JointType::kPrismatic) return {1.0, "m"};
  return unit == AngleUnit::kDeg ? std::make_pair(units::kDegPerRad, std::string("deg"))
                                 : std::make_pair(1.0, std::string("rad"));
}

nlohmann::json vec(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

nlohmann::json mat(const Eigen::MatrixXd& m) {
  nlohmann::json a = nlohmann::json::array();
  for (int r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    a.push_back(row);
  }
  return a;
}

const JointSolution* chosenOrBest(const JointEstimate& e) {
  if (e.chosen >= 0) return &e.solutions[e.chosen];
  const JointSolution* best = nullptr;
  for (const JointSolution& s : e.solutions)
    if (!best || s.rms_px < best->rms_px) best = &s;
  return best;
}

}  // namespace

EstimateRecord makeEstimateRecord(const std::string& name, const JointEstimate& estimate, std::size_t markers) {
  EstimateRecord r;
  r.name = name;
  r.estimate = estimate;
  r.markers = markers;
  return r;
}

EstimateColumns EstimateColumns::of(const std::vector<EstimateRecord>& records) {
  EstimateColumns c;
  for (const EstimateRecord& r : records) {
    c.time |= r.timestamp_s.has_value();
    c.reading |= r.reading.has_value();
    c.truth |= r.truth.has_value();
    c.timing |= r.detect_seconds > 0;
  }
  return c;
}

Table estimatesTable(const RobotModel& model, const std::vector<EstimateRecord>& records, AngleUnit unit,
                     const std::optional<EstimateColumns>& columns) {
  const int n = model.dof();
  const EstimateColumns cols = columns ? *columns : EstimateColumns::of(records);
  const bool any_time = cols.time, any_reading = cols.reading, any_truth = cols.truth, any_timing = cols.timing;
  const int prec = unit == AngleUnit::kDeg ? 4 : 6;
  Table t("Joint estimates");
  t.addColumn("image");
  if (any_time) t.addColumn("t", "s", 3);
  t.addColumn("status").addColumn("markers");
  for (int i = 0; i < n; ++i) t.addColumn(jointName(model, i), jointScale(model, i, unit).second, prec);
  for (int i = 0; i < n; ++i) t.addColumn("sigma_" + jointName(model, i), jointScale(model, i, unit).second, prec);
  if (cols.reading_values)
    for (int i = 0; i < n; ++i) t.addColumn("reading_" + jointName(model, i), jointScale(model, i, unit).second, prec);
  if (any_reading)
    for (int i = 0; i < n; ++i) t.addColumn(jointName(model, i) + "-reading", jointScale(model, i, unit).second, prec);
  if (any_truth)
    for (int i = 0; i < n; ++i) t.addColumn(jointName(model, i) + "-truth", jointScale(model, i, unit).second, prec);
  t.addColumn("rms", "px", 3).addColumn("solutions").addColumn("branch");
  t.addColumn("position_residual", "mm", 3).addColumn("angle_residual", unit == AngleUnit::kDeg ? "deg" : "rad", prec);
  if (any_timing) t.addColumn("detect", "ms", 1).addColumn("pose", "ms", 1).addColumn("ik", "ms", 1);

  for (const EstimateRecord& r : records) {
    const JointEstimate& e = r.estimate;
    const bool ok = e.status == EstimateStatus::kOk;
    std::vector<Cell> row;
    row.emplace_back(r.name);
    if (any_time) row.push_back(r.timestamp_s ? Cell(*r.timestamp_s) : Cell());
    row.emplace_back(toString(e.status));
    row.emplace_back(static_cast<double>(r.markers));
    for (int i = 0; i < n; ++i) row.push_back(ok ? Cell(e.q[i] * jointScale(model, i, unit).first) : Cell());
    for (int i = 0; i < n; ++i) row.push_back(ok ? Cell(e.sigma[i] * jointScale(model, i, unit).first) : Cell());
    if (cols.reading_values)
      for (int i = 0; i < n; ++i)
        row.push_back(r.reading ? Cell((*r.reading)[i] * jointScale(model, i, unit).first) : Cell());
    if (any_reading)
      for (int i = 0; i < n; ++i)
        row.push_back(ok && r.reading
                          ? Cell(wrap(model, i, e.q[i] - (*r.reading)[i]) * jointScale(model, i, unit).first)
                          : Cell());
    if (any_truth)
      for (int i = 0; i < n; ++i)
        row.push_back(ok && r.truth ? Cell(wrap(model, i, e.q[i] - (*r.truth)[i]) * jointScale(model, i, unit).first)
                                    : Cell());
    const JointSolution* s = chosenOrBest(e);
    row.push_back(s ? Cell(s->rms_px) : Cell());
    row.emplace_back(static_cast<double>(e.solutions.size()));
    row.push_back(ok ? Cell(s->branch) : Cell());
    row.push_back(s ? Cell(s->position_residual_m * 1000.0) : Cell());
    row.push_back(s ? Cell(s->angle_residual_rad * (unit == AngleUnit::kDeg ? 180.0 / kPi : 1.0)) : Cell());
    if (any_timing) {
      row.emplace_back(r.detect_seconds * 1e3);
      row.emplace_back(r.pose_seconds * 1e3);
      row.emplace_back(r.ik_seconds * 1e3);
    }
    t.addRow(std::move(row));
  }
  return t;
}

nlohmann::json estimatesJson(const RobotModel& model, const std::vector<EstimateRecord>& records,
                             const nlohmann::json& inputs) {
  nlohmann::json doc = jsonDocument("armcal.estimates", 1);
  doc["inputs"] = inputs;
  nlohmann::json names = nlohmann::json::array();
  for (int i = 0; i < model.dof(); ++i) names.push_back(jointName(model, i));
  doc["joints"] = names;
  doc["units"] = {{"angles", "rad"}, {"lengths", "m"}, {"pixels", "px"}};
  nlohmann::json arr = nlohmann::json::array();
  for (const EstimateRecord& r : records) {
    const JointEstimate& e = r.estimate;
    nlohmann::json j;
    j["name"] = r.name;
    if (r.timestamp_s) j["timestamp_s"] = *r.timestamp_s;
    j["status"] = toString(e.status);
    j["message"] = e.message;
    j["markers"] = r.markers;
    j["corners"] = e.corners;
    if (e.status != EstimateStatus::kMapNotFound) {
      j["map_pose"] = {{"cam_T_map", poseToRowMajor(e.map_pose.cam_T_map)},
                       {"rms_px", e.map_pose.rms_px},
                       {"used_ids", e.map_pose.used_ids}};
      j["base_T_ee_measured"] = poseToRowMajor(e.base_T_ee_measured);
    }
    nlohmann::json sols = nlohmann::json::array();
    for (const JointSolution& s : e.solutions) {
      sols.push_back({{"q", vec(s.q)},
                      {"branch", s.branch},
                      {"within_limits", s.within_limits},
                      {"converged", s.converged},
                      {"rms_px", s.rms_px},
                      {"max_px", s.max_px},
                      {"position_residual_m", s.position_residual_m},
                      {"angle_residual_rad", s.angle_residual_rad}});
    }
    j["solutions"] = sols;
    j["chosen"] = e.chosen;
    if (e.status == EstimateStatus::kOk) {
      j["q"] = vec(e.q);
      j["sigma"] = vec(e.sigma);
      j["covariance"] = mat(e.covariance);
      j["model_covariance"] = mat(e.model_covariance);
      j["sigma_px"] = e.sigma_px;
    }
    if (r.reading) {
      j["reading"] = vec(*r.reading);
      if (e.status == EstimateStatus::kOk) {
        Eigen::VectorXd d = e.q - *r.reading;
        for (int i = 0; i < d.size(); ++i) d[i] = wrap(model, i, d[i]);
        j["minus_reading"] = vec(d);
      }
    }
    if (r.truth) {
      j["truth"] = vec(*r.truth);
      if (e.status == EstimateStatus::kOk) {
        Eigen::VectorXd d = e.q - *r.truth;
        for (int i = 0; i < d.size(); ++i) d[i] = wrap(model, i, d[i]);
        j["minus_truth"] = vec(d);
      }
    }
    if (r.detect_seconds > 0) {
      j["seconds"] = {{"detect", r.detect_seconds}, {"pose", r.pose_seconds}, {"ik", r.ik_seconds}};
    }
    arr.push_back(j);
  }
  doc["estimates"] = arr;
  return doc;
}

Table estimateSummaryTable(const RobotModel& model, const std::vector<EstimateRecord>& records, AngleUnit unit) {
  const int n = model.dof();
  Table t("Per-joint accuracy");
  const std::string u = unit == AngleUnit::kDeg ? "deg" : "rad";
  const int prec = unit == AngleUnit::kDeg ? 4 : 6;
  t.addColumn("joint").addColumn("estimates").addColumn("rms(q-reading)", u, prec).addColumn("rms(q-truth)", u, prec);
  t.addColumn("max|q-truth|", u, prec).addColumn("mean sigma", u, prec).addColumn("truth within 3 sigma", "%", 1);
  for (int i = 0; i < n; ++i) {
    const double k = jointScale(model, i, unit).first;
    std::size_t count = 0, nr = 0, nt = 0, inside = 0;
    double sr = 0, st = 0, maxt = 0, ss = 0;
    for (const EstimateRecord& r : records) {
      if (r.estimate.status != EstimateStatus::kOk) continue;
      ++count;
      ss += r.estimate.sigma[i];
      if (r.reading) {
        const double d = wrap(model, i, r.estimate.q[i] - (*r.reading)[i]);
        sr += d * d, ++nr;
      }
      if (r.truth) {
        const double d = wrap(model, i, r.estimate.q[i] - (*r.truth)[i]);
        st += d * d, ++nt;
        maxt = std::max(maxt, std::abs(d));
        if (std::abs(d) <= 3 * r.estimate.sigma[i]) ++inside;
      }
    }
    std::vector<Cell> row{jointName(model, i), static_cast<double>(count)};
    row.push_back(nr ? Cell(std::sqrt(sr / nr) * k) : Cell());
    row.push_back(nt ? Cell(std::sqrt(st / nt) * k) : Cell());
    row.push_back(nt ? Cell(maxt * k) : Cell());
    row.push_back(count ? Cell(ss / count * k) : Cell());
    row.push_back(nt ? Cell(100.0 * inside / nt) : Cell());
    t.addRow(std::move(row));
  }
  return t;
}

EstimateAccuracy estimateAccuracy(const RobotModel& model, const std::vector<EstimateRecord>& records) {
  EstimateAccuracy a;
  double sum2_reading = 0, sum2_truth = 0, sum2_reading_truth = 0;
  std::size_t inside = 0, reading_truth = 0;
  for (const EstimateRecord& r : records) {
    if (r.estimate.status != EstimateStatus::kOk) continue;
    ++a.ok;
    const Eigen::VectorXd& q = r.estimate.q;
    if (r.reading) {
      for (int i = 0; i < q.size(); ++i) {
        const double d = wrap(model, i, q[i] - (*r.reading)[i]);
        sum2_reading += d * d;
        ++a.reading_values;
      }
    }
    if (!r.truth) continue;
    const Eigen::VectorXd& t = *r.truth;
    for (int i = 0; i < q.size() && i < t.size(); ++i) {
      const double d = wrap(model, i, q[i] - t[i]);
      sum2_truth += d * d;
      if (r.reading) {
        const double dr = wrap(model, i, (*r.reading)[i] - t[i]);
        sum2_reading_truth += dr * dr;
        ++reading_truth;
      }
      inside += std::abs(d) <= 3 * r.estimate.sigma[i];
      ++a.truth_values;
    }
  }
  if (a.reading_values) a.rms_vs_reading = std::sqrt(sum2_reading / a.reading_values);
  if (a.truth_values) {
    a.rms_vs_truth = std::sqrt(sum2_truth / a.truth_values);
    a.percent_within_3sigma = 100.0 * inside / a.truth_values;
  }
  if (reading_truth) a.rms_reading_vs_truth = std::sqrt(sum2_reading_truth / reading_truth);
  return a;
}

}  // namespace armcal
