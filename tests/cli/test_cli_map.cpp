// `armcal map make|print|show` end to end through the built executable, including bad input.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>

#include "support/cli_run.hpp"
#include "support/test_support.hpp"

namespace {

using ::armcal::test::CliRun;
CliRun armcal(const std::string& args) { return ::armcal::test::runArmcalCli(args); }

void writeFile(const std::filesystem::path& p, const std::string& text) {
  std::ofstream f(p);
  f << text;
}

std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

const std::string kHeader = "format: armcal.marker_map\nformat_version: 1\nmarker_size: 0.05\n";

TEST(CliMap, MakeShowPrintRoundTrip) {
  const auto dir = armcal::test::scratchDir("cli_map");
  CliRun r = armcal("map make --grid 2x3 --first-id 14 --size 0.08 --pitch 0.1135,0.0945 -o " + q(dir / "a.yaml"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("6 markers"), std::string::npos) << r.output;
  r = armcal("map show " + q(dir / "a.yaml"));
  ASSERT_EQ(r.code, 0) << r.output;
  // Metres by default on the console (docs/cli.md), millimetres with --mm.
  EXPECT_NE(r.output.find("14-17"), std::string::npos) << r.output;  // horizontal pair, 11.35 cm
  EXPECT_NE(r.output.find("0.11350"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("14-15"), std::string::npos) << r.output;  // vertical pair, 9.45 cm
  EXPECT_NE(r.output.find("0.09450"), std::string::npos) << r.output;
  r = armcal("map show " + q(dir / "a.yaml") + " --mm");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("113.50"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("94.50"), std::string::npos) << r.output;
  // The grid shorthand equals the preset (same table).
  const CliRun preset = armcal("map show --preset paper_a --format csv");
  const CliRun file = armcal("map show " + q(dir / "a.yaml") + " --format csv");
  ASSERT_EQ(preset.code, 0);
  EXPECT_EQ(preset.output.substr(preset.output.find("\n")), file.output.substr(file.output.find("\n")));
  r = armcal("map make --grid 2x3 --first-id 14 --cm --size 8 --pitch 11.35,9.45 --order row -o " +
             q(dir / "row.yaml"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(armcal("map show " + q(dir / "row.yaml") + " --format csv").output.find("14-15,horizontal"),
            std::string::npos);
  r = armcal("map print " + q(dir / "a.yaml") + " -o " + q(dir / "a.pdf"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("A4 portrait"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("100 %"), std::string::npos) << r.output;
  EXPECT_GT(std::filesystem::file_size(dir / "a.pdf"), 1000u);
  r = armcal("map print --preset paper_c -o " + q(dir / "c.png") + " --dpi 100 --paper fit");
  ASSERT_EQ(r.code, 0) << r.output;
  r = armcal("map print --preset paper_b -o " + q(dir / "b.svg"));
  ASSERT_EQ(r.code, 0) << r.output;
  r = armcal("map make --preset paper_c -o " + q(dir / "c.yaml"));
  ASSERT_EQ(r.code, 0) << r.output;
  r = armcal("map show " + q(dir / "c.yaml") + " --json -");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("\"format\": \"armcal.map_show\""), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"neighbours\""), std::string::npos);
  EXPECT_EQ(armcal("map --help").code, 0);
  EXPECT_NE(armcal("map print --help").output.find("actual size"), std::string::npos);
}

TEST(CliMap, BadInputFailsCleanlyWithoutOutput) {
  const auto dir = armcal::test::scratchDir("cli_map_bad");
  const auto expectError = [&](const std::string& args, const std::string& part,
                               const std::filesystem::path& must_not_exist = {}) {
    const CliRun r = armcal(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(part), std::string::npos) << args << "\n" << r.output;
    if (!must_not_exist.empty()) {
      EXPECT_FALSE(std::filesystem::exists(must_not_exist)) << must_not_exist;
    }
  };
  writeFile(dir / "malformed.yaml", kHeader + "markers: [ {id: 1, x: 0\n");
  expectError("map show " + q(dir / "malformed.yaml"), "malformed.yaml: YAML syntax error");
  writeFile(dir / "dup.yaml", kHeader + "markers:\n  - {id: 3, x: 0, y: 0}\n  - {id: 3, x: 0.1, y: 0}\n");
  expectError("map print " + q(dir / "dup.yaml") + " -o " + q(dir / "dup.pdf"), "duplicate id 3", dir / "dup.pdf");
  writeFile(dir / "overlap.yaml", kHeader + "markers:\n  - {id: 3, x: 0, y: 0}\n  - {id: 4, x: 0.03, y: 0.03}\n");
  expectError("map print " + q(dir / "overlap.yaml") + " -o " + q(dir / "o.pdf"), "overlaps", dir / "o.pdf");
  writeFile(dir / "outside.yaml", kHeader + "dictionary: DICT_4X4_50\nmarkers:\n  - {id: 50, x: 0, y: 0}\n");
  expectError("map show " + q(dir / "outside.yaml"), "outside dictionary DICT_4X4_50");
  writeFile(dir / "nodict.yaml", kHeader + "dictionary: DICT_6X6_2500\nmarkers:\n  - {id: 5, x: 0, y: 0}\n");
  expectError("map show " + q(dir / "nodict.yaml"), "unknown dictionary 'DICT_6X6_2500'");
  writeFile(dir / "field.yaml", kHeader + "markers:\n  - {id: 5, x: 0, why: 0}\n");
  expectError("map show " + q(dir / "field.yaml"), "markers[0]: unknown field 'why'");
  expectError("map show " + q(dir / "none.yaml"), "no such file");
  expectError("map make --grid 2x3 --size 0.08 --pitch 0.05 -o " + q(dir / "g.yaml"), "overlaps", dir / "g.yaml");
  expectError("map make --grid 2by3 --size 0.08 --pitch 0.1 -o " + q(dir / "g.yaml"), "--grid", dir / "g.yaml");
  expectError("map make --grid 2x3 --size 0 --pitch 0.1 -o " + q(dir / "g.yaml"), "--size", dir / "g.yaml");
  expectError("map make --grid 2x3 --size 0.08 --pitch 0.1 --first-id 248 -o " + q(dir / "g.yaml"),
              "outside dictionary", dir / "g.yaml");
  expectError("map print --preset paper_z -o " + q(dir / "z.pdf"), "unknown map preset 'paper_z'", dir / "z.pdf");
  expectError("map print --preset paper_a --paper a5 -o " + q(dir / "z.pdf"), "paper 'a5'", dir / "z.pdf");
  expectError("map print --preset paper_a -o " + q(dir / "z.tiff"), "unknown output format", dir / "z.tiff");
  expectError("map print --preset paper_a --paper a4-landscape -o " + q(dir / "z.pdf"), "does not fit", dir / "z.pdf");

  // An existing output is kept unless --force; an unwritable directory is refused.
  writeFile(dir / "exists.pdf", "keep me");
  expectError("map print --preset paper_a -o " + q(dir / "exists.pdf"), "already exists");
  std::ifstream keep(dir / "exists.pdf");
  std::string kept((std::istreambuf_iterator<char>(keep)), std::istreambuf_iterator<char>());
  EXPECT_EQ(kept, "keep me");
  EXPECT_EQ(armcal("map print --preset paper_a --force -o " + q(dir / "exists.pdf")).code, 0);
  writeFile(dir / "exists.yaml", "keep");
  expectError("map make --preset paper_a -o " + q(dir / "exists.yaml"), "already exists");
  std::filesystem::create_directories(dir / "ro");
  ::chmod((dir / "ro").c_str(), 0555);
  if (::access((dir / "ro").c_str(), W_OK) != 0) {  // (root can write anywhere)
    expectError("map print --preset paper_a -o " + q(dir / "ro" / "a.pdf"), "not writable", dir / "ro" / "a.pdf");
    expectError("map make --preset paper_a -o " + q(dir / "ro" / "a.yaml"), "not writable", dir / "ro" / "a.yaml");
  }
  ::chmod((dir / "ro").c_str(), 0755);
  expectError("map print --preset paper_a -o " + q(dir / "nodir" / "a.pdf"), "does not exist");
  // Unwritable even for root: a "directory" that is a file, and an output that is a directory.
  expectError("map print --preset paper_a -o " + q(dir / "exists.yaml" / "a.pdf"), "does not exist");
  std::filesystem::create_directories(dir / "out.pdf");
  expectError("map print --preset paper_a -o " + q(dir / "out.pdf"), "is a directory");
  expectError("map make --preset paper_a -o " + q(dir / "out.pdf"), "is a directory");
  // No stray temporary files were left behind.
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
}

}  // namespace
