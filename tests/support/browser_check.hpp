// Headless-Chromium checks of an HTML report: a screenshot, and a probe of the loaded DOM (every
// image decoded, every inline SVG plot laid out, no resource fetched, no load error). Shared by the
// report module's browser test and the pipeline's (tests/cli/test_cli_run.cpp).
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>

namespace armcal::test {

/// The first Chromium found on PATH ("" when none).
inline std::string findChromium() {
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"}) {
    const std::string cmd = std::string("command -v ") + name + " >/dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return name;
  }
  return {};
}

/// Runs headless Chromium (fresh profile `profile`, no network services, 120 s timeout) on `url`
/// with extra `args`, stdout to `out`, stderr to `err`; returns its exit code.
inline int runChromium(const std::string& exe, const std::filesystem::path& profile, const std::string& args,
                       const std::string& url, const std::filesystem::path& out, const std::filesystem::path& err) {
  const std::string cmd = "timeout 120 " + exe +
                          " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
                          " --disable-background-networking --disable-component-update --disable-sync"
                          " --disable-extensions --hide-scrollbars --user-data-dir='" +
                          profile.string() + "' " + args + " '" + url + "' >'" + out.string() + "' 2>'" + err.string() +
                          "'";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/// A width × height screenshot of the page at `html` into `png`; returns Chromium's exit code.
inline int screenshot(const std::string& exe, const std::filesystem::path& html, const std::filesystem::path& png,
                      int width, int height, const std::filesystem::path& profile) {
  return runChromium(
      exe, profile,
      "--window-size=" + std::to_string(width) + "," + std::to_string(height) + " --screenshot='" + png.string() + "'",
      "file://" + std::filesystem::absolute(html).string(), png.string() + ".out", png.string() + ".err");
}

/// Pixels of an 8-bit BGR image within 40 levels of an sRGB colour 0xRRGGBB.
inline int countColor(const cv::Mat& bgr, unsigned rgb) {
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

/// Injected into <head>: records resource load errors and, after `load`, the state of every image
/// and plot into <html data-check="...">.
inline const char* kBrowserProbe = R"JS(<script>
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

/// Loads a probed copy of `html` (written beside it as probe.html) in Chromium and returns the
/// probe's JSON: images, images_decoded, plots, plots_laid_out, resources, external, errors.
/// Fails the current test (and returns {}) when Chromium fails or the probe did not run.
inline nlohmann::json probePage(const std::string& exe, const std::filesystem::path& html,
                                const std::filesystem::path& work) {
  std::ifstream in(html, std::ios::binary);
  std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t head = page.find("<head>");
  if (head == std::string::npos) {
    ADD_FAILURE() << html << ": no <head>";
    return {};
  }
  page.insert(head + 6, kBrowserProbe);
  const auto probed = html.parent_path() / "probe.html";
  { std::ofstream(probed, std::ios::binary) << page; }
  const int rc =
      runChromium(exe, work / "probe-profile", "--virtual-time-budget=10000 --dump-dom",
                  "file://" + std::filesystem::absolute(probed).string(), work / "dom.html", work / "dom.err");
  std::filesystem::remove(probed);
  if (rc != 0) {
    ADD_FAILURE() << "chromium exited with " << rc;
    return {};
  }
  std::ifstream din(work / "dom.html", std::ios::binary);
  const std::string dom((std::istreambuf_iterator<char>(din)), std::istreambuf_iterator<char>());
  const std::size_t at = dom.find("data-check=\"");
  if (at == std::string::npos) {
    ADD_FAILURE() << "probe did not run; DOM starts: " << dom.substr(0, 300);
    return {};
  }
  std::string json = dom.substr(at + 12, dom.find('"', at + 12) - at - 12);
  for (std::size_t i; (i = json.find("&quot;")) != std::string::npos;) json.replace(i, 6, "\"");
  return nlohmann::json::parse(json);
}

}  // namespace armcal::test
