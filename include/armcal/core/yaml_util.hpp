// armcal/core/yaml_util.hpp — reading YAML input files with errors that name file and field.
//
//   YAML::Node root = armcal::loadYamlFile("robot.yaml");
//   double b = armcal::yamlDouble(root["joints"][0], "b", "robot.yaml: joints[0]");
//   // -> InputError "robot.yaml: joints[0]: field 'b': expected a number, got 'abc'"
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <string>
#include <vector>

#include "armcal/core/error.hpp"

namespace armcal {

/// Parses a YAML file; throws InputError naming the file (and line for syntax errors).
YAML::Node loadYamlFile(const std::filesystem::path& path);

/// The InputError for a yaml-cpp exception met while reading `where`: "<where>: line L, column C:
/// <what was wrong>" in armcal's words (a list or a plain value where a mapping was expected, a
/// value that is not of the expected type).
InputError yamlStructureError(const std::string& where, const YAML::Exception& e);

/// Runs `read()` (a reader's body); a yaml-cpp exception it lets out — operator[] on a plain value,
/// as<T>() on a node of another kind — becomes yamlStructureError(where, e). Every reader of a YAML
/// file runs its body through this, so malformed structure never escapes as a yaml-cpp exception.
template <class F>
auto withYamlErrors(const std::string& where, F&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const YAML::Exception& e) {
    throw yamlStructureError(where, e);
  }
}

/// The child `key` of `node`; throws InputError "<where>: missing field '<key>'".
YAML::Node yamlRequire(const YAML::Node& node, const std::string& key, const std::string& where);

/// A finite number in field `key`; throws InputError naming where, key and the bad value.
double yamlDouble(const YAML::Node& node, const std::string& key, const std::string& where);

/// As yamlDouble, but returns `fallback` when the field is absent.
double yamlDoubleOr(const YAML::Node& node, const std::string& key, double fallback, const std::string& where);

/// An integer in field `key`.
int yamlInt(const YAML::Node& node, const std::string& key, const std::string& where);

/// A string in field `key`.
std::string yamlString(const YAML::Node& node, const std::string& key, const std::string& where);

/// A sequence of finite numbers in field `key`; `expected_size` < 0 accepts any length.
std::vector<double> yamlDoubles(const YAML::Node& node, const std::string& key, int expected_size,
                                const std::string& where);

}  // namespace armcal
