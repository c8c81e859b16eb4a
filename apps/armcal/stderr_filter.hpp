// Turns what OpenCV's image codecs and video back-ends print on stderr into armcal warnings.
//
// libpng ("libpng warning: iCCP: ..."), libjpeg ("Corrupt JPEG data: 3 extraneous bytes ..."),
// libtiff, GStreamer/GLib ("(armcal:123): GStreamer-WARNING **: ...") and OpenCV's own log
// ("[ WARN:0@0.1] global cap_gstreamer.cpp (1127) open ...") write straight to file descriptor 2;
// none of them has a hook OpenCV 4.6 exposes. StderrFilter points fd 2 at a pipe read by a small
// forked process that copies every line to the real stderr, rewriting those lines as
// "<prefix>: warning: <decoder>: <message>". A separate process (not a thread) so that whatever a
// crashing armcal printed last — a sanitizer report, an abort message — still reaches the user.
// Progress lines ("\r...") are passed through at once.
#pragma once

#include <sys/types.h>
#include <string>

namespace armcal::cli {

/// Rewrites one line printed by a codec or back-end; returns it unchanged when it is not one.
std::string translateStderrLine(const std::string& prefix, const std::string& line);

/// While alive, fd 2 goes through translateStderrLine (see the file comment).
class StderrFilter {
 public:
  explicit StderrFilter(const std::string& prefix);
  ~StderrFilter();  // restores fd 2 and waits until every line is out
  StderrFilter(const StderrFilter&) = delete;
  StderrFilter& operator=(const StderrFilter&) = delete;

 private:
  int saved_ = -1;
  pid_t child_ = -1;
};

}  // namespace armcal::cli
