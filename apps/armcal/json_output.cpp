#include "json_output.hpp"

#include <cstdlib>
#include <iostream>

#include "armcal/core/json_document.hpp"

namespace armcal::cli {
namespace {

std::string& stdoutJson() {
  static std::string text;
  return text;
}

/// A value that parses whole as a number: a joint value taken for FILE by the old flag form.
bool looksLikeNumber(const std::string& s) {
  if (s.empty()) return false;
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return end && *end == '\0';
}

const char* const kNewForm =
    "--json takes a FILE ('-' for stdout): write '--json -' to print the JSON on stdout, or '--json out.json'";

/// The `--json` option given on the command line of `sub` or of its parsed subcommand (`map show`,
/// `map build`), or nullptr.
const CLI::Option* givenJsonOption(const CLI::App& sub) {
  const CLI::Option* opt = sub.get_option_no_throw("--json");
  if (opt && opt->count() > 0) return opt;
  for (const CLI::App* nested : sub.get_subcommands())
    if (const CLI::Option* o = givenJsonOption(*nested)) return o;
  return nullptr;
}

}  // namespace

CLI::Option* addJsonOption(CLI::App& app, std::string& path, const std::string& help) {
  return app.add_option("--json", path, help + " (FILE, or '-' for stdout)")->type_name("FILE")->expected(0, 1);
}

std::string checkJsonUsage(const CLI::App& sub) {
  const CLI::Option* opt = givenJsonOption(sub);
  if (!opt) return {};
  const std::string value = opt->as<std::string>();
  if (value.empty()) return std::string(kNewForm) + " (it was given without a FILE)";
  if (looksLikeNumber(value))
    return std::string(kNewForm) + " (got the number '" + value + "' for FILE: a joint value after the old flag?)";
  return {};
}

bool jsonToStdout(const CLI::App& sub) {
  const CLI::Option* opt = givenJsonOption(sub);
  return opt && opt->as<std::string>() == kJsonStdout;
}

void checkJsonOutput(const std::string& path, Overwrite policy) {
  if (!path.empty() && path != kJsonStdout) checkWritable(path, policy);
}

void writeJsonOutput(const std::string& path, const nlohmann::json& doc, Overwrite policy) {
  if (path.empty()) return;
  if (path == kJsonStdout) {
    stdoutJson() = doc.dump(2) + "\n";
    return;
  }
  writeJsonAtomically(path, doc, policy);
  std::cout << "wrote " << path << "\n";
}

std::string takeStdoutJson() {
  std::string text;
  text.swap(stdoutJson());
  return text;
}

}  // namespace armcal::cli
