#include <gtest/gtest.h>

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
