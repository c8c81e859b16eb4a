#include "armcal/core/yaml_util.hpp"

#include <cmath>

#include "armcal/core/error.hpp"

namespace armcal {

YAML::Node loadYamlFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path.string() + ": no such file");
  try {
    YAML::Node root = YAML::LoadFile(path.string());
    if (!root || root.IsNull()) throw InputError(path.string() + ": file is empty");
    return root;
  } catch (const YAML::ParserException& e) {
    throw InputError(path.string() + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) + ", column " +
                     std::to_string(e.mark.column + 1) + ": " + e.msg);
  } catch (const YAML::BadFile&) {
    throw InputError(path.string() + ": cannot read");
  }
}

InputError yamlStructureError(const std::string& where, const YAML::Exception& e) {
  std::string at;
  if (!e.mark.is_null()) {
    at = ": line " + std::to_string(e.mark.line + 1) + ", column " + std::to_string(e.mark.column + 1);
  }
  std::string what = "unexpected YAML structure";
  if (dynamic_cast<const YAML::BadSubscript*>(&e)) {
    what = "expected a mapping (key: value lines) here, found a plain value";
  } else if (dynamic_cast<const YAML::BadConversion*>(&e)) {
    what = "a value has the wrong type (e.g. a list or mapping where a plain value is expected)";
  } else if (dynamic_cast<const YAML::ParserException*>(&e)) {
    what = "YAML syntax error: " + e.msg;
  }
  return InputError(where + at + ": " + what);
}

YAML::Node yamlRequire(const YAML::Node& node, const std::string& key, const std::string& where) {
  if (!node.IsMap()) throw InputError(where + ": expected a mapping with field '" + key + "'");
  YAML::Node child = node[key];
  if (!child) throw InputError(where + ": missing field '" + key + "'");
  return child;
}

namespace {
double asDouble(const YAML::Node& v, const std::string& key, const std::string& where) {
  if (!v.IsScalar()) throw InputError(where + ": field '" + key + "': expected a number");
  double d = 0;
  try {
    d = v.as<double>();
  } catch (const YAML::Exception&) {
    throw InputError(where + ": field '" + key + "': expected a number, got '" + v.Scalar() + "'");
  }
  if (!std::isfinite(d)) {
    throw InputError(where + ": field '" + key + "': expected a finite number, got '" + v.Scalar() + "'");
  }
  return d;
}
}  // namespace

double yamlDouble(const YAML::Node& node, const std::string& key, const std::string& where) {
  return asDouble(yamlRequire(node, key, where), key, where);
}

double yamlDoubleOr(const YAML::Node& node, const std::string& key, double fallback, const std::string& where) {
  if (!node.IsMap() || !node[key]) return fallback;
  return asDouble(node[key], key, where);
}

int yamlInt(const YAML::Node& node, const std::string& key, const std::string& where) {
  YAML::Node v = yamlRequire(node, key, where);
  try {
    return v.as<int>();
  } catch (const YAML::Exception&) {
    throw InputError(where + ": field '" + key + "': expected an integer, got '" +
                     (v.IsScalar() ? v.Scalar() : std::string("a non-scalar")) + "'");
  }
}

std::string yamlString(const YAML::Node& node, const std::string& key, const std::string& where) {
  YAML::Node v = yamlRequire(node, key, where);
  if (!v.IsScalar()) throw InputError(where + ": field '" + key + "': expected a string");
  return v.Scalar();
}

std::vector<double> yamlDoubles(const YAML::Node& node, const std::string& key, int expected_size,
                                const std::string& where) {
  YAML::Node v = yamlRequire(node, key, where);
  if (!v.IsSequence()) throw InputError(where + ": field '" + key + "': expected a list of numbers");
  if (expected_size >= 0 && static_cast<int>(v.size()) != expected_size) {
    throw InputError(where + ": field '" + key + "': expected " + std::to_string(expected_size) + " numbers, got " +
                     std::to_string(v.size()));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    out.push_back(asDouble(v[i], key + "[" + std::to_string(i) + "]", where));
  }
  return out;
}

}  // namespace armcal
