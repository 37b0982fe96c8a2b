#include "regolith/cli/predict_command.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "cli/command_outcome.h"

namespace regolith::cli {
namespace {

using test::Outcome;

Outcome predict(const std::vector<std::string>& args) { return test::run_command(predict_command, args); }

const std::vector<std::string> kPaperCase{"--mass", "1", "--diameter", "0.1", "--gravity", "9.81",
                                          "--friction-angle", "22", "--bulk-density", "1400"};

std::vector<std::string> with(std::vector<std::string> base, std::vector<std::string> extra) {
  base.insert(base.end(), extra.begin(), extra.end());
  return base;
}

std::string temp_path(const std::string& name) {
  return "/tmp/regolith_test_" + std::to_string(::getpid()) + "_" + name;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(PredictCommand, JsonHasEveryDesignKey) {
  const Outcome r = predict(with(kPaperCase, {"--velocity", "3", "--format", "json"}));
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"froude", "regime", "z_stop", "t_stop", "z_stop_over_d", "t_stop_scaled",
                        "fr_transition", "a_peak", "t_stop_vstar", "z_h", "f_o", "h", "z_1",
                        "method", "warnings"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["regime"], "II");
  EXPECT_EQ(j["method"], "closed");
}

TEST(PredictCommand, NoArrestIsNullInJsonAndInfInCsv) {
  const std::vector<std::string> fluffy{"--mass", "100", "--diameter", "0.1", "--gravity", "1",
                                        "--velocity", "1", "--friction-angle", "2",
                                        "--bulk-density", "50"};
  const Outcome j = predict(with(fluffy, {"--format", "json"}));
  ASSERT_EQ(j.rc, 0) << j.err;
  const auto doc = nlohmann::json::parse(j.out);
  EXPECT_EQ(doc["regime"], "no_arrest");
  EXPECT_TRUE(doc["z_stop"].is_null());
  EXPECT_TRUE(doc["t_stop"].is_null());
  const Outcome c = predict(with(fluffy, {"--format", "csv"}));
  EXPECT_NE(c.out.find(",no_arrest,inf,inf,inf,inf,inf,"), std::string::npos) << c.out;
  EXPECT_EQ(c.out.find("nan"), std::string::npos);
  const Outcome t = predict(fluffy);
  EXPECT_NE(t.out.find("no arrest"), std::string::npos);
}

TEST(PredictCommand, CsvCarriesRoundTripPrecision) {
  const Outcome r = predict(with(kPaperCase, {"--froude", "3", "--format", "csv"}));
  ASSERT_EQ(r.rc, 0);
  std::istringstream lines(r.out);
  std::string header, row;
  std::getline(lines, header);
  std::getline(lines, row);
  EXPECT_EQ(header.substr(0, 27), "froude,regime,z_stop,t_stop");
  const double z = std::stod(row.substr(row.find("II,") + 3));
  const Outcome j = predict(with(kPaperCase, {"--froude", "3", "--format", "json"}));
  EXPECT_EQ(z, nlohmann::json::parse(j.out)["z_stop"].get<double>());   // bit for bit
}

TEST(PredictCommand, BadInputIsOneLineNamingTheFieldAndExit2) {
  struct Bad {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Bad> cases{
      {{"--mass", "0", "--diameter", "0.1", "--gravity", "9.81", "--velocity", "1",
        "--friction-angle", "22", "--bulk-density", "1400"},
       "--mass = 0 is out of range: must lie in [1e-9, 1e12] kg"},
      {{"--mass", "1", "--diameter", "nan", "--gravity", "9.81", "--velocity", "1",
        "--friction-angle", "22", "--bulk-density", "1400"},
       "--diameter = nan is out of range: must lie in [1e-6, 1e4] m"},
      {{"--mass", "1", "--diameter", "0.1", "--gravity", "inf", "--velocity", "1",
        "--friction-angle", "22", "--bulk-density", "1400"},
       "--gravity = inf is out of range: must lie in [1e-9, 1e4] m/s^2"},
      {{"--mass", "1", "--diameter", "0.1", "--gravity", "9.81", "--velocity=-1",
        "--friction-angle", "22", "--bulk-density", "1400"},
       "--velocity = -1 is out of range: must lie in [0, 1e4] m/s"},
      {{"--mass", "1", "--diameter", "0.1", "--gravity", "9.81", "--velocity", "1",
        "--friction-angle", "90", "--bulk-density", "1400"},
       "--friction-angle = 90 is out of range: must lie in [1, 89] deg"},
      {{"--mass", "1", "--diameter", "0.1", "--gravity", "9.81", "--velocity", "1",
        "--friction-angle", "22", "--bulk-density=-5"},
       "--bulk-density = -5 is out of range: must lie in [1, 3e4] kg/m^3"},
      {{"--mass", "abc", "--diameter", "0.1", "--gravity", "9.81", "--velocity", "1",
        "--friction-angle", "22", "--bulk-density", "1400"},
       "--mass = 'abc' is not a number"},
      {{"--mass", "1", "--diameter", "0.1", "--gravity", "9.81", "--velocity", "1", "--froude",
        "1", "--friction-angle", "22", "--bulk-density", "1400"},
       "give --velocity or --froude, not both"},
      {{"--mass", "1", "--diameter", "0.1", "--gravity", "9.81", "--velocity", "1",
        "--friction-angle", "22", "--bulk-density", "1400", "--law", "nonsense"},
       "--law = nonsense is unknown"},
      {{"--mass", "1", "--diameter", "0.1", "--gravity", "9.81", "--velocity", "1"},
       "--friction-angle and --bulk-density (physical path) or --f0-prime, --h-prime and "
       "--z1-ratio (fit path) are required"},
      {{"--mass", "1", "--diameter", "0.1", "--gravity", "9.81", "--velocity", "1",
        "--f0-prime", "4.07", "--h-prime", "1.66"},
       "--z1-ratio is required (dimensionless)"},
      {{"--mass", "1", "--diameter", "0.1", "--gravity", "9.81", "--velocity", "1",
        "--friction-angle", "22", "--bulk-density", "1400", "--format", "xml"},
       "--format = xml is not accepted"},
  };
  for (const auto& b : cases) {
    const Outcome r = predict(b.args);
    EXPECT_EQ(r.rc, 2) << b.message;
    EXPECT_EQ(r.out, "");
    EXPECT_NE(r.err.find(b.message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  const Outcome unknown = predict({"--mass", "1", "--bogus", "2"});
  EXPECT_EQ(unknown.rc, 2);
  EXPECT_NE(unknown.err.find("bogus"), std::string::npos);
}

TEST(PredictCommand, TrajectoryFileHasMetadataAndEndsAtStop) {
  const std::string path = temp_path("traj.csv");
  const Outcome r = predict(with(kPaperCase, {"--velocity", "1", "--trajectory", path, "--samples",
                                          "50", "--format", "json"}));
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::string text = slurp(path);
  std::remove(path.c_str());
  EXPECT_NE(text.find("# gravity_mps2 = 9.81\n"), std::string::npos);
  EXPECT_NE(text.find("# diameter_m = 0.1\n"), std::string::npos);
  EXPECT_NE(text.find("# mass_kg = 1\n"), std::string::npos);
  EXPECT_NE(text.find("# source = "), std::string::npos);
  EXPECT_NE(text.find("\nt,z,v,a\n"), std::string::npos);
  std::istringstream lines(text);
  std::string line, last;
  int rows = 0;
  bool data = false;
  while (std::getline(lines, line)) {
    if (data) {
      ++rows;
      last = line;
    }
    if (line == "t,z,v,a") data = true;
  }
  EXPECT_EQ(rows, 50);
  const double t_end = std::stod(last);
  EXPECT_NEAR(t_end / nlohmann::json::parse(r.out)["t_stop"].get<double>(), 1.0, 1e-9);   // ODE target
}

TEST(PredictCommand, NoTrajectoryFileOnBadInput) {
  const std::string path = temp_path("never.csv");
  const Outcome r = predict({"--mass", "-1", "--diameter", "0.1", "--gravity", "9.81", "--velocity",
                         "1", "--friction-angle", "22", "--bulk-density", "1400", "--trajectory",
                         path});
  EXPECT_EQ(r.rc, 2);
  EXPECT_FALSE(std::ifstream(path).good());
}

TEST(PredictCommand, BatchKeepsInputColumnsAndAppendsKeys) {
  const std::string path = temp_path("cases.csv");
  std::ofstream(path) << "id,mass,diameter,gravity,froude,friction_angle,bulk_density\n"
                         "a,1,0.1,9.81,0,22,1400\n"
                         "b,1,0.1,0.001,3,22,1400\n";
  const Outcome r = predict({"--batch", path, "--format", "csv"});
  std::remove(path.c_str());
  ASSERT_EQ(r.rc, 0) << r.err;
  std::istringstream lines(r.out);
  std::string header, row1, row2;
  std::getline(lines, header);
  std::getline(lines, row1);
  std::getline(lines, row2);
  EXPECT_EQ(header,
            "id,mass,diameter,gravity,froude,friction_angle,bulk_density,regime,z_stop,t_stop,"
            "t_stop_vstar,z_stop_over_d,t_stop_scaled,fr_transition,a_peak,z_h,f_o,h,z_1,d_eff,"
            "d_eff_source,rho_p,rho_p_source,method,"
            "warnings");
  EXPECT_EQ(row1.substr(0, 25), "a,1,0.1,9.81,0,22,1400,I,");
  EXPECT_EQ(row2.substr(0, 27), "b,1,0.1,0.001,3,22,1400,II,");
}

TEST(PredictCommand, BatchBadRowStopsWithLineAndWritesNothing) {
  const std::string path = temp_path("bad.csv");
  std::ofstream(path) << "mass,diameter,gravity,velocity,friction_angle,bulk_density\n"
                         "1,0.1,9.81,1,22,1400\n"
                         "# a comment line\n"
                         "1,0.1,9.81,1,95,1400\n";
  const Outcome r = predict({"--batch", path, "--format", "csv"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find(path + " line 4: friction_angle = 95 is out of range"), std::string::npos)
      << r.err;
  // A present but out-of-range value names its line too.
  std::ofstream(path) << "mass,diameter,gravity,velocity,friction_angle,bulk_density\n"
                         "1,0.1,9.81,1,22,1400\n"
                         "-1,0.1,9.81,1,22,1400\n"
                         "1,0.1,9.81,1,95,1400\n";
  const Outcome m = predict({"--batch", path, "--format", "csv"});
  EXPECT_EQ(m.rc, 2);
  EXPECT_NE(m.err.find(path + " line 3: mass = -1 is out of range: must lie in [1e-9, 1e12] kg"),
            std::string::npos)
      << m.err;
  const Outcome k = predict({"--batch", path, "--format", "csv", "--keep-going"});
  std::remove(path.c_str());
  EXPECT_EQ(k.rc, 0);
  EXPECT_NE(k.out.find(",error\n"), std::string::npos);
  EXPECT_NE(k.out.find("friction_angle = 95 is out of range"), std::string::npos);
}

TEST(PredictCommand, BatchRejectsUnknownColumnsAndRaggedRows) {
  const std::string path = temp_path("cols.csv");
  std::ofstream(path) << "mass,diametre,gravity\n1,0.1,9.81\n";
  Outcome r = predict({"--batch", path});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("column 'diametre' is not a case field"), std::string::npos);
  std::ofstream(path) << "mass,diameter\n1\n";
  r = predict({"--batch", path});
  std::remove(path.c_str());
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("line 2: has 1 cells, the header has 2"), std::string::npos);
}

TEST(DemoCommand, PrintsBothGravities) {
  std::ostringstream out, err;
  EXPECT_EQ(demo_command({}, out, err), 0);
  EXPECT_NE(out.str().find("9.81"), std::string::npos);
  EXPECT_NE(out.str().find("0.006"), std::string::npos);
}

}  // namespace
}  // namespace regolith::cli
