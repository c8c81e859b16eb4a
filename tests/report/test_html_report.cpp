// The HTML/Markdown report: self-contained page, unique ids, TOC anchors, thumbnails, files written.
#include <gtest/gtest.h>

#include <cstdint>

#include <cctype>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "armcal/core/error.hpp"
#include "report/sample_report.hpp"
#include "support/test_support.hpp"

namespace {

using ::armcal::test::readFile;

std::string base64Decode(const std::string& s) {
  std::string out;
  std::uint32_t val = 0;  // only the low bits matter; unsigned, so the shifts are defined
  int bits = -8;
  for (char c : s) {
    std::uint32_t d;
    if (c >= 'A' && c <= 'Z')
      d = static_cast<std::uint32_t>(c - 'A');
    else if (c >= 'a' && c <= 'z')
      d = static_cast<std::uint32_t>(c - 'a' + 26);
    else if (c >= '0' && c <= '9')
      d = static_cast<std::uint32_t>(c - '0' + 52);
    else if (c == '+')
      d = 62;
    else if (c == '/')
      d = 63;
    else
      break;  // '=' padding
    val = ((val << 6) | d) & 0xFFFFFFu;
    bits += 6;
    if (bits >= 0) {
      out += static_cast<char>((val >> bits) & 0xFF);
      bits -= 8;
    }
  }
  return out;
}

// Values of an attribute, e.g. attrValues(html, "src=\"") → every src value (no regex: the
// values are megabyte-long data URIs, too long for std::regex's recursion).
std::vector<std::string> attrValues(const std::string& s, const std::string& prefix) {
  std::vector<std::string> out;
  for (std::size_t i = s.find(prefix); i != std::string::npos; i = s.find(prefix, i + 1)) {
    if (i > 0 && (std::isalnum(static_cast<unsigned char>(s[i - 1])) || s[i - 1] == '-')) continue;  // word boundary
    const std::size_t a = i + prefix.size(), b = s.find('"', a);
    out.push_back(s.substr(a, b - a));
  }
  return out;
}

std::size_t countOf(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t i = s.find(what); i != std::string::npos; i = s.find(what, i + 1)) ++n;
  return n;
}

}  // namespace

TEST(HtmlReport, Base64KnownVectors) {
  // RFC 4648 §10.
  EXPECT_EQ(armcal::base64Encode(""), "");
  EXPECT_EQ(armcal::base64Encode("f"), "Zg==");
  EXPECT_EQ(armcal::base64Encode("fo"), "Zm8=");
  EXPECT_EQ(armcal::base64Encode("foo"), "Zm9v");
  EXPECT_EQ(armcal::base64Encode("foob"), "Zm9vYg==");
  EXPECT_EQ(armcal::base64Encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(armcal::base64Encode("foobar"), "Zm9vYmFy");
  std::string bin;
  for (int i = 0; i < 256; ++i) bin += static_cast<char>(i);
  EXPECT_EQ(base64Decode(armcal::base64Encode(bin)), bin);
}

TEST(HtmlReport, PageIsSelfContainedWithUniqueIds) {
  const armcal::Report r = armcal::test::sampleReport();
  const std::string html = r.toHtml();
  // No external resource: every src is a data: URI, every href is an anchor or a data: URI.
  for (const std::string& src : attrValues(html, "src=\"")) EXPECT_EQ(src.rfind("data:", 0), 0u) << src.substr(0, 60);
  for (const std::string& href : attrValues(html, "href=\"")) {
    EXPECT_TRUE(href.rfind("#", 0) == 0 || href.rfind("data:", 0) == 0) << href.substr(0, 60);
  }
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/"));  // only XML namespaces
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("url(http"), std::string::npos);
  EXPECT_EQ(html.find("@import"), std::string::npos);
  // Seven inline SVG plots, three thumbnails, three tables, format tags.
  EXPECT_EQ(countOf(html, "<svg "), 7u);
  EXPECT_EQ(countOf(html, "<img "), 3u);
  EXPECT_EQ(countOf(html, "<table>"), 3u);
  EXPECT_NE(html.find("<meta name=\"armcal-format\" content=\"armcal.report\">"), std::string::npos);
  // Ids are unique across the page (cairo's glyph ids are prefixed per figure).
  std::set<std::string> ids;
  for (const std::string& id : attrValues(html, "id=\"")) EXPECT_TRUE(ids.insert(id).second) << "duplicate id " << id;
  // Every in-page link points at an existing id (TOC, glyph references).
  for (const std::string& href : attrValues(html, "href=\"#")) EXPECT_TRUE(ids.count(href)) << href;
  // Numbered headings and captions.
  EXPECT_NE(html.find("<h2 id=\"sec-3\"><span class=\"no\">3</span>Arm kinematics</h2>"), std::string::npos);
  EXPECT_NE(html.find("<h3 id=\"sec-1-1\"><span class=\"no\">1.1</span>Residuals</h3>"), std::string::npos);
  EXPECT_NE(html.find("<span class=\"lbl\">Figure 7.</span>"), std::string::npos);
  EXPECT_NE(html.find("<caption><span class=\"lbl\">Table 2.</span>Identified DH parameters</caption>"),
            std::string::npos);
  // The CSV download link carries exactly the table's CSV.
  const auto csv_links = attrValues(html, "href=\"data:text/csv;charset=utf-8;base64,");
  ASSERT_EQ(csv_links.size(), 3u);
  EXPECT_EQ(base64Decode(csv_links[0]).substr(0, 53), "parameter,estimate [px],sigma [px],truth [px]\nfx,7566");
}

