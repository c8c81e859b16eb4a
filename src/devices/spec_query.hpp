// Internal: "path?key=value&key=value" splitting for device spec strings, with checked numbers.
#pragma once

#include <map>
#include <string>

namespace armcal::detail {

/// A spec's target and its options.
struct SpecQuery {
  std::string target;                          ///< Before '?'.
  std::map<std::string, std::string> options;  ///< After '?', split at '&' and '='.
};

/// Splits `rest`; throws InputError naming `spec` for an option without '=' or given twice.
SpecQuery splitSpecQuery(const std::string& rest, const std::string& spec);
/// Integer option `key` in [lo, hi]; `fallback` when absent. Throws InputError naming spec/key.
int specInt(const SpecQuery& q, const std::string& key, int fallback, int lo, int hi, const std::string& spec);
/// Throws InputError when `q` has an option not in `known` (comma-separated list for the message).
void specCheckKeys(const SpecQuery& q, const std::string& known, const std::string& spec);

}  // namespace armcal::detail
