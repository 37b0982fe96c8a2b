#include "regolith/cli/sbc_command.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sstream>

namespace regolith::cli {
namespace {

TEST(SbcCommand, SmallRunIsDeterministicAndHasEverySetting) {
  auto run = [](const std::vector<std::string>& a) {
    std::ostringstream out, err;
    const int rc = sbc_command(a, out, err);
    EXPECT_EQ(rc, 0) << err.str();
    return out.str();
  };
  const std::string one = run({"--draws", "20", "--threads", "1", "--format", "json"});
  const std::string two = run({"--draws", "20", "--threads", "2", "--format", "json"});
  const auto a = nlohmann::json::parse(one), b = nlohmann::json::parse(two);
  ASSERT_EQ(a.size(), 20u);   // the settings of the documented table
  for (std::size_t i = 0; i < a.size(); ++i) {
    // Same seed, other thread count: the same coverage counts.
    EXPECT_EQ(a[i]["coverage68"], b[i]["coverage68"]);
    EXPECT_EQ(a[i]["coverage95"], b[i]["coverage95"]);
    EXPECT_GE(a[i]["coverage95"].get<double>(), a[i]["coverage68"].get<double>());
  }
}

TEST(SbcCommand, QuietIsAcceptedAndNoProgressReachesAStreamThatIsNotATerminal) {
  std::ostringstream out, err;
  EXPECT_EQ(sbc_command({"--draws", "10", "--quiet", "--format", "csv"}, out, err), 0);
  EXPECT_EQ(err.str(), "");
  EXPECT_EQ(out.str().rfind("setting,draws,", 0), 0u) << out.str();
  std::ostringstream out2, err2;
  EXPECT_EQ(sbc_command({"--draws", "10", "--format", "csv"}, out2, err2), 0);
  EXPECT_EQ(err2.str(), "");   // not a terminal: no counter
  // wall_s differs between runs; the coverage columns do not.
  auto strip = [](const std::string& csv) {
    std::string s;
    std::istringstream is(csv);
    for (std::string l; std::getline(is, l);) s += l.substr(0, l.rfind(',')) + "\n";
    return s;
  };
  EXPECT_EQ(strip(out.str()), strip(out2.str()));
}

TEST(SbcCommand, BadInputNamesTheFlag) {
  std::ostringstream out, err;
  EXPECT_EQ(sbc_command({"--draws", "5"}, out, err), 2);
  EXPECT_NE(err.str().find("--draws = 5 is out of range: must be an integer in [10, 1e+06]"),
            std::string::npos)
      << err.str();
  EXPECT_EQ(out.str(), "");
}

}  // namespace
}  // namespace regolith::cli
