#include "regolith/util/caveats.h"

#include <gtest/gtest.h>

#include <set>

namespace regolith::util {
namespace {

TEST(Caveats, EveryFlagHasItsOwnNameThatReadsBack) {
  std::set<std::string_view> seen;
  for (int i = 0; i <= static_cast<int>(Flag::unmeasured); ++i) {
    const auto f = static_cast<Flag>(i);
    const std::string_view n = flag_name(f);
    EXPECT_FALSE(n.empty()) << i;
    EXPECT_TRUE(seen.insert(n).second) << n;
    ASSERT_TRUE(flag_named(n).has_value()) << n;
    EXPECT_EQ(*flag_named(n), f) << n;
  }
  EXPECT_FALSE(flag_named("at-prior-bound").has_value());
  EXPECT_FALSE(flag_named("").has_value());
}

TEST(Caveats, AFlagIsRaisedOnceAndKeepsItsPlace) {
  Caveats c;
  c.raise(Flag::at_prior_bound, "the lower bound");
  c.raise(Flag::unconstrained);
  c.raise(Flag::at_prior_bound, "the upper bound");
  EXPECT_EQ(c.flag_names(), (std::vector<std::string>{"at_prior_bound", "unconstrained"}));
  EXPECT_EQ(c.joined_flags(";"), "at_prior_bound;unconstrained");
  EXPECT_EQ(c.messages(), (std::vector<std::string>{"at_prior_bound: the lower bound",
                                                    "at_prior_bound: the upper bound"}));
  EXPECT_TRUE(c.has(Flag::unconstrained));
  EXPECT_FALSE(c.has(Flag::degenerate));
}

TEST(Caveats, LoweringRemovesTheFlagAndOnlyItsMessages) {
  Caveats c;
  c.raise(Flag::truncated, "the trace ends early");
  c.raise(Flag::clipped, "2 runs");
  // A message that begins with another flag's name is not that flag's.
  c.raise(Flag::rebound, "truncated: no");
  c.lower(Flag::truncated);
  EXPECT_EQ(c.flag_names(), (std::vector<std::string>{"clipped", "rebound"}));
  EXPECT_EQ(c.messages(), (std::vector<std::string>{"clipped: 2 runs", "rebound: truncated: no"}));
  c.lower(Flag::degenerate);   // not raised: nothing changes
  EXPECT_EQ(c.flags().size(), 2u);
}

TEST(Caveats, MergeAddsOnlyNewFlagsAndAllLines) {
  Caveats a, b;
  a.raise(Flag::unconstrained);
  a.warnings.push_back("w1");
  b.raise(Flag::unconstrained, "b's");
  b.raise(Flag::beyond_tested_froude, "Fr 12");
  b.warnings.push_back("w2");
  a.merge(b);
  EXPECT_EQ(a.joined_flags(", "), "unconstrained, beyond_tested_froude");
  EXPECT_EQ(a.messages().size(), 2u);
  EXPECT_EQ(a.warnings, (std::vector<std::string>{"w1", "w2"}));
  EXPECT_EQ(Caveats{}.joined_flags(";"), "");
}

}  // namespace
}  // namespace regolith::util
