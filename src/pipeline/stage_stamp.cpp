#include "armcal/pipeline/stage_stamp.hpp"

#include <cstdio>
#include <fstream>
#include <vector>

#include "armcal/core/error.hpp"
#include "armcal/core/json_document.hpp"

namespace armcal {
namespace fs = std::filesystem;

void StampHasher::bytes(const char* data, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    h_ ^= static_cast<unsigned char>(data[i]);
    h_ *= 1099511628211ull;
  }
}

StampHasher& StampHasher::add(const std::string& label, const std::string& value) {
  bytes(label.data(), label.size());
  bytes("\x1f", 1);
  const std::string n = std::to_string(value.size());
  bytes(n.data(), n.size());
  bytes("\x1f", 1);
  bytes(value.data(), value.size());
  bytes("\x1e", 1);
  return *this;
}

StampHasher& StampHasher::addFile(const fs::path& path) { return add("file:" + path.string(), hashFile(path)); }

std::string StampHasher::hex() const {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h_));
  return buf;
}

std::string hashFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot read (needed to check whether a stage is up to date)");
  StampHasher h;
  std::vector<char> buf(1 << 20);
  std::uint64_t total = 0;
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const std::size_t n = static_cast<std::size_t>(in.gcount());
    h.add("", std::string(buf.data(), n));
    total += n;
  }
  h.add("size", std::to_string(total));
  return h.hex();
}

std::string StageStamp::outputHash() const {
  StampHasher h;
  h.add("stage", stage);
  for (const auto& [name, hash] : outputs) h.add(name, hash);
  return h.hex();
}

int storedStampVersion(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir / "stamp.json", ec)) return 0;
  try {
    const nlohmann::json j = nlohmann::json::parse(readTextFile(dir / "stamp.json"));
    if (!j.is_object() || j.value("format", "") != "armcal.stage_stamp") return 0;
    return j.value("format_version", 0);
  } catch (const std::exception&) {
    return 0;
  }
}

std::optional<StageStamp> readStageStamp(const fs::path& dir) {
  try {
    const nlohmann::json j = readJsonDocument(dir / "stamp.json", "armcal.stage_stamp", kStageStampVersion);
    StageStamp s;
    s.stage = j.at("stage").get<std::string>();
    s.input_hash = j.at("input_hash").get<std::string>();
    for (const auto& [k, v] : j.at("outputs").items()) s.outputs[k] = v.get<std::string>();
    s.summary = j.value("summary", "");
    return s;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

void writeStageStamp(const fs::path& dir, const StageStamp& stamp) {
  nlohmann::json j = jsonDocument("armcal.stage_stamp", kStageStampVersion);
  j["stage"] = stamp.stage;
  j["input_hash"] = stamp.input_hash;
  j["outputs"] = nlohmann::json::object();
  for (const auto& [k, v] : stamp.outputs) j["outputs"][k] = v;
  j["output_hash"] = stamp.outputHash();
  j["summary"] = stamp.summary;
  writeJsonAtomically(dir / "stamp.json", j, Overwrite::kAllow);
}

bool stampIsFresh(const fs::path& dir, const std::string& input_hash) {
  const auto s = readStageStamp(dir);
  if (!s || s->input_hash != input_hash) return false;
  for (const auto& [name, hash] : s->outputs) {
    const fs::path p = dir / name;
    if (!fs::exists(p)) return false;
    try {
      if (hashFile(p) != hash) return false;
    } catch (const Error&) {
      return false;
    }
  }
  return true;
}

}  // namespace armcal
