#include "armcal/devices/line_feed.hpp"
#include "armcal/core/units.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <optional>
#include <sstream>

#include "spec_query.hpp"

namespace armcal {
namespace {

using Clock = std::chrono::steady_clock;
using armcal::units::kRadPerDeg;
constexpr std::size_t kMaxLine = 64 * 1024;

enum class Units { kUndeclared, kRadPerDeg, kRad };

// Reads lines from a file descriptor with timeouts (poll), keeping partial lines buffered.
class LineReader {
 public:
  LineReader(int fd, bool owned, std::string what, std::function<bool()> cancelled)
      : fd_(fd), owned_(owned), what_(std::move(what)), cancelled_(std::move(cancelled)) {}
  ~LineReader() {
    if (owned_ && fd_ >= 0) ::close(fd_);
  }
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  // The next complete line; nullopt at the end of the input. `wait` false: only what is already
  // there (returns nullopt with `would_block` set when no complete line is buffered).
  std::optional<std::string> next(int timeout_ms, bool wait, bool& would_block) {
    would_block = false;
    const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
    for (;;) {
      const auto nl = buffer_.find('\n');
      if (nl != std::string::npos) {
        std::string line = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        return line;
      }
      if (eof_) {
        if (!buffer_.empty())
          throw InputError(what_ + ": line " + std::to_string(lines_ + 1) +
                           ": the last line has no newline (incomplete)");
        return std::nullopt;
      }
      if (buffer_.size() > kMaxLine)
        throw InputError(what_ + ": line " + std::to_string(lines_ + 1) + ": longer than 64 KiB");
      int ms = 0;
      if (wait) {
        ms = -1;
        if (timeout_ms > 0) {
          const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
          if (left <= 0)
            throw DeviceError(what_ + ": no complete line within " + std::to_string(timeout_ms) + " ms (after line " +
                              std::to_string(lines_) + ")");
          ms = static_cast<int>(left);
        }
      }
      if (cancelled_ && (ms < 0 || ms > 100)) ms = 100;  // look at the cancel flag regularly
      pollfd p{fd_, POLLIN, 0};
      const int r = ::poll(&p, 1, ms);
      if (cancelled_ && cancelled_()) throw JointSourceCancelled(what_ + ": cancelled while waiting for a line");
      if (r < 0 && errno == EINTR) continue;
      if (r < 0) throw DeviceError(what_ + ": poll failed: " + std::strerror(errno));
      if (r == 0) {
        if (!wait) {
          would_block = true;
          return std::nullopt;
        }
        continue;
      }
      char buf[4096];
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
      if (n < 0) throw DeviceError(what_ + ": read failed: " + std::strerror(errno));
      if (n == 0) eof_ = true;
      buffer_.append(buf, static_cast<std::size_t>(n > 0 ? n : 0));
    }
  }
  std::size_t& lineCount() { return lines_; }

 private:
  int fd_;
  bool owned_;
  std::string what_;
  std::function<bool()> cancelled_;
  std::string buffer_;
  bool eof_ = false;
  std::size_t lines_ = 0;
};

int connectTcp(const std::string& target, const std::string& spec, int timeout_ms) {
  // target: tcp://HOST:PORT
  const std::string hp = target.substr(6);
  const auto colon = hp.rfind(':');
  if (colon == std::string::npos || colon == 0)
    throw InputError("joint source '" + spec + "': expected tcp://HOST:PORT, e.g. lines:tcp://127.0.0.1:5005");
  std::string host = hp.substr(0, colon);
  const std::string port_s = hp.substr(colon + 1);
  char* end = nullptr;
  const long port = std::strtol(port_s.c_str(), &end, 10);
  if (port_s.empty() || *end != '\0' || port < 1 || port > 65535)
    throw InputError("joint source '" + spec + "': port '" + port_s + "': expected 1..65535");
  if (host == "localhost") host = "127.0.0.1";
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::inet_pton(AF_INET, host.c_str(), &addr.sin_addr) != 1)
    throw InputError("joint source '" + spec + "': host '" + host + "': expected a numeric IPv4 address or localhost");
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) throw DeviceError(spec + ": socket failed: " + std::strerror(errno));
  int rc = ::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  if (rc != 0 && errno == EINPROGRESS) {
    pollfd p{fd, POLLOUT, 0};
    rc = ::poll(&p, 1, timeout_ms > 0 ? timeout_ms : 5000);
    int err = 0;
    socklen_t len = sizeof err;
    ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
    if (rc == 1 && err == 0)
      rc = 0;
    else {
      errno = rc == 0 ? ETIMEDOUT : err;
      rc = -1;
    }
  }
  if (rc != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    throw DeviceError(spec + ": cannot connect to " + host + ":" + std::to_string(port) + ": " + why +
                      " (armcal connects as a client: the program feeding the lines must listen on that port)");
  }
  return fd;
}

