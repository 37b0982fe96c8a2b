// `regolith cases`: formats, keys, no NaN, and bad input answered with exit 2 and one line.
#include "regolith/cli/cases_command.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sstream>

namespace regolith::cli {
namespace {

const std::string kCases = std::string(REGOLITH_SOURCE_DIR) + "/mission_cases/";

struct Outcome {
  int rc;
  std::string out, err;
};

Outcome cases(std::vector<std::string> args) {
  std::ostringstream out, err;
  const int rc = cases_command(args, out, err);
  return {rc, out.str(), err.str()};
}

TEST(CasesCommand, JsonIsAnArrayWithTheContractKeys) {
  const Outcome r = cases({kCases, "--format", "json"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.is_array());
  ASSERT_GE(j.size(), 6u);
  for (const auto& row : j) {
    for (const char* k : {"mission", "event", "target", "v_c", "gravity", "d_eff", "froude",
                          "regime", "z_stop_lo", "z_stop_hi", "t_stop_lo", "t_stop_hi", "validity",
                          "method"})
      EXPECT_TRUE(row.contains(k)) << k;
    EXPECT_EQ(row["method"], "closed");
    // Unbounded depths (no arrest) are null, never NaN; bounded ones are ordered.
    if (!row["z_stop_hi"].is_null()) {
      EXPECT_LE(row["z_stop_lo"].get<double>(), row["z_stop_hi"].get<double>());
    }
  }
  EXPECT_EQ(r.out.find("nan"), std::string::npos);
}

TEST(CasesCommand, NoArrestRowIsNullInJsonAndInfInCsv) {
  // The shipped MMX corer case (a 2 cm x 10 cm steel rod, assumed) does not arrest in the model.
  const Outcome j = cases({kCases + "mmx-sampler.toml", "--format", "json"});
  ASSERT_EQ(j.rc, 0) << j.err;
  const auto row = nlohmann::json::parse(j.out)[0];
  EXPECT_EQ(row["regime"], "no_arrest");
  EXPECT_TRUE(row["z_stop_hi"].is_null());
  const Outcome c = cases({kCases + "mmx-sampler.toml", "--format", "csv"});
  ASSERT_EQ(c.rc, 0) << c.err;
  EXPECT_NE(c.out.find(",no_arrest,inf,inf,inf,inf,tested,"), std::string::npos) << c.out;
}

TEST(CasesCommand, TableAndMarkdownNameTheMethod) {
  for (const char* f : {"table", "markdown"}) {
    const Outcome r = cases({kCases, "--format", f});
    ASSERT_EQ(r.rc, 0) << r.err;
    EXPECT_NE(r.out.find("Method: Eq. 12 closed forms"), std::string::npos);
    EXPECT_NE(r.out.find("MASCOT landing"), std::string::npos);
  }
}

TEST(CasesCommand, ConstantsFileChangesTheBandAndIsNamed) {
  const std::string paper = std::string(REGOLITH_SOURCE_DIR) + "/constants/sunday2022-eq12.toml";
  const Outcome a = cases({kCases, "--format", "csv"});
  const Outcome b = cases({kCases, "--format", "csv", "--constants", paper});
  ASSERT_EQ(b.rc, 0) << b.err;
  EXPECT_EQ(a.out, b.out);   // the shipped file holds the defaults
  const Outcome t = cases({kCases, "--constants", paper});
  EXPECT_NE(t.out.find("from " + paper), std::string::npos);
  EXPECT_EQ(cases({kCases, "--constants", "/no/such.toml"}).rc, 2);
}

TEST(CasesCommand, BadInputIsExitTwoWithOneLine) {
  const Outcome none = cases({});
  EXPECT_EQ(none.rc, 2);
  EXPECT_EQ(none.err, "regolith cases: a case file or folder is required (e.g. mission_cases/)\n");
  const Outcome missing = cases({"/no/such.toml"});
  EXPECT_EQ(missing.rc, 2);
  EXPECT_EQ(missing.err, "regolith cases: /no/such.toml: no such file or folder\n");
  const Outcome fmt = cases({kCases, "--format", "xml"});
  EXPECT_EQ(fmt.rc, 2);
  const Outcome material = cases({kCases + "materials/ryugu.toml"});   // not a case file
  EXPECT_EQ(material.rc, 2);
  EXPECT_NE(material.err.find("schema = 'regolith-material-1' is not accepted here"), std::string::npos)
      << material.err;
}

}  // namespace
}  // namespace regolith::cli
