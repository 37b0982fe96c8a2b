#include "regolith/cli/caveats_output.h"

#include <gtest/gtest.h>

namespace regolith::cli {
namespace {

util::Caveats example() {
  util::Caveats c;
  c.raise(util::Flag::at_prior_bound, "the MAP is at the upper prior bound 60 deg");
  c.raise(util::Flag::beyond_tested_froude);
  c.warnings.push_back("Fr = 12 > 10");
  return c;
}

// The one rendering each format uses: the same flags, messages and warnings in each.
TEST(CaveatsOutput, EveryFormatCarriesTheSameCaveats) {
  const util::Caveats c = example();
  nlohmann::ordered_json j;
  put_caveats(j, c);
  EXPECT_EQ(j["flags"], nlohmann::ordered_json({"at_prior_bound", "beyond_tested_froude"}));
  EXPECT_EQ(j["messages"].size(), 1u);
  EXPECT_EQ(j["warnings"], nlohmann::ordered_json({"Fr = 12 > 10"}));
  nlohmann::ordered_json bare;
  put_caveats(bare, c, /*with_warnings=*/false);
  EXPECT_FALSE(bare.contains("warnings"));

  EXPECT_EQ(flags_cell(c), "at_prior_bound;beyond_tested_froude");
  EXPECT_EQ(flags_cell(util::Caveats{}), "none");
  EXPECT_EQ(messages_cell(c), "at_prior_bound: the MAP is at the upper prior bound 60 deg");
  EXPECT_EQ(warnings_cell(c), "Fr = 12 > 10");
  EXPECT_EQ(caveat_notes(c),
            "note: at_prior_bound: the MAP is at the upper prior bound 60 deg\n"
            "warning: Fr = 12 > 10\n");
  EXPECT_EQ(caveat_label_lines(c, 6),
            (std::vector<std::string>{"flags: at_prior_bound, beyond_tested_froude",
                                      "warning: Fr = 12 > 10"}));
}

TEST(CaveatsOutput, AFigureCountsTheLinesItHasNoRoomFor) {
  util::Caveats c = example();
  for (int i = 0; i < 7; ++i) c.warnings.push_back("w" + std::to_string(i));
  const auto lines = caveat_label_lines(c, 6);   // 1 flags line + 8 warnings = 9 lines
  ASSERT_EQ(lines.size(), 6u);
  EXPECT_EQ(lines[4], "warning: w2");
  EXPECT_EQ(lines[5], "4 more caveats: see the text output");
  EXPECT_TRUE(caveat_label_lines(util::Caveats{}, 6).empty());
}

}  // namespace
}  // namespace regolith::cli