class LineFeedSource final : public JointSource {
 public:
  LineFeedSource(const std::string& rest, const std::string& spec, const JointMap& map,
                 const JointSourceOptions& options)
      : spec_(spec), map_(map), options_(options) {
    const detail::SpecQuery q = detail::splitSpecQuery(rest, spec);
    detail::specCheckKeys(q, "units,mode,timeout_ms", spec);
    if (q.target.empty())
      throw InputError("joint source '" + spec + "': expected lines:-, lines:FILE or lines:tcp://127.0.0.1:PORT");
    if (q.options.count("units")) units_ = parseUnits(q.options.at("units"), "option 'units'");
    timeout_ms_ = detail::specInt(q, "timeout_ms", 5000, 0, 86400000, spec);
    const bool is_tcp = q.target.rfind("tcp://", 0) == 0;
    const bool is_file = !is_tcp && q.target != "-";
    latest_ = !is_file;
    if (q.options.count("mode")) {
      const std::string m = q.options.at("mode");
      if (m != "next" && m != "latest")
        throw InputError("joint source '" + spec + "': option 'mode': expected next or latest, got '" + m + "'");
      latest_ = m == "latest";
    }
    int fd = 0;
    bool owned = true;
    if (is_tcp) {
      fd = connectTcp(q.target, spec, timeout_ms_);
      kind_ = "TCP " + q.target.substr(6);
    } else if (q.target == "-") {
      fd = 0;
      owned = false;
      kind_ = "standard input";
    } else {
      fd = ::open(q.target.c_str(), O_RDONLY | O_CLOEXEC);
      if (fd < 0) throw InputError(spec + ": cannot open '" + q.target + "': " + std::strerror(errno));
      kind_ = "file " + q.target;
    }
    name_ = "lines:" + q.target;
    reader_ = std::make_unique<LineReader>(fd, owned, name_, options.cancelled);
  }

  JointReading read() override {
    bool would_block = false;
    std::optional<JointReading> last;
    for (;;) {
      auto line = reader_->next(timeout_ms_, !last, would_block);
      if (!line) {
        if (last) return finish(std::move(*last));
        throw JointFeedEnded(where() + ": the feed ended after line " + std::to_string(reader_->lineCount()) +
                             " (expected readings of " + std::to_string(map_.size()) + " joints)");
      }
      ++reader_->lineCount();
      if (auto r = parse(*line)) {
        if (!latest_) return finish(std::move(*r));
        last = std::move(r);
      }
    }
  }
  std::size_t jointCount() const override { return map_.size(); }
  std::string description() const override {
    return "line feed from " + kind_ + " (" + std::to_string(map_.size()) + " joints, " +
           (units_ == Units::kRadPerDeg ? "deg"
            : units_ == Units::kRad     ? "rad"
                                        : "units from the header") +
           ", " + (latest_ ? "newest line" : "every line") + ")";
  }

 private:
  std::string where() const { return name_; }
  std::string at() const { return where() + ": line " + std::to_string(reader_->lineCount()); }

  Units parseUnits(const std::string& u, const std::string& what) const {
    if (u == "deg") return Units::kRadPerDeg;
    if (u == "rad") return Units::kRad;
    throw InputError(where() + ": " + what + ": expected deg or rad, got '" + u + "'");
  }

