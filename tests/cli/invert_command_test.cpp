#include "regolith/cli/invert_command.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace regolith::cli {
namespace {

struct Outcome {
  int rc;
  std::string out, err;
};

Outcome invert(std::vector<std::string> args) {
  std::ostringstream out, err;
  const int rc = invert_command(args, out, err);
  return {rc, out.str(), err.str()};
}

// The paper's sphere at 0.1 m/s on Phobos; 0.0739 m is the model's depth at 22 deg, 1400 kg/m^3.
const std::vector<std::string> kBase{"--mass", "1", "--diameter", "0.1", "--gravity", "0.006",
                                     "--velocity", "0.1", "--depth", "0.07389602834437785",
                                     "--depth-sigma", "0.005"};

std::vector<std::string> with(std::vector<std::string> base, std::vector<std::string> extra) {
  base.insert(base.end(), extra.begin(), extra.end());
  return base;
}

std::string temp_path(const std::string& name) {
  return "/tmp/regolith_test_" + std::to_string(::getpid()) + "_" + name;
}

bool exists(const std::string& path) { return std::ifstream(path).good(); }

TEST(InvertCommand, JsonHasEveryDesignKey) {
  const Outcome r = invert(with(kBase, {"--solve-for", "friction-angle", "--bulk-density", "1400",
                                        "--format", "json"}));
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"solve_for", "median", "map", "ci68", "ci95", "method", "flags", "unit",
                        "nuisance", "reachable_depth"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["solve_for"], "friction-angle");
  EXPECT_EQ(j["method"], "grid");
  EXPECT_EQ(j["nuisance"], "none");
  EXPECT_EQ(j["ci68"].size(), 2u);
  // 0.5 deg: a 7 % depth sigma gives a posterior about 1.5 deg wide around the 22 deg truth.
  EXPECT_NEAR(j["median"].get<double>(), 22.0, 0.5);
  EXPECT_LT(j["ci95"][0].get<double>(), j["ci68"][0].get<double>());
  EXPECT_GT(j["ci95"][1].get<double>(), j["ci68"][1].get<double>());
}

TEST(InvertCommand, NuisanceIsStatedAndCsvHasTheKeys) {
  const Outcome r = invert(with(kBase, {"--velocity-sigma", "0.005", "--solve-for",
                                        "friction-angle", "--bulk-density", "1400",
                                        "--bulk-density-sigma", "100", "--format", "csv"}));
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, r.out.find('\n')),
            "solve_for,unit,median,map,ci68_lo,ci68_hi,ci95_lo,ci95_hi,method,nuisance,flags");
  EXPECT_NE(r.out.find("gauss-hermite"), std::string::npos);
  EXPECT_NE(r.out.find("(bulk-density)"), std::string::npos);
}

TEST(InvertCommand, TableNamesTheMethodAndFlags) {
  const Outcome r = invert({"--mass", "1", "--diameter", "0.1", "--gravity", "9.81", "--froude",
                            "3", "--depth", "0.0001", "--depth-sigma", "0.00001", "--solve-for",
                            "friction-angle", "--bulk-density", "1400"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("method grid"), std::string::npos);
  EXPECT_NE(r.out.find("observation_outside_model_range"), std::string::npos);
  EXPECT_NE(r.out.find("note: observation_outside_model_range: depth 0.0001 m"), std::string::npos);
}

TEST(InvertCommand, MarkdownTable) {
  const Outcome r = invert(with(kBase, {"--solve-for", "friction-angle", "--bulk-density", "1400",
                                        "--format", "markdown"}));
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("| median"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| 95 % interval"), std::string::npos) << r.out;
}

TEST(InvertCommand, PosteriorFileIsWrittenAndNothingOnError) {
  const std::string path = temp_path("posterior.csv");
  std::remove(path.c_str());
  const Outcome r = invert(with(kBase, {"--solve-for", "bulk-density", "--friction-angle", "22",
                                        "--posterior", path, "--format", "json"}));
  ASSERT_EQ(r.rc, 0) << r.err;
  std::ifstream f(path);
  std::string line, header;
  int rows = 0;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header.empty()) header = line;
    else ++rows;
  }
  std::remove(path.c_str());
  EXPECT_EQ(header, "bulk_density,density,cdf");
  EXPECT_EQ(rows, 401);
  const Outcome bad = invert(with(kBase, {"--solve-for", "bulk-density", "--friction-angle", "95",
                                          "--posterior", path}));
  EXPECT_EQ(bad.rc, 2);
  EXPECT_FALSE(exists(path));
}

