// armcal — command-line entry point. Subcommands live in cmd_*.cpp (see command.hpp).
//
// main() owns three things no command has to think about:
//  - the output transaction: every command except `run` and `demo` (whose pipeline keeps its own
//    stage records) and `capture` / `sim-rig` (a dataset written one complete sample at a time,
//    resumable) writes inside one armcal::OutputSet, committed when the command returns and
//    rolled back when it throws (an interruption commits what was completed);
//  - signals: SIGINT and SIGTERM set the flag cli::interrupted() reports, long loops finish their
//    current frame or stage, outputs are written, and the exit code is 130 (SIGINT) or 143
//    (SIGTERM); a second signal at least one second after the first ends the process at once
//    (copies that arrive together — `timeout` and process-group kills deliver the same signal to
//    the process and to its group — count as one);
//  - `--json -`: the command's console output goes to stderr while it runs and stdout carries the
//    JSON document alone, printed when the outputs are committed (json_output.hpp); `--json`
//    without a FILE and the old names of renamed options (renamed_option.hpp) are refused, exit 2;
//  - the error translation: armcal errors print as "armcal <cmd>: error: <message>" with their exit
//    code; anything else is an internal error (exit 1) with the detail and a request to report it.
//    Lines that OpenCV's codecs and video back-ends print on stderr (libpng, libjpeg, GStreamer,
//    OpenCV's own log) are turned into armcal warnings (stderr_filter.hpp).
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <new>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "armcal/core/error.hpp"
#include "armcal/core/output_set.hpp"
#include "armcal/core/resource_limits.hpp"
#include "armcal/core/version.hpp"
#include "command.hpp"
#include "help_formatter.hpp"
#include "json_output.hpp"
#include "option_checks.hpp"
#include "renamed_option.hpp"
#include "stderr_filter.hpp"

namespace armcal::cli {

std::vector<CommandRegistration>& commands() {
  static std::vector<CommandRegistration> list;
  return list;
}

bool registerCommand(const std::string& name, const std::string& description, Setup setup, int order) {
  commands().push_back({name, description, std::move(setup), order});
  return true;
}

namespace {
std::atomic<int> g_signal{0};
std::atomic<long long> g_first_signal_ns{0};  // CLOCK_MONOTONIC time of the first signal
bool g_stderr_tty = false;
constexpr long long kSecondSignalAfterNs = 1'000'000'000;

long long monotonicNs() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);  // async-signal-safe
  return static_cast<long long>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void onSignal(int sig) {
  const long long now = monotonicNs();
  if (g_signal.load() == 0) {
    g_first_signal_ns = now;
    g_signal = sig;
    return;
  }
  if (now - g_first_signal_ns.load() < kSecondSignalAfterNs) return;  // a copy of the first
  // A second Ctrl-C / SIGTERM: end the process at once, with the status of that signal.
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  ::sigaction(sig, &dfl, nullptr);
  ::raise(sig);
}

void installSignalHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
}
}  // namespace

bool interrupted() { return g_signal.load() != 0; }

int interruptedExitCode() { return g_signal.load() == SIGTERM ? 143 : 130; }

namespace {
/// `what` (a file path, most often) cut at the front to `width` characters: "...images/s000.png".
std::string shortenedFront(const std::string& what, std::size_t width) {
  std::vector<std::size_t> starts;  // where each UTF-8 code point starts
  for (std::size_t i = 0; i < what.size(); ++i)
    if ((static_cast<unsigned char>(what[i]) & 0xC0) != 0x80) starts.push_back(i);
  if (starts.size() <= width || width <= 3) return what;
  return "..." + what.substr(starts[starts.size() - (width - 3)]);
}
}  // namespace