  void header(const std::string& body) {
    const auto colon = body.find(':');
    if (colon == std::string::npos) return;
    std::string key = body.substr(0, colon), value = body.substr(colon + 1);
    auto trim = [](std::string& s) {
      s.erase(0, s.find_first_not_of(" \t"));
      s.erase(s.find_last_not_of(" \t") + 1);
    };
    trim(key);
    trim(value);
    if (key == "units") {
      const Units u = parseUnits(value, "line " + std::to_string(reader_->lineCount()) + ": header 'units'");
      if (units_ != Units::kUndeclared && u != units_)
        throw InputError(at() + ": the header declares units " + value + " but the feed's units are already " +
                         (units_ == Units::kRadPerDeg ? "deg" : "rad"));
      units_ = u;
    } else if (key == "format") {
      if (value != "armcal.joint_feed" && value != "armcal.joint_feed 1")
        throw InputError(at() + ": header 'format': expected 'armcal.joint_feed 1', got '" + value + "'");
    } else if (key == "joints") {
      if (value != std::to_string(map_.size()))
        throw InputError(at() + ": the header declares " + value + " joints, the joint map has " +
                         std::to_string(map_.size()));
    }
  }

  std::optional<JointReading> parse(std::string line) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos) return std::nullopt;
    if (line[first] == '#') {
      header(line.substr(first + 1));
      return std::nullopt;
    }
    for (char& c : line)
      if (c == ',') c = ' ';
    std::istringstream in(line);
    std::vector<double> v;
    std::string tok;
    while (in >> tok) {
      char* end = nullptr;
      const double x = std::strtod(tok.c_str(), &end);
      if (*end != '\0' || !std::isfinite(x))
        throw InputError(at() + ": value " + std::to_string(v.size() + 1) + " '" + tok + "' is not a finite number");
      v.push_back(x);
    }
    if (v.size() != map_.size() + 1)
      throw InputError(at() + ": expected " + std::to_string(map_.size() + 1) + " numbers (t and " +
                       std::to_string(map_.size()) + " joints), got " + std::to_string(v.size()));
    if (units_ == Units::kUndeclared)
      throw InputError(at() +
                       ": the joint units are not declared: add a '# units: deg' (or rad) line before the "
                       "readings, or the option ?units=deg");
    if (have_t_ && v[0] < last_t_)
      throw InputError(at() + ": time " + std::to_string(v[0]) +
                       " s goes backwards (previous reading at t = " + std::to_string(last_t_) + " s)");
    have_t_ = true;
    last_t_ = v[0];
    JointReading r;
    r.timestamp_s = v[0];
    r.q.resize(static_cast<Eigen::Index>(map_.size()));
    const double scale = units_ == Units::kRadPerDeg ? kRadPerDeg : 1.0;
    for (std::size_t j = 0; j < map_.size(); ++j) r.q[static_cast<Eigen::Index>(j)] = v[j + 1] * scale;
    line_of_reading_ = reader_->lineCount();
    return r;
  }

  JointReading finish(JointReading r) const {
    for (std::size_t j = 0; j < map_.size(); ++j) {
      const auto& e = map_.joints[j];
      const double q = r.q[static_cast<Eigen::Index>(j)];
      if (q < e.q_min || q > e.q_max) {
        std::ostringstream os;
        os.setf(std::ios::fixed);
        os.precision(2);
        os << where() << ": line " << line_of_reading_ << ": joint " << j + 1 << " '" << e.name << "' at "
           << q / kRadPerDeg << "° is outside the joint limits [" << e.q_min / kRadPerDeg << "°, "
           << e.q_max / kRadPerDeg << "°]";
        r.faults.push_back(os.str());
      }
    }
    if (!r.faults.empty() && options_.faults == FaultPolicy::kThrow) {
      std::string msg;
      for (const auto& f : r.faults) msg += (msg.empty() ? "" : "; ") + f;
      throw DeviceError(msg);
    }
    return r;
  }

  std::string spec_;
  std::string name_;  // "lines:" + target, without the options
  JointMap map_;
  JointSourceOptions options_;
  Units units_ = Units::kUndeclared;
  int timeout_ms_ = 5000;
  bool latest_ = false;
  std::string kind_;
  std::unique_ptr<LineReader> reader_;
  bool have_t_ = false;
  double last_t_ = 0;
  std::size_t line_of_reading_ = 0;
};

}  // namespace

std::unique_ptr<JointSource> openLineFeed(const std::string& rest, const std::string& spec, const JointMap& map,
                                          const JointSourceOptions& options) {
  if (map.size() == 0) throw InputError(spec + ": the joint map has no joints");
  return std::make_unique<LineFeedSource>(rest, spec, map, options);
}

}  // namespace armcal
