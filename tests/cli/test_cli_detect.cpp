// `armcal detect` / `armcal validate` end to end on rendered images, and their bad-input behaviour
// (issue 3 items 5, 6, 10).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "armcal/camera/camera_io.hpp"
#include "armcal/camera/image_file.hpp"
#include "armcal/core/atomic_file.hpp"
#include "armcal/markers/marker_map_texture.hpp"
#include "armcal/sim/renderer.hpp"
#include "armcal/sim/view_poses.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

namespace fs = std::filesystem;

struct RunResult {
  int code = -1;
  std::string out, err;
};

RunResult runArmcal(const std::string& args, const fs::path& dir) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = std::string("cd '") + dir.string() + "' && '" + ARMCAL_EXE + "' " + args + " >'" +
                          out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readTextFile(out);
  r.err = readTextFile(err);
  return r;
}

// The paper's camera at 1.1 m in front of a map, map centre at pixel `q`.
Pose paperView(const Eigen::Vector2d& q, double distance = 1.1) {
  return targetPoseAt(paperBaslerCamera(), Eigen::Vector3d::Zero(), q, distance,
                      fromRollPitchYaw(M_PI + 0.1, -0.08, 0.05));
}

void renderTexture(const PlanarTexture& texture, const Pose& cam_T_map, const fs::path& file) {
  RenderOptions ro;
  ro.blur_sigma_px = 0.8;
  ro.noise_sigma = 2;
  writeImage(file, renderPlanarTarget(paperBaslerCamera(), texture, cam_T_map, ro), Overwrite::kAllow);
}

void render(const MarkerMap& printed, const Pose& cam_T_map, const fs::path& file) {
  renderTexture(MarkerMapTexture(printed, MarkerMapTexture::sheetBounds(0.21, 0.297)), cam_T_map, file);
}

// Two printed sheets in one plane (a map cannot hold an id twice, a printed scene can).
class TwoSheets : public PlanarTexture {
 public:
  TwoSheets(const MarkerMap& a, const MarkerMap& b) : a_(a, MarkerMapTexture::sheetBounds(0.21, 0.297)), b_(b, 0.01) {}
  double reflectance(double x, double y) const override {
    const PlaneBounds bb = b_.bounds();
    if (x >= bb.min_x && x <= bb.max_x && y >= bb.min_y && y <= bb.max_y) return b_.reflectance(x, y);
    return a_.reflectance(x, y);
  }
  PlaneBounds bounds() const override {
    PlaneBounds p = a_.bounds(), q = b_.bounds();
    return {std::min(p.min_x, q.min_x), std::min(p.min_y, q.min_y), std::max(p.max_x, q.max_x),
            std::max(p.max_y, q.max_y)};
  }

 private:
  MarkerMapTexture a_, b_;
};

class CliDetect : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::scratchDir("cli");
    saveCamera(dir_ / "cam.yaml", paperBaslerCamera(), CameraFileInfo{}, Overwrite::kAllow);
  }
  fs::path dir_;
};

TEST_F(CliDetect, DetectsMapWritesJsonAndOverlay) {
  const Pose truth = paperView({1239, 1023});
  render(markerMapPreset("paper_a"), truth, dir_ / "a.png");
  const RunResult r = runArmcal("detect --camera cam.yaml --map paper_a --json det.json --overlay ov a.png", dir_);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("6/6 markers of map paper_a"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir_ / "ov" / "a_detect.png"));
  std::ifstream f(dir_ / "det.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j["format"], "armcal.detections");
  EXPECT_EQ(j["format_version"], 1);
  const auto& img = j["images"][0];
  EXPECT_EQ(img["status"], "ok");
  EXPECT_EQ(img["search"], "coarse");  // the fast search found the whole map at 1/8
  EXPECT_EQ(img["candidate_downscale"], 8);
  ASSERT_EQ(img["markers"].size(), 6u);
  EXPECT_EQ(img["markers"][0]["id"], 14);
  EXPECT_EQ(img["markers"][0]["cam_T_marker"].size(), 2u);
  EXPECT_EQ(img["cam_T_map"]["covariance_rvec_tvec"].size(), 36u);
  EXPECT_EQ(img["cam_T_map"]["residuals"].size(), 24u);
  const auto& p = img["cam_T_map"]["map_p_cam"];
  const Eigen::Vector3d map_p_cam(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  EXPECT_LT((map_p_cam - truth.inverse().translation()).norm(), 0.002);
  // Refuses to overwrite without --force; nothing changes.
  const RunResult again = runArmcal("detect --camera cam.yaml --map paper_a --json det.json a.png", dir_);
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("det.json"), std::string::npos) << again.err;
  EXPECT_EQ(runArmcal("detect --camera cam.yaml --map paper_a --json det.json --force a.png", dir_).code, 0);
}

