// The row writers every table command shares (cli/row_writer.h): the same visitor gives the JSON
// members and the CSV cells, no NaN reaches either, unbounded is null / inf.
#include "regolith/cli/row_writer.h"

#include <gtest/gtest.h>

#include <limits>

namespace regolith::cli {
namespace {

template <class V>
void visit(V&& v, double x) {
  v.num("x", x);
  v.opt("y", std::nullopt);
  v.count("n", 3);
  v.str("s", "a,b");
  v.flag("f", true);
}

TEST(RowWriter, JsonAndCsvFromOneVisitor) {
  nlohmann::ordered_json j;
  visit(JsonRow{j}, 0.25);
  EXPECT_EQ(j.dump(), R"({"x":0.25,"y":null,"n":3,"s":"a,b","f":true})");
  std::string csv;
  visit(CsvRow{csv}, 0.25);
  EXPECT_EQ(csv, "0.25,,3,\"a,b\",true");
}

TEST(RowWriter, UnboundedIsNullInJsonAndInfInCsvAndNanIsRefusedByName) {
  const double inf = std::numeric_limits<double>::infinity();
  nlohmann::ordered_json j;
  JsonRow{j}.num("z_stop", inf);
  EXPECT_TRUE(j["z_stop"].is_null());
  std::string csv;
  CsvRow{csv}.num("z_stop", inf);
  EXPECT_EQ(csv, "inf");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  try {
    JsonRow{j}.opt("width68_mean", nan);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "result width68_mean is not a number (NaN)");
  }
  EXPECT_THROW(CsvRow{csv}.num("width68_mean", nan), std::runtime_error);
}

}  // namespace
}  // namespace regolith::cli
