// docs/cli.md's console and output conventions, checked on every command a user runs on small
// inputs (a simulated study at 0.4 of the paper camera, rendered chessboard views):
//  - no line a command prints, on stdout or stderr, is wider than 120 columns (UTF-8 code points),
//    nor any line of any command's --help (every subcommand's too);
//  - the console's units are the flags': radians unless --deg, metres unless --mm, named in the
//    headers; the files keep their documented units whatever the flags;
//  - `--json -` puts the command's JSON document, alone, on stdout (the console tables go to
//    stderr) and writes no file named `-`; `--json FILE` writes FILE;
//  - the old `fk --json q...` / `ik ... --json` flag form and renamed options are refused (exit 2)
//    with the new form in the message.
// The study is made once inside one TEST (ctest runs every TEST in its own process).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "armcal/camera/camera_io.hpp"
#include "armcal/core/atomic_file.hpp"
#include "support/console_width.hpp"
#include "support/pinhole_camera.hpp"
#include "support/test_support.hpp"

namespace {

namespace fs = std::filesystem;

struct Output {
  int code = -1;
  std::string out, err;
};

/// Runs `armcal <args>` in `dir`; stdout and stderr captured apart.
Output runArmcal(const std::string& args, const fs::path& dir) {
  const fs::path out = dir / ".stdout.txt", err = dir / ".stderr.txt";
  const std::string cmd =
      "cd '" + dir.string() + "' && '" + ARMCAL_EXE + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  Output r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = armcal::readTextFile(out);
  r.err = armcal::readTextFile(err);
  return r;
}

/// Runs `args` and checks that it succeeds and that no console line of it exceeds 120 columns
/// (stdout is not console output when it carries the JSON document: `json_on_stdout`).
Output fits(const std::string& args, const fs::path& dir, int expected_code = 0, bool json_on_stdout = false) {
  const Output r = runArmcal(args, dir);
  EXPECT_EQ(r.code, expected_code) << "armcal " << args << "\n" << r.out << r.err;
  if (!json_on_stdout) armcal::test::expectConsoleFits(r.out, "armcal " + args + ": stdout");
  armcal::test::expectConsoleFits(r.err, "armcal " + args + ": stderr");
  return r;
}

/// `armcal <args>` as a user types it: the tool found on PATH, so that --help's usage line reads
/// "armcal ..." (not the build folder's path); stdout and stderr together.
std::string helpText(const std::string& args) {
  const std::string bin = fs::path(ARMCAL_EXE).parent_path().string();
  const std::string cmd = "PATH='" + bin + "':\"$PATH\" armcal " + args + " 2>&1";
  std::string text;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) text.append(buf, n);
    EXPECT_EQ(::pclose(p), 0) << cmd << "\n" << text;
  }
  return text;
}

/// The names in the "Subcommands:" list of a --help text (each on a line indented by two blanks;
/// a wrapped description continues on lines indented further).
std::vector<std::string> subcommandsOf(const std::string& help) {
  std::vector<std::string> names;
  std::istringstream in(help);
  bool on = false;
  for (std::string line; std::getline(in, line);) {
    if (line == "Subcommands:")
      on = true;
    else if (on && line.size() > 2 && line.compare(0, 2, "  ") == 0 && line[2] != ' ')
      names.push_back(line.substr(2, line.find(' ', 2) - 2));
    else if (on && !line.empty() && line[0] != ' ')
      on = false;
  }
  return names;
}

/// `args` with `--json -`: valid JSON of `format` alone on stdout, no file named '-', and lines
/// within 120 columns; then with `--json FILE` (+ `force`): FILE holds the same kind of document.
nlohmann::json jsonToStdout(const std::string& args, const std::string& format, const fs::path& dir,
                            const std::string& stderr_part, int expected_code = 0) {
  const Output r = fits(args + " --json -", dir, expected_code, true);
  EXPECT_FALSE(fs::exists(dir / "-")) << "armcal " << args << " --json - wrote a file named '-'";
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(r.out);
  } catch (const nlohmann::json::exception& e) {
    ADD_FAILURE() << "armcal " << args << " --json -: stdout is not one JSON document (" << e.what() << "):\n"
                  << r.out.substr(0, 400);
  }
  EXPECT_EQ(doc.value("format", std::string()), format) << args;
  EXPECT_NE(r.err.find(stderr_part), std::string::npos)
      << "armcal " << args << " --json -: the console output belongs on stderr:\n"
      << r.err;
  const fs::path file = dir / ("out_" + format + ".json");
  const Output f = runArmcal(args + " --force --json '" + file.string() + "'", dir);
  EXPECT_EQ(f.code, expected_code) << args << "\n" << f.err;
  EXPECT_TRUE(fs::exists(file)) << "armcal " << args << " --json FILE did not write FILE";
  if (fs::exists(file)) {
    EXPECT_EQ(nlohmann::json::parse(armcal::readTextFile(file)).value("format", ""), format);
  }
  EXPECT_NE(f.out.find("wrote " + file.string()), std::string::npos) << f.out;
  return doc;
}

