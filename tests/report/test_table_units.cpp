// tableInUnits: a table kept in its files' units (cm, deg) shown in the console's (m/mm, rad/deg).
#include <gtest/gtest.h>

#include "armcal/report/table_units.hpp"

namespace armcal {
namespace {

Table paperStyleTable() {
  Table t("Neighbours");
  t.addColumn("pair").addColumn("distance", "cm", 3).addColumn("yaw", "deg", 2).addColumn("rms", "px", 3);
  t.addColumn("error", "%", 3).addColumn("side", "mm", 1);
  t.addRow({std::string("0-1"), 12.5, 90.0, 0.25, 1.5, 80.0});
  t.addRow({std::string("1-2"), Cell(), -45.0, 0.5, Cell(), 100.0});
  t.addNote("a note");
  return t;
}

TEST(TableUnits, SiByDefaultWithTheUnitsNamedAndTheResolutionKept) {
  const Table t = tableInUnits(paperStyleTable(), DisplayUnits{});
  EXPECT_EQ(t.title(), "Neighbours");
  ASSERT_EQ(t.columns().size(), 6u);
  EXPECT_EQ(t.headerText(1), "distance [m]");
  EXPECT_EQ(t.headerText(2), "yaw [rad]");
  EXPECT_EQ(t.headerText(3), "rms [px]");
  EXPECT_EQ(t.headerText(4), "error [%]");
  EXPECT_EQ(t.headerText(5), "side [m]");
  EXPECT_EQ(t.columns()[1].precision, 5);  // 0.001 cm = 0.00001 m
  EXPECT_EQ(t.columns()[2].precision, 4);  // 0.01 deg ~ 0.0002 rad
  EXPECT_EQ(t.columns()[5].precision, 4);  // 0.1 mm = 0.0001 m
  EXPECT_EQ(t.cellText(0, 1), "0.12500");
  EXPECT_EQ(t.cellText(0, 2), "1.5708");
  EXPECT_EQ(t.cellText(1, 2), "-0.7854");
  EXPECT_EQ(t.cellText(0, 3), "0.250");  // px: as it was
  EXPECT_EQ(t.cellText(0, 4), "1.500");  // %: as it was
  EXPECT_EQ(t.cellText(1, 1), "");       // empty cells stay empty
  EXPECT_EQ(t.cellText(0, 5), "0.0800");
  EXPECT_EQ(t.cellText(1, 0), "1-2");
  EXPECT_EQ(t.notes(), std::vector<std::string>{"a note"});
}

TEST(TableUnits, MillimetresAndDegreesOnRequest) {
  const Table t = tableInUnits(paperStyleTable(), DisplayUnits{LengthUnit::kMm, AngleUnit::kDeg});
  EXPECT_EQ(t.headerText(1), "distance [mm]");
  EXPECT_EQ(t.headerText(2), "yaw [deg]");
  EXPECT_EQ(t.headerText(5), "side [mm]");
  EXPECT_EQ(t.columns()[1].precision, 2);
  EXPECT_EQ(t.columns()[2].precision, 2);
  EXPECT_EQ(t.cellText(0, 1), "125.00");
  EXPECT_EQ(t.cellText(0, 2), "90.00");  // already degrees: the very value
  EXPECT_EQ(t.cellText(0, 5), "80.0");
  // The converted copy leaves the original alone (its files keep cm).
  const Table original = paperStyleTable();
  EXPECT_EQ(original.headerText(1), "distance [cm]");
  EXPECT_EQ(original.toCsv(), paperStyleTable().toCsv());
}

TEST(TableUnits, FactorsOfEachUnit) {
  const DisplayUnits si{};
  EXPECT_DOUBLE_EQ(*displayFactor("cm", si), 0.01);
  EXPECT_DOUBLE_EQ(*displayFactor("mm", si), 0.001);
  EXPECT_EQ(*displayFactor("m", si), 1.0);
  EXPECT_DOUBLE_EQ(*displayFactor("deg", si), units::kRadPerDeg);
  EXPECT_DOUBLE_EQ(*displayFactor("cm", DisplayUnits{LengthUnit::kMm, AngleUnit::kDeg}), 10.0);
  EXPECT_DOUBLE_EQ(*displayFactor("rad", DisplayUnits{LengthUnit::kMm, AngleUnit::kDeg}), 1 / units::kRadPerDeg);
  EXPECT_FALSE(displayFactor("px", si).has_value());
  EXPECT_FALSE(displayFactor("%", si).has_value());
  EXPECT_FALSE(displayFactor("", si).has_value());
}

}  // namespace
}  // namespace armcal
