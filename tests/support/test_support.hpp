// Helpers shared by the test suites: where the real-photo data lives, scratch directories, file reading.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <random>
#include <string>

namespace armcal::test {

/// `../shared/data` beside the checkout (or $ARMCAL_SHARED_DATA), if it exists.
inline std::optional<std::filesystem::path> sharedDataDir() {
  if (const char* env = std::getenv("ARMCAL_SHARED_DATA")) {
    if (std::filesystem::is_directory(env)) return std::filesystem::path(env);
  }
  const std::filesystem::path p = std::filesystem::path(ARMCAL_SOURCE_DIR) / ".." / "shared" / "data";
  if (std::filesystem::is_directory(p)) return std::filesystem::canonical(p);
  return std::nullopt;
}

/// A fresh empty directory under the build tree for one test's outputs.
inline std::filesystem::path scratchDir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string leaf = name;
  if (info) leaf = std::string(info->test_suite_name()) + "." + info->name() + "." + name;
  const std::filesystem::path p = std::filesystem::path(ARMCAL_BINARY_DIR) / "test-scratch" / leaf;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

/// The whole content of file `p` ("" when it cannot be read).
inline std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace armcal::test

/// Skips the current test when ../shared/data is absent (a user's clone has none).
#define ARMCAL_REQUIRE_SHARED_DATA(var)                                                  \
  const auto var##_opt = ::armcal::test::sharedDataDir();                                \
  if (!var##_opt) GTEST_SKIP() << "../shared/data not present; real-photo test skipped"; \
  const std::filesystem::path var = *var##_opt
