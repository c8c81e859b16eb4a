// Browser check: the sample report.html opened in headless Chromium renders its plots and
// thumbnails and loads no missing asset. Skipped when no Chromium is installed
// (scripts/install-deps.sh installs Debian's `chromium`). Two launches, each under a timeout.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "report/sample_report.hpp"
#include "support/test_support.hpp"

namespace {

std::string findChromium() {
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"}) {
    const std::string cmd = std::string("command -v ") + name + " >/dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return name;
  }
  return {};
}

std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Runs headless Chromium on `url` with `args`, stdout to `out`, stderr to `err`; returns the exit code.
int runChromium(const std::string& exe, const std::filesystem::path& profile, const std::string& args,
                const std::string& url, const std::filesystem::path& out, const std::filesystem::path& err) {
  const std::string cmd = "timeout 120 " + exe +
                          " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
                          " --disable-background-networking --disable-component-update --disable-sync"
                          " --disable-extensions --hide-scrollbars --user-data-dir='" + profile.string() + "' " + args +
                          " '" + url + "' >'" + out.string() + "' 2>'" + err.string() + "'";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// Pixels within 40 levels of an sRGB colour.
int countColor(const cv::Mat& bgr, unsigned rgb) {
  const int r = rgb >> 16 & 255, g = rgb >> 8 & 255, b = rgb & 255;
  int n = 0;
  for (int y = 0; y < bgr.rows; ++y) {
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      n += std::abs(p[0] - b) <= 40 && std::abs(p[1] - g) <= 40 && std::abs(p[2] - r) <= 40;
    }
  }
  return n;
}

// Injected into <head> of a copy of the page: records resource load errors (capture phase) and,
// after `load`, the state of every image and plot into <html data-check="...">.
const char* kProbe = R"JS(<script>
window.__errors = [];
window.addEventListener('error', function (e) {
  var t = e.target || {};
  window.__errors.push(String(t.src || t.href || e.message || 'error'));
}, true);
window.addEventListener('load', function () {
  var imgs = Array.prototype.slice.call(document.images);
  var svgs = Array.prototype.slice.call(document.querySelectorAll('figure.plot > svg'));
  var external = Array.prototype.slice.call(document.querySelectorAll('[src],[href]')).filter(function (el) {
    var v = el.getAttribute('src') || el.getAttribute('href') || el.getAttribute('xlink:href') || '';
    return !(v.indexOf('data:') === 0 || v.indexOf('#') === 0);
  }).length;
  var check = {
    images: imgs.length,
    images_decoded: imgs.filter(function (i) { return i.complete && i.naturalWidth > 0; }).length,
    plots: svgs.length,
    plots_laid_out: svgs.filter(function (s) { var r = s.getBoundingClientRect(); return r.width > 300 && r.height > 150; }).length,
    resources: performance.getEntriesByType('resource').length,
    external: external,
    errors: window.__errors
  };
  document.documentElement.setAttribute('data-check', JSON.stringify(check));
});
</script>)JS";

}  // namespace

TEST(Browser, ReportRendersInHeadlessChromium) {
  const std::string exe = findChromium();
  if (exe.empty()) GTEST_SKIP() << "chromium not installed (scripts/install-deps.sh installs it)";
  const auto dir = armcal::test::scratchDir("browser");
  const auto folder = dir / "report";
  armcal::test::sampleReport().write(folder, armcal::Overwrite::kRefuse);
  const auto html_path = std::filesystem::absolute(folder / "report.html");

  // 1. Screenshot of the real page.
  const auto shot = dir / "screenshot.png";
  const int rc1 = runChromium(exe, dir / "profile1", "--window-size=1280,2000 --screenshot='" + shot.string() + "'",
                              "file://" + html_path.string(), dir / "shot.out", dir / "shot.err");
  ASSERT_EQ(rc1, 0) << readFile(dir / "shot.err").substr(0, 2000);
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
  EXPECT_GT(countColor(img, 0x0072B2), 400);
  EXPECT_GT(countColor(img, 0xD55E00), 200);

  // 2. DOM after load on a probed copy: every image decoded, every plot laid out, nothing missing.
  std::string html = readFile(html_path);
  html.insert(html.find("<head>") + 6, kProbe);
  const auto probed = folder / "probe.html";
  { std::ofstream(probed, std::ios::binary) << html; }
  const int rc2 = runChromium(exe, dir / "profile2", "--virtual-time-budget=10000 --dump-dom",
                              "file://" + std::filesystem::absolute(probed).string(), dir / "dom.html", dir / "dom.err");
  ASSERT_EQ(rc2, 0) << readFile(dir / "dom.err").substr(0, 2000);
  const std::string dom = readFile(dir / "dom.html");
  const std::size_t at = dom.find("data-check=\"");
  ASSERT_NE(at, std::string::npos) << "probe did not run; DOM starts: " << dom.substr(0, 300);
  std::string json = dom.substr(at + 12, dom.find('"', at + 12) - at - 12);
  for (std::size_t i; (i = json.find("&quot;")) != std::string::npos;) json.replace(i, 6, "\"");
  const nlohmann::json check = nlohmann::json::parse(json);
  SCOPED_TRACE(check.dump());
  EXPECT_EQ(check["images"], 3);
  EXPECT_EQ(check["images_decoded"], 3);
  EXPECT_EQ(check["plots"], 7);
  EXPECT_EQ(check["plots_laid_out"], 7);
  EXPECT_EQ(check["resources"], 0);  // nothing fetched beyond the page itself
  EXPECT_EQ(check["external"], 0);
  EXPECT_TRUE(check["errors"].empty());
}
