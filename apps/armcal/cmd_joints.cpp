// `armcal joints`: live joint readings from a joint source (Dynamixel servos or a line feed), in
// the robot model's convention, with the raw ticks, the moving flags and the faults — so a user
// checks the joint map's zero and direction before capturing.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "armcal/devices/joint_map.hpp"
#include "armcal/devices/joint_source.hpp"
#include "armcal/devices/line_feed.hpp"
#include "armcal/kinematics/robot_model.hpp"
#include "armcal/report/table.hpp"
#include "command.hpp"
#include "renamed_option.hpp"
#include "robot_args.hpp"

namespace {

struct Options {
  std::string source;
  std::string map;
  std::string robot;
  int joints = 0;
  bool once = false;
  double rate = 10.0;
  long count = 0;
  bool deg = false;  // printed angles in degrees (docs/cli.md: radians unless --deg)
};

armcal::JointMap loadMap(const Options& o) {
  using namespace armcal;
  if (!o.map.empty() && o.joints > 0) throw InputError("--map and --joints: give one of them");
  JointMap map;
  if (!o.map.empty()) {
    map = loadJointMap(o.map);
  } else if (o.joints > 0) {
    if (o.source.rfind("lines:", 0) != 0)
      throw InputError("--joints: only a line feed (lines:…) can do without a joint map; give --map FILE");
    map = plainJointMap(static_cast<std::size_t>(o.joints));
  } else {
    throw InputError("--map FILE is required (or --joints N for a line feed)");
  }
  if (!o.robot.empty()) {
    const RobotModel arm = robotModelByName(o.robot);
    std::vector<double> lo, hi;
    for (const auto& j : arm.joints) {
      lo.push_back(j.q_min);
      hi.push_back(j.q_max);
    }
    if (lo.size() != map.size())
      throw InputError("--robot " + o.robot + " has " + std::to_string(lo.size()) + " joints but the joint map has " +
                       std::to_string(map.size()));
    map.setLimits(lo, hi, "--robot " + o.robot);
  }
  return map;
}

void checkOptions(const Options& o) {
  using armcal::InputError;
  if (!(o.rate > 0 && o.rate <= 1000)) throw InputError("--rate: expected 0 < rate <= 1000 readings per second");
  if (o.count < 0) throw InputError("--count: expected a number >= 0");
}

/// The message refusing the old `--units deg|rad` (docs/cli.md: radians unless --deg).
std::string unitsRefusal(const std::string& value) {
  const std::string rule = " (printed angles are radians unless --deg, as on every command; docs/cli.md)";
  if (value == "deg") return "--units deg is now --deg" + rule;
  if (value == "rad") return "--units rad is now the default: leave it out" + rule;
  return "--units is now --deg" + rule;
}

std::string formatReading(const armcal::JointReading& r, const armcal::JointMap& map, bool deg) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(3) << "t " << std::setw(9) << r.timestamp_s << " s";
  for (std::size_t j = 0; j < map.size(); ++j) {
    const double v =
        deg ? armcal::units::degreesFromRadians(r.q[static_cast<Eigen::Index>(j)]) : r.q[static_cast<Eigen::Index>(j)];
    os << "  " << map.joints[j].name << " " << std::showpos << std::setprecision(deg ? 2 : 4) << v << std::noshowpos
       << (deg ? "°" : "");
    if (j < r.ticks.size())
      os << " [" << r.ticks[j] << (j < r.joint_moving.size() && r.joint_moving[j] ? " moving]" : "]");
  }
  os << (r.moving ? "  MOVING" : "");
  return os.str();
}

