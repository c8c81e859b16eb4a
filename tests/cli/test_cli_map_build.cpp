// `armcal detect` without a map and `armcal map build` end to end through the built executable on
// rendered photographs of the box-and-wall scene; the built map used by detect, shown and printed
// sheet by sheet; bad input writes nothing.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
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

// Renders `map` from every pose (blur 1 px, noise 2 grey levels, noise seeds from `seed`) as
// DIR/img_100.png, img_101.png, ...; returns the files as quoted command-line arguments.
std::string renderViews(const fs::path& dir, const CameraModel& cam, const MarkerMap& map,
                        const std::vector<Pose>& poses, std::uint64_t seed) {
  const MarkerMapScene scene(map);
  RenderOptions ro;
  ro.blur_sigma_px = 1.0;
  ro.noise_sigma = 2.0;
  ro.edge_samples = 8;
  std::string images;
  for (std::size_t v = 0; v < poses.size(); ++v) {
    ro.noise_seed = seed + v;
    const fs::path f = dir / ("img_" + std::to_string(100 + v) + ".png");
    writeImage(f, scene.render(cam, poses[v], ro), Overwrite::kAllow);
    images += " " + q(f);
  }
  return images;
}

TEST(CliMapBuild, DetectWithoutMapThenBuildAndUseTheMap) {
  const fs::path dir = test::scratchDir("cli_map_build");
  const CameraModel cam = binnedCamera();
  saveCamera(dir / "cam.yaml", cam, CameraFileInfo{}, Overwrite::kAllow);
  const MarkerMap truth = test::boxAndWallMap();
  const auto poses = test::boxAndWallViews(24, 3, 0.9, 1.5);
  const std::string images = renderViews(dir, cam, truth, poses, 50);
  const std::string sizes =
      " --dictionary DICT_6X6_250 --marker-size 0.07 --marker-sizes 14=0.06,15=0.06,18=0.06,19=0.06";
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
          " --json " + q(dir / "built.json") + " --plot " + q(dir / "built.svg") + " --force" + images);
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
          q(dir / "none.yaml") + " --json " + q(dir / "none.json") + images);
  EXPECT_NE(r.code, 0);
  EXPECT_FALSE(fs::exists(dir / "none.yaml"));
  EXPECT_FALSE(fs::exists(dir / "none.json"));
  r = cli("map build --camera " + q(dir / "cam.yaml") + " --dictionary DICT_6X6_250 -o " + q(dir / "none.yaml") +
          images);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--marker-size"), std::string::npos) << r.output;
}

