// docs/reference.md holds every command's --help verbatim (scripts/gen-reference.sh). This test
// regenerates it from the built tool into a scratch file and compares, so the reference cannot
// drift from the tool: after changing a --help text, run `scripts/gen-reference.sh`.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "support/test_support.hpp"

TEST(DocsReference, IsUpToDateWithEveryCommandsHelp) {
  const auto dir = armcal::test::scratchDir("reference");
  const std::filesystem::path source(ARMCAL_SOURCE_DIR);
  const auto generated = dir / "reference.md";
  const std::string cmd = "bash '" + (source / "scripts" / "gen-reference.sh").string() + "' '" + ARMCAL_EXE + "' '" +
                          generated.string() + "' >/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const std::string want = armcal::test::readFile(generated);
  const std::string have = armcal::test::readFile(source / "docs" / "reference.md");
  ASSERT_FALSE(want.empty());
  if (want != have) {
    std::size_t at = 0;
    while (at < want.size() && at < have.size() && want[at] == have[at]) ++at;
    const std::size_t line_start = have.rfind('\n', at == 0 ? 0 : at - 1);
    const std::size_t from = line_start == std::string::npos ? 0 : line_start + 1;
    ADD_FAILURE() << "docs/reference.md is out of date: run scripts/gen-reference.sh. First difference at byte " << at
                  << ":\n  docs:      " << have.substr(from, 160) << "\n  generated: " << want.substr(from, 160);
  }
}
