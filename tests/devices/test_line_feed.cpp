// Line feeds from a file, a pipe (through standard input) and a TCP socket on 127.0.0.1 that the
// test opens and closes itself; malformed lines name the line number.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <thread>

#include "armcal/core/error.hpp"
#include "armcal/core/units.hpp"
#include "armcal/devices/joint_map.hpp"
#include "armcal/devices/joint_source.hpp"
#include "armcal/devices/line_feed.hpp"
#include "support/test_support.hpp"

namespace {

using namespace armcal;
using armcal::units::kRadPerDeg;

std::string writeFeed(const std::string& name, const std::string& text) {
  const auto dir = test::scratchDir(name);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(LineFeed, FileInDegreesLineByLine) {
  const std::string path = writeFeed("deg.txt",
                                     "# format: armcal.joint_feed 1\n# units: deg\n# joints: 3\n\n0.0 10 -20 30\n0.05, "
                                     "11, -21, 31\r\n# note\n0.1\t12\t-22\t32\n");
  auto src = openJointSource("lines:" + path, plainJointMap(3));
  EXPECT_NE(src->description().find("every line"), std::string::npos);
  const JointReading a = src->read();
  EXPECT_DOUBLE_EQ(a.timestamp_s, 0.0);
  EXPECT_NEAR(a.q[1], -20 * kRadPerDeg, 1e-15);
  EXPECT_FALSE(a.moving);
  EXPECT_NEAR(src->read().q[2], 31 * kRadPerDeg, 1e-15);
  const JointReading c = src->read();
  EXPECT_DOUBLE_EQ(c.timestamp_s, 0.1);
  EXPECT_NEAR(c.q[0], 12 * kRadPerDeg, 1e-15);
  EXPECT_THROW(src->read(), JointFeedEnded);
}

TEST(LineFeed, UnitsFromTheOptionAndConflicts) {
  const std::string rad = writeFeed("rad.txt", "0 0.5 -0.25\n");
  EXPECT_DOUBLE_EQ(openJointSource("lines:" + rad + "?units=rad", plainJointMap(2))->read().q[0], 0.5);
  EXPECT_NE(errorOf([&] { openJointSource("lines:" + rad, plainJointMap(2))->read(); }).find("units are not declared"),
            std::string::npos);
  const std::string hdr = writeFeed("hdr.txt", "# units: rad\n0 1 2\n");
  EXPECT_NE(errorOf([&] {
              openJointSource("lines:" + hdr + "?units=deg", plainJointMap(2))->read();
            }).find("line 1: the header declares units rad"),
            std::string::npos);
  EXPECT_NE(
      errorOf([&] { openJointSource("lines:" + hdr + "?units=grad", plainJointMap(2)); }).find("expected deg or rad"),
      std::string::npos);
}

TEST(LineFeed, MalformedLinesNameTheLine) {
  const JointMap m = plainJointMap(2);
  auto err = [&](const std::string& text) {
    const std::string p = writeFeed("bad.txt", text);
    return errorOf([&] {
      auto s = openJointSource("lines:" + p + "?units=deg", m);
      for (;;) s->read();
    });
  };
  EXPECT_NE(err("0 1 2\n0.1 1\n").find("bad.txt: line 2: expected 3 numbers (t and 2 joints), got 2"),
            std::string::npos);
  EXPECT_NE(err("0 1 2\n\n0.1 1 x2\n").find("line 3: value 3 'x2' is not a finite number"), std::string::npos);
  EXPECT_NE(err("0 1 nan\n").find("line 1: value 3 'nan'"), std::string::npos);
  EXPECT_NE(err("1 1 2\n0.5 1 2\n").find("line 2: time 0.500000 s goes backwards"), std::string::npos);
  EXPECT_NE(err("0 1 2\n0.1 1 2").find("line 2: the last line has no newline"), std::string::npos);
  EXPECT_NE(err("# joints: 4\n0 1 2\n").find("line 1: the header declares 4 joints, the joint map has 2"),
            std::string::npos);
  EXPECT_NE(err("0 1 2\n").find("ended after line 1"), std::string::npos);
  EXPECT_NE(err("# format: armcal.joint_feed 2\n").find("line 1: header 'format': expected 'armcal.joint_feed 1'"),
            std::string::npos);
}

TEST(LineFeed, LimitsAreFaults) {
  JointMap m = plainJointMap(1);
  m.setLimits({-10 * kRadPerDeg}, {10 * kRadPerDeg}, "robot");
  const std::string p = writeFeed("lim.txt", "0 5\n1 20\n");
  auto src = openJointSource("lines:" + p + "?units=deg", m);
  EXPECT_TRUE(src->read().faults.empty());
  EXPECT_NE(errorOf([&] {
              src->read();
            }).find("line 2: joint 1 'q1' at 20.00° is outside the joint limits [-10.00°, 10.00°]"),
            std::string::npos);
  JointSourceOptions report;
  report.faults = FaultPolicy::kReport;
  auto live = openJointSource("lines:" + p + "?units=deg", m, report);
  live->read();
  EXPECT_EQ(live->read().faults.size(), 1u);
}

// Standard input replaced by a pipe for the test, restored afterwards.
class StdinPipe {
 public:
  StdinPipe() {
    saved_ = ::dup(0);
    int fds[2];
    EXPECT_EQ(::pipe(fds), 0);
    ::dup2(fds[0], 0);
    ::close(fds[0]);
    write_ = fds[1];
  }
  ~StdinPipe() {
    closeWriter();
    ::dup2(saved_, 0);
    ::close(saved_);
  }
  void write(const std::string& s) { ASSERT_EQ(::write(write_, s.data(), s.size()), static_cast<ssize_t>(s.size())); }
  void closeWriter() {
    if (write_ >= 0) ::close(write_);
    write_ = -1;
  }

 private:
  int saved_ = -1;
  int write_ = -1;
};

TEST(LineFeed, PipeOnStandardInputGivesTheNewestLine) {
  StdinPipe pipe;
  auto src = openJointSource("lines:-?units=rad&timeout_ms=2000", plainJointMap(2));
  EXPECT_NE(src->description().find("standard input"), std::string::npos);
  pipe.write("0 0.1 0.2\n1 1.1 1.2\n2 2.1 2.2\n3 3.1");  // the last line is not complete yet
  const JointReading r = src->read();                    // newest complete line: t = 2
  EXPECT_DOUBLE_EQ(r.timestamp_s, 2.0);
  EXPECT_DOUBLE_EQ(r.q[1], 2.2);
  std::thread later([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    pipe.write(" 3.2\n");
  });
  const JointReading r2 = src->read();  // waits for the line to complete
  later.join();
  EXPECT_DOUBLE_EQ(r2.timestamp_s, 3.0);
  EXPECT_DOUBLE_EQ(r2.q[1], 3.2);
  pipe.closeWriter();
  EXPECT_THROW(src->read(), JointFeedEnded);
}

TEST(LineFeed, WaitingCanBeCancelled) {
  StdinPipe pipe;
  JointSourceOptions o;
  std::atomic<bool> stop{false};
  o.cancelled = [&] { return stop.load(); };
  auto src = openJointSource("lines:-?units=rad&timeout_ms=0", plainJointMap(1), o);  // wait forever
  std::thread later([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    stop = true;
  });
  try {
    src->read();
    ADD_FAILURE() << "read() returned";
  } catch (const JointSourceCancelled& e) {
    EXPECT_EQ(e.code(), ExitCode::kInterrupted);
  }
  later.join();
}

TEST(LineFeed, PipeTimesOut) {
  StdinPipe pipe;
  auto src = openJointSource("lines:-?units=rad&timeout_ms=50", plainJointMap(1));
  EXPECT_NE(errorOf([&] { src->read(); }).find("no complete line within 50 ms"), std::string::npos);
}

// A TCP server on 127.0.0.1 (ephemeral port) that sends `text` to the first client, then closes.
class LocalServer {
 public:
  explicit LocalServer(std::string text) : text_(std::move(text)) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    EXPECT_EQ(::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    EXPECT_EQ(::listen(fd_, 1), 0);
    socklen_t len = sizeof a;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] {
      const int c = ::accept(fd_, nullptr, nullptr);
      if (c < 0) return;
      (void)!::write(c, text_.data(), text_.size());
      ::close(c);
    });
  }
  ~LocalServer() {
    ::shutdown(fd_, SHUT_RDWR);
    ::close(fd_);
    if (thread_.joinable()) thread_.join();
  }
  int port() const { return port_; }

