#include "armcal/estimation/line_log.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "armcal/core/error.hpp"

namespace armcal {

LineLog::LineLog(const std::filesystem::path& path, Overwrite policy) : path_(path) {
  checkWritable(path, policy);
  const int flags = O_WRONLY | O_CREAT | O_CLOEXEC | (policy == Overwrite::kAllow ? O_TRUNC : O_EXCL);
  fd_ = ::open(path.c_str(), flags, 0644);
  if (fd_ < 0) {
    const int err = errno;
    if (err == EEXIST) throw InputError(path.string() + ": exists already (use --force to overwrite)");
    throw InputError(path.string() + ": cannot be created: " + std::strerror(err));
  }
}

LineLog::~LineLog() {
  if (fd_ >= 0) ::close(fd_);
}

void LineLog::writeLine(const std::string& line) {
  std::string buf = line;
  buf += '\n';
  std::size_t done = 0;
  while (done < buf.size()) {
    const ssize_t w = ::write(fd_, buf.data() + done, buf.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      throw InputError(path_.string() + ": write failed: " + std::strerror(errno));
    }
    done += static_cast<std::size_t>(w);
  }
  ++lines_;
}

}  // namespace armcal
