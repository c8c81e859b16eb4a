// Run config parsing (errors name file and field; paths relative to the config) and stage stamps.
#include <gtest/gtest.h>

#include <fstream>

#include "armcal/core/error.hpp"
#include "armcal/pipeline/run_config.hpp"
#include "armcal/pipeline/stage_stamp.hpp"
#include "support/test_support.hpp"

namespace {
namespace fs = std::filesystem;

void touch(const fs::path& p, const std::string& text = "x") {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

const std::string kHead = "format: armcal.run_config\nformat_version: 1\n";

// A folder with a minimal valid layout: dataset/dataset.yaml, calib/*.png, camera.yaml.
fs::path layout(const std::string& name) {
  const fs::path d = armcal::test::scratchDir(name);
  touch(d / "dataset" / "dataset.yaml");
  for (const char* f : {"calib/a1.png", "calib/a2.png", "calib/a3.png", "calib/b.png", "calib/notes.txt"}) touch(d / f);
  touch(d / "camera.yaml");
  return d;
}

std::string errorOf(const fs::path& cfg) {
  try {
    armcal::loadRunConfig(cfg);
  } catch (const armcal::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RunConfig, ResolvesPathsRelativeToTheConfig) {
  const fs::path d = layout("resolve");
  touch(d / "run.yaml", kHead +
                            "camera:\n  chessboard: {images: [calib/], cols: 9, rows: 6, square: 0.025}\n"
                            "map: paper_a\nrobot: phantomx_reactor\ndataset: dataset\n");
  const armcal::RunConfig c = armcal::loadRunConfig(d / "run.yaml");
  EXPECT_EQ(c.name, "run");
  EXPECT_TRUE(c.camera.calibrate());
  ASSERT_EQ(c.camera.chessboard_images.size(), 4u);  // the .txt is not an image
  EXPECT_EQ(c.camera.chessboard_images[0].filename(), "a1.png");
  EXPECT_TRUE(c.camera.chessboard_images[0].is_absolute());
  EXPECT_EQ(c.camera.cols, 9);
  EXPECT_DOUBLE_EQ(c.camera.square, 0.025);
  EXPECT_EQ(c.map, "paper_a");
  EXPECT_EQ(c.dataset_dir, fs::absolute(d / "dataset").lexically_normal());
  EXPECT_LT(c.identification.joint_sigma, 0);  // derived from the dataset
}

TEST(RunConfig, LensModelAndImageSizeOfTheCamera) {
  const fs::path d = layout("lens");
  touch(d / "run.yaml", kHead +
                            "camera:\n  chessboard: {images: [calib/], model: fisheye}\n"
                            "map: paper_a\nrobot: phantomx_reactor\ndataset: dataset\n");
  const armcal::RunConfig c = armcal::loadRunConfig(d / "run.yaml");
  EXPECT_EQ(c.camera.model, armcal::LensModel::kFisheye);
  EXPECT_FALSE(c.camera.image_size);
  EXPECT_EQ(c.resolved["camera"]["chessboard"]["model"], "fisheye");
  touch(d / "run2.yaml", kHead +
                             "camera: {file: camera.yaml, image_size: [640, 480]}\n"
                             "map: paper_a\nrobot: phantomx_reactor\ndataset: dataset\n");
  const armcal::RunConfig f = armcal::loadRunConfig(d / "run2.yaml");
  ASSERT_TRUE(f.camera.image_size);
  EXPECT_EQ(*f.camera.image_size, cv::Size(640, 480));
  EXPECT_EQ(f.camera.model, armcal::LensModel::kBrown);
  EXPECT_EQ(f.resolved["camera"]["image_size"], nlohmann::json::array({640, 480}));
  // A config without the new keys resolves as before (the camera stage's hash does not move).
  touch(d / "run3.yaml",
        kHead + "camera: {file: camera.yaml}\nmap: paper_a\nrobot: phantomx_reactor\ndataset: dataset\n");
  const nlohmann::json plain = armcal::loadRunConfig(d / "run3.yaml").resolved["camera"];
  EXPECT_EQ(plain.size(), 1u) << plain.dump();
  EXPECT_TRUE(plain.contains("file"));
  EXPECT_FALSE(armcal::loadRunConfig(d / "run.yaml").resolved["camera"].contains("image_size"));
}

TEST(RunConfig, ExpandsPatterns) {
  const fs::path d = layout("patterns");
  const auto files = armcal::expandImageList({"calib/a*.png", "calib/b.png"}, d, "here");
  ASSERT_EQ(files.size(), 4u);
  EXPECT_EQ(files[3].filename(), "b.png");
  EXPECT_THROW(armcal::expandImageList({"calib/z*.png"}, d, "here"), armcal::InputError);
  EXPECT_THROW(armcal::expandImageList({"nothing/"}, d, "here"), armcal::InputError);
}

TEST(RunConfig, ErrorsNameTheFileAndTheField) {
  const fs::path d = layout("errors");
  const auto check = [&](const std::string& body, const std::string& expect) {
    touch(d / "bad.yaml", body);
    const std::string e = errorOf(d / "bad.yaml");
    EXPECT_NE(e.find(expect), std::string::npos) << "for:\n" << body << "\ngot: " << e;
    EXPECT_NE(e.find("bad.yaml"), std::string::npos) << e;
  };
  check("format: armcal.dataset\nformat_version: 1\n", "expected 'armcal.run_config'");
  check("format: armcal.run_config\nformat_version: 7\n", "format_version");
  check(kHead + "camera: {file: missing.yaml}\ndataset: dataset\n", "missing.yaml");
  check(kHead + "camera: {file: camera.yaml}\ndataset: nowhere\n", "field 'dataset'");
  check(kHead + "camera: {file: camera.yaml, chessboard: {images: [calib/]}}\ndataset: dataset\n", "not both");
  check(kHead + "camera: {file: camera.yaml}\ndataset: dataset\nmap: paper_z\n", "neither an existing file");
  check(kHead + "camera: {file: camera.yaml}\ndataset: dataset\ncolour: blue\n", "unknown field 'colour'");
  check(kHead + "camera: {chessboard: {images: [calib/b.png]}}\ndataset: dataset\n", "at least 3 chessboard images");
  check(kHead + "camera: {file: camera.yaml}\ndataset: dataset\nidentification: {loss: l2}\n", "field 'loss'");
  check(kHead + "camera: {file: camera.yaml}\ndataset: calib\n", "has no dataset.yaml");
  check(kHead + "camera: {chessboard: {images: [calib/], model: kannala}}\ndataset: dataset\n",
        "field 'model': unknown lens model 'kannala'");
  check(kHead + "camera: {file: camera.yaml, image_size: [640]}\ndataset: dataset\n",
        "field 'image_size': expected [width, height]");
  check(kHead + "camera: {file: camera.yaml, image_size: [640, 0]}\ndataset: dataset\n", "1 to 100000 px");
  check(kHead + "camera: {file: camera.yaml, image_size: [640, wide]}\ndataset: dataset\n", "got 'wide'");
  check(kHead + "camera: {chessboard: {images: [calib/]}, image_size: [640, 480]}\ndataset: dataset\n",
        "'image_size' is for a camera 'file'");
  EXPECT_NE(errorOf(d / "absent.yaml").find("not found"), std::string::npos);
}

TEST(StageStamp, HashesContentAndDetectsChangedOutputs) {
  const fs::path d = armcal::test::scratchDir("stamp");
  touch(d / "a.txt", "alpha");
  touch(d / "b.txt", "alpha");
  EXPECT_EQ(armcal::hashFile(d / "a.txt"), armcal::hashFile(d / "b.txt"));
  touch(d / "b.txt", "alphb");
  EXPECT_NE(armcal::hashFile(d / "a.txt"), armcal::hashFile(d / "b.txt"));
  // Labelled values do not run together: ("ab","c") != ("a","bc").
  EXPECT_NE(armcal::StampHasher().add("ab", "c").hex(), armcal::StampHasher().add("a", "bc").hex());

  armcal::StageStamp s{"camera", "0123456789abcdef", {{"a.txt", armcal::hashFile(d / "a.txt")}}, "ok"};
  armcal::writeStageStamp(d, s);
  EXPECT_TRUE(armcal::stampIsFresh(d, "0123456789abcdef"));
  EXPECT_FALSE(armcal::stampIsFresh(d, "fedcba9876543210"));
  const auto back = armcal::readStageStamp(d);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->outputHash(), s.outputHash());
  EXPECT_EQ(back->summary, "ok");
  touch(d / "a.txt", "tampered");
  EXPECT_FALSE(armcal::stampIsFresh(d, "0123456789abcdef"));
  fs::remove(d / "a.txt");
  EXPECT_FALSE(armcal::stampIsFresh(d, "0123456789abcdef"));
  touch(d / "stamp.json", "{ truncated");
  EXPECT_FALSE(armcal::readStageStamp(d));
}

}  // namespace