void printProgress(const std::string& task, std::size_t done, std::size_t total, const std::string& what_in) {
  static std::mutex mu;
  // The line fits the console's 120 columns (docs/cli.md): a long path loses its front.
  const std::size_t head = task.size() + 2 * std::to_string(total).size() + 5;  // "task [d/t] "
  const std::string what = shortenedFront(what_in, head < 100 ? 120 - head : 20);
  std::lock_guard<std::mutex> lock(mu);
  if (g_stderr_tty) {
    std::cerr << "\r\033[K" << task << " [" << done << "/" << total << "] " << what;
    if (done == total) std::cerr << "\n";
    std::cerr.flush();
  } else {
    const std::size_t step = std::max<std::size_t>(1, total / 10);
    if (done == total || done % step == 0) {
      std::cerr << task << " [" << done << "/" << total << "] " << what << "\n";
    }
  }
}

namespace {

const char* kReport =
    "this is a bug in armcal: please report it with the command line and, if you can, the input files";

int internalError(const std::string& name, const std::string& detail) {
  std::cerr << "armcal " << name << ": internal error: " << detail << "\n  (" << kReport << ")\n";
  return static_cast<int>(ExitCode::kFailure);
}

/// With `--json -`: std::cout (the console tables) goes to stderr while the command runs; publish()
/// restores it and prints the JSON document kept by writeJsonOutput, alone, on stdout.
class StdoutForJson {
 public:
  explicit StdoutForJson(bool on) : saved_(on ? std::cout.rdbuf(std::cerr.rdbuf()) : nullptr) {}
  ~StdoutForJson() { release(); }
  StdoutForJson(const StdoutForJson&) = delete;
  StdoutForJson& operator=(const StdoutForJson&) = delete;
  void publish() {
    release();
    std::cout << takeStdoutJson() << std::flush;
  }

 private:
  void release() {
    if (saved_) std::cout.rdbuf(saved_);
    saved_ = nullptr;
  }
  std::streambuf* saved_;
};

/// Runs one command and translates whatever it throws (see the file comment).
int runCommand(const std::string& name, const Runner& run, bool json_to_stdout) {
  try {
    StdoutForJson json_stdout(json_to_stdout);
    std::unique_ptr<OutputSet> outputs;
    // run/demo keep stage records of their own; capture/sim-rig write a resumable dataset sample by sample.
    static const char* const kStaged[] = {"run", "demo", "capture", "sim-rig"};
    if (std::none_of(std::begin(kStaged), std::end(kStaged), [&](const char* n) { return name == n; }))
      outputs = std::make_unique<OutputSet>();
    int code = 0;
    try {
      code = run();
    } catch (const Error& e) {
      if (e.code() != ExitCode::kInterrupted || !outputs) throw;
      outputs->commit();  // interrupted: what was completed is kept
      json_stdout.publish();
      throw;
    }
    if (outputs) outputs->commit();
    json_stdout.publish();
    if (interrupted() && (code == 0 || code == static_cast<int>(ExitCode::kInterrupted))) {
      return interruptedExitCode();
    }
    return code;
  } catch (const Error& e) {
    std::cerr << "armcal " << name << ": error: " << e.what() << "\n";
    if (e.code() == ExitCode::kInterrupted) return interruptedExitCode();
    return static_cast<int>(e.code());
  } catch (const std::filesystem::filesystem_error& e) {
    // The file system refused something (permissions, a vanished folder, a full disk): name the path.
    std::cerr << "armcal " << name << ": error: " << e.path1().string() << ": " << e.code().message()
              << (e.path2().empty() ? std::string() : " (with " + e.path2().string() + ")") << "\n";
    return static_cast<int>(ExitCode::kBadInput);
  } catch (const std::bad_alloc&) {
    std::cerr << "armcal " << name
              << ": error: out of memory: the job needs more memory than this machine has (an input or option "
                 "value far too large?)\n";
    return static_cast<int>(ExitCode::kFailure);
  } catch (const cv::Exception& e) {
    return internalError(name, "OpenCV " + e.func + ": " + e.err);
  } catch (const YAML::Exception& e) {
    return internalError(name, std::string("YAML: ") + e.what());
  } catch (const nlohmann::json::exception& e) {
    return internalError(name, std::string("JSON: ") + e.what());
  } catch (const std::exception& e) {
    return internalError(name, e.what());
  } catch (...) {
    return internalError(name, "unknown exception");
  }
}

/// Returns the registration named `word`, or nullptr.
const CommandRegistration* findCommand(const std::string& word) {
  for (const auto& r : commands())
    if (r.name == word) return &r;
  return nullptr;
}

/// Exit 2 with a clear message when the first word is not a command (CLI11 would only say "A
/// subcommand is required"); returns -1 when argv names a command or only options.
int checkCommandWord(int argc, char** argv) {
  if (argc < 2) return -1;
  const std::string word = argv[1];
  if (word.empty() || word[0] == '-' || findCommand(word)) return -1;
  std::cerr << "armcal: unknown command '" << word << "'. Commands:";
  for (const auto& r : commands()) std::cerr << " " << r.name;
  std::cerr << "\nRun 'armcal --help' for what each does.\n";
  return static_cast<int>(ExitCode::kBadInput);
}

}  // namespace
}  // namespace armcal::cli

