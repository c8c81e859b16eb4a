#include "armcal/core/json_document.hpp"

#include <algorithm>

#include "armcal/core/error.hpp"
#include "armcal/core/version.hpp"

namespace armcal {

nlohmann::json jsonDocument(const std::string& format, int version) {
  nlohmann::json j;
  j["format"] = format;
  j["format_version"] = version;
  j["generator"] = generator();
  return j;
}

void writeJsonAtomically(const std::filesystem::path& path, const nlohmann::json& doc, Overwrite policy) {
  writeTextAtomically(path, doc.dump(2) + "\n", policy);
}

int jsonInt(const nlohmann::json& j, const std::string& where, long long min_value, long long max_value) {
  const std::string range = " in " + std::to_string(min_value) + ".." + std::to_string(max_value);
  if (j.is_number_unsigned()) {
    if (j.get<unsigned long long>() > static_cast<unsigned long long>(std::max(0LL, max_value))) {
      throw InputError(where + ": expected an integer" + range + ", got " + j.dump());
    }
  } else if (!j.is_number_integer() || j.get<long long>() < min_value || j.get<long long>() > max_value) {
    throw InputError(where + ": expected an integer" + range + ", got " + j.dump());
  }
  return static_cast<int>(j.get<long long>());
}

namespace {

// "line L, column C" of the 1-based byte offset `byte` of `text` (nlohmann's parse_error::byte).
std::string textPosition(const std::string& text, std::size_t byte) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i + 1 < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

}  // namespace

nlohmann::json readJsonDocument(const std::filesystem::path& path, const std::string& format, int max_version) {
  const std::string text = readTextFile(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path.string() + ": invalid JSON at " + textPosition(text, e.byte));
  } catch (const nlohmann::json::exception&) {
    // out_of_range 406: a number literal beyond the double range (e.g. 1e400).
    throw InputError(path.string() + ": a number is outside the range of a double (|x| > 1.8e308)");
  }
  if (!j.is_object() || !j.contains("format") || j["format"] != format) {
    throw InputError(path.string() + ": field 'format': expected \"" + format + "\"");
  }
  if (!j.contains("format_version")) {
    throw InputError(path.string() + ": missing field 'format_version' (an integer ≤ " + std::to_string(max_version) +
                     ")");
  }
  (void)jsonInt(j["format_version"], path.string() + ": field 'format_version'", 1, max_version);
  return j;
}

}  // namespace armcal
