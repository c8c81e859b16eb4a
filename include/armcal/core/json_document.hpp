// armcal/core/json_document.hpp — the envelope of every JSON file armcal writes.
//
//   nlohmann::json doc = armcal::jsonDocument("armcal.detections", 1);
//   doc["images"] = ...;
//   armcal::writeJsonAtomically("out.json", doc, armcal::Overwrite::kRefuse);
//
// Each document starts with {"format": "armcal.<kind>", "format_version": N, "generator": "armcal
// 0.1.0"}; docs/formats.md describes each kind. Readers check both with `requireJsonFormat`.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "armcal/core/atomic_file.hpp"

namespace armcal {

/// A new JSON object carrying the format name, its version and the generator.
nlohmann::json jsonDocument(const std::string& format, int version);

/// Writes `doc` pretty-printed (2-space indent) atomically; non-finite numbers become null.
void writeJsonAtomically(const std::filesystem::path& path, const nlohmann::json& doc, Overwrite policy);

/// The value of `j` as an int; throws InputError "<where>: expected an integer" when it is not an
/// integral number in [min_value, max_value] (a float such as 1e30 or 2.5 is refused, not cast).
int jsonInt(const nlohmann::json& j, const std::string& where, long long min_value = -2147483647LL - 1,
            long long max_value = 2147483647LL);

/// Reads a JSON file and checks its "format" and that "format_version" ≤ `max_version`;
/// throws InputError naming the file on any mismatch or syntax error.
nlohmann::json readJsonDocument(const std::filesystem::path& path, const std::string& format, int max_version);

}  // namespace armcal