 private:
  std::string text_;
  int fd_ = -1;
  int port_ = 0;
  std::thread thread_;
};

TEST(LineFeed, TcpClientOnLoopback) {
  LocalServer server("# units: deg\n0 1 2\n0.5 3 4\n");
  auto src = openJointSource("lines:tcp://127.0.0.1:" + std::to_string(server.port()) + "?mode=next", plainJointMap(2));
  EXPECT_NE(src->description().find("TCP 127.0.0.1:"), std::string::npos);
  EXPECT_NEAR(src->read().q[1], 2 * kRadPerDeg, 1e-15);
  const JointReading r = src->read();
  EXPECT_DOUBLE_EQ(r.timestamp_s, 0.5);
  EXPECT_NEAR(r.q[0], 3 * kRadPerDeg, 1e-15);
  EXPECT_THROW(src->read(), JointFeedEnded);
}

TEST(LineFeed, TcpErrors) {
  int port = 0;
  {
    LocalServer server("");
    port = server.port();
  }  // closed: nobody listens there now
  const std::string e =
      errorOf([&] { openJointSource("lines:tcp://127.0.0.1:" + std::to_string(port), plainJointMap(1)); });
  EXPECT_NE(e.find("cannot connect to 127.0.0.1:" + std::to_string(port)), std::string::npos) << e;
  EXPECT_NE(e.find("must listen on that port"), std::string::npos) << e;
  EXPECT_NE(errorOf([&] { openJointSource("lines:tcp://robot.local:5005", plainJointMap(1)); }).find("numeric IPv4"),
            std::string::npos);
  EXPECT_NE(
      errorOf([&] { openJointSource("lines:tcp://127.0.0.1:99999", plainJointMap(1)); }).find("expected 1..65535"),
      std::string::npos);
  EXPECT_NE(errorOf([&] { openJointSource("lines:/nonexistent/feed.txt", plainJointMap(1)); }).find("cannot open"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { openJointSource("lines:x.txt?mode=fast", plainJointMap(1)); }).find("option 'mode'"),
            std::string::npos);
}

}  // namespace
