// Browser check: the sample report.html opened in headless Chromium renders its plots and
// thumbnails and loads no missing asset. Skipped when no Chromium is installed
// (scripts/install-deps.sh installs Debian's `chromium`). Two launches, each under a timeout.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "report/sample_report.hpp"
#include "support/browser_check.hpp"
#include "support/test_support.hpp"

TEST(Browser, ReportRendersInHeadlessChromium) {
  const std::string exe = armcal::test::findChromium();
  if (exe.empty()) GTEST_SKIP() << "chromium not installed (scripts/install-deps.sh installs it)";
  const auto dir = armcal::test::scratchDir("browser");
  const auto folder = dir / "report";
  armcal::test::sampleReport().write(folder, armcal::Overwrite::kRefuse);
  const auto html_path = std::filesystem::absolute(folder / "report.html");

  // 1. Screenshot of the real page.
  const auto shot = dir / "screenshot.png";
  const int rc1 = armcal::test::screenshot(exe, html_path, shot, 1280, 2000, dir / "profile1");
  ASSERT_EQ(rc1, 0) << armcal::test::readFile(shot.string() + ".err").substr(0, 2000);
  const cv::Mat img = cv::imread(shot.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty()) << "no screenshot at " << shot;
  EXPECT_EQ(img.cols, 1280);
  EXPECT_EQ(img.rows, 2000);
  cv::Mat grey, nonwhite;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  cv::threshold(grey, nonwhite, 245, 255, cv::THRESH_BINARY_INV);
  const double ink = cv::countNonZero(nonwhite) / static_cast<double>(img.total());
  EXPECT_GT(ink, 0.03) << "page looks blank";
  // The first plots are in view: palette blue (series 1) and vermillion (series 2) are drawn.
  EXPECT_GT(armcal::test::countColor(img, 0x0072B2), 400);
  EXPECT_GT(armcal::test::countColor(img, 0xD55E00), 200);

  // 2. DOM after load on a probed copy: every image decoded, every plot laid out, nothing missing.
  const nlohmann::json check = armcal::test::probePage(exe, html_path, dir);
  ASSERT_FALSE(check.is_null()) << "the probe of " << html_path << " returned nothing";
  SCOPED_TRACE(check.dump());
  EXPECT_EQ(check["images"], 3);
  EXPECT_EQ(check["images_decoded"], 3);
  EXPECT_EQ(check["plots"], 7);
  EXPECT_EQ(check["plots_laid_out"], 7);
  EXPECT_EQ(check["resources"], 0);  // nothing fetched beyond the page itself
  EXPECT_EQ(check["external"], 0);
  EXPECT_TRUE(check["errors"].empty());
}
