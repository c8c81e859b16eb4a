// The .xlsx workbook: a valid zip with one worksheet per table, numbers stored as numbers.
// The zip is read back here with zlib (independent of libxlsxwriter's writer).
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <regex>

#include "armcal/core/error.hpp"
#include "armcal/report/workbook.hpp"
#include "support/test_support.hpp"

namespace {

std::uint32_t le32(const std::string& b, std::size_t i) {
  return static_cast<std::uint8_t>(b.at(i)) | static_cast<std::uint8_t>(b.at(i + 1)) << 8 |
         static_cast<std::uint8_t>(b.at(i + 2)) << 16 |
         static_cast<std::uint32_t>(static_cast<std::uint8_t>(b.at(i + 3))) << 24;
}
std::uint16_t le16(const std::string& b, std::size_t i) {
  return static_cast<std::uint16_t>(static_cast<std::uint8_t>(b.at(i)) | static_cast<std::uint8_t>(b.at(i + 1)) << 8);
}

// Every member of a zip archive, by name, decompressed (stored or deflate), CRC-checked.
std::map<std::string, std::string> readZip(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // End of central directory: signature 0x06054b50 within the last 64 KiB + 22 bytes.
  std::size_t eocd = std::string::npos;
  for (std::size_t i = b.size() >= 22 ? b.size() - 22 : 0; i + 1 > 0 && i + 4 <= b.size(); --i) {
    if (le32(b, i) == 0x06054b50) {
      eocd = i;
      break;
    }
    if (i == 0) break;
  }
  if (eocd == std::string::npos) throw std::runtime_error("no end of central directory");
  const std::size_t entries = le16(b, eocd + 10);
  std::size_t p = le32(b, eocd + 16);
  std::map<std::string, std::string> out;
  for (std::size_t e = 0; e < entries; ++e) {
    if (le32(b, p) != 0x02014b50) throw std::runtime_error("bad central directory entry");
    const std::uint16_t method = le16(b, p + 10);
    const std::uint32_t crc = le32(b, p + 16), csize = le32(b, p + 20), usize = le32(b, p + 24);
    const std::uint16_t nlen = le16(b, p + 28), xlen = le16(b, p + 30), clen = le16(b, p + 32);
    const std::uint32_t local = le32(b, p + 42);
    const std::string name = b.substr(p + 46, nlen);
    p += 46 + nlen + xlen + clen;
    if (le32(b, local) != 0x04034b50) throw std::runtime_error("bad local header for " + name);
    const std::size_t data = local + 30 + le16(b, local + 26) + le16(b, local + 28);
    std::string content(usize, '\0');
    if (method == 0) {
      content = b.substr(data, csize);
    } else if (method == 8) {
      z_stream zs{};
      if (inflateInit2(&zs, -MAX_WBITS) != Z_OK) throw std::runtime_error("inflateInit2");
      zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(b.data() + data));
      zs.avail_in = csize;
      zs.next_out = reinterpret_cast<Bytef*>(content.data());
      zs.avail_out = usize;
      const int rc = inflate(&zs, Z_FINISH);
      inflateEnd(&zs);
      if (rc != Z_STREAM_END) throw std::runtime_error("inflate failed for " + name);
    } else {
      throw std::runtime_error("unsupported zip method for " + name);
    }
    if (crc32(0, reinterpret_cast<const Bytef*>(content.data()), static_cast<uInt>(content.size())) != crc) {
      throw std::runtime_error("CRC mismatch for " + name);
    }
    out[name] = content;
  }
  return out;
}

// Cell reference → <c> element text, from a worksheet XML.
std::map<std::string, std::string> cells(const std::string& sheet_xml) {
  std::map<std::string, std::string> out;
  const std::regex c_re("<c r=\"([A-Z]+[0-9]+)\"([^>]*?)(/>|>(.*?)</c>)");
  for (auto it = std::sregex_iterator(sheet_xml.begin(), sheet_xml.end(), c_re); it != std::sregex_iterator(); ++it) {
    out[(*it)[1]] = (*it)[2].str() + "|" + (*it)[4].str();
  }
  return out;
}

// The shared strings of a workbook, in index order.
std::vector<std::string> sharedStrings(const std::string& xml) {
  std::vector<std::string> out;
  const std::regex si_re("<si><t[^>]*>(.*?)</t></si>");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), si_re); it != std::sregex_iterator(); ++it)
    out.push_back((*it)[1]);
  return out;
}

// The value of a cell as text: a number's <v>, or the shared string it indexes.
std::string cellValue(const std::map<std::string, std::string>& c, const std::vector<std::string>& sst,
                      const std::string& ref) {
  const auto it = c.find(ref);
  if (it == c.end()) return "<missing>";
  std::smatch m;
  const std::string& s = it->second;
  if (!std::regex_search(s, m, std::regex("<v>(.*?)</v>"))) return "";
  if (s.find("t=\"s\"") != std::string::npos) return sst.at(std::stoul(m[1]));
  return m[1];
}

}  // namespace