// `map build --sheets LAYOUT`: markers printed on one sheet of LAYOUT keep that sheet's layout
// exactly (only the sheet's pose is estimated), and every marker lands where the rendered truth has
// it. The map frame is the reference marker's (its map_T_marker is the identity), so the truth in
// the built map's frame is map_T_ref⁻¹·map_T_marker of the true map: no alignment is fitted.
TEST(CliMapBuild, RigidSheetsKeepTheirLayoutAndMatchTheRenderedTruth) {
  const fs::path dir = test::scratchDir("cli_map_build_sheets");
  const CameraModel cam = binnedCamera();
  saveCamera(dir / "cam.yaml", cam, CameraFileInfo{}, Overwrite::kAllow);
  const MarkerMap truth = test::boxAndWallMap();
  // The layout file a user would write: the true sheets' layouts; their poses are only a rough
  // guess (every sheet shifted by 2 cm and turned by 3 degrees), the build estimates them.
  MarkerMap layout = truth;
  for (auto& sh : layout.sheets) {
    sh.map_T_sheet.translation() += Eigen::Vector3d(0.02, -0.02, 0.02);
    sh.map_T_sheet.linear() =
        sh.map_T_sheet.linear() * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  saveMarkerMap(dir / "layout.yaml", layout, Overwrite::kAllow);
  const std::string images = renderViews(dir, cam, truth, test::boxAndWallViews(20, 11, 0.9, 1.4), 700);
  const std::string sizes =
      " --dictionary DICT_6X6_250 --marker-size 0.07 --marker-sizes 14=0.06,15=0.06,18=0.06,19=0.06";
  const CliRun r =
      cli("map build --camera " + q(dir / "cam.yaml") + sizes + " --reference 5 --sheets " + q(dir / "layout.yaml") +
          " -o " + q(dir / "built.yaml") + " --json " + q(dir / "built.json") + " --force" + images);
  ASSERT_EQ(r.code, 0) << r.output;
  const MarkerMap built = loadMarkerMap(dir / "built.yaml");
  std::ifstream rj(dir / "built.json");
  const nlohmann::json rep = nlohmann::json::parse(rj);
  std::map<int, std::string> sheet_of;
  for (const auto& m : rep["markers"]) sheet_of[m["id"].get<int>()] = m["sheet"].get<std::string>();
  const Pose ref_T_map = truth.mapTMarker(static_cast<std::size_t>(truth.indexOf(5))).inverse();
  double sum2 = 0, worst_deg = 0;
  int n = 0;
  for (std::size_t i = 0; i < built.markers.size(); ++i) {
    const int id = built.markers[i].id;
    const int t = truth.indexOf(id);
    ASSERT_GE(t, 0) << id;
    const Pose want = ref_T_map * truth.mapTMarker(static_cast<std::size_t>(t));
    const Pose got = built.mapTMarker(i);
    const double e = (got.translation() - want.translation()).norm();
    const double deg = Eigen::AngleAxisd(want.linear().transpose() * got.linear()).angle() * 180 / M_PI;
    // The targets for a built map: centres within 0.1 mm, orientations within 0.05 deg.
    EXPECT_LT(e, 0.1e-3) << "marker " << id << " position error " << e * 1e3 << " mm";
    EXPECT_LT(deg, 0.05) << "marker " << id;
    sum2 += e * e;
    worst_deg = std::max(worst_deg, deg);
    ++n;
    // The report names the rigid sheet of every marker printed on a named sheet of the layout.
    const int s = truth.markers[static_cast<std::size_t>(t)].sheet;
    if (s >= 0 && !truth.sheets[static_cast<std::size_t>(s)].name.empty()) {
      EXPECT_EQ(sheet_of[id], truth.sheets[static_cast<std::size_t>(s)].name) << id;
    }
  }
  EXPECT_GE(n, 18);
  EXPECT_LT(std::sqrt(sum2 / n), 0.05e-3);  // measured 0.002 mm
  std::cout << "map build --sheets: " << n << " markers, position error RMS " << std::sqrt(sum2 / n) * 1e3
            << " mm, worst orientation " << worst_deg << " deg\n";
  // Rigid: two markers of one named sheet have exactly their printed relative pose (a free build
  // leaves the noise of the corners in it, tens of micrometres).
  int pairs = 0;
  for (std::size_t a = 0; a < built.markers.size(); ++a) {
    for (std::size_t b = a + 1; b < built.markers.size(); ++b) {
      const int ta = truth.indexOf(built.markers[a].id), tb = truth.indexOf(built.markers[b].id);
      const int sa = truth.markers[static_cast<std::size_t>(ta)].sheet;
      if (sa < 0 || sa != truth.markers[static_cast<std::size_t>(tb)].sheet) continue;
      const Pose got = built.mapTMarker(a).inverse() * built.mapTMarker(b);
      const Pose want =
          truth.mapTMarker(static_cast<std::size_t>(ta)).inverse() * truth.mapTMarker(static_cast<std::size_t>(tb));
      EXPECT_LT((got.translation() - want.translation()).norm(), 1e-7)
          << built.markers[a].id << "-" << built.markers[b].id;
      EXPECT_LT(Eigen::AngleAxisd(want.linear().transpose() * got.linear()).angle(), 1e-7);
      ++pairs;
    }
  }
  EXPECT_GE(pairs, 60);  // the wall's 4x3 grid alone has 66 pairs
}

}  // namespace
}  // namespace armcal
