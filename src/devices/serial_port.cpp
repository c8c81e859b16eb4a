#include "armcal/devices/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <utility>

#include "armcal/core/error.hpp"

namespace armcal {
namespace {

constexpr int kMinBaud = 1200;
constexpr int kMaxBaud = 4500000;

std::string sysError(const std::string& path, const std::string& what) {
  return path + ": " + what + ": " + std::strerror(errno);
}

void checkBaud(const std::string& path, int baud) {
  if (baud < kMinBaud || baud > kMaxBaud)
    throw InputError(path + ": baud rate " + std::to_string(baud) + " is outside " + std::to_string(kMinBaud) + "–" +
                     std::to_string(kMaxBaud));
}

// Raw 8N1, no flow control, reads return at once (VMIN = VTIME = 0; waiting is done with poll).
void makeRaw(int fd, const std::string& path) {
  termios tio{};
  if (tcgetattr(fd, &tio) != 0) throw DeviceError(sysError(path, "not a serial port (tcgetattr)"));
  cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (tcsetattr(fd, TCSANOW, &tio) != 0) throw DeviceError(sysError(path, "cannot set raw mode"));
}

}  // namespace

SerialPort::SerialPort(const std::string& path, int baud) : path_(path) {
  checkBaud(path, baud);
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw DeviceError(sysError(path, "cannot open"));
  try {
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0)
      throw DeviceError(sysError(path, "the port is already open (by another joint source or program; flock)"));
    makeRaw(fd_, path);
    setBaud(baud);
    discardInput();
  } catch (...) {
    close();
    throw;
  }
}

SerialPort::~SerialPort() { close(); }

SerialPort::SerialPort(SerialPort&& other) noexcept
    : path_(std::move(other.path_)), fd_(std::exchange(other.fd_, -1)), baud_(other.baud_) {}

SerialPort& SerialPort::operator=(SerialPort&& other) noexcept {
  if (this != &other) {
    close();
    path_ = std::move(other.path_);
    fd_ = std::exchange(other.fd_, -1);
    baud_ = other.baud_;
  }
  return *this;
}

void SerialPort::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void SerialPort::setBaud(int baud) {
  checkBaud(path_, baud);
  if (!setTtyBaud(fd_, baud)) throw DeviceError(sysError(path_, "cannot set " + std::to_string(baud) + " baud"));
  baud_ = baud;
}

void SerialPort::write(const std::uint8_t* data, std::size_t n) {
  std::size_t done = 0;
  while (done < n) {
    const ssize_t k = ::write(fd_, data + done, n - done);
    if (k > 0) {
      done += static_cast<std::size_t>(k);
      continue;
    }
    if (k < 0 && errno == EINTR) continue;
    if (k < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      pollfd p{fd_, POLLOUT, 0};
      if (::poll(&p, 1, 1000) <= 0) throw DeviceError(path_ + ": write timed out (1 s)");
      continue;
    }
    throw DeviceError(sysError(path_, "write failed"));
  }
  if (::tcdrain(fd_) != 0 && errno != EINTR) throw DeviceError(sysError(path_, "tcdrain failed"));
}

std::size_t SerialPort::readSome(std::uint8_t* data, std::size_t n, Clock::time_point deadline) {
  for (;;) {
    const ssize_t k = ::read(fd_, data, n);
    if (k > 0) return static_cast<std::size_t>(k);
    if (k < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)
      throw DeviceError(sysError(path_, "read failed"));
    const auto now = Clock::now();
    if (now >= deadline) return 0;
    const auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline - now);
    pollfd p{fd_, POLLIN, 0};
    const int ms = static_cast<int>((left.count() + 999) / 1000);
    const int r = ::poll(&p, 1, ms);
    if (r < 0 && errno != EINTR) throw DeviceError(sysError(path_, "poll failed"));
    if (r > 0 && (p.revents & (POLLERR | POLLNVAL)))
      throw DeviceError(path_ + ": the port reported an error (adapter unplugged?)");
    if (r > 0 && (p.revents & POLLHUP) && !(p.revents & POLLIN))
      throw DeviceError(path_ + ": the other end hung up (adapter unplugged?)");
  }
}

void SerialPort::discardInput() { ::tcflush(fd_, TCIFLUSH); }

SerialPort::Clock::duration SerialPort::transmitTime(std::size_t n) const {
  return std::chrono::microseconds(static_cast<long long>(n) * 10 * 1000000LL / baud_);
}

}  // namespace armcal