TEST(InvertCommand, BadInputIsOneLineNamingTheFieldAndExit2) {
  struct Bad {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<std::string> phi{"--solve-for", "friction-angle", "--bulk-density", "1400"};
  auto base_with = [&](std::vector<std::string> a) { return with(with(kBase, phi), a); };
  const std::vector<Bad> cases{
      {{"--mass", "1", "--diameter", "0.1", "--gravity", "0.006", "--velocity", "0.1", "--depth",
        "0.07", "--depth-sigma", "0", "--solve-for", "friction-angle", "--bulk-density", "1400"},
       "--depth-sigma = 0 is out of range: must be a finite number > 0 (m)"},
      {{"--mass", "1", "--diameter", "0.1", "--gravity", "0.006", "--velocity", "0.1", "--depth",
        "0", "--depth-sigma", "0.005", "--solve-for", "friction-angle", "--bulk-density", "1400"},
       "--depth = 0 is out of range: must be a finite number > 0 (m)"},
      {base_with({"--velocity-sigma=-0.1"}),
       "--velocity-sigma = -0.1 is out of range: must be a finite number > 0 (m/s)"},
      {base_with({"--friction-angle-range", "40:30"}),
       "--friction-angle-range = 40:30 is out of range: must be LO:HI with 0 < LO < HI < 90 (degrees)"},
      {base_with({"--friction-angle-range", "30:30"}),
       "--friction-angle-range = 30:30 is out of range: must be LO:HI with 0 < LO < HI < 90 (degrees)"},
      {base_with({"--friction-angle-range", "10:95"}),
       "--friction-angle-range = 10:95 is out of range: must be LO:HI with 0 < LO < HI < 90 (degrees)"},
      {base_with({"--friction-angle-range", "ten"}),
       "--friction-angle-range = 'ten' is not LO:HI (0 < LO < HI < 90 (degrees))"},
      {base_with({"--bulk-density-range", "300:3500"}),
       "--bulk-density-range applies only with --solve-for bulk-density"},
      {base_with({"--friction-angle", "22"}),
       "--friction-angle cannot be given with --solve-for friction-angle: it is the unknown (its "
       "prior is --friction-angle-range)"},
      {base_with({"--duration", "2.3"}), "--duration-sigma is required with --duration (s)"},
      {base_with({"--duration", "2.3", "--duration-sigma", "0"}),
       "--duration-sigma = 0 is out of range: must be a finite number > 0 (s)"},
      {base_with({"--method", "mcmc"}),
       "--method = mcmc is not available yet in this version: use grid"},
      {base_with({"--method", "lsq"}),
       "--method = lsq is not available yet in this version: use grid"},
      {base_with({"--method", "anneal"}), "--method = anneal is not accepted: use grid"},
      {base_with({"--format", "xml"}), "--format = xml is not accepted"},
      {with(kBase, {"--solve-for", "both", "--bulk-density", "1400"}),
       "--solve-for = both is not available yet in this version: use friction-angle or bulk-density"},
      {with(kBase, {"--solve-for", "porosity"}),
       "--solve-for = porosity is not accepted: use friction-angle or bulk-density"},
      {kBase, "--solve-for is required: friction-angle or bulk-density"},
      {with(kBase, {"--solve-for", "friction-angle"}),
       "--bulk-density is required with --solve-for friction-angle (kg/m^3)"},
      {with(kBase, {"--solve-for", "bulk-density", "--friction-angle", "90"}),
       "--friction-angle = 90 is out of range: must lie in (0, 90) degrees"},
      {with(kBase, {"--solve-for", "bulk-density", "--friction-angle", "22", "--bulk-density-range",
                    "0:3000"}),
       "--bulk-density-range = 0:3000 is out of range: must be LO:HI with 0 < LO < HI, finite (kg/m^3)"},
      {{"--mass", "1", "--diameter", "0.1", "--gravity", "0.006", "--froude", "4", "--depth",
        "0.07", "--depth-sigma", "0.005", "--velocity-sigma", "0.01", "--solve-for",
        "friction-angle", "--bulk-density", "1400"},
       "--velocity-sigma needs --velocity"},
      {base_with({"--bulk-density-sigma", "abc"}), "--bulk-density-sigma = 'abc' is not a number"},
      {base_with({"--nuisance-points", "0"}),
       "--nuisance-points = 0 is out of range: must be an integer in [1, 64]"},
      {{"--mass", "1000", "--diameter", "0.1", "--gravity", "1.62", "--froude", "2", "--depth",
        "0.1", "--depth-sigma", "0.01", "--solve-for", "friction-angle", "--bulk-density", "50",
        "--friction-angle-range", "10:20"},
       "no friction-angle in the prior range 10:20 deg stops the projectile"},
  };
  for (const auto& b : cases) {
    const Outcome r = invert(b.args);
    EXPECT_EQ(r.rc, 2) << b.message;
    EXPECT_EQ(r.out, "");
    EXPECT_NE(r.err.find(b.message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

TEST(InvertCommand, HelpHasAnExample) {
  const Outcome r = invert({"--help"});
  EXPECT_EQ(r.rc, 0);
  EXPECT_NE(r.out.find("regolith invert --mass 1"), std::string::npos);
}

}  // namespace
}  // namespace regolith::cli
