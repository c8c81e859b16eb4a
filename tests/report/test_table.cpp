#include <gtest/gtest.h>

#include <algorithm>

#include "armcal/report/table.hpp"

TEST(Table, RendersTextCsvMarkdownJson) {
  armcal::Table t("Intrinsics");
  t.addColumn("parameter").addColumn("estimate", "px", 2).addColumn("note");
  t.addRow({std::string("fx"), 7566.123456789, std::string("a, \"quoted\"")});
  t.addRow({std::string("cy"), 1023.0, armcal::Cell{}});
  const std::string text = t.toText();
  EXPECT_NE(text.find("estimate [px]"), std::string::npos);
  EXPECT_NE(text.find("7566.12"), std::string::npos);
  const std::string csv = t.toCsv();
  EXPECT_NE(csv.find("7566.1234567"), std::string::npos);  // full precision in CSV
  EXPECT_NE(csv.find("\"a, \"\"quoted\"\"\""), std::string::npos);
  EXPECT_NE(t.toMarkdown().find("| fx | 7566.12 |"), std::string::npos);
  EXPECT_EQ(t.toJson()["rows"][1][2], nullptr);
  EXPECT_NE(t.toHtml().find("&quot;quoted&quot;"), std::string::npos);
  EXPECT_THROW(t.addRow({1.0}), std::invalid_argument);
}

TEST(Table, ValuesThatRoundToZeroHaveNoMinusSign) {
  armcal::Table t;
  t.addColumn("q", "deg", 2);
  t.addRow({-1e-15});
  t.addRow({-0.004});
  t.addRow({-0.005001});
  t.addRow({-0.0});
  const std::string md = t.toMarkdown();
  EXPECT_EQ(md.find("-0.00 "), std::string::npos) << md;
  EXPECT_NE(md.find("| -0.01 |"), std::string::npos) << md;  // a real negative value keeps its sign
  EXPECT_NE(md.find("| 0.00 |"), std::string::npos) << md;
}

// CSV for Excel on Windows (which reads a UTF-8 file without a BOM as cp1252): armcal's own symbols
// are spelt in ASCII, the other outputs keep them; the user's non-ASCII text adds a BOM.
TEST(Table, CsvSpellsArmcalsSymbolsInAsciiAndMarksUserUtf8WithABom) {
  armcal::Table t("Joints");
  t.addColumn("Δq1", "deg", 3).addColumn("σ", "deg", 3).addColumn("|P − P_c|", "mm", 2).addColumn("note");
  t.addRow({0.5, 0.1, 1.25, std::string("θ2 ≥ 90° → elbow up")});
  const std::string csv = t.toCsv();
  EXPECT_EQ(csv.rfind("dq1 [deg],sigma [deg],|P - P_c| [mm],note\n", 0), 0u) << csv;
  EXPECT_NE(csv.find("theta2 >= 90 deg -> elbow up"), std::string::npos) << csv;
  EXPECT_TRUE(std::all_of(csv.begin(), csv.end(), [](char c) { return static_cast<unsigned char>(c) < 0x80; })) << csv;
  EXPECT_NE(t.toMarkdown().find("σ [deg]"), std::string::npos) << "only the CSV is respelt";
  EXPECT_NE(t.toHtml().find("θ2 ≥ 90°"), std::string::npos);
  armcal::Table u;
  u.addColumn("image");
  u.addRow({std::string("straße_01.png")});
  const std::string bom = u.toCsv();
  EXPECT_EQ(bom, "\xEF\xBB\xBFimage\nstraße_01.png\n");
}