int main(int argc, char** argv) {
  using namespace armcal::cli;
  installSignalHandlers();
  g_stderr_tty = ::isatty(STDERR_FILENO);
  cv::setNumThreads(0);  // armcal parallelises itself where it helps; keep OpenCV single-threaded.

  CLI::App app{
      "armcal — calibrate a camera, estimate camera poses from printed ArUco marker maps, and\n"
      "check and identify a robot arm's kinematics with a camera carried by the arm.\n\n"
      "Units: metres and radians inside and in files unless a file says otherwise; --deg flags\n"
      "accept degrees at the command line. Every command's --help is its manual.\n"
      "Exit codes: 0 ok, 1 internal failure, 2 bad input, 3 pattern/map not found,\n"
      "4 unreachable pose, 5 solver did not converge, 6 device failure, 7 implausible result,\n"
      "130 interrupted (SIGINT), 143 terminated (SIGTERM). Output rules: docs/cli.md."};
  app.formatter(std::make_shared<HelpFormatter>());  // inherited by every subcommand added below
  app.require_subcommand(1);
  app.fallthrough();  // --max-megapixels may also follow the command name
  double max_megapixels = armcal::kDefaultMaxImageMegapixels;
  app.add_option("--max-megapixels", max_megapixels,
                 "Largest image any command decodes, megapixels; larger images are refused before decoding")
      ->check(inRange(armcal::NumberRange::positive("MP").upTo(1e5)))
      ->capture_default_str();
  app.set_version_flag("--version", armcal::generator());

  auto& regs = commands();
  std::stable_sort(regs.begin(), regs.end(),
                   [](const CommandRegistration& a, const CommandRegistration& b) { return a.order < b.order; });
  if (const int rc = checkCommandWord(argc, argv); rc >= 0) return rc;
  std::vector<std::pair<CLI::App*, Runner>> subs;
  for (auto& reg : regs) {
    CLI::App* sub = app.add_subcommand(reg.name, reg.description);
    subs.emplace_back(sub, reg.setup(*sub));
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : static_cast<int>(armcal::ExitCode::kBadInput);
  }

  armcal::setMaxImageMegapixels(max_megapixels);
  for (auto& [sub, run] : subs) {
    if (!sub->parsed()) continue;
    const std::string name = sub->get_name();
    std::string why = renamedOptionError();
    if (why.empty()) why = checkJsonUsage(*sub);
    if (!why.empty()) {
      std::cerr << "armcal " << name << ": error: " << why << "\n";
      return static_cast<int>(armcal::ExitCode::kBadInput);
    }
    StderrFilter filter("armcal " + name);  // codec / back-end chatter becomes armcal warnings
    return runCommand(name, run, jsonToStdout(*sub));
  }
  return static_cast<int>(armcal::ExitCode::kBadInput);
}
