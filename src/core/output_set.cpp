#include "armcal/core/output_set.hpp"

#include <sys/stat.h>

#include <atomic>

#include "armcal/core/error.hpp"

namespace armcal {
namespace fs = std::filesystem;

namespace {
std::atomic<OutputSet*> g_active{nullptr};

void removeQuietly(const fs::path& p) {
  std::error_code ec;
  fs::remove(p, ec);
}
}  // namespace

OutputSet::OutputSet() {
  OutputSet* expected = nullptr;
  if (!g_active.compare_exchange_strong(expected, this)) {
    throw Error("internal error: a second output set was opened while one is active");
  }
}

OutputSet::~OutputSet() {
  if (!done_) rollback();
  OutputSet* self = this;
  g_active.compare_exchange_strong(self, nullptr);
}

OutputSet* OutputSet::active() { return g_active.load(); }

OutputSet::Identity OutputSet::identify(const fs::path& p) {
  Identity id;
  std::error_code ec;
  id.normal = fs::weakly_canonical(fs::absolute(p, ec), ec);
  if (ec) id.normal = fs::absolute(p, ec).lexically_normal();
  struct stat st {};
  if (::stat(p.c_str(), &st) == 0) {
    id.exists = true;
    id.dev = static_cast<unsigned long long>(st.st_dev);
    id.ino = static_cast<unsigned long long>(st.st_ino);
  }
  return id;
}

bool OutputSet::same(const Identity& a, const Identity& b) {
  if (a.exists && b.exists) return a.dev == b.dev && a.ino == b.ino;
  return a.normal == b.normal;
}

void OutputSet::addInput(const fs::path& input) {
  if (input.empty() || input == "-") return;
  Identity id = identify(input);
  std::lock_guard<std::mutex> lock(mu_);
  inputs_.emplace_back(input, std::move(id));
}

void OutputSet::addInputs(const std::vector<std::string>& inputs) {
  for (const auto& in : inputs) addInput(in);
}

void OutputSet::checkNotInput(const fs::path& output) const {
  if (output.empty() || output == "-") return;
  const Identity out = identify(output);
  std::lock_guard<std::mutex> lock(mu_);
  for (const auto& [path, id] : inputs_) {
    if (same(out, id)) {
      throw InputError(output.string() + ": refusing to write an output onto the input '" + path.string() +
                       "' (it is the same file); choose another output path");
    }
  }
}

void OutputSet::checkDistinct(const std::vector<fs::path>& outputs) const {
  std::vector<std::pair<fs::path, Identity>> seen;
  for (const auto& p : outputs) {
    if (p.empty() || p == "-") continue;
    checkNotInput(p);
    const Identity id = identify(p);
    for (const auto& [q, qid] : seen) {
      if (same(id, qid)) {
        throw InputError(p.string() + ": two outputs on one path ('" + q.string() + "' and '" + p.string() +
                         "'); give each output its own name");
      }
    }
    seen.emplace_back(p, id);
  }
}

void OutputSet::adopt(const fs::path& tmp, const fs::path& dest) {
  const Identity id = identify(dest);
  std::lock_guard<std::mutex> lock(mu_);
  if (!staged_names_.insert(id.normal.string()).second) {
    removeQuietly(tmp);
    throw InputError(dest.string() +
                     ": two outputs of this command on one path (the names collide, e.g. "
                     "two inputs with the same file name); nothing was written");
  }
  staged_.emplace_back(tmp, dest);
}

void OutputSet::commit() {
  std::lock_guard<std::mutex> lock(mu_);
  for (std::size_t i = 0; i < staged_.size(); ++i) {
    std::error_code ec;
    fs::rename(staged_[i].first, staged_[i].second, ec);
    if (ec) {
      const std::string what =
          staged_[i].second.string() + ": cannot move the finished file into place (" + ec.message() + ")";
      for (std::size_t j = i; j < staged_.size(); ++j) removeQuietly(staged_[j].first);
      staged_.clear();
      done_ = true;
      throw Error(what);
    }
  }
  staged_.clear();
  staged_names_.clear();
  // Not done: a set may commit more than once (what was staged since is renamed at the next commit,
  // removed if the command fails after all).
}

void OutputSet::rollback() {
  std::lock_guard<std::mutex> lock(mu_);
  for (const auto& [tmp, dest] : staged_) removeQuietly(tmp);
  staged_.clear();
  staged_names_.clear();
  done_ = true;
}

std::vector<fs::path> OutputSet::staged() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<fs::path> out;
  for (const auto& s : staged_) out.push_back(s.second);
  return out;
}

}  // namespace armcal
