// armcal/core/yaml_keys.hpp — unknown fields in a versioned file are refused.
//
// A misspelt field ("joint_sigma_degs") silently ignored is a wrong result waiting to happen; every
// reader of a versioned armcal file lists the fields its version knows and refuses the others:
//
//   armcal::requireKnownKeys(root, {"format", "format_version", "robot", "samples"}, "dataset.yaml");
//   // InputError "dataset.yaml: unknown field 'colour_space' (expected one of: format, ...)"
#pragma once

#include <yaml-cpp/yaml.h>
#include <string>
#include <vector>

namespace armcal {

/// Throws InputError naming `where` and the first key of the mapping `node` not in `known`, with
/// the list of known ones; also when `node` is not a mapping.
void requireKnownKeys(const YAML::Node& node, const std::vector<std::string>& known, const std::string& where);

}  // namespace armcal
