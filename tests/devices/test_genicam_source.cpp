// GenICam cameras through Aravis, against Aravis's GigE Vision camera simulator on 127.0.0.1
// (FakeGigECamera): the same discovery, GVCP control and GVSP streaming a real GigE camera uses.
// Each test starts its own simulator and stops it before it ends; nothing leaves the loopback.
#include <gtest/gtest.h>

#include <chrono>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "armcal/camera/camera_model.hpp"
#include "armcal/core/error.hpp"
#include "armcal/devices/camera_list.hpp"
#include "armcal/devices/fake_gige_camera.hpp"
#include "armcal/devices/frame_source.hpp"
#include "armcal/devices/genicam_source.hpp"
#include "armcal/markers/marker_map_texture.hpp"
#include "armcal/sim/renderer.hpp"

namespace armcal {
namespace {

// Pattern that encodes the frame number: frame n's pixel (x, y) = (x + 3y + 7n) mod 251.
cv::Mat numberedPattern(int w, int h, std::uint64_t n) {
  cv::Mat m(h, w, CV_8UC1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) m.at<unsigned char>(y, x) = static_cast<unsigned char>((x + 3 * y + 7 * n) % 251);
  return m;
}

// Which frame number a received pattern carries (its (0,0) value is 7n mod 251), or -1 when the
// image is not a pattern frame at all.
long patternNumber(const cv::Mat& img, std::uint64_t max_n) {
  for (std::uint64_t n = 0; n <= max_n; ++n) {
    if (img.at<unsigned char>(0, 0) != (7 * n) % 251) continue;
    if (cv::norm(img, numberedPattern(img.cols, img.rows, n), cv::NORM_INF) == 0) return static_cast<long>(n);
  }
  return -1;
}

FakeGigECameraOptions fakeOptions(const std::string& serial, int w = 320, int h = 240, double fps = 50) {
  FakeGigECameraOptions o;
  o.serial = serial;
  o.width = w;
  o.height = h;
  o.fps = fps;
  o.port_wait_s = 120;  // another test program on this machine may be serving one
  return o;
}

std::string message(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

#define EXPECT_HAS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

TEST(GenICamSource, DiscoversTheFakeCameraOnLoopbackAndStreamsItsPixels) {
  FakeGigECamera cam([](const FakeFrameRequest& r) { return numberedPattern(r.width, r.height, r.frame); },
                     fakeOptions("armcal-t1"));
  auto src = openFrameSource("aravis:armcal-t1?pixel_format=Mono8&fps=40");
  EXPECT_EQ(src->kind(), FrameSourceKind::kCamera);
  EXPECT_EQ(src->frameSize(), cv::Size(320, 240));
  EXPECT_HAS(src->description(), "armcal-t1");
  Frame f;
  long last_n = -1;
  std::int64_t last_ts = 0;
  double last_t = -1;
  for (int k = 0; k < 12; ++k) {
    ASSERT_EQ(src->next(f), FrameRead::kFrame) << src->endMessage();
    ASSERT_EQ(f.image.type(), CV_8UC1);
    EXPECT_TRUE(f.colour.empty());
    const long n = patternNumber(f.image, cam.framesServed());
    ASSERT_GE(n, 0) << "frame " << k << " is not the pattern the camera served";
    EXPECT_GT(n, last_n);
    EXPECT_GT(f.device_timestamp_ns, last_ts);
    EXPECT_GT(f.timestamp_s, last_t);
    last_n = n;
    last_ts = f.device_timestamp_ns;
    last_t = f.timestamp_s;
  }
  EXPECT_EQ(src->incompleteFrames(), 0u);
  EXPECT_EQ(cam.lastError(), "");
}

TEST(GenICamSource, OpensByIpAddressAtThePaperCamerasSizeWithARenderedMapView) {
  const CameraModel basler = paperBaslerCamera();
  ASSERT_EQ(basler.width, 2430);
  ASSERT_EQ(basler.height, 1984);
  const MarkerMapTexture texture(markerMapPreset("paper_a"));
  Pose cam_T_map = Pose::Identity();
  cam_T_map.translation() = Eigen::Vector3d(0.01, -0.02, 1.0);
  const cv::Mat view = renderPlanarTarget(basler, texture, cam_T_map);
  FakeGigECamera cam([&](const FakeFrameRequest&) { return view; }, fakeOptions("armcal-t2", 2430, 1984, 10));
  auto src = openFrameSource("aravis:127.0.0.1?pixel_format=Mono8");
  EXPECT_EQ(src->frameSize(), cv::Size(2430, 1984));
  // A 4.8 MB frame is ~3300 packets on the loopback: on a loaded machine some frames lose packets
  // and are reported dropped (kDropped, counted; BufferPoolIsBoundedAndLostFramesAreCounted). What
  // this test holds is that a frame that does arrive is the render, pixel for pixel.
  Frame f;
  FrameRead got = FrameRead::kDropped;
  int reads = 0;
  for (; reads < 20 && got == FrameRead::kDropped; ++reads) got = src->next(f);
  ASSERT_EQ(got, FrameRead::kFrame) << src->endMessage() << " (after " << reads << " reads)";
  EXPECT_EQ(src->incompleteFrames() + 1, static_cast<std::size_t>(reads))
      << "every read before was a counted incomplete frame";
  EXPECT_EQ(cv::norm(f.image, view, cv::NORM_INF), 0) << "the render arrived altered";
}

TEST(GenICamSource, Mono12IsShiftedToEightBits) {
  cv::Mat twelve(240, 320, CV_16UC1);
  for (int y = 0; y < twelve.rows; ++y)
    for (int x = 0; x < twelve.cols; ++x)
      twelve.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>((13 * x + 17 * y) % 4096);
  FakeGigECamera cam(
      [&](const FakeFrameRequest& r) {
        EXPECT_EQ(r.format, PixelFormat::kMono12);
        return twelve;
      },
      fakeOptions("armcal-t3"));
  auto src = openFrameSource("aravis:armcal-t3?pixel_format=Mono12");
  Frame f;
  ASSERT_EQ(src->next(f), FrameRead::kFrame) << src->endMessage();
  ASSERT_EQ(f.image.type(), CV_8UC1);
  cv::Mat expected(twelve.size(), CV_8UC1);
  for (int y = 0; y < twelve.rows; ++y)
    for (int x = 0; x < twelve.cols; ++x) expected.at<unsigned char>(y, x) = twelve.at<std::uint16_t>(y, x) >> 4;
  EXPECT_EQ(cv::norm(f.image, expected, cv::NORM_INF), 0);
  EXPECT_TRUE(f.colour.empty());
}

// A smooth colour image: bilinear demosaicing reproduces it to within a few grey levels.
cv::Mat smoothColour(int w, int h) {
  cv::Mat m(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      m.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<unsigned char>(40 + x * 150 / w),              // B
                                        static_cast<unsigned char>(200 - y * 120 / h),             // G
                                        static_cast<unsigned char>(60 + (x + y) * 90 / (w + h)));  // R
    }
  }
  return m;
}

TEST(GenICamSource, BayerRG8IsDemosaicedToTheServedColoursAndGrey) {
  const cv::Mat colour = smoothColour(320, 240);
  FakeGigECamera cam([&](const FakeFrameRequest&) { return colour; }, fakeOptions("armcal-t4"));
  auto src = openFrameSource("aravis:armcal-t4?pixel_format=BayerRG8");
  Frame f;
  ASSERT_EQ(src->next(f), FrameRead::kFrame) << src->endMessage();
  ASSERT_EQ(f.colour.type(), CV_8UC3);
  // The mosaic built here by the PFNC definition (R at (0,0), G at (1,0) and (0,1), B at (1,1)),
  // demosaiced by OpenCV (its name for that layout counts from pixel (1,1): "BG").
  cv::Mat mosaic(colour.size(), CV_8UC1);
  for (int y = 0; y < colour.rows; ++y) {
    for (int x = 0; x < colour.cols; ++x) {
      const int channel = (y % 2 == 0) ? (x % 2 == 0 ? 2 : 1) : (x % 2 == 0 ? 1 : 0);
      mosaic.at<unsigned char>(y, x) = colour.at<cv::Vec3b>(y, x)[channel];
    }
  }
  cv::Mat opencv;
  cv::cvtColor(mosaic, opencv, cv::COLOR_BayerBG2BGR);
  EXPECT_EQ(cv::norm(f.colour, opencv, cv::NORM_INF), 0);
  // Independent of any naming: away from the border, the demosaiced image is the served one.
  const cv::Rect inner(4, 4, colour.cols - 8, colour.rows - 8);
  EXPECT_LE(cv::norm(f.colour(inner), colour(inner), cv::NORM_INF), 3);
  cv::Mat grey;
  cv::cvtColor(f.colour, grey, cv::COLOR_BGR2GRAY);
  EXPECT_EQ(cv::norm(f.image, grey, cv::NORM_INF), 0);
}

TEST(GenICamSource, Rgb8KeepsTheColourExactly) {
  const cv::Mat colour = smoothColour(320, 240);
  FakeGigECamera cam([&](const FakeFrameRequest&) { return colour; }, fakeOptions("armcal-t5"));
  auto src = openFrameSource("aravis:armcal-t5?pixel_format=RGB8");
  Frame f;
  ASSERT_EQ(src->next(f), FrameRead::kFrame) << src->endMessage();
  EXPECT_EQ(cv::norm(f.colour, colour, cv::NORM_INF), 0);
  cv::Mat grey;
  cv::cvtColor(colour, grey, cv::COLOR_BGR2GRAY);
  EXPECT_EQ(cv::norm(f.image, grey, cv::NORM_INF), 0);
}

TEST(GenICamSource, SoftwareTriggerDeliversExactlyOneFramePerTrigger) {
  FakeGigECamera cam([](const FakeFrameRequest& r) { return numberedPattern(r.width, r.height, r.frame); },
                     fakeOptions("armcal-t6"));
  auto src = openFrameSource("aravis:armcal-t6?trigger=software");
  EXPECT_TRUE(src->softwareTriggered());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(cam.framesServed(), 0u) << "frames without a trigger";
  Frame f;
  for (std::uint64_t k = 0; k < 4; ++k) {
    src->trigger();
    ASSERT_EQ(src->next(f), FrameRead::kFrame) << src->endMessage();
    EXPECT_EQ(patternNumber(f.image, 8), static_cast<long>(k));
  }
  // next() without a pending trigger triggers by itself.
  ASSERT_EQ(src->next(f), FrameRead::kFrame);
  EXPECT_EQ(patternNumber(f.image, 8), 4);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(cam.framesServed(), 5u);
  EXPECT_EQ(src->droppedFrames(), 0u);

  EXPECT_HAS(message([] { openFrameSource("aravis:armcal-t6"); }), "another program holds its control channel");
  src.reset();
  auto free_running = openFrameSource("aravis:armcal-t6");
  EXPECT_FALSE(free_running->softwareTriggered());
  EXPECT_HAS(message([&] { free_running->trigger(); }), "trigger=software");
}

TEST(GenICamSource, BufferPoolIsBoundedAndLostFramesAreCounted) {
  FakeGigECamera cam([](const FakeFrameRequest& r) { return numberedPattern(r.width, r.height, r.frame); },
                     fakeOptions("armcal-t7", 320, 240, 50));
  auto src = openFrameSource("aravis:armcal-t7?buffers=3");
  Frame f;
  ASSERT_EQ(src->next(f), FrameRead::kFrame) << src->endMessage();
  const long first = patternNumber(f.image, cam.framesServed());
  // The reader stalls for 1 s (≈ 50 frames) while only 3 buffers can hold frames.
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  std::size_t received = 1, dropped_at_last = 0, incomplete_at_last = 0;
  long last = first;
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(400);
  while (std::chrono::steady_clock::now() < until) {
    const FrameRead r = src->next(f);
    // A frame whose packets were lost on the loopback (a loaded machine starves the receiver) is
    // an incomplete frame: reported as kDropped and counted, never delivered.
    if (r == FrameRead::kDropped) continue;
    ASSERT_EQ(r, FrameRead::kFrame) << src->endMessage();
    ++received;
    last = patternNumber(f.image, cam.framesServed());
    ASSERT_GE(last, 0);
    // Every frame the camera sent is received, counted as dropped or counted as incomplete.
    EXPECT_EQ(static_cast<long>(f.index), last - first);
    dropped_at_last = src->droppedFrames();
    incomplete_at_last = src->incompleteFrames();
  }
  EXPECT_GE(dropped_at_last, 30u) << "a pool that grew would have kept them";
  EXPECT_EQ(received + dropped_at_last + incomplete_at_last, static_cast<std::size_t>(last - first + 1));
}

TEST(GenICamSource, ErrorsNameTheCameraTheFeatureAndTheOption) {
  FakeGigECamera cam([](const FakeFrameRequest& r) { return numberedPattern(r.width, r.height, r.frame); },
                     fakeOptions("armcal-t8"));
  const std::string missing = message([] { openFrameSource("aravis:no-such-camera"); });
  EXPECT_HAS(missing, "no-such-camera");
  EXPECT_HAS(missing, "Aravis-Fake-armcal-t8");  // what it does see
  EXPECT_HAS(message([] { openFrameSource("aravis:armcal-t8?speed=3"); }), "unknown option 'speed'");
  EXPECT_HAS(message([] { openFrameSource("aravis:armcal-t8?fps=fast"); }), "fps='fast' is not a number");
  EXPECT_HAS(message([] { openFrameSource("aravis:armcal-t8?fps=-2"); }), "must be > 0");
  EXPECT_HAS(message([] { openFrameSource("aravis:armcal-t8?pixel_format=YUV422_8"); }), "'YUV422_8' is not supported");
  EXPECT_HAS(message([] { openFrameSource("aravis:armcal-t8?trigger=sometimes"); }), "none, software or hardware");
  const std::string no_entry = message([] { openFrameSource("aravis:armcal-t8?pixel_format=BayerRG16"); });
  EXPECT_HAS(no_entry, "PixelFormat has no entry 'BayerRG16'");
  EXPECT_HAS(no_entry, "Mono12");  // what it offers
  EXPECT_HAS(no_entry, "armcal-t8");
  const std::string gain = message([] { openFrameSource("aravis:armcal-t8?gain_db=3"); });
  EXPECT_HAS(gain, "has no feature Gain");
  EXPECT_HAS(gain, "gain_raw=");
  EXPECT_HAS(message([] { openFrameSource("aravis:armcal-t8?exposure_us=1"); }), "outside the camera's range");
  EXPECT_HAS(message([] { openFrameSource("aravis:armcal-t8?gain_raw=99"); }), "feature GainRaw");
  const std::string line = message([] { openFrameSource("aravis:armcal-t8?trigger=hardware&line=Line1"); });
  EXPECT_HAS(line, "TriggerSource has no entry 'Line1'");
  EXPECT_HAS(line, "Line0");
  // Settings the camera has are applied.
  EXPECT_NO_THROW(openFrameSource("aravis:armcal-t8?exposure_us=2000&gain_raw=2&fps=30&trigger=hardware&line=Line0"));
}

TEST(GenICamSource, ACameraThatGoesAwayIsReportedDisconnected) {
  auto cam = std::make_unique<FakeGigECamera>(
      [](const FakeFrameRequest& r) { return numberedPattern(r.width, r.height, r.frame); }, fakeOptions("armcal-t9"));
  auto src = openFrameSource("aravis:armcal-t9?timeout_s=1");
  Frame f;
  ASSERT_EQ(src->next(f), FrameRead::kFrame);
  cam.reset();
  FrameRead r = FrameRead::kFrame;
  for (int k = 0; k < 20 && r != FrameRead::kDisconnected; ++k) r = src->next(f);
  EXPECT_EQ(r, FrameRead::kDisconnected);
  EXPECT_HAS(src->endMessage(), "armcal-t9");
  EXPECT_HAS(src->endMessage(), "no frame for 1 s");
}

TEST(FakeGigECamera, OnlyOneOwnsTheLoopbackPortAndTheListShowsIt) {
  FakeGigECamera cam([](const FakeFrameRequest& r) { return numberedPattern(r.width, r.height, r.frame); },
                     fakeOptions("armcal-t10", 2430, 1984));
  EXPECT_HAS(message([] {
               FakeGigECameraOptions o = fakeOptions("armcal-t11");
               o.port_wait_s = 0.3;
               FakeGigECamera second([](const FakeFrameRequest& r) { return cv::Mat(r.height, r.width, CV_8UC1); }, o);
             }),
             "3956");
  CameraListOptions o;
  o.v4l2 = false;
  const std::vector<CameraInfo> all = listCameras(o);
  const CameraInfo* mine = nullptr;
  for (const auto& c : all)
    if (c.serial == "armcal-t10") mine = &c;
  ASSERT_NE(mine, nullptr);
  EXPECT_EQ(mine->spec, "aravis:Aravis-Fake-armcal-t10");
  EXPECT_EQ(mine->transport, "GigE Vision");
  EXPECT_EQ(mine->address, "127.0.0.1");
  EXPECT_EQ(mine->width, 2430);
  EXPECT_EQ(mine->height, 1984);
  EXPECT_EQ(mine->sensor_width, 2430);
  EXPECT_EQ(mine->pixel_format, "Mono8");
  EXPECT_NE(std::find(mine->pixel_formats.begin(), mine->pixel_formats.end(), "Mono12"), mine->pixel_formats.end());
  EXPECT_HAS(message([] { FakeGigECamera bad({}, fakeOptions("x")); }), "no image callback");
}

}  // namespace
}  // namespace armcal
