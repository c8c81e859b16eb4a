#include "stderr_filter.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <iostream>

namespace armcal::cli {

namespace {
bool startsWith(const std::string& s, const std::string& p) { return s.compare(0, p.size(), p) == 0; }

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\r')) s.pop_back();
  std::size_t b = 0;
  while (b < s.size() && s[b] == ' ') ++b;
  return s.substr(b);
}

// "[ WARN:0@0.012] global /build/.../cap_gstreamer.cpp (1127) open OpenCV | GStreamer warning: x"
// -> "GStreamer warning: x" (what follows the "(line) function" part).
std::string openCvLogMessage(const std::string& line) {
  std::size_t p = line.find("] ");
  if (p == std::string::npos) return line;
  std::size_t q = line.find(") ", p);
  if (q == std::string::npos) return line.substr(p + 2);
  std::size_t r = line.find(' ', q + 2);  // skip the function name
  std::string msg = r == std::string::npos ? line.substr(q + 2) : line.substr(r + 1);
  if (startsWith(msg, "OpenCV | ")) msg = msg.substr(9);
  return trimmed(msg);
}

void writeAll(int fd, const std::string& s) {
  std::size_t done = 0;
  while (done < s.size()) {
    const ssize_t w = ::write(fd, s.data() + done, s.size() - done);
    if (w <= 0) return;
    done += static_cast<std::size_t>(w);
  }
}

[[noreturn]] void forward(int in, int out, const std::string& prefix) {
  std::string pending;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(in, buf, sizeof buf);
    if (n <= 0) break;
    pending.append(buf, static_cast<std::size_t>(n));
    std::size_t nl;
    while ((nl = pending.find('\n')) != std::string::npos) {
      writeAll(out, translateStderrLine(prefix, pending.substr(0, nl)) + "\n");
      pending.erase(0, nl + 1);
    }
    if (!pending.empty() && pending[0] == '\r') {  // a progress line on a terminal: show it now
      writeAll(out, pending);
      pending.clear();
    }
  }
  if (!pending.empty()) writeAll(out, translateStderrLine(prefix, pending));
  ::_exit(0);
}
}  // namespace

std::string translateStderrLine(const std::string& prefix, const std::string& line) {
  const std::string w = prefix + ": warning: ";
  if (startsWith(line, "libpng warning: ")) return w + "PNG decoder: " + trimmed(line.substr(16));
  if (startsWith(line, "libpng error: ")) return w + "PNG decoder error: " + trimmed(line.substr(14));
  if (startsWith(line, "Corrupt JPEG data: "))
    return w + "JPEG decoder: the image is damaged (" + trimmed(line.substr(19)) + "); it was used as decoded";
  if (startsWith(line, "Premature end of JPEG file"))
    return w + "JPEG decoder: the file ends early (truncated); the missing part is grey";
  if (startsWith(line, "TIFF")) return w + "TIFF decoder: " + trimmed(line);
  if (startsWith(line, "[ WARN:") || startsWith(line, "[ERROR:") || startsWith(line, "[ INFO:"))
    return w + "video/image back-end: " + openCvLogMessage(line);
  if (startsWith(line, "(") &&
      (line.find("GStreamer-") != std::string::npos || line.find("GLib") != std::string::npos)) {
    const std::size_t p = line.find("**: ");
    std::string msg = p == std::string::npos ? line : line.substr(p + 4);
    // GLib puts a time stamp "12:00:00.000: " before the message.
    if (msg.size() > 14 && msg[2] == ':' && msg[5] == ':' && msg.find(": ") != std::string::npos)
      msg = msg.substr(msg.find(": ") + 2);
    return w + "GStreamer: " + trimmed(msg);
  }
  return line;
}

StderrFilter::StderrFilter(const std::string& prefix) {
  int fds[2];
  if (::pipe(fds) != 0) return;  // no filter; stderr stays as it is
  std::cerr.flush();
  std::fflush(stderr);
  saved_ = ::dup(STDERR_FILENO);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    ::close(saved_);
    saved_ = -1;
    return;
  }
  if (pid == 0) {
    // Ctrl-C reaches the whole process group: the forwarder outlives armcal's clean stop (EOF ends it).
    std::signal(SIGINT, SIG_IGN);
    std::signal(SIGTERM, SIG_IGN);
    ::close(fds[1]);
    forward(fds[0], saved_, prefix);
  }
  child_ = pid;
  ::close(fds[0]);
  ::dup2(fds[1], STDERR_FILENO);
  ::close(fds[1]);
}

StderrFilter::~StderrFilter() {
  if (child_ < 0) return;
  std::cerr.flush();
  std::fflush(stderr);
  ::dup2(saved_, STDERR_FILENO);  // closes the pipe's last write end: the forwarder sees EOF
  ::close(saved_);
  int status = 0;
  ::waitpid(child_, &status, 0);
}

}  // namespace armcal::cli