TEST_F(CliDetect, NoMarkerOfTheMapIsExit3AndMultiImageRunsKeepGoing) {
  render(markerMapPreset("paper_c"), paperView({1239, 1023}), dir_ / "c.png");  // ids 1-9, not in map a
  const RunResult none = runArmcal("detect --camera cam.yaml --map paper_a c.png", dir_);
  EXPECT_EQ(none.code, 3);
  EXPECT_NE(none.err.find("no marker of map paper_a found in c.png"), std::string::npos) << none.err;
  // Another dictionary with the same ids: nothing must be found either.
  const MarkerMap other = makeGridMap("a4x4", "DICT_4X4_50", 2, 3, 14, 0.08, 0.1135, 0.0945, true);
  render(other, paperView({1239, 1023}), dir_ / "dict4.png");
  const RunResult wrong_dict = runArmcal("detect --camera cam.yaml --map paper_a dict4.png", dir_);
  EXPECT_EQ(wrong_dict.code, 3) << wrong_dict.out;
  // Two images, one with the map: exit 0, the other is listed.
  render(markerMapPreset("paper_a"), paperView({1239, 1023}), dir_ / "a.png");
  const RunResult mixed = runArmcal("detect --camera cam.yaml --map paper_a --json m.json a.png c.png", dir_);
  EXPECT_EQ(mixed.code, 0) << mixed.err;
  EXPECT_NE(mixed.err.find("warning: no marker of map paper_a found in c.png"), std::string::npos) << mixed.err;
  std::ifstream f(dir_ / "m.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j["images"][1]["status"], "map_not_found");
  EXPECT_EQ(j["images_without_map"][0], "c.png");
}

TEST_F(CliDetect, PartialMapStillGivesAMapPose) {
  // Map centre near the left edge: the left column (ids 14-16) is out of the image.
  const Pose truth = paperView({-60, 1000});
  render(markerMapPreset("paper_a"), truth, dir_ / "part.png");
  const RunResult r = runArmcal("detect --camera cam.yaml --map paper_a --json p.json part.png", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream f(dir_ / "p.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  const auto& img = j["images"][0];
  EXPECT_EQ(img["markers"].size(), 3u) << r.out;
  EXPECT_EQ(img["cam_T_map"]["used_ids"], nlohmann::json({17, 18, 19}));
  const auto& p = img["cam_T_map"]["map_p_cam"];
  EXPECT_LT((Eigen::Vector3d(p[0], p[1], p[2]) - truth.inverse().translation()).norm(), 0.005);
}

TEST_F(CliDetect, DuplicatedIdKeepsTheConsistentCopy) {
  MarkerMap copy = markerMapPreset("paper_a");  // a second id 14, right of the map's sheet
  copy.markers = {copy.markers[0]};
  copy.markers[0].x = 0.16;
  copy.markers[0].y = 0;
  copy.markers[0].size = 0.06;
  const Pose view = targetPoseAt(paperBaslerCamera(), Eigen::Vector3d(0.045, 0, 0), {1215, 992}, 1.2,
                                 fromRollPitchYaw(M_PI + 0.05, -0.05, 0.03));
  renderTexture(TwoSheets(markerMapPreset("paper_a"), copy), view, dir_ / "dup.png");
  const RunResult r = runArmcal("detect --camera cam.yaml --map paper_a --json d.json dup.png", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("id 14 seen 2 times"), std::string::npos) << r.out;
  std::ifstream f(dir_ / "d.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  const auto& img = j["images"][0];
  EXPECT_EQ(img["markers"].size(), 6u);
  ASSERT_EQ(img["dropped_detections"].size(), 1u);
  EXPECT_TRUE(img["cam_T_map"]["rejected"].empty());
}

TEST_F(CliDetect, BadInputsAreRefusedWithClearMessages) {
  render(markerMapPreset("paper_a"), paperView({1239, 1023}), dir_ / "a.png");
  // Malformed map YAML.
  writeTextAtomically(dir_ / "bad.yaml",
                      "format: armcal.marker_map\nformat_version: 1\nmarkers: [ {id: 3, x: oops} ]\n",
                      Overwrite::kAllow);
  const RunResult bad_map = runArmcal("detect --camera cam.yaml --map bad.yaml a.png", dir_);
  EXPECT_EQ(bad_map.code, 2);
  EXPECT_NE(bad_map.err.find("bad.yaml"), std::string::npos) << bad_map.err;
  // Missing map file that is not a preset.
  const RunResult no_map = runArmcal("detect --camera cam.yaml --map nothere.yaml a.png", dir_);
  EXPECT_EQ(no_map.code, 2);
  EXPECT_NE(no_map.err.find("nothere.yaml"), std::string::npos);
  // Image size differs from the calibration.
  writeImage(dir_ / "small.png", cv::Mat(480, 640, CV_8UC1, cv::Scalar(128)), Overwrite::kAllow);
  const RunResult size = runArmcal("detect --camera cam.yaml --map paper_a --json s.json small.png", dir_);
  EXPECT_EQ(size.code, 2);
  EXPECT_NE(size.err.find("640x480"), std::string::npos) << size.err;
  EXPECT_NE(size.err.find("2430x1984"), std::string::npos) << size.err;
  EXPECT_FALSE(fs::exists(dir_ / "s.json"));
  // Missing image.
  const RunResult missing = runArmcal("detect --camera cam.yaml --map paper_a missing.png", dir_);
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("missing.png"), std::string::npos);
  // Unknown refinement.
  EXPECT_EQ(runArmcal("detect --camera cam.yaml --map paper_a --refine magic a.png", dir_).code, 2);
}

TEST_F(CliDetect, ValidatePrintsThePapersTablesAndWritesCsvJson) {
  const Pose truth = paperView({1239, 1023});
  render(markerMapPreset("paper_a"), truth, dir_ / "a.png");
  const double d = truth.inverse().translation().norm();
  const RunResult r = runArmcal("validate --camera cam.yaml --map paper_a --csv tables --json v.json --true-distance " +
                                    std::to_string(d) + " a.png",
                                dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("paper Table 1"), std::string::npos);
  EXPECT_NE(r.out.find("paper Table 3"), std::string::npos);
  for (const char* f : {"table1_marker_poses.csv", "table2_neighbour_distances.csv", "table3_summary.csv"})
    EXPECT_TRUE(fs::exists(dir_ / "tables" / f)) << f;
  std::ifstream f(dir_ / "v.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j["format"], "armcal.validation");
  EXPECT_EQ(j["horizontal"]["pairs"], 3);
  EXPECT_EQ(j["vertical"]["pairs"], 4);
  EXPECT_NEAR(j["horizontal"]["mean_true_m"].get<double>(), 0.1135, 1e-9);
  EXPECT_NEAR(j["vertical"]["mean_true_m"].get<double>(), 0.0945, 1e-9);
  // Rendered with the calibration itself: the distances are right to well under 0.2 %.
  EXPECT_LT(j["horizontal"]["percent_error"].get<double>(), 0.2);
  EXPECT_LT(j["vertical"]["percent_error"].get<double>(), 0.2);
  EXPECT_LT(j["distance"]["percent_error"].get<double>(), 0.1);
  // No map in view: exit 3.
  render(markerMapPreset("paper_c"), truth, dir_ / "c.png");
  EXPECT_EQ(runArmcal("validate --camera cam.yaml --map paper_a c.png", dir_).code, 3);
}

}  // namespace
}  // namespace armcal
