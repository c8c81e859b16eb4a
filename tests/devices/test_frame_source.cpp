// Frame sources that need no device: image folders, MJPG videos (whole and truncated), cameras that
// cannot be opened, frames of the wrong size.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "armcal/core/error.hpp"
#include "armcal/devices/frame_source.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

namespace fs = std::filesystem;

std::string readAll(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

cv::Mat numbered(int w, int h, int k) {
  cv::Mat m(h, w, CV_8UC1, cv::Scalar(20 + 10 * k));
  return m;
}

TEST(FrameSource, FolderSortedWithTimestampsAndDroppedFrames) {
  const fs::path dir = test::scratchDir("folder");
  for (int k : {2, 0, 1}) cv::imwrite((dir / ("f" + std::to_string(k) + ".png")).string(), numbered(64, 48, k));
  std::ofstream(dir / "f3.png") << "not a png";
  std::ofstream(dir / "notes.txt") << "ignored";
  FrameSourceOptions o;
  o.folder_fps = 10;
  auto src = openFrameSource(dir.string(), o);
  EXPECT_EQ(src->kind(), FrameSourceKind::kImageFolder);
  EXPECT_EQ(src->frameSize(), cv::Size(64, 48));
  Frame f;
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(src->next(f), FrameRead::kFrame);
    EXPECT_EQ(f.name, "f" + std::to_string(k) + ".png");
    EXPECT_DOUBLE_EQ(f.timestamp_s, k / 10.0);
    EXPECT_EQ(f.image.at<unsigned char>(0, 0), 20 + 10 * k);
  }
  EXPECT_EQ(src->next(f), FrameRead::kDropped);
  EXPECT_EQ(src->next(f), FrameRead::kEnd);
  EXPECT_NO_THROW(src->requireSize(64, 48, "cam.yaml"));
  try {
    src->requireSize(2430, 1984, "cam.yaml");
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("64x48"), std::string::npos) << m;
    EXPECT_NE(m.find("2430x1984"), std::string::npos) << m;
    EXPECT_NE(m.find("cam.yaml"), std::string::npos) << m;
  }
}

TEST(FrameSource, MjpgVideoFramesTimestampsAndTruncation) {
  const fs::path dir = test::scratchDir("video");
  const fs::path avi = dir / "v.avi";
  {
    cv::VideoWriter w(avi.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 20, cv::Size(96, 64), false);
    ASSERT_TRUE(w.isOpened());
    for (int k = 0; k < 12; ++k) w.write(numbered(96, 64, k));
  }
  auto src = openFrameSource(avi.string());
  EXPECT_EQ(src->kind(), FrameSourceKind::kVideoFile);
  EXPECT_EQ(src->frameSize(), cv::Size(96, 64));
  Frame f;
  int frames = 0;
  while (src->next(f) == FrameRead::kFrame) {
    EXPECT_EQ(f.image.type(), CV_8UC1);
    EXPECT_NEAR(f.timestamp_s, frames / 20.0, 1e-9);
    EXPECT_NEAR(f.image.at<unsigned char>(10, 10), 20 + 10 * frames, 3);
    ++frames;
  }
  EXPECT_EQ(frames, 12);
  EXPECT_EQ(src->endMessage(), "");
  EXPECT_THROW(src->requireSize(2430, 1984, "camera.yaml"), InputError);

  // A truncated copy: the frames before the cut are delivered, then the end is reported.
  const std::string bytes = readAll(avi);
  std::ofstream(dir / "cut.avi", std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size() * 8 / 10));
  auto cut = openFrameSource((dir / "cut.avi").string());
  int got = 0;
  while (cut->next(f) == FrameRead::kFrame) ++got;
  EXPECT_GT(got, 0);
  EXPECT_LT(got, 12);
  EXPECT_NE(cut->endMessage().find("ended after " + std::to_string(got)), std::string::npos) << cut->endMessage();
}

TEST(FrameSource, MissingInputsAndCamerasThatCannotBeOpened) {
  EXPECT_THROW(openFrameSource("/nonexistent/file.avi"), InputError);
  EXPECT_THROW(openFrameSource("/dev/video97"), InputError);
  try {
    openFrameSource("97");
    FAIL() << "camera 97 opened";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("camera '97'"), std::string::npos) << e.what();
  }
  const fs::path dir = test::scratchDir("junk");
  std::ofstream(dir / "junk.avi") << "this is no video";
  EXPECT_THROW(openFrameSource((dir / "junk.avi").string()), InputError);
  EXPECT_THROW(openFrameSource(dir.string()), InputError) << "a folder without images";
}

}  // namespace
}  // namespace armcal