/// The first `n` sample images of a dataset folder, relative to the test folder as a user types
/// them (a single word wider than 120 columns, a long absolute path, is printed whole: docs/cli.md).
std::string images(const fs::path& folder, int n) {
  std::string s;
  for (int k = 0; k < n; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "s%03d.png", k);
    s += " '" + (folder / name).string() + "'";
  }
  return s;
}

const char* const kTable5 = "--deg --position 0.0334 -0.1908 0.1834 --approach 0.33983 -0.94049 0";

}  // namespace

TEST(CliConsole, EveryCommandFits120ColumnsAndJsonDashIsStdout) {
  const fs::path dir = armcal::test::scratchDir("console");
  // The study: simulate -> identify -> estimate / track / detect / validate / map build.
  fits(
      "simulate --robot phantomx_reactor --camera-preset paper --camera-scale 0.4 --map-preset paper_a "
      "--poses 24 --held-out 6 --seed 5 -o sim",
      dir);
  ASSERT_TRUE(fs::exists(dir / "sim" / "truth.yaml"));
  const Output id = fits("identify sim -o sim/cal", dir);
  ASSERT_TRUE(fs::exists(dir / "sim" / "cal" / "identification.yaml"));
  // Units: the console in metres and radians, or --mm / --deg, named in the headers; the files in
  // their documented units (parameters.csv mm / deg / px) whatever the flags.
  for (const char* h : {"consistency_rms [m]", "position_mean [m]", "rotation_mean [rad]", "q2.a             m "})
    EXPECT_NE(id.out.find(h), std::string::npos) << h << "\n" << id.out;
  EXPECT_EQ(id.out.find("[mm]"), std::string::npos) << id.out;
  EXPECT_EQ(id.out.find("[deg]"), std::string::npos) << id.out;
  const Output id_mm = fits("identify sim -o sim/cal_mm_deg --mm --deg", dir);
  for (const char* h : {"consistency_rms [mm]", "position_mean [mm]", "rotation_mean [deg]", "q2.a             mm "})
    EXPECT_NE(id_mm.out.find(h), std::string::npos) << h << "\n" << id_mm.out;
  EXPECT_EQ(id_mm.out.find("[m]"), std::string::npos) << id_mm.out;
  EXPECT_EQ(id_mm.out.find("[rad]"), std::string::npos) << id_mm.out;
  for (const char* f : {"parameters.csv", "validation.csv", "identification.yaml", "robot_calibrated.yaml"}) {
    EXPECT_EQ(armcal::readTextFile(dir / "sim" / "cal" / f), armcal::readTextFile(dir / "sim" / "cal_mm_deg" / f))
        << f << ": the console flags changed a file";
  }
  EXPECT_NE(armcal::readTextFile(dir / "sim" / "cal" / "parameters.csv").find("q2.a,mm,"), std::string::npos);
  const std::string setup =
      "--robot sim/cal/robot_calibrated.yaml --camera sim/camera.yaml --map sim/map.yaml "
      "--hand-eye sim/cal/identification.yaml";
  jsonToStdout(
      "estimate --dataset sim --robot sim/cal/robot_calibrated.yaml --hand-eye sim/cal/identification.yaml "
      "-o est.csv --force",
      "armcal.estimates", dir, "wrote est.csv");
  // estimate: the console and the CSV in radians, or degrees with --deg (the JSON is radians).
  const std::string est =
      "estimate --dataset sim --robot sim/cal/robot_calibrated.yaml --hand-eye sim/cal/identification.yaml --force";
  const Output rad = fits(est + " -o est_rad.csv", dir);
  const Output deg = fits(est + " --deg -o est_deg.csv", dir);
  for (const Output* o : {&rad, &deg}) {
    const std::string u = o == &rad ? "[rad]" : "[deg]", other = o == &rad ? "[deg]" : "[rad]";
    EXPECT_NE(o->out.find(u), std::string::npos) << o->out;
    EXPECT_EQ(o->out.find(other), std::string::npos) << "estimate" << (o == &rad ? "" : " --deg") << ":\n" << o->out;
  }
  EXPECT_NE(armcal::readTextFile(dir / "est_rad.csv").find("q1 [rad]"), std::string::npos);
  EXPECT_NE(armcal::readTextFile(dir / "est_deg.csv").find("q1 [deg]"), std::string::npos);
  jsonToStdout("track " + setup + " sim/images -o joints.csv --force", "armcal.estimates", dir, "Tracking summary");
  const std::string shots = images("sim/images", 4);
  jsonToStdout("detect --camera sim/camera.yaml --map sim/map.yaml --overlay ov --force" + shots, "armcal.detections",
               dir, "wrote");
  jsonToStdout("detect --camera sim/camera.yaml --dictionary DICT_6X6_250 --marker-size 0.08" + shots, "armcal.markers",
               dir, "markers of DICT_6X6_250");
  jsonToStdout("validate --camera sim/camera.yaml --map sim/map.yaml --csv tables --force" + shots, "armcal.validation",
               dir, "");
  fits("map show sim/map.yaml", dir);
  jsonToStdout("map show sim/map.yaml", "armcal.map_show", dir, "Neighbour distances");
  // map show, detect, validate, map build: the console in metres and radians (or --mm, --deg),
  // named in the headers; their files in their documented units (the paper's cm and deg) whatever
  // the flags.
  const auto consoleUnits = [&](const std::string& args, const std::string& files_si, const std::string& files_mm,
                                const std::vector<std::string>& shown_si, const std::vector<std::string>& shown_mm) {
    const Output si = fits(args + files_si, dir);
    const Output mm = fits(args + files_mm + " --mm --deg", dir);
    for (const auto& u : shown_si) EXPECT_NE(si.out.find(u), std::string::npos) << u << " " << args << si.out;
    for (const char* u : {"[cm]", "[mm]", "[deg]", " cm "}) EXPECT_EQ(si.out.find(u), std::string::npos) << u << si.out;
    for (const auto& u : shown_mm) EXPECT_NE(mm.out.find(u), std::string::npos) << u << " " << args << mm.out;
    for (const char* u : {"[cm]", "[m]", "[rad]", " cm "}) EXPECT_EQ(mm.out.find(u), std::string::npos) << u << mm.out;
  };
  consoleUnits("map show sim/map.yaml --force", " --json ms_si.json", " --json ms_mm.json", {"[m]", "[rad]", " m;"},
               {"[mm]", "[deg]", " mm;"});
  EXPECT_EQ(armcal::readTextFile(dir / "ms_si.json"), armcal::readTextFile(dir / "ms_mm.json"));
  EXPECT_NE(armcal::readTextFile(dir / "ms_si.json").find("\"cm\""), std::string::npos) << "the JSON keeps cm";
  consoleUnits("detect --camera sim/camera.yaml --map sim/map.yaml --force" + shots, " --json det_si.json",
               " --json det_mm.json", {" m in the map frame, distance "}, {" mm in the map frame, distance "});
  EXPECT_EQ(armcal::readTextFile(dir / "det_si.json"), armcal::readTextFile(dir / "det_mm.json"));
  consoleUnits("detect --camera sim/camera.yaml --dictionary DICT_6X6_250 --marker-size 0.08 --force" + shots,
               " --json free_si.json", " --json free_mm.json", {"[m]"}, {"[mm]"});
  EXPECT_EQ(armcal::readTextFile(dir / "free_si.json"), armcal::readTextFile(dir / "free_mm.json"));
  consoleUnits("validate --camera sim/camera.yaml --map sim/map.yaml --force" + shots,
               " --csv val_si --json val_si.json", " --csv val_mm --json val_mm.json", {"[m]", "[rad]"},
               {"[mm]", "[deg]"});
  EXPECT_EQ(armcal::readTextFile(dir / "val_si.json"), armcal::readTextFile(dir / "val_mm.json"));
  for (const char* f : {"table1_marker_poses.csv", "table2_neighbour_distances.csv", "table3_summary.csv"}) {
    EXPECT_EQ(armcal::readTextFile(dir / "val_si" / f), armcal::readTextFile(dir / "val_mm" / f)) << f;
    EXPECT_NE(armcal::readTextFile(dir / "val_si" / f).find("[cm]"), std::string::npos) << f << ": the paper's cm";
  }
  consoleUnits("map build --camera sim/camera.yaml --marker-size 0.08 --name built --force" + shots,
               " -o built_si.yaml", " -o built_mm.yaml", {"[m]", "[rad]"}, {"[mm]", "[deg]"});
  EXPECT_EQ(armcal::readTextFile(dir / "built_si.yaml"), armcal::readTextFile(dir / "built_mm.yaml"));
  jsonToStdout("map build --camera sim/camera.yaml --marker-size 0.08 -o built.yaml" + shots, "armcal.map_build", dir,
               "Built map");
  fits("camera sim/camera.yaml", dir);
  fits("undistort --camera sim/camera.yaml -o und" + images("sim/images", 2), dir);
  fits("plan-poses --camera-preset paper --camera-scale 0.4 --map-preset paper_a --poses 8 --candidates 40 -o plan.csv",
       dir);

  // Camera calibration on rendered chessboard views of a small camera.
  armcal::CameraModel cam = armcal::test::pinholeCamera(640, 480, 600);
  cam.dist = {-0.12, 0.05, 0.0005, -0.0003, 0};
  armcal::saveCamera(dir / "small.yaml", cam, {}, armcal::Overwrite::kAllow);
  fits("render --camera small.yaml --cols 9 --rows 6 --square 0.025 --random 8 --distance 0.5 0.8 -o views", dir);
  jsonToStdout("calibrate --cols 9 --rows 6 --square 0.025 -o cam.yaml views/*.png", "armcal.calibration_report", dir,
               "wrote cam.yaml");

  // Kinematics.
  jsonToStdout("fk --robot phantomx_reactor --frames --deg 70.14 0.59 90 0.59 140", "armcal.fk", dir, "base_T_ee");
  jsonToStdout(std::string("ik --robot phantomx_reactor ") + kTable5, "armcal.ik", dir, "Inverse kinematics");
  jsonToStdout(std::string("ik --robot phantomx_reactor ") + kTable5 + " --roll -90 --allow-outside-limits --all",
               "armcal.ik", dir, "other 1");
  fits("fk --robot ur5e --frames 0.1 -1.2 1.5 -0.3 1.0 0.4", dir);
  fits("plot-arm --robot phantomx_reactor --deg -o arm.svg --q \"-70.14 0.59 90 -0.59 -150\" --force", dir);
  jsonToStdout("sources --no-aravis", "armcal.sources", dir, "");

  // The old flag form and the renamed options: refused, exit 2, naming the new form.
  for (const std::string& old :
       {std::string("fk --json 0.1 0.2 0.3 0.4 0.5"), std::string("fk --json -- 0.1 0.2 0.3 0.4 0.5"),
        std::string("ik ") + kTable5 + " --json"}) {
    const Output r = runArmcal(old, dir);
    EXPECT_EQ(r.code, 2) << old << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find("write '--json -' to print the JSON on stdout"), std::string::npos) << old << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << old << "\n" << r.out;
    EXPECT_FALSE(fs::exists(dir / "0.1")) << old;
  }
  Output r = runArmcal(std::string("ik ") + kTable5 + " --angle-tolerance 0.5", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--angle-tolerance is now --angle-tolerance-deg 0.5"), std::string::npos) << r.err;
  r = runArmcal(std::string("ik ") + kTable5 + " --angle-tolerance-deg 0.5", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  r = runArmcal("plot-arm -o a2.svg --q \"0 0 0 0 0\" --azimuth 60", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--azimuth is now --azimuth-deg 60"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "a2.svg"));
  // map build --report and map show --format json were the maps' JSON before --json FILE|-.
  r = runArmcal("map build --camera sim/camera.yaml --marker-size 0.08 -o b2.yaml --report b2.json" + shots, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--report is now --json b2.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "b2.yaml"));
  EXPECT_FALSE(fs::exists(dir / "b2.json"));
  r = runArmcal("map show sim/map.yaml --format json", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--format json is now --json FILE"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  // An unreachable target (exit 4): the table of the closest solutions, and no JSON (nothing written).
  r = runArmcal(std::string("ik ") + kTable5 + " --roll -90 --json -", dir);
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("Inverse kinematics"), std::string::npos) << r.err;
  // Millimetres typed as metres: a warning naming the option.
  r = runArmcal("detect --camera sim/camera.yaml --dictionary DICT_6X6_250 --marker-size 8 --json m80.json" + shots,
                dir);
  EXPECT_NE(r.err.find("warning: --marker-size 8 means 8 metres"), std::string::npos) << r.err;
  r = runArmcal("map make --grid 2x3 --size 80 --pitch 0.1,0.1 -o big.yaml", dir);
  EXPECT_NE(r.err.find("warning: --size 80 means 80 metres"), std::string::npos) << r.err;
}

TEST(CliConsole, EveryCommandsHelpFits120Columns) {
  const std::string top = helpText("--help");
  armcal::test::expectConsoleFits(top, "armcal --help");
  const std::vector<std::string> commands = subcommandsOf(top);
  EXPECT_GE(commands.size(), 23u) << top;  // every command of docs/cli.md's table
  std::size_t pages = 0;
  for (const std::string& c : commands) {
    const std::string help = helpText(c + " --help");
    EXPECT_NE(help.find("Usage: armcal " + c), std::string::npos) << help;
    armcal::test::expectConsoleFits(help, "armcal " + c + " --help");
    ++pages;
    for (const std::string& sub : subcommandsOf(help)) {  // map make/print/show/build, sim-rig serve/truth
      armcal::test::expectConsoleFits(helpText(c + " " + sub + " --help"), "armcal " + c + " " + sub + " --help");
      ++pages;
    }
  }
  EXPECT_GE(pages, 29u);  // 23 commands, map's 4 and sim-rig's 2 subcommands
}
