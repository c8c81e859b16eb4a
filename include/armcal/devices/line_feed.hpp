// armcal/devices/line_feed.hpp — joint readings as lines of text, from any other controller.
//
// A line feed lets a ROS node, a UR RTDE script, a PLC bridge or a log file feed armcal without
// armcal linking them. Format (`armcal.joint_feed`, docs/formats/joint_feed.md): one reading per
// line,
//
//   # format: armcal.joint_feed 1   ← optional header comment: format and version
//   # units: deg            ← header comment declaring the joint units (deg or rad), or ?units=
//   # joints: 5             ← optional header comment: the number of joints, checked
//   0.000  10.5 -20.25 90 0.5 0
//   0.050  10.6 -20.20 90 0.5 0
//
// i.e. the time `t` [s] then one value per joint of the map, in the robot model's convention,
// separated by spaces, tabs or commas. `#` starts a comment line; blank lines are skipped. Lines
// must end with a newline; `t` must not decrease.
//
// Specs (openJointSource): `lines:-` standard input, `lines:FILE`, `lines:tcp://127.0.0.1:PORT`
// (armcal connects as a TCP client to the program that serves the lines; the host is a numeric
// IPv4 address or `localhost`). Options after `?`: `units=deg|rad`; `mode=next|latest`
// (next: every line in turn — the default for files; latest: the newest complete line available,
// waiting for one when none is — the default for stdin and TCP, so a fast feed never lags);
// `timeout_ms` (how long read() waits for a line; default 5000, 0 = forever).
//
// A malformed line is an InputError naming the feed, the line number and what was expected
// ("lines:run.txt: line 7: expected 6 numbers (t and 5 joints), got 5"). When the feed ends,
// read() throws JointFeedEnded; a read that times out or a connection that fails is a DeviceError.
#pragma once

#include <memory>
#include <string>

#include "armcal/core/error.hpp"
#include "armcal/devices/joint_map.hpp"
#include "armcal/devices/joint_source.hpp"

namespace armcal {

/// The feed ended (end of file, the writer closed stdin or the connection).
class JointFeedEnded : public DeviceError {
 public:
  explicit JointFeedEnded(const std::string& message) : DeviceError(message) {}
};

/// Opens a line feed; `rest` is the spec after "lines:" (e.g. "-", "run.txt?units=deg",
/// "tcp://127.0.0.1:5005"), `spec` the whole spec for messages. The map gives the joint count,
/// the names and the limits. Throws InputError for a bad spec, DeviceError when it cannot open.
std::unique_ptr<JointSource> openLineFeed(const std::string& rest, const std::string& spec, const JointMap& map,
                                          const JointSourceOptions& options = {});

}  // namespace armcal