TEST(HtmlReport, ThumbnailIsADownscaledJpegOfTheImage) {
  const cv::Mat src = armcal::test::sampleOverlay(1224, 1024, 5);
  armcal::Report r("thumbs");
  r.image(src, "ov", "overlay", 306);
  cv::Mat grey;
  cv::cvtColor(src, grey, cv::COLOR_BGR2GRAY);
  r.image(grey, "small", "already small", 2000);  // never upscaled
  const std::string html = r.toHtml();
  const auto uris = attrValues(html, "src=\"data:image/jpeg;base64,");
  ASSERT_EQ(uris.size(), 2u);
  const std::string bytes = base64Decode(uris[0]);
  const cv::Mat thumb = cv::imdecode(std::vector<unsigned char>(bytes.begin(), bytes.end()), cv::IMREAD_COLOR);
  ASSERT_FALSE(thumb.empty());
  EXPECT_EQ(thumb.cols, 306);
  EXPECT_EQ(thumb.rows, 256);  // aspect kept: 1024 · 306 / 1224
  cv::Mat expected;
  cv::resize(src, expected, thumb.size(), 0, 0, cv::INTER_AREA);
  cv::Mat diff;
  cv::absdiff(thumb, expected, diff);
  EXPECT_LT(cv::mean(diff)[0], 6.0);  // JPEG q85 of the area-downscaled image
  EXPECT_NE(html.find("width=\"306\" height=\"256\""), std::string::npos);
  const std::string b2 = base64Decode(uris[1]);
  const cv::Mat t2 = cv::imdecode(std::vector<unsigned char>(b2.begin(), b2.end()), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(t2.cols, 1224);
  EXPECT_THROW(r.image(cv::Mat(), "empty", "x"), armcal::InputError);
  EXPECT_THROW(r.image(cv::Mat(4, 4, CV_32F), "float", "x"), armcal::InputError);
}

TEST(HtmlReport, WritesTheFolderAndRefusesToOverwrite) {
  const armcal::Report r = armcal::test::sampleReport();
  const auto dir = armcal::test::scratchDir("report") / "out";
  const auto written = r.write(dir, armcal::Overwrite::kRefuse);
  // html, md, xlsx, 3 csv, 7 × (svg + png), 3 jpg.
  EXPECT_EQ(written.size(), 2u + 1u + 3u + 14u + 3u);
  for (const auto& p : written) EXPECT_GT(std::filesystem::file_size(p), 0u) << p;
  EXPECT_EQ(readFile(dir / "tables" / "intrinsics.csv").substr(0, 49),
            "parameter,estimate [px],sigma [px],truth [px]\nfx,");
  EXPECT_EQ(readFile(dir / "tables" / "dh.csv").substr(0, 5), "joint");
  EXPECT_TRUE(std::filesystem::exists(dir / "tables" / "summary.csv"));  // stem from the title
  const cv::Mat png = cv::imread((dir / "plots" / "reprojection.png").string());
  EXPECT_EQ(png.cols, 2 * 760);
  // Every file the Markdown refers to exists beside it.
  const std::string md = readFile(dir / "report.md");
  EXPECT_EQ(md.rfind("<!-- format: armcal.report, format_version: 1 -->", 0), 0u);
  std::vector<std::string> refs;
  for (const std::string kind : {"plots/", "images/", "tables/"}) {
    for (std::size_t i = md.find("](" + kind); i != std::string::npos; i = md.find("](" + kind, i + 1)) {
      refs.push_back(md.substr(i + 2, md.find(')', i) - i - 2));
    }
  }
  EXPECT_EQ(refs.size(), 7u * 2 + 3u + 3u);
  for (const std::string& ref : refs) EXPECT_TRUE(std::filesystem::exists(dir / ref)) << ref;
  // Markdown TOC anchors match GitHub's slugs of the headings.
  EXPECT_NE(md.find("- [1 Camera calibration](#1-camera-calibration)"), std::string::npos);
  EXPECT_NE(md.find("## 1 Camera calibration"), std::string::npos);
  EXPECT_NE(md.find("  - [1.1 Residuals](#11-residuals)"), std::string::npos);
  EXPECT_NE(md.find("**Table 1: Camera intrinsics**"), std::string::npos);
  // A second write is refused before anything is touched; --force rewrites.
  const auto before = std::filesystem::last_write_time(dir / "report.html");
  EXPECT_THROW(r.write(dir, armcal::Overwrite::kRefuse), armcal::InputError);
  EXPECT_EQ(std::filesystem::last_write_time(dir / "report.html"), before);
  std::filesystem::remove(dir / "report.html");
  EXPECT_THROW(r.write(dir, armcal::Overwrite::kRefuse), armcal::InputError);  // other files still exist
  EXPECT_FALSE(std::filesystem::exists(dir / "report.html"));
  EXPECT_NO_THROW(r.write(dir, armcal::Overwrite::kAllow));
  EXPECT_TRUE(std::filesystem::exists(dir / "report.html"));
  // No temporary files left behind.
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
}

TEST(HtmlReport, EscapesTextAndHandlesEmptyReport) {
  armcal::Report r("<script>alert(1)</script> & co");
  r.paragraph("a < b && c > d").callout(armcal::Callout::kError, "\"quoted\"");
  const std::string html = r.toHtml();
  EXPECT_EQ(html.find("<script>"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;"), std::string::npos);
  EXPECT_NE(html.find("a &lt; b &amp;&amp; c &gt; d"), std::string::npos);
  EXPECT_EQ(html.find("<nav"), std::string::npos);  // no sections, no TOC
  const auto dir = armcal::test::scratchDir("empty-report");
  const auto written = armcal::Report("empty").write(dir, armcal::Overwrite::kRefuse);
  EXPECT_EQ(written.size(), 2u);  // html + md only, no workbook without tables
}
