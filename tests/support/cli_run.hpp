// Runs the built `armcal` executable as a user would and captures what it printed.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace armcal::test {

/// Exit code and combined stdout + stderr of one `armcal` invocation.
struct CliRun {
  int code = -1;
  std::string output;
};

/// Runs `ARMCAL_EXE args` through the shell (stderr merged into stdout), after `shell_prefix`
/// (e.g. "ulimit -f 8;" to make writes beyond 4 KiB fail as on a full disk).
inline CliRun runArmcalCli(const std::string& args, const std::string& shell_prefix = "") {
  const std::string cmd = shell_prefix + std::string(ARMCAL_EXE) + " " + args + " 2>&1";
  CliRun r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace armcal::test
