#include "regolith/cli/predict_command.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "cli/command_outcome.h"
#include "regolith/model/input_ranges.h"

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
      // One leading '+' is a sign; "+-1" is not a number (it was once read as -1).
      {{"--mass", "+-1", "--diameter", "0.1", "--gravity", "9.81", "--velocity", "1",
        "--friction-angle", "22", "--bulk-density", "1400"},
       "--mass = '+-1' is not a number"},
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

// --quiet only silences the terminal's counter: the output and stderr of a batch of more rows
// than one progress update (4096) are the same with and without it, and nothing reaches a
// stderr that is not a terminal.
TEST(PredictCommand, BatchQuietChangesNothingButTheCounter) {
  const std::string path = temp_path("many.csv");
  {
    std::ofstream f(path);
    f << "mass,diameter,gravity,froude,friction_angle,bulk_density\n";
    for (int i = 0; i < 9000; ++i) f << "1,0.1,9.81," << 0.5 + (i % 50) * 0.1 << ",30,1400\n";
  }
  const Outcome loud = predict({"--batch", path, "--format", "csv"});
  const Outcome quiet = predict({"--batch", path, "--format", "csv", "--quiet"});
  std::remove(path.c_str());
  ASSERT_EQ(loud.rc, 0) << loud.err;
  ASSERT_EQ(quiet.rc, 0) << quiet.err;
  EXPECT_EQ(loud.out, quiet.out);
  EXPECT_EQ(loud.err, "");
  EXPECT_EQ(quiet.err, "");
  EXPECT_EQ(std::count(loud.out.begin(), loud.out.end(), '\n'), 9001);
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

// ---------------------------------------------------------------------------------------------
// Edges of the accepted ranges, extreme rows, caveats in every format.

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = temp_path(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string shortest(double v) {
  char buf[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

// A case in which every field is set by flag, the fit path's or the physical path's.
std::vector<std::string> physical_case(const std::string& field, const std::string& value) {
  std::vector<std::pair<std::string, std::string>> f{
      {"mass", "1"}, {"diameter", "0.1"}, {"gravity", "9.81"}, {"velocity", "1"},
      {"friction-angle", "22"}, {"bulk-density", "1400"}};
  if (field == "froude") f[3] = {"froude", value};
  std::vector<std::string> args;
  bool replaced = field == "froude";
  for (auto& [k, v] : f) {
    args.push_back("--" + k);
    args.push_back(k == field ? (replaced = true, value) : v);
  }
  if (!replaced) args.insert(args.end(), {"--" + field, value});
  return args;
}

std::vector<std::string> fit_case(const std::string& field, const std::string& value) {
  std::vector<std::string> args{"--mass", "1", "--diameter", "0.1", "--gravity", "9.81",
                                "--velocity", "1"};
  for (const auto& [k, v] : std::vector<std::pair<std::string, std::string>>{
           {"f0-prime", "4.07"}, {"h-prime", "1.66"}, {"z1-ratio", "0.4"}}) {
    args.push_back("--" + k);
    args.push_back(k == field ? value : v);
  }
  return args;
}

TEST(PredictEdges, EveryRangeBoundIsAcceptedFiniteAndTheNextDoubleOutsideIsExit2) {
  for (const auto& r : model::input_ranges()) {
    const std::string field = r.name;
    if (field.rfind("law-param", 0) == 0) continue;   // tests/model/table1_laws_test.cpp
    const bool fit = field == "f0-prime" || field == "h-prime";
    auto args = [&](double v) {
      auto a = fit ? fit_case(field, shortest(v)) : physical_case(field, shortest(v));
      return a;
    };
    for (double inside : {r.lo, r.hi}) {
      for (const char* fmt : {"json", "csv"}) {
        const Outcome ok = predict(with(args(inside), {"--format", fmt}));
        ASSERT_EQ(ok.rc, 0) << field << " = " << inside << ": " << ok.err;
        EXPECT_EQ(ok.out.find("nan"), std::string::npos) << field << " = " << inside << ok.out;
        if (std::string(fmt) == "json") {
          const auto j = nlohmann::json::parse(ok.out);
          if (j["regime"] != "no_arrest") {
            EXPECT_TRUE(j["z_stop"].is_number() && j["t_stop"].is_number()) << field << ok.out;
          }
        }
      }
    }
    for (double outside : {std::nextafter(r.lo, -1.0), std::nextafter(r.hi, 2.0 * r.hi)}) {
      const Outcome bad = predict(args(outside));
      EXPECT_EQ(bad.rc, 2) << field << " = " << outside;
      EXPECT_NE(bad.err.find("--" + field + " = "), std::string::npos) << bad.err;
      EXPECT_NE(bad.err.find("is out of range: must lie in " + model::range_text(r)),
                std::string::npos)
          << bad.err;
      EXPECT_EQ(bad.out, "");
    }
  }
}

TEST(PredictEdges, TheDocsListEveryRangeAsTheCodeHasIt) {
  std::ifstream f(std::string(REGOLITH_SOURCE_DIR) + "/docs/model.md");
  std::ostringstream text;
  text << f.rdbuf();
  for (const auto& r : model::input_ranges())
    EXPECT_NE(text.str().find("| `" + std::string(r.name) + "` | " + model::range_text(r) + " | "),
              std::string::npos)
        << r.name << " " << model::range_text(r);
}

TEST(PredictEdges, BatchRowsOfExtremeValuesAreNamedNotNaN) {
  // These rows used to print z_stop=-nan or t_stop=-nan with exit 0.
  const std::string header = "mass,diameter,gravity,velocity,friction_angle,bulk_density\n";
  struct Row {
    std::string cells, message;
  };
  for (const Row& row : std::vector<Row>{
           {"1e-320,0.1,9.81,1,22,1400", "line 2: mass = 1e-320 is out of range: must lie in [1e-9, 1e12] kg"},
           {"1,0.1,1e-320,1,22,1400", "line 2: gravity = 1e-320 is out of range: must lie in [1e-9, 1e4] m/s^2"},
           {"1,0.1,9.81,1e308,22,1400", "line 2: velocity = 1e308 is out of range: must lie in [0, 1e4] m/s"}}) {
    const std::string path = write_temp("extreme.csv", header + row.cells + "\n");
    for (const char* fmt : {"table", "markdown", "json", "csv"}) {
      const Outcome r = predict({"--batch", path, "--format", fmt});
      EXPECT_EQ(r.rc, 2) << row.cells;
      EXPECT_EQ(r.out, "");
      EXPECT_EQ(r.err, "regolith predict: " + path + " " + row.message + "\n");
    }
    std::remove(path.c_str());
  }
}

TEST(PredictEdges, ExtremeRowsNeverEndTheProcessEvenWithKeepGoing) {
  // Mass 1e308 and a subnormal diameter reached Boost's lambert_w0 as NaN; its exception escaped
  // the worker thread (terminate, SIGABRT) even with --keep-going.
  const std::string path =
      write_temp("boost.csv", "id,mass,diameter,gravity,velocity,friction_angle,bulk_density\n"
                              "big,1e308,0.1,9.81,1,22,1400\n"
                              "tiny,1,1e-310,9.81,1,22,1400\n"
                              "fine,1,0.1,9.81,1,22,1400\n");
  for (const char* fmt : {"table", "markdown", "json", "csv"}) {
    const Outcome k = predict({"--batch", path, "--format", fmt, "--keep-going"});
    EXPECT_EQ(k.rc, 0) << fmt << k.err;
    EXPECT_EQ(k.out.find("nan"), std::string::npos) << k.out;
    EXPECT_NE(k.out.find("mass = 1e308 is out of range"), std::string::npos) << fmt << k.out;
    EXPECT_NE(k.out.find("diameter = 1e-310 is out of range"), std::string::npos) << fmt << k.out;
  }
  const Outcome stop = predict({"--batch", path, "--format", "json"});
  std::remove(path.c_str());
  EXPECT_EQ(stop.rc, 2);
  EXPECT_NE(stop.err.find("line 2: mass = 1e308 is out of range"), std::string::npos) << stop.err;
  const Outcome single = predict(physical_case("mass", "1e308"));
  EXPECT_EQ(single.rc, 2);   // was exit 1, "internal error"
}

TEST(PredictEdges, AnOdeThatCannotFinishIsNamedAndStaysInItsRow) {
  const std::vector<std::string> extreme{"--mass", "1e-9", "--diameter", "1e4", "--gravity", "1e-9",
                                         "--velocity", "0", "--friction-angle", "1",
                                         "--bulk-density", "1", "--method", "ode"};
  const Outcome r = predict(extreme);
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("the ODE could not finish this case"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  const Outcome closed = predict(std::vector<std::string>(extreme.begin(), extreme.end() - 2));
  EXPECT_EQ(closed.rc, 0) << closed.err;   // the closed forms hold there
  // A trajectory the integrator cannot finish is not written cut short: exit 1, no file.
  const std::string trace = temp_path("cut.csv");
  const Outcome cut = predict({"--mass", "1e-9", "--diameter", "1e4", "--gravity", "1e-9",
                               "--velocity", "0", "--friction-angle", "1", "--bulk-density", "1",
                               "--trajectory", trace, "--samples", "10"});
  EXPECT_EQ(cut.rc, 1);
  EXPECT_NE(cut.err.find("the ODE could not finish this trajectory (step_cap"), std::string::npos)
      << cut.err;
  EXPECT_EQ(cut.out, "");
  EXPECT_FALSE(std::ifstream(trace).good());
  const std::string path = write_temp("ode.csv", "mass,diameter,gravity,velocity,friction_angle,bulk_density\n"
                                                  "1e-9,1e4,1e-9,0,1,1\n1,0.1,9.81,1,22,1400\n");
  const Outcome k = predict({"--batch", path, "--method", "ode", "--keep-going", "--format", "csv"});
  const Outcome s = predict({"--batch", path, "--method", "ode", "--format", "csv"});
  std::remove(path.c_str());
  EXPECT_EQ(k.rc, 0) << k.err;
  EXPECT_NE(k.out.find("line 2: the ODE could not finish this case"), std::string::npos) << k.out;
  EXPECT_EQ(s.rc, 1);
  EXPECT_EQ(s.out, "");
  EXPECT_EQ(s.err.rfind("regolith predict: " + path + " line 2: the ODE could not finish", 0), 0u) << s.err;
}

TEST(PredictCaveats, AnInputTheLawDoesNotUseIsAWarningEverywhere) {
  const std::vector<std::string> base{"--mass", "1", "--diameter", "0.1", "--gravity", "9.81",
                                      "--velocity", "1", "--law", "clark_behringer2013"};
  const std::string warning =
      "--friction-angle and --bulk-density are not used by law clark_behringer2013 and had no effect";
  const Outcome plain = predict(with(base, {"--format", "json"}));
  ASSERT_EQ(plain.rc, 0) << plain.err;
  for (const char* fmt : {"table", "markdown", "json", "csv"}) {
    const Outcome r = predict(with(base, {"--friction-angle", "10", "--bulk-density", "1400", "--format", fmt}));
    ASSERT_EQ(r.rc, 0) << r.err;
    EXPECT_NE(r.out.find(warning), std::string::npos) << fmt << r.out;
    EXPECT_NE(r.err.find("warning: " + warning), std::string::npos) << fmt << r.err;
  }
  const auto j = nlohmann::json::parse(
      predict(with(base, {"--friction-angle", "80", "--bulk-density", "1400", "--format", "json"})).out);
  EXPECT_EQ(j["warnings"][0], warning);
  EXPECT_EQ(j["z_stop"], nlohmann::json::parse(plain.out)["z_stop"]);   // no effect indeed
  // The fit path uses neither the area nor the projectile density.
  const Outcome fit = predict(with(fit_case("", ""), {"--area", "1", "--projectile-density", "1000",
                                                      "--format", "json"}));
  ASSERT_EQ(fit.rc, 0) << fit.err;
  const auto w = nlohmann::json::parse(fit.out)["warnings"];
  EXPECT_EQ(w[0], "--area is not used by the fit path of law sunday2022 and had no effect");
  EXPECT_EQ(w[1], "--projectile-density is not used by the fit path of law sunday2022 and had no effect");
}

TEST(PredictBatch, FlagsFillMissingColumnsAndAFlagWithItsColumnIsExit2) {
  const std::string path = write_temp("fill.csv", "mass,gravity,velocity\n1,9.81,1\n1,1.62,1\n");
  const Outcome filled = predict({"--batch", path, "--diameter", "0.1", "--friction-angle", "22",
                                  "--bulk-density", "1400", "--format", "csv"});
  ASSERT_EQ(filled.rc, 0) << filled.err;
  EXPECT_EQ(std::count(filled.out.begin(), filled.out.end(), '\n'), 3);
  const Outcome single = predict(with(kPaperCase, {"--velocity", "1", "--format", "json"}));
  EXPECT_NE(filled.out.find(shortest(nlohmann::json::parse(single.out)["z_stop"].get<double>())),
            std::string::npos);
  const Outcome both = predict({"--batch", path, "--gravity", "1", "--diameter", "0.1",
                                "--friction-angle", "22", "--bulk-density", "1400"});
  std::remove(path.c_str());
  EXPECT_EQ(both.rc, 2);
  EXPECT_EQ(both.err, "regolith predict: --gravity and column gravity of " + path +
                          " both give gravity: give it once (a flag only fills a column the file "
                          "lacks)\n");
}

TEST(PredictBatch, TableAndMarkdownKeepLabelsAndWarnings) {
  const std::string path = write_temp("labels.csv", "id,label,mass,diameter,gravity,velocity,friction_angle,bulk_density\n"
                                                    "A1,slow,1,0.1,9.81,1,22,1400\n"
                                                    "A2,fast,1,0.1,0.001,30,22,1400\n");
  for (const char* fmt : {"table", "markdown"}) {
    const Outcome r = predict({"--batch", path, "--format", fmt});
    ASSERT_EQ(r.rc, 0) << r.err;
    for (const char* s : {"id", "label", "A1", "slow", "A2", "fast", "D [m]", "rho_p [kg/m^3]", "(derived)"})
      EXPECT_NE(r.out.find(s), std::string::npos) << fmt << " " << s << "\n" << r.out;
    EXPECT_NE(r.out.find("line 3: warning: Fr = 3000 > 10"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("line 2: warning"), std::string::npos) << r.out;
    EXPECT_NE(r.err.find("1 of 2 rows carry warnings"), std::string::npos) << r.err;
  }
  const Outcome md = predict({"--batch", path, "--format", "markdown"});
  std::istringstream lines(md.out);
  std::string line;
  std::getline(lines, line);
  const auto columns = std::count(line.begin(), line.end(), '|');
  int rows = 0;
  while (std::getline(lines, line) && !line.empty()) {
    EXPECT_EQ(std::count(line.begin(), line.end(), '|'), columns) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 3);   // separator and two cases
  std::remove(path.c_str());
}

TEST(PredictBatch, JsonGivesNumbersAsNumbersAndLabelsAsStrings) {
  const std::string path = write_temp("types.csv", "id,mass,diameter,gravity,velocity,friction_angle,bulk_density,area\n"
                                                   "7,1,0.1,9.81,1,22,1400,\n");
  const Outcome r = predict({"--batch", path, "--format", "json"});
  std::remove(path.c_str());
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto row = nlohmann::json::parse(r.out)[0];
  EXPECT_TRUE(row["id"].is_string());
  EXPECT_EQ(row["id"], "7");
  EXPECT_TRUE(row["mass"].is_number());
  EXPECT_EQ(row["gravity"].get<double>(), 9.81);
  EXPECT_TRUE(row["area"].is_null());   // an empty cell is an absent value
}

TEST(PredictBatch, InvalidUtf8InALabelGivesValidJson) {
  // Used to be "internal error: [json.exception.type_error.316]".
  const std::string path = write_temp("utf8.csv", "label,mass,diameter,gravity,velocity,friction_angle,bulk_density\n"
                                                  "caf\xe9 \xff,1,0.1,9.81,1,22,1400\n");
  const Outcome r = predict({"--batch", path, "--format", "json"});
  const Outcome k = predict({"--batch", path, "--format", "json", "--keep-going"});
  std::remove(path.c_str());
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);   // throws on invalid UTF-8
  EXPECT_EQ(j[0]["label"], "caf\xef\xbf\xbd \xef\xbf\xbd");   // each invalid byte is U+FFFD
  EXPECT_EQ(k.rc, 0);
  EXPECT_TRUE(nlohmann::json::accept(k.out));
}

TEST(PredictCaveats, DerivedInputsAreShownInEveryFormat) {
  // An Apollo-like lander: 1800 kg on a 0.694 m^2 pad at lunar gravity.
  const std::vector<std::string> lander{"--mass", "1800", "--area", "0.694", "--gravity", "1.62",
                                        "--velocity", "1", "--friction-angle", "40",
                                        "--bulk-density", "1500"};
  const std::string caution = "is derived as m / (pi D^3 / 6), a sphere's, while --area";
  const Outcome j = predict(with(lander, {"--format", "json"}));
  ASSERT_EQ(j.rc, 0) << j.err;
  const auto doc = nlohmann::json::parse(j.out);
  const double d_eff = 2.0 * std::sqrt(0.694 / M_PI);
  EXPECT_NEAR(doc["d_eff"].get<double>(), d_eff, 1e-15 * d_eff);   // rounding of one sqrt
  EXPECT_EQ(doc["d_eff_source"], "derived");
  EXPECT_NEAR(doc["rho_p"].get<double>(), 1800.0 / (M_PI * d_eff * d_eff * d_eff / 6.0), 1e-9);
  EXPECT_EQ(doc["rho_p_source"], "derived");
  EXPECT_NE(doc["warnings"].dump().find(caution), std::string::npos);
  EXPECT_NE(j.err.find(caution), std::string::npos);
  for (const char* fmt : {"table", "markdown"}) {
    const Outcome t = predict(with(lander, {"--format", fmt}));
    for (const char* s : {"d_eff", "derived: D' = 2 sqrt(A / pi)", "rho_p", "derived: m / (pi D^3 / 6)",
                          "Froude number", "regime"})
      EXPECT_NE(t.out.find(s), std::string::npos) << fmt << " " << s;
    EXPECT_NE(t.out.find(caution), std::string::npos);
  }
  const Outcome csv = predict(with(lander, {"--format", "csv"}));
  EXPECT_NE(csv.out.find("d_eff,d_eff_source,rho_p,rho_p_source"), std::string::npos);
  EXPECT_NE(csv.out.find(",derived,"), std::string::npos);
  // A realistic lander density: no caution, and the depth differs a lot (0.2 m against 0.5 m).
  const Outcome light = predict(with(lander, {"--projectile-density", "300", "--format", "json"}));
  const auto l = nlohmann::json::parse(light.out);
  EXPECT_EQ(l["rho_p_source"], "given");
  EXPECT_EQ(l["warnings"].dump().find(caution), std::string::npos);
  EXPECT_GT(l["z_stop"].get<double>(), 2.0 * doc["z_stop"].get<double>());
}

TEST(PredictFormats, MarkdownIsMarkdownAndNoArrestHasNoTransition) {
  const Outcome md = predict(with(kPaperCase, {"--velocity", "1", "--format", "markdown"}));
  ASSERT_EQ(md.rc, 0);
  EXPECT_NE(md.out.find("| quantity"), std::string::npos) << md.out;
  EXPECT_NE(md.out.find("|---"), std::string::npos) << md.out;
  const std::vector<std::string> fluffy{"--mass", "100", "--diameter", "0.1", "--gravity", "1",
                                        "--velocity", "1", "--friction-angle", "2",
                                        "--bulk-density", "50"};
  const Outcome t = predict(fluffy);
  ASSERT_EQ(t.rc, 0);
  EXPECT_EQ(t.out.find("Fr_t = 0"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("no arrest at any Fr, so no transition"), std::string::npos) << t.out;
  EXPECT_TRUE(nlohmann::json::parse(predict(with(fluffy, {"--format", "json"})).out)["fr_transition"].is_null());
  const Outcome help = predict({"--help"});
  EXPECT_NE(help.out.find("at 0.1 m/s on Phobos"), std::string::npos);
  EXPECT_NE(help.out.find("--velocity 0.1"), std::string::npos);
  EXPECT_NE(help.out.find("mass [1e-9, 1e12] kg"), std::string::npos);
}

// Rows of a trace file: (t, z, v).
std::vector<std::array<double, 3>> trace_rows(const std::string& text) {
  std::istringstream lines(text);
  std::string line;
  bool data = false;
  std::vector<std::array<double, 3>> rows;
  while (std::getline(lines, line)) {
    if (data) {
      std::array<double, 3> r{};
      std::istringstream cells(line);
      std::string c;
      for (auto& x : r) {
        std::getline(cells, c, ',');
        x = std::stod(c);
      }
      rows.push_back(r);
    }
    if (line == "t,z,v,a") data = true;
  }
  return rows;
}

TEST(PredictTrajectory, LogSpacingResolvesTheContactOfALongRun) {
  // No arrest: the run goes to 1000 D (100 m, about 13 s); the contact time D / v is 0.1 s.
  const std::vector<std::string> fluffy{"--mass", "100", "--diameter", "0.1", "--gravity", "1",
                                        "--velocity", "1", "--friction-angle", "2",
                                        "--bulk-density", "50", "--samples", "200"};
  const std::string lin = temp_path("lin.csv"), log = temp_path("log.csv");
  ASSERT_EQ(predict(with(fluffy, {"--trajectory", lin})).rc, 0);
  const Outcome r = predict(with(fluffy, {"--trajectory", log, "--trajectory-spacing", "log"}));
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto a = trace_rows(slurp(lin)), b = trace_rows(slurp(log));
  std::remove(lin.c_str());
  std::remove(log.c_str());
  ASSERT_EQ(a.size(), 200u);
  ASSERT_EQ(b.size(), 200u);
  EXPECT_EQ(a.back()[0], b.back()[0]);   // same run, same end
  EXPECT_EQ(b.front()[0], 0.0);
  auto within_contact = [](const std::vector<std::array<double, 3>>& rows) {
    int n = 0;
    for (const auto& x : rows) n += x[0] > 0.0 && x[0] < 0.1;
    return n;
  };
  EXPECT_EQ(within_contact(a), 1);     // 13 s / 199 rows: one row in the first 0.1 s
  EXPECT_GE(within_contact(b), 100);   // geometric from 1e-6 of the run: most rows resolve it
  for (std::size_t i = 1; i < b.size(); ++i) EXPECT_GT(b[i][0], b[i - 1][0]) << i;
  const Outcome bad = predict(with(fluffy, {"--trajectory", log, "--trajectory-spacing", "cubic"}));
  EXPECT_EQ(bad.rc, 2);
  EXPECT_EQ(bad.err, "regolith predict: --trajectory-spacing = cubic is not accepted: use linear or log\n");
  // Without --trajectory the option has nothing to act on: a warning, never silent.
  const Outcome unused = predict(with(kPaperCase, {"--velocity", "1", "--trajectory-spacing", "log",
                                                   "--rtol", "1e-8", "--format", "json"}));
  ASSERT_EQ(unused.rc, 0) << unused.err;
  const auto w = nlohmann::json::parse(unused.out)["warnings"];
  EXPECT_EQ(w[0], "--trajectory-spacing is not used without --trajectory and had no effect");
  EXPECT_EQ(w[1], "--rtol is not used by the closed forms (method auto, law sunday2022) and had no effect");
  EXPECT_NE(unused.err.find("warning: --trajectory-spacing is not used"), std::string::npos);
}

TEST(DemoCommand, PrintsBothGravities) {
  std::ostringstream out, err;
  EXPECT_EQ(demo_command({}, out, err), 0);
  EXPECT_NE(out.str().find("9.81"), std::string::npos);
  EXPECT_NE(out.str().find("0.006"), std::string::npos);
}

// Ranges: LO:HI[:N] on the angle, the density or the speed gives one row per point, every
// combination of several ranges, the band under a table, and each point what a single predict
// of it gives.
const std::vector<std::string> kPhobosSphere{"--mass", "1", "--diameter", "0.1", "--gravity", "0.006"};

std::vector<std::string> plus(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST(PredictRanges, OneRowPerPointEachAsASinglePredictGivesIt) {
  const Outcome r = predict(plus(kPhobosSphere, {"--velocity", "0.1", "--friction-angle", "20:45:6",
                                                 "--bulk-density", "1400", "--format", "json"}));
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 6u);
  EXPECT_EQ(j[0]["friction_angle"], 20.0);   // ends included
  EXPECT_EQ(j[5]["friction_angle"], 45.0);
  const Outcome one = predict(plus(kPhobosSphere, {"--velocity", "0.1", "--friction-angle", "30",
                                                   "--bulk-density", "1400", "--format", "json"}));
  ASSERT_EQ(one.rc, 0) << one.err;
  EXPECT_EQ(j[2]["z_stop"], nlohmann::json::parse(one.out)["z_stop"]);   // the same arithmetic
  // The depth falls with the angle.
  for (std::size_t i = 1; i < j.size(); ++i)
    EXPECT_LT(j[i]["z_stop"].get<double>(), j[i - 1]["z_stop"].get<double>());
}

TEST(PredictRanges, SeveralRangesGiveEveryCombinationInEveryFormat) {
  const auto args = plus(kPhobosSphere, {"--velocity", "0.05:0.2:3", "--friction-angle", "25:35:2",
                                         "--bulk-density", "1400"});
  const Outcome csv = predict(plus(args, {"--format", "csv"}));
  ASSERT_EQ(csv.rc, 0) << csv.err;
  EXPECT_EQ(csv.out.rfind("friction_angle,velocity,label,froude,", 0), 0u) << csv.out;
  EXPECT_EQ(std::count(csv.out.begin(), csv.out.end(), '\n'), 7);   // header and 2 x 3 rows
  const Outcome table = predict(args);
  ASSERT_EQ(table.rc, 0) << table.err;
  EXPECT_NE(table.out.find("point"), std::string::npos);
  EXPECT_NE(table.out.find("Band over the 6 points: z_stop "), std::string::npos) << table.out;
  const Outcome md = predict(plus(args, {"--format", "markdown"}));
  EXPECT_NE(md.out.find("| point |"), std::string::npos);
  // Left out, N is 11.
  const Outcome eleven = predict(plus(kPhobosSphere, {"--velocity", "0.1", "--friction-angle", "20:45",
                                                      "--bulk-density", "1400", "--format", "json"}));
  EXPECT_EQ(nlohmann::json::parse(eleven.out).size(), 11u);
}

TEST(PredictRanges, NoArrestIsAPointAndTheBandSaysUnbounded) {
  const Outcome r = predict({"--mass", "0.25", "--diameter", "0.02", "--projectile-density", "7958",
                             "--gravity", "0.006", "--velocity", "0.001", "--friction-angle",
                             "30:80:3", "--bulk-density", "1850"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("no_arrest"), std::string::npos);
  EXPECT_NE(r.out.find("-unbounded (some points do not arrest)"), std::string::npos) << r.out;
}

TEST(PredictRanges, BadRangesAreExitTwoWithOneLine) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> bad{
      {{"--friction-angle", "20:95", "--bulk-density", "1400", "--velocity", "0.1"},
       "--friction-angle 20:95 = 95 is out of range: must lie in [1, 89] deg"},
      {{"--friction-angle", "45:20:3", "--bulk-density", "1400", "--velocity", "0.1"}, "LO <= HI"},
      {{"--friction-angle", "20:45:1", "--bulk-density", "1400", "--velocity", "0.1"}, "N = 1 is out of range"},
      {{"--friction-angle", "20:x", "--bulk-density", "1400", "--velocity", "0.1"}, "'x' is not a number"},
      {{"--friction-angle", "20:45:2:3", "--bulk-density", "1400", "--velocity", "0.1"}, "is not LO:HI:N"},
      {{"--friction-angle", "20:45", "--bulk-density", "1400", "--velocity", "0.1", "--trajectory",
        "t.csv"}, "--trajectory takes one case, not a range"},
      {{"--friction-angle", "1:89:400", "--bulk-density", "300:3000:400", "--velocity", "0.1"},
       "the ranges give 160000 points: at most 100000"},
  };
  for (const auto& [args, says] : bad) {
    const Outcome r = predict(plus(kPhobosSphere, args));
    EXPECT_EQ(r.rc, 2) << says;
    EXPECT_TRUE(r.out.empty()) << says;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  }
}

}  // namespace
}  // namespace regolith::cli
