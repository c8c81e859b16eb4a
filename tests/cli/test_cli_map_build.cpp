// `armcal detect` without a map and `armcal map build` end to end through the built executable on
// rendered photographs of the box-and-wall scene; the built map used by detect, shown and printed
// sheet by sheet; bad input writes nothing.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "armcal/camera/camera_io.hpp"
#include "armcal/camera/image_file.hpp"
#include "armcal/markers/marker_map_scene.hpp"
#include "support/cli_run.hpp"
#include "support/marker_scenes.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

namespace fs = std::filesystem;
using test::CliRun;
CliRun cli(const std::string& args) { return test::runArmcalCli(args); }
std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

CameraModel binnedCamera() {
  CameraModel cam = paperBaslerCamera();
  cam.width /= 2, cam.height /= 2, cam.fx /= 2, cam.fy /= 2;
  cam.cx = (cam.cx + 0.5) / 2 - 0.5, cam.cy = (cam.cy + 0.5) / 2 - 0.5;
  return cam;
}

TEST(CliMapBuild, DetectWithoutMapThenBuildAndUseTheMap) {
  const fs::path dir = test::scratchDir("cli_map_build");
  const CameraModel cam = binnedCamera();
  saveCamera(dir / "cam.yaml", cam, CameraFileInfo{}, Overwrite::kAllow);
  const MarkerMap truth = test::boxAndWallMap();
  const MarkerMapScene scene(truth);
  RenderOptions ro;
  ro.blur_sigma_px = 1.0;
  ro.noise_sigma = 2.0;
  ro.edge_samples = 8;
  std::string images;
  const auto poses = test::boxAndWallViews(24, 3, 0.9, 1.5);
  for (std::size_t v = 0; v < poses.size(); ++v) {
    ro.noise_seed = 50 + v;
    const fs::path f = dir / ("img_" + std::to_string(100 + v) + ".png");
    writeImage(f, scene.render(cam, poses[v], ro), Overwrite::kAllow);
    images += " " + q(f);
  }
  const std::string sizes = " --dictionary DICT_6X6_250 --marker-size 0.07 --marker-sizes 14=0.06,15=0.06,18=0.06,19=0.06";
  // Detection without a map: a table per image and the JSON.
  CliRun r = cli("detect --camera " + q(dir / "cam.yaml") + sizes + " --json " + q(dir / "m.json") + " --force " +
                 q(dir / "img_100.png"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("camera position in each marker's frame"), std::string::npos) << r.output;
  std::ifstream mj(dir / "m.json");
  const nlohmann::json m = nlohmann::json::parse(mj);
  EXPECT_EQ(m["format"], "armcal.markers");
  ASSERT_FALSE(m["images"][0]["markers"].empty());
  EXPECT_EQ(m["images"][0]["markers"][0]["cam_T_marker"].size(), 2u);
  // Neither a map nor a dictionary; both.
  r = cli("detect --camera " + q(dir / "cam.yaml") + " " + q(dir / "img_100.png"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--dictionary"), std::string::npos) << r.output;
  r = cli("detect --camera " + q(dir / "cam.yaml") + " --map paper_a --marker-size 0.08 " + q(dir / "img_100.png"));
  EXPECT_EQ(r.code, 2) << r.output;
  // Build.
  r = cli("map build --camera " + q(dir / "cam.yaml") + sizes + " --reference 5 -o " + q(dir / "built.yaml") +
          " --report " + q(dir / "built.json") + " --plot " + q(dir / "built.svg") + " --force" + images);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find(" markers, reference 5"), std::string::npos) << r.output;
  std::ifstream rj(dir / "built.json");
  const nlohmann::json rep = nlohmann::json::parse(rj);
  EXPECT_EQ(rep["format"], "armcal.map_build");
  EXPECT_GE(rep["markers"].size(), 18u);  // every marker these 24 views show (17 faces away from most)
  EXPECT_TRUE(rep["disconnected_ids"].empty());
  EXPECT_EQ(rep["views"].size(), poses.size());
  EXPECT_GT(fs::file_size(dir / "built.svg"), 1000u);
  // The built map works as a map: detect finds it, show lists poses, print writes every sheet.
  r = cli("detect --camera " + q(dir / "cam.yaml") + " --map " + q(dir / "built.yaml") + " " + q(dir / "img_105.png"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("markers of map built"), std::string::npos) << r.output;
  r = cli("map show " + q(dir / "built.yaml"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("3-D map"), std::string::npos) << r.output;
  r = cli("map print " + q(dir / "built.yaml") + " -o " + q(dir / "built.pdf") + " --force");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "built_marker_5.pdf")) << r.output;
  // Bad input: images that never show two markers together — an error, nothing written.
  r = cli("map build --camera " + q(dir / "cam.yaml") + " --dictionary DICT_6X6_250 --marker-sizes 99=0.05 -o " +
          q(dir / "none.yaml") + " --report " + q(dir / "none.json") + images);
  EXPECT_NE(r.code, 0);
  EXPECT_FALSE(fs::exists(dir / "none.yaml"));
  EXPECT_FALSE(fs::exists(dir / "none.json"));
  r = cli("map build --camera " + q(dir / "cam.yaml") + " --dictionary DICT_6X6_250 -o " + q(dir / "none.yaml") + images);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--marker-size"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace armcal
