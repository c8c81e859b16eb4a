// observeDataset: what every image of a dataset gives identify, handeye and the run's poses stage —
// checked on a rendered study against its truth (camera poses, skip reasons, progress).
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "armcal/calibration/dataset.hpp"
#include "armcal/calibration/dataset_observation.hpp"
#include "armcal/core/error.hpp"
#include "armcal/core/transform.hpp"
#include "estimation/estimation_study.hpp"
#include "support/test_support.hpp"

namespace armcal {
namespace {

struct RenderedStudy {
  std::filesystem::path dir;
  Dataset dataset;
  test::Study study;
};

/// Four rendered samples of the paper camera at 0.4 scale and map paper_a.
const RenderedStudy& renderedStudy() {
  static const RenderedStudy s = [] {
    RenderedStudy r{test::scratchDir("DatasetObservation"), {}, test::makeStudy(4, 7, test::scaledPaperCamera(0.4))};
    writeSimulatedDataset(r.dir / "sim", r.study.options, r.study.plan, Overwrite::kAllow, {});
    r.dataset = loadDataset(r.dir / "sim");
    return r;
  }();
  return s;
}

TEST(DatasetObservation, EveryRenderedSampleGivesTheTrueCameraPose) {
  const RenderedStudy& s = renderedStudy();
  std::vector<std::size_t> seen;
  const auto views = observeDataset(s.dataset, s.study.options.map, s.study.options.camera,
                                    [&](std::size_t done, std::size_t n, const std::string& image) {
                                      EXPECT_EQ(n, 4u);
                                      EXPECT_EQ(image, s.dataset.samples[done - 1].image.string());
                                      seen.push_back(done);
                                    });
  ASSERT_EQ(views.size(), 4u);
  EXPECT_EQ(seen, (std::vector<std::size_t>{1, 2, 3, 4}));
  for (std::size_t i = 0; i < views.size(); ++i) {
    const DatasetSampleView& v = views[i];
    SCOPED_TRACE(s.dataset.samples[i].name);
    EXPECT_EQ(v.index, i);
    ASSERT_TRUE(v.usable()) << v.skip_reason;
    ASSERT_TRUE(s.dataset.samples[i].base_T_cam_true.has_value());
    const Pose truth = s.dataset.samples[i].base_T_cam_true->inverse() * s.study.options.base_T_map;
    EXPECT_LT((v.cam_T_map.translation() - truth.translation()).norm(), 2e-3);
    EXPECT_LT(rotationAngleBetween(v.cam_T_map.linear(), truth.linear()), 0.2 * M_PI / 180);
    // Four corners per used marker, at least the 2 an identification needs, each a map corner.
    EXPECT_GE(v.observation.markers(), 2u);
    EXPECT_EQ(v.observation.q_px.size(), 4 * v.observation.markers());
    EXPECT_EQ(v.observation.map_p.size(), v.observation.q_px.size());
  }
}

TEST(DatasetObservation, AnImageWithoutTheMapIsSkippedWithItsReason) {
  const RenderedStudy& s = renderedStudy();
  Dataset ds = s.dataset;
  const std::filesystem::path blank = s.dir / "blank.png";
  cv::imwrite(blank.string(),
              cv::Mat(s.study.options.camera.height, s.study.options.camera.width, CV_8UC1, cv::Scalar(128)));
  ds.samples[1].image = std::filesystem::absolute(blank);
  const auto views = observeDataset(ds, s.study.options.map, s.study.options.camera);
  ASSERT_EQ(views.size(), 4u);
  EXPECT_EQ(views[1].skip_reason, "no map marker in view");
  EXPECT_TRUE(views[1].observation.q_px.empty());
  EXPECT_TRUE(views[0].usable());
  EXPECT_TRUE(views[2].usable());
}

// A map file whose marker side is half the printed one: every image's pose fails the scale check
// (an ImplausibleError), and that is a skipped sample with the check's words, not a failed walk.
TEST(DatasetObservation, AFailedMapPoseIsASkippedSampleNotAFailure) {
  const RenderedStudy& s = renderedStudy();
  MarkerMap wrong = s.study.options.map;
  for (auto& m : wrong.markers) m.size *= 0.5;
  const auto views = observeDataset(s.dataset, wrong, s.study.options.camera);
  ASSERT_EQ(views.size(), 4u);
  for (const auto& v : views) {
    EXPECT_FALSE(v.usable());
    EXPECT_EQ(v.skip_reason.rfind("no map pose: ", 0), 0u) << v.skip_reason;
    EXPECT_NE(v.skip_reason.find("disagree about scale"), std::string::npos) << v.skip_reason;
  }
}

TEST(DatasetObservation, AThrowingProgressCallbackStopsTheWalk) {
  const RenderedStudy& s = renderedStudy();
  std::size_t calls = 0;
  EXPECT_THROW(observeDataset(s.dataset, s.study.options.map, s.study.options.camera,
                              [&](std::size_t, std::size_t, const std::string&) {
                                ++calls;
                                throw std::runtime_error("stop");
                              }),
               std::runtime_error);
  EXPECT_EQ(calls, 1u);
}

TEST(DatasetObservation, AMissingImageNamesTheFile) {
  const RenderedStudy& s = renderedStudy();
  Dataset ds = s.dataset;
  ds.samples[2].image = "images/not_there.png";
  try {
    observeDataset(ds, s.study.options.map, s.study.options.camera);
    FAIL() << "expected an InputError";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not_there.png"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace armcal
