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

namespace {
std::size_t widest(const std::string& text) {
  std::size_t w = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    w = std::max(w, armcal::displayWidth(text.substr(start, end - start)));
    start = end + 1;
  }
  return w;
}
}  // namespace

// Console tables fit 120 columns (docs/cli.md): units move under the headers, a long last text
// column is word-wrapped, or a wide table is cut into blocks of columns that repeat the first one;
// notes are wrapped; every cell is still printed; widths count UTF-8 code points, not bytes.
TEST(Table, TextFitsTheConsoleWidthWithEveryCell) {
  armcal::Table wide("Joint estimates");
  wide.addColumn("image");
  for (int i = 1; i <= 20; ++i) wide.addColumn("σ_q" + std::to_string(i), "deg", 4);
  std::vector<armcal::Cell> row{std::string("s000.png")};
  for (int i = 1; i <= 20; ++i) row.emplace_back(1000.0 + i + 0.5);
  wide.addRow(row);
  wide.addNote(std::string(30, 'x') + " " + std::string(60, 'y') + " " + std::string(60, 'z'));
  const std::string text = wide.toText();
  EXPECT_LE(widest(text), armcal::kConsoleColumns) << text;
  for (int i = 1; i <= 20; ++i) {
    const std::string h = "σ_q" + std::to_string(i);
    EXPECT_TRUE(text.find(h + " ") != std::string::npos || text.find(h + "\n") != std::string::npos) << i << text;
    EXPECT_NE(text.find(std::to_string(1000 + i) + ".5000"), std::string::npos) << i << text;
  }
  std::size_t names = 0;
  for (std::size_t p = text.find("s000.png"); p != std::string::npos; p = text.find("s000.png", p + 1)) ++names;
  EXPECT_GE(names, 2u) << "each block repeats the row's name\n" << text;
  EXPECT_NE(text.find("[deg]"), std::string::npos) << "units on a line of their own\n" << text;
  EXPECT_NE(text.find(std::string(60, 'z')), std::string::npos) << "notes wrap between words, not inside them";
  // The unlimited layout is one line per row, as before.
  EXPECT_GT(widest(wide.toText(100000)), armcal::kConsoleColumns);

  armcal::Table status("Identified parameters");
  status.addColumn("parameter").addColumn("estimate", "mm", 3).addColumn("status");
  const std::string reason =
      "unidentifiable: absorbed by theta_offset of joint 2 and the camera mount; held at its nominal value in every "
      "fit";
  status.addRow({std::string("joint1.b"), 1.5, reason});
  const std::string s = status.toText();
  EXPECT_LE(widest(s), armcal::kConsoleColumns) << s;
  EXPECT_EQ(s.find("joint1.b", s.find("joint1.b") + 1), std::string::npos) << "wrapped in place, not in blocks\n" << s;
  EXPECT_NE(s.find("held at its nominal"), std::string::npos) << s;
  // A Greek header is as wide as it looks: 'σ [deg]' takes 7 columns, so the rule under it is 7 wide.
  armcal::Table greek;
  greek.addColumn("σ", "deg", 1);
  greek.addRow({1.0});
  EXPECT_EQ(greek.toText(), "σ [deg]\n-------\n    1.0\n");
}

TEST(Table, UnitsGoUnderTheHeadersWhenThatMakesItFit) {
  armcal::Table t("Camera w.r.t. each marker");
  t.addColumn("image");
  for (const char* h : {"X_i", "Y_i", "Z_i", "X_c", "Y_c", "Z_c", "distance"}) t.addColumn(h, "cm", 2);
  for (const char* h : {"roll_c", "pitch_c", "yaw_c"}) t.addColumn(h, "deg", 2);
  std::vector<armcal::Cell> row{std::string("shots/view_000.png")};
  for (int k = 0; k < 10; ++k) row.emplace_back(-171.05);
  t.addRow(row);
  const std::string text = t.toText();
  EXPECT_LE(widest(text), armcal::kConsoleColumns) << text;
  EXPECT_GT(widest(t.toText(100000)), armcal::kConsoleColumns) << "one header line needs more than 120";
  EXPECT_EQ(text.find("shots/view_000.png", text.find("shots/view_000.png") + 1), std::string::npos) << "one block\n"
                                                                                                     << text;
  EXPECT_NE(text.find("pitch_c"), std::string::npos);
  EXPECT_NE(text.find("   [cm]"), std::string::npos) << text;
}
