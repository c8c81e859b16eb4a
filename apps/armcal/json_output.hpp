// `--json FILE` of every command (docs/cli.md, "Output rules"): the command's machine-readable
// result written to FILE, or to stdout when FILE is `-`.
//
//   addJsonOption(app, o->json, "Write the detections as JSON (armcal.detections v1)");
//   checkJsonOutput(o.json, policy);             // before any work: FILE writable ('-' always is)
//   ...
//   writeJsonOutput(o.json, doc, policy);        // FILE: staged in the OutputSet, "wrote FILE"
//
// With `--json -`, stdout carries the JSON document and nothing else: main() sends the command's
// console output (tables, "wrote ..." lines) to stderr while it runs, and prints the document on
// stdout when the command's outputs are committed — a command that fails prints no JSON, as it
// leaves no file. `-` is never a file path (OutputSet and the entry checks skip it).
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "armcal/core/atomic_file.hpp"

namespace armcal::cli {

/// The `--json` value that means stdout.
inline const std::string kJsonStdout = "-";

/// Adds `--json FILE` to `app` with `help` (the document written). Given without a FILE, or with a
/// number for FILE (the old `fk --json q1 ...` / `ik ... --json` flag form), the command line is
/// refused by checkJsonUsage with a message giving the new form.
CLI::Option* addJsonOption(CLI::App& app, std::string& path, const std::string& help);

/// After parsing `sub`: "" when its `--json` (if any; also that of its parsed subcommand, as
/// `map build`'s) was given properly, else the error message (main prints it and exits 2).
std::string checkJsonUsage(const CLI::App& sub);

/// True when the parsed subcommand `sub` (or its parsed subcommand) has `--json -`.
bool jsonToStdout(const CLI::App& sub);

/// Before any work: throws InputError when FILE cannot be written (checkWritable); `-` and "" pass.
void checkJsonOutput(const std::string& path, Overwrite policy);

/// Writes `doc` to FILE atomically (in the active OutputSet) and prints "wrote FILE"; for `-`,
/// keeps it for stdout (printed by main after the commit: takeStdoutJson). "" does nothing.
void writeJsonOutput(const std::string& path, const nlohmann::json& doc, Overwrite policy);

/// The JSON text kept for stdout by writeJsonOutput (then cleared); "" when none.
std::string takeStdoutJson();

}  // namespace armcal::cli