int run(const Options& o) {
  using namespace armcal;
  checkOptions(o);
  const JointMap map = loadMap(o);
  JointSourceOptions so;
  so.faults = FaultPolicy::kReport;
  so.cancelled = [] { return cli::interrupted(); };
  auto src = openJointSource(o.source, map, so);
  std::cout << wrapText(src->description(), kConsoleColumns, "  ") << "\n";
  std::cout << "joints [" << (o.deg ? "deg" : "rad")
            << "] (model convention); [servo ticks]; faults on their own lines\n";
  const auto period = std::chrono::duration<double>(1.0 / o.rate);
  const bool deg = o.deg;
  const long limit = o.once ? 1 : o.count;
  bool faulty = false;
  auto next = std::chrono::steady_clock::now();
  for (long n = 0; limit == 0 || n < limit; ++n) {
    if (cli::interrupted()) return static_cast<int>(ExitCode::kInterrupted);
    JointReading r;
    try {
      r = src->read();
    } catch (const JointSourceCancelled&) {
      return static_cast<int>(ExitCode::kInterrupted);
    } catch (const JointFeedEnded&) {
      std::cout << "end of the feed after " << n << " reading" << (n == 1 ? "" : "s") << "\n";
      return faulty ? static_cast<int>(ExitCode::kDevice) : 0;
    }
    std::cout << formatReading(r, map, deg) << "\n";
    for (const auto& f : r.faults) std::cout << "  FAULT " << f << "\n";
    faulty = faulty || !r.faults.empty();
    std::cout.flush();
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    if (limit == 0 || n + 1 < limit) std::this_thread::sleep_until(next);
  }
  return faulty ? static_cast<int>(ExitCode::kDevice) : 0;
}

const bool registered = armcal::cli::registerCommand(
    "joints", "Live joint readings from servos or a line feed (check the joint map's zero and direction)",
    [](CLI::App& app) -> armcal::cli::Runner {
      auto o = std::make_shared<Options>();
      app.footer(
          "Reads the arm's joints from a joint source and prints each reading in the robot model's\n"
          "convention (radians, or degrees with --deg), with the raw servo ticks in brackets,\n"
          "'moving' per servo and every fault (error bits such as overload or overheating, readings\n"
          "outside the joint limits, a mirrored servo that disagrees) on its own line.\n\n"
          "Sources (docs/devices.md):\n"
          "  dynamixel:/dev/ttyUSB0?baud=1000000&protocol=1   USB2Dynamixel/U2D2; options baud, protocol,\n"
          "        timeout_ms, retries, read=auto|sequential|bulk|sync, open_delay_ms, probe=0|1\n"
          "  dynamixel:/dev/ttyUSB0?baud=115200&timeout_ms=100&open_delay_ms=2000   an ArbotiX-M\n"
          "  lines:-  lines:FILE  lines:tcp://127.0.0.1:PORT   't q1 ... qn' per line; ?units=deg|rad,\n"
          "        mode=next|latest, timeout_ms (docs/formats/joint_feed.md)\n"
          "The joint map (--map, docs/formats/joint_map.md) says which servo drives which joint and how\n"
          "ticks become angles; a line feed may use --joints N instead. --robot takes the joint limits\n"
          "from the robot model. To check zero and direction: pose each joint by hand (torque is not\n"
          "switched on) at the model's zero and at +90 degrees and compare with the printed angles (--deg).\n\n"
          "Examples:\n"
          "  armcal joints --source dynamixel:/dev/ttyUSB0 --map examples/joint_map_reactor.yaml --robot "
          "phantomx_reactor\n"
          "  armcal joints --source 'dynamixel:/dev/ttyUSB0?baud=57600' --map arm.yaml --once\n"
          "  my_bridge | armcal joints --source 'lines:-?units=deg' --joints 6 --rate 20 --deg\n"
          "Exit codes: 0 ok, 2 bad input (options, joint map, malformed feed line), 6 device failure\n"
          "(no answer, wrong baud, checksum errors, a missing servo) or a reading with faults, 130 Ctrl-C.");
      app.add_option("--source", o->source, "Joint source spec (see below)")->required();
      app.add_option("--map", o->map, "Joint map file (armcal.joint_map)");
      app.add_option("--joints", o->joints, "Number of joints of a line feed without a joint map");
      app.add_option("--robot", o->robot, "Robot model (preset or file) whose joint limits apply");
      app.add_flag("--once", o->once, "Print one reading and exit");
      app.add_option("--rate", o->rate, "Readings per second")->capture_default_str();
      app.add_option("--count", o->count, "Stop after this many readings (0 = until Ctrl-C or the feed ends)")
          ->capture_default_str();
      app.add_flag("--deg", o->deg, "Printed angles in degrees (default radians)");
      // The old --units deg|rad is refused with the new form (docs/cli.md).
      app.add_option_function<std::string>("--units",
                                           [](const std::string& value) {
                                             if (armcal::cli::renamedOptionError().empty())
                                               armcal::cli::renamedOptionError() = unitsRefusal(value);
                                           })
          ->group("");
      return [o]() { return run(*o); };
    },
    62);

}  // namespace
