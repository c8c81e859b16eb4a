// escapeMarkup: the entities of the four markup characters, everything else byte for byte; checked
// by an independent unescape on every byte value and on random strings.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "armcal/core/markup_escape.hpp"

namespace armcal {
namespace {

/// The inverse of the four entity replacements (written here, not taken from the library).
std::string unescape(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    bool matched = false;
    for (const auto& [entity, c] :
         {std::pair<std::string, char>{"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}}) {
      if (s.compare(i, entity.size(), entity) == 0) {
        out += c;
        i += entity.size();
        matched = true;
        break;
      }
    }
    if (!matched) out += s[i++];
  }
  return out;
}

TEST(MarkupEscape, TheFourCharactersBecomeEntities) {
  EXPECT_EQ(escapeMarkup("a & b < c > d \"e\""), "a &amp; b &lt; c &gt; d &quot;e&quot;");
  EXPECT_EQ(escapeMarkup("&amp;"), "&amp;amp;");  // already escaped text is escaped again
  EXPECT_EQ(escapeMarkup(""), "");
  EXPECT_EQ(escapeMarkup("joint_1 'wrist' θ=90°"), "joint_1 'wrist' θ=90°");  // UTF-8 and ' unchanged
}

TEST(MarkupEscape, EveryByteRoundTripsAndNoMarkupCharacterRemains) {
  std::string all;
  for (int b = 0; b < 256; ++b) all += static_cast<char>(b);
  std::mt19937 rng(3);
  std::vector<std::string> inputs = {all};
  for (int i = 0; i < 200; ++i) {
    std::string s(static_cast<std::size_t>(rng() % 40), ' ');
    for (char& c : s) c = "&<>\"a;lt#"[rng() % 9];
    inputs.push_back(s);
  }
  for (const std::string& s : inputs) {
    const std::string e = escapeMarkup(s);
    EXPECT_EQ(e.find_first_of("<>\""), std::string::npos) << s;
    EXPECT_EQ(unescape(e), s);
  }
}

}  // namespace
}  // namespace armcal