TEST(Workbook, SheetNamesFollowExcelRules) {
  EXPECT_EQ(armcal::excelSheetName("Table 2: distances [cm]", {}), "Table 2 distances (cm)");
  EXPECT_EQ(armcal::excelSheetName("", {}), "Sheet");
  EXPECT_EQ(armcal::excelSheetName("'quoted'", {}), "quoted");
  EXPECT_EQ(armcal::excelSheetName("a/b\\c?d*e", {}), "abcde");
  EXPECT_EQ(armcal::excelSheetName("History", {}), "History 1");
  const std::string long_name = "Identified DH parameters of the arm after calibration";
  const std::string n1 = armcal::excelSheetName(long_name, {});
  EXPECT_EQ(n1.size(), 31u);
  const std::string n2 = armcal::excelSheetName(long_name, {n1});
  EXPECT_LE(n2.size(), 31u);
  EXPECT_NE(n1, n2);
  EXPECT_EQ(n2.substr(n2.size() - 4), " (2)");
  EXPECT_EQ(armcal::excelSheetName("intrinsics", {"Intrinsics"}), "intrinsics (2)");  // case-insensitive
  // Cut at a word boundary, not mid-word.
  EXPECT_EQ(armcal::excelSheetName("Distances between neighbouring marker centres", {}),
            "Distances between neighbouring");
  EXPECT_EQ(armcal::excelSheetName("Supercalifragilisticexpialidocious words", {}), "Supercalifragilisticexpialidoci");
  // UTF-8 is cut on code points: 40 × "σ" (2 bytes each) → 31 code points, 62 bytes.
  std::string sigmas;
  for (int i = 0; i < 40; ++i) sigmas += "\u03c3";
  EXPECT_EQ(armcal::excelSheetName(sigmas, {}).size(), 62u);
}

TEST(Workbook, WritesValidZipWithCellValues) {
  armcal::Table intr("Camera intrinsics");
  intr.addColumn("parameter").addColumn("estimate", "px", 3).addColumn("sigma", "px");
  intr.addRow({std::string("fx"), 7566.123456789, 0.25});
  intr.addRow({std::string("cy"), 1023.5, armcal::Cell{}});
  intr.addRow({std::string("bad"), std::nan(""), 1.0});
  intr.addNote("σ from the covariance of the final Levenberg–Marquardt iteration");
  armcal::Table dist("Table 2: distances [cm]");
  dist.addColumn("pair").addColumn("truth", "cm", 2).addColumn("measured", "cm", 2);
  dist.addRow({std::string("14-15"), 9.45, 9.4123});

  armcal::Workbook wb;
  wb.add(intr).add(dist).add(dist);
  ASSERT_EQ(wb.sheetNames().size(), 3u);
  EXPECT_EQ(wb.sheetNames()[1], "Table 2 distances (cm)");
  EXPECT_EQ(wb.sheetNames()[2], "Table 2 distances (cm) (2)");

  const auto dir = armcal::test::scratchDir("xlsx");
  const auto path = dir / "report.xlsx";
  wb.write(path, armcal::Overwrite::kRefuse);
  EXPECT_THROW(wb.write(path, armcal::Overwrite::kRefuse), armcal::InputError);
  const auto zip = readZip(path);
  ASSERT_TRUE(zip.count("xl/worksheets/sheet1.xml"));
  ASSERT_TRUE(zip.count("xl/worksheets/sheet3.xml"));
  ASSERT_TRUE(zip.count("[Content_Types].xml"));
  EXPECT_NE(zip.at("xl/workbook.xml").find("name=\"Table 2 distances (cm) (2)\""), std::string::npos);

  const auto sst = sharedStrings(zip.count("xl/sharedStrings.xml") ? zip.at("xl/sharedStrings.xml") : "");
  const auto c1 = cells(zip.at("xl/worksheets/sheet1.xml"));
  EXPECT_EQ(cellValue(c1, sst, "A1"), "Camera intrinsics");  // title row
  EXPECT_EQ(cellValue(c1, sst, "B2"), "estimate [px]");      // header with unit
  EXPECT_EQ(cellValue(c1, sst, "A3"), "fx");
  // Numbers are numbers (no t="s"), at full precision.
  ASSERT_TRUE(c1.count("B3"));
  EXPECT_EQ(c1.at("B3").find("t=\"s\""), std::string::npos);
  EXPECT_NEAR(std::stod(cellValue(c1, sst, "B3")), 7566.123456789, 1e-9);
  EXPECT_NEAR(std::stod(cellValue(c1, sst, "C3")), 0.25, 1e-15);
  EXPECT_FALSE(c1.count("C4"));                                // empty cell not written
  EXPECT_EQ(cellValue(c1, sst, "B5"), "nan");                  // non-finite as text
  EXPECT_EQ(cellValue(c1, sst, "A7").substr(0, 2), "\u03c3");  // note below a blank row
  // Header bold, number format "0.000" for the 3-decimal column.
  const std::string& styles = zip.at("xl/styles.xml");
  EXPECT_NE(styles.find("formatCode=\"0.000\""), std::string::npos);
  EXPECT_NE(styles.find("<b/>"), std::string::npos);
  // Frozen header and column widths.
  EXPECT_NE(zip.at("xl/worksheets/sheet1.xml").find("state=\"frozen\""), std::string::npos);
  EXPECT_NE(zip.at("xl/worksheets/sheet1.xml").find("<col "), std::string::npos);

  const auto c2 = cells(zip.at("xl/worksheets/sheet2.xml"));
  EXPECT_EQ(cellValue(c2, sst, "A3"), "14-15");
  EXPECT_NEAR(std::stod(cellValue(c2, sst, "C3")), 9.4123, 1e-12);
}

TEST(Workbook, EmptyWorkbookAndBadPath) {
  const auto dir = armcal::test::scratchDir("xlsx-empty");
  armcal::Workbook wb;
  wb.write(dir / "empty.xlsx", armcal::Overwrite::kRefuse);
  EXPECT_TRUE(readZip(dir / "empty.xlsx").count("xl/worksheets/sheet1.xml"));
  EXPECT_THROW(wb.write(dir / "missing-dir" / "x.xlsx", armcal::Overwrite::kAllow), armcal::InputError);
  // Nothing half-written is left behind after a failure.
  for (const auto& e : std::filesystem::directory_iterator(dir)) EXPECT_EQ(e.path().filename(), "empty.xlsx");
}
