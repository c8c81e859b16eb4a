#include "spec_query.hpp"

#include <cerrno>
#include <cstdlib>
#include <sstream>

#include "armcal/core/error.hpp"

namespace armcal::detail {

SpecQuery splitSpecQuery(const std::string& rest, const std::string& spec) {
  SpecQuery q;
  const auto qm = rest.find('?');
  q.target = rest.substr(0, qm);
  if (qm == std::string::npos) return q;
  std::stringstream ss(rest.substr(qm + 1));
  std::string item;
  while (std::getline(ss, item, '&')) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("joint source '" + spec + "': option '" + item + "': expected key=value");
    const std::string key = item.substr(0, eq);
    if (q.options.count(key)) throw InputError("joint source '" + spec + "': option '" + key + "' given twice");
    q.options[key] = item.substr(eq + 1);
  }
  return q;
}

int specInt(const SpecQuery& q, const std::string& key, int fallback, int lo, int hi, const std::string& spec) {
  auto it = q.options.find(key);
  if (it == q.options.end()) return fallback;
  const std::string& v = it->second;
  char* end = nullptr;
  errno = 0;
  const long x = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno != 0 || x < lo || x > hi)
    throw InputError("joint source '" + spec + "': option '" + key + "': expected an integer in " + std::to_string(lo) +
                     ".." + std::to_string(hi) + ", got '" + v + "'");
  return static_cast<int>(x);
}

void specCheckKeys(const SpecQuery& q, const std::string& known, const std::string& spec) {
  std::stringstream ss(known);
  std::string k;
  std::map<std::string, bool> ok;
  while (std::getline(ss, k, ',')) ok[k] = true;
  for (const auto& kv : q.options)
    if (!ok.count(kv.first))
      throw InputError("joint source '" + spec + "': unknown option '" + kv.first + "' (expected one of: " + known +
                       ")");
}

}  // namespace armcal::detail
