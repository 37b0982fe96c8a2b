#include "regolith/cli/invert_command.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <unistd.h>

#include "cli/command_outcome.h"
#include "regolith/cli/invert_report.h"
#include "regolith/inversion/site_grid.h"

namespace regolith::cli {
namespace {

using test::Outcome;

Outcome invert(const std::vector<std::string>& args) { return test::run_command(invert_command, args); }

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
            "solve_for,unit,median,map,ci68_lo,ci68_hi,ci95_lo,ci95_hi,method,nuisance,flags,"
            "diameter_used,diameter_source,projectile_density_used,projectile_density_source,"
            "froude,regime,warnings");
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
      {base_with({"--method", "anneal"}), "--method = anneal is not accepted: use grid, mcmc or lsq"},
      {base_with({"--format", "xml"}), "--format = xml is not accepted"},
      {with(kBase, {"--solve-for", "both", "--bulk-density", "1400"}),
       "--bulk-density cannot be given with --solve-for both: it is an unknown"},
      {with(kBase, {"--solve-for", "porosity"}),
       "--solve-for = porosity is not accepted: use friction-angle, bulk-density or both"},
      {kBase, "--solve-for is required: friction-angle, bulk-density or both"},
      {with(kBase, {"--solve-for", "friction-angle"}),
       "--bulk-density is required with --solve-for friction-angle (kg/m^3)"},
      {with(kBase, {"--solve-for", "bulk-density", "--friction-angle", "90"}),
       "--friction-angle = 90 is out of range: must lie in (0, 90) degrees"},
      {with(kBase, {"--solve-for", "bulk-density", "--friction-angle", "22", "--bulk-density-range",
                    "0:3000"}),
       "--bulk-density-range = 0:3000 is out of range: must be LO:HI with 1 <= LO < HI <= 30000 (kg/m^3)"},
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

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream is(text);
  for (std::string l; std::getline(is, l);) out.push_back(l);
  return out;
}

TEST(InvertCommand, BothFromOneDepthIsFlaggedDegenerate) {
  const Outcome r = invert(with(kBase, {"--solve-for", "both", "--format", "json"}));
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["solve_for"], "both");
  for (const char* k : {"friction_angle_median", "friction_angle_ci95", "bulk_density_median",
                        "bulk_density_ci68"})
    EXPECT_TRUE(j.contains(k)) << k;
  const auto flags = j["flags"].get<std::vector<std::string>>();
  EXPECT_NE(std::find(flags.begin(), flags.end(), "degenerate"), flags.end()) << r.out;
}

TEST(InvertCommand, ExtraNuisanceGoesToTheSiteGridAndIsStated) {
  const Outcome r = invert(with(kBase, {"--solve-for", "friction-angle", "--bulk-density", "1400",
                                        "--gravity-sigma", "0.0003", "--alpha-sigma", "1",
                                        "--format", "json"}));
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const std::string n = j["nuisance"];
  EXPECT_NE(n.find("(gravity)"), std::string::npos) << n;
  EXPECT_NE(n.find("(alpha)"), std::string::npos) << n;
}

TEST(InvertCommand, BatchRowsAppendTheResultColumns) {
  const std::string path = temp_path("obs.csv");
  write_text(path,
             "id,mass,diameter,velocity,depth,depth_sigma\n"
             "a,1,0.1,0.1,0.07389602834437785,0.005\n"
             "b,1,0.1,0.1,0.07389602834437785,0.010\n");
  const Outcome r = invert({"--batch", path, "--gravity", "0.006", "--solve-for", "friction-angle",
                            "--bulk-density", "1400", "--format", "csv"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto l = lines_of(r.out);
  ASSERT_EQ(l.size(), 3u) << r.out;
  EXPECT_EQ(l[0], "id,mass,diameter,velocity,depth,depth_sigma,median,map,ci68_lo,ci68_hi,"
                  "ci95_lo,ci95_hi,method,flags,diameter_used,diameter_source,"
                  "projectile_density_used,projectile_density_source,froude,regime,warnings");
  EXPECT_EQ(l[1].rfind("a,1,0.1,0.1,0.07389602834437785,0.005,", 0), 0u) << l[1];
  // The same row inverted alone gives the same numbers.
  const Outcome one = invert(with(kBase, {"--solve-for", "friction-angle", "--bulk-density",
                                          "1400", "--format", "csv"}));
  const auto lo = lines_of(one.out);
  const std::string median_alone = lo[1].substr(lo[1].find("deg,") + 4);
  const std::string tail = l[1].substr(std::string("a,1,0.1,0.1,0.07389602834437785,0.005,").size());
  EXPECT_EQ(tail.substr(0, tail.find(',')), median_alone.substr(0, median_alone.find(',')));
  std::remove(path.c_str());
}

TEST(InvertCommand, BatchSitesCombineImpactsIntoOnePosterior) {
  const std::string path = temp_path("site.csv");
  write_text(path,
             "site,mass,diameter,velocity,depth,depth_sigma\n"
             "north,1,0.1,0.05,0.03,0.004\n"
             "north,1,0.1,0.3,0.12,0.004\n"
             "south,1,0.1,0.1,0.06,0.004\n");
  const Outcome r = invert({"--batch", path, "--gravity", "0.0057", "--solve-for",
                            "friction-angle", "--bulk-density", "1400", "--format", "csv"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto l = lines_of(r.out);
  ASSERT_EQ(l.size(), 3u) << r.out;
  EXPECT_EQ(l[0].rfind("site,impacts,lines,median,", 0), 0u) << l[0];
  EXPECT_EQ(l[1].rfind("north,2,2;3,", 0), 0u) << l[1];
  EXPECT_EQ(l[2].rfind("south,1,4,", 0), 0u) << l[2];

  // A site whose rows disagree on gravity is rejected, naming the line and column.
  write_text(path,
             "site,gravity,mass,diameter,velocity,depth,depth_sigma\n"
             "x,0.0057,1,0.1,0.05,0.03,0.004\n"
             "x,0.006,1,0.1,0.3,0.12,0.004\n");
  const Outcome bad = invert({"--batch", path, "--solve-for", "friction-angle", "--bulk-density",
                              "1400"});
  EXPECT_EQ(bad.rc, 2);
  EXPECT_NE(bad.err.find("line 3: gravity = '0.006' differs from '0.0057'"), std::string::npos)
      << bad.err;
  EXPECT_EQ(bad.out, "");
  std::remove(path.c_str());
}

TEST(InvertCommand, BatchBadRowNamesItsLineOrIsReportedWithKeepGoing) {
  const std::string path = temp_path("badrow.csv");
  write_text(path,
             "mass,diameter,velocity,depth,depth_sigma\n"
             "1,0.1,0.1,0.0739,0.005\n"
             "1,0.1,0.1,0.0739,-1\n");
  const std::vector<std::string> common{"--batch", path, "--gravity", "0.006", "--solve-for",
                                        "friction-angle", "--bulk-density", "1400", "--format",
                                        "csv"};
  const Outcome r = invert(common);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("line 3: depth_sigma = -1 is out of range"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  const Outcome k = invert(with(common, {"--keep-going"}));
  ASSERT_EQ(k.rc, 0) << k.err;
  const auto l = lines_of(k.out);
  ASSERT_EQ(l.size(), 3u);
  EXPECT_NE(l[0].find(",error"), std::string::npos);
  EXPECT_NE(l[2].find("depth_sigma = -1 is out of range"), std::string::npos) << l[2];
  std::remove(path.c_str());
}

// --batch solves rows on worker threads, each result in its own slot: the output is the same
// bytes at any thread count, in every format, and the error without --keep-going is the first
// failing row in file order (rows 3 and 5 cannot arrest: no angle stops 1000 kg on 10 kg/m^3).
TEST(InvertCommand, BatchOutputIsTheSameAtAnyThreadCount) {
  const std::string path = temp_path("threads.csv");
  write_text(path,
             "id,mass,velocity,velocity_sigma,depth,depth_sigma,duration,duration_sigma,bulk_density\n"
             "a,1,1,0.05,0.05,0.002,,,1400\n"
             "b,1,2,0.05,0.08,0.002,,,1400\n"
             "c,1000,0.1,,0.05,0.005,,,10\n"
             "d,1,1.5,0.05,0.06,0.002,0.06,0.003,1400\n"
             "e,1000,0.2,,0.05,0.005,,,10\n"
             "f,1,0.5,0.05,0.03,0.002,,,1400\n");
  const std::vector<std::string> common{"--batch", path, "--diameter", "0.1", "--gravity", "9.81",
                                        "--solve-for", "friction-angle", "--quiet"};
  for (const std::string fmt : {"json", "csv", "table", "markdown"}) {
    const Outcome one = invert(with(common, {"--keep-going", "--format", fmt, "--threads", "1"}));
    ASSERT_EQ(one.rc, 0) << one.err;
    for (const std::string n : {"2", "3", "7"}) {
      const Outcome many = invert(with(common, {"--keep-going", "--format", fmt, "--threads", n}));
      ASSERT_EQ(many.rc, 0) << many.err;
      EXPECT_EQ(many.out, one.out) << fmt << " at " << n << " threads";
    }
  }
  for (const std::string n : {"1", "2", "7"}) {
    const Outcome r = invert(with(common, {"--threads", n}));
    EXPECT_EQ(r.rc, 2);
    EXPECT_NE(r.err.find(path + " line 4: no friction-angle in the prior range"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;   // one line: row c's
    EXPECT_EQ(r.out, "");
  }
  const Outcome bad = invert(with(common, {"--threads", "0"}));
  EXPECT_EQ(bad.rc, 2);
  EXPECT_NE(bad.err.find("--threads = 0 is out of range"), std::string::npos) << bad.err;
  std::remove(path.c_str());
}

TEST(InvertCommand, ABatchOfOneLargeSiteIsTheSameOnAnyNumberOfThreads) {
  // 30 drops, each speed to 3 %, the bulk density known to 100 kg/m^3: large enough that the
  // site's impacts are shared over the threads the batch gives its only site.
  const std::string path = temp_path("large_site.csv");
  std::string csv = "site,mass,diameter,velocity,velocity_sigma,depth,depth_sigma\n";
  for (int i = 0; i < 30; ++i) {
    const double v = 0.05 + 0.005 * i;
    csv += "a,1,0.1," + std::to_string(v) + "," + std::to_string(0.03 * v) + "," +
           std::to_string(0.03 + 0.002 * i) + ",0.004\n";
  }
  write_text(path, csv);
  const std::vector<std::string> args{"--batch", path, "--gravity", "0.006", "--solve-for",
                                      "friction-angle", "--bulk-density", "1400",
                                      "--bulk-density-sigma", "100", "--nuisance-points", "9",
                                      "--format", "json", "--quiet"};
  const Outcome one = invert(with(args, {"--threads", "1"}));
  ASSERT_EQ(one.rc, 0) << one.err;
  const Outcome two = invert(with(args, {"--threads", "2"}));
  ASSERT_EQ(two.rc, 0) << two.err;
  EXPECT_EQ(two.out, one.out);
  std::remove(path.c_str());
}

TEST(InvertCommand, OneTwoParameterInversionIsTheSameOnAnyNumberOfThreads) {
  // The paper's sphere on Phobos, depth and duration: the grid's rows split over the threads.
  const std::vector<std::string> args{"--mass", "1", "--diameter", "0.1", "--gravity", "0.006",
                                      "--velocity", "0.142512", "--depth", "0.0384",
                                      "--depth-sigma", "0.005", "--duration", "0.9776",
                                      "--duration-sigma", "0.0293", "--solve-for", "both",
                                      "--format", "json", "--quiet"};
  const Outcome one = invert(with(args, {"--threads", "1"}));
  ASSERT_EQ(one.rc, 0) << one.err;
  EXPECT_NE(one.out.find("\"evaluations\""), std::string::npos) << one.out;
  for (const std::string n : {"2", "3"}) {
    const Outcome many = invert(with(args, {"--threads", n}));
    ASSERT_EQ(many.rc, 0) << many.err;
    EXPECT_EQ(many.out, one.out) << n << " threads";
  }
}

TEST(InvertCommand, PlotIsAPngOrAClearError) {
  const std::string png = temp_path("post.png");
  std::remove(png.c_str());
  const Outcome r = invert(with(kBase, {"--solve-for", "friction-angle", "--bulk-density", "1400",
                                        "--plot", png}));
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
    EXPECT_EQ(r.rc, 2);
    EXPECT_NE(r.err.find("needs gnuplot"), std::string::npos);
    return;
  }
  ASSERT_EQ(r.rc, 0) << r.err;
  std::ifstream f(png, std::ios::binary);
  char sig[8] = {};
  f.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  std::remove(png.c_str());
  const std::string png2 = temp_path("post2.png");
  const Outcome two = invert(with(kBase, {"--solve-for", "both", "--duration", "2.31",
                                          "--duration-sigma", "0.05", "--plot", png2}));
  ASSERT_EQ(two.rc, 0) << two.err;
  EXPECT_TRUE(exists(png2));
  std::remove(png2.c_str());
}

TEST(InvertCommand, McmcIsReproducibleForASeedAndWritesItsSamples) {
  const std::string samples = temp_path("samples.csv");
  const auto args = with(kBase, {"--velocity-sigma", "0.005", "--solve-for", "friction-angle",
                                 "--bulk-density", "1400", "--method", "mcmc", "--seed", "7",
                                 "--format", "json"});
  const Outcome a = invert(with(args, {"--samples", samples}));
  const Outcome b = invert(args);
  ASSERT_EQ(a.rc, 0) << a.err;
  EXPECT_EQ(a.out.substr(0, a.out.find("\"evaluations\"")),
            b.out.substr(0, b.out.find("\"evaluations\"")));   // same seed, same chain
  const auto j = nlohmann::json::parse(a.out);
  EXPECT_EQ(j["method"], "mcmc");
  for (const char* k : {"acceptance_fraction", "autocorrelation_time_steps",
                        "friction_angle_effective_sample_size", "friction_angle_split_rhat"})
    EXPECT_TRUE(j.contains(k)) << k;
  // Against the grid: the same posterior; 0.3 deg is several Monte Carlo errors of a median from
  // ~2,000 effective samples of a posterior ~1.5 deg wide (sd/sqrt(ESS) ~ 0.03 deg).
  const Outcome g = invert(with(kBase, {"--velocity-sigma", "0.005", "--solve-for",
                                        "friction-angle", "--bulk-density", "1400", "--format",
                                        "json"}));
  const auto jg = nlohmann::json::parse(g.out);
  EXPECT_NEAR(j["median"].get<double>(), jg["median"].get<double>(), 0.3);
  const auto rows = lines_of([&] {
    std::ifstream f(samples);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  }());
  ASSERT_GT(rows.size(), 100u);
  EXPECT_EQ(rows[2], "friction_angle_deg,u_velocity[0],log_density");
  std::remove(samples.c_str());
  const Outcome other = invert(with(kBase, {"--velocity-sigma", "0.005", "--solve-for",
                                            "friction-angle", "--bulk-density", "1400", "--method",
                                            "mcmc", "--seed", "8", "--format", "json"}));
  EXPECT_NE(other.out, a.out);
}

TEST(InvertCommand, LsqReportsItsBandAndChecks) {
  const Outcome r = invert(with(kBase, {"--solve-for", "friction-angle", "--bulk-density", "1400",
                                        "--method", "lsq", "--format", "json"}));
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "lsq");
  EXPECT_EQ(j["median"], j["map"]);
  EXPECT_TRUE(j.contains("condition_number"));
  // One depth, both free: the fit's covariance is rank-deficient and the pair degenerate.
  const Outcome both = invert(with(kBase, {"--solve-for", "both", "--method", "lsq", "--format",
                                           "json"}));
  ASSERT_EQ(both.rc, 0) << both.err;
  const auto flags = nlohmann::json::parse(both.out)["flags"].get<std::vector<std::string>>();
  EXPECT_NE(std::find(flags.begin(), flags.end(), "degenerate"), flags.end()) << both.out;
}

TEST(InvertCommand, MethodOptionsAreCheckedAndNamed) {
  const auto base = with(kBase, {"--solve-for", "friction-angle", "--bulk-density", "1400"});
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {with(base, {"--seed", "3"}), "--seed applies only with --method mcmc"},
      {with(base, {"--method", "mcmc", "--walkers", "5"}), "walkers"},
      {with(base, {"--method", "mcmc", "--steps", "10"}),
       "--steps = 10 is out of range: must be an integer in [100, 1e+08]"},
      {with(base, {"--method", "mcmc", "--seed", "-1"}),
       "--seed = -1 is out of range: must be an integer in [0, 9e+15]"},
      {with(kBase, {"--solve-for", "both", "--method", "mcmc", "--plot", "x.png"}),
       "--plot and --posterior with --solve-for both need --method grid"},
  };
  for (const auto& [args, msg] : cases) {
    const Outcome r = invert(args);
    EXPECT_EQ(r.rc, 2) << msg;
    EXPECT_NE(r.err.find(msg), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

TEST(InvertCommand, ConstantsFileCovarianceWidensTheBand) {
  const std::string path = temp_path("constants.toml");
  write_text(path,
             "schema = \"regolith-constants-1\"\nmethod = \"test\"\nsource = \"test\"\n"
             "[scaling]\nalpha = 19.6\neta = 3.7\nz1_ratio = 0.4\n"
             "covariance = [[4.0, 0.3, 0.0], [0.3, 0.25, 0.0], [0.0, 0.0, 0.0]]\n");
  const auto args = with(kBase, {"--solve-for", "friction-angle", "--bulk-density", "1400",
                                 "--format", "json"});
  const Outcome exact = invert(args);
  const Outcome cov = invert(with(args, {"--constants", path}));
  ASSERT_EQ(cov.rc, 0) << cov.err;
  const auto je = nlohmann::json::parse(exact.out), jc = nlohmann::json::parse(cov.out);
  auto width = [](const nlohmann::json& j) {
    return j["ci68"][1].get<double>() - j["ci68"][0].get<double>();
  };
  EXPECT_GT(width(jc), 1.05 * width(je));
  const std::string n = jc["nuisance"];
  EXPECT_NE(n.find("(alpha)"), std::string::npos) << n;
  EXPECT_NE(n.find("(eta)"), std::string::npos) << n;
  const Outcome both = invert(with(args, {"--constants", path, "--alpha", "20"}));
  EXPECT_EQ(both.rc, 2);
  EXPECT_NE(both.err.find("--alpha cannot be combined with --constants"), std::string::npos);
  const Outcome missing = invert(with(args, {"--constants", path + ".none"}));
  EXPECT_EQ(missing.rc, 2);
  EXPECT_NE(missing.err.find("--constants"), std::string::npos) << missing.err;
  std::remove(path.c_str());
}

TEST(InvertCommand, HelpHasAnExample) {
  const Outcome r = invert({"--help"});
  EXPECT_EQ(r.rc, 0);
  EXPECT_NE(r.out.find("regolith invert --mass 1"), std::string::npos);
}

// ---- Batch output in every format, caveats, inputs at the edges ----------------------------

const std::vector<std::string> kPhiKnownRho{"--gravity", "0.006", "--solve-for", "friction-angle",
                                            "--bulk-density", "1400"};

// Markdown: the same number of unescaped '|' on every line (one column count).
void expect_one_markdown_column_count(const std::string& text) {
  const auto l = lines_of(text);
  ASSERT_GE(l.size(), 3u) << text;
  auto bars = [](const std::string& line) {
    int n = 0;
    for (std::size_t i = 0; i < line.size(); ++i)
      if (line[i] == '|' && (i == 0 || line[i - 1] != '\\')) ++n;
    return n;
  };
  for (const auto& line : l) EXPECT_EQ(bars(line), bars(l[0])) << line;
}

// Plain table: every line padded to the same columns, so of one length.
void expect_one_table_width(const std::string& text) {
  const auto l = lines_of(text);
  ASSERT_GE(l.size(), 2u) << text;
  for (const auto& line : l) EXPECT_EQ(line.size(), l[0].size()) << line;
}

struct BatchFile {
  std::string name, text;
  std::vector<std::string> extra;   // flags besides the file
  std::size_t rows;                 // output rows expected
};

std::vector<BatchFile> batch_files() {
  const std::string one = "id,mass,diameter,velocity,depth,depth_sigma\n"
                          "a,1,0.1,0.1,0.0739,0.005\n";
  std::string many = "id,mass,diameter,velocity,depth,depth_sigma\n";
  for (int i = 0; i < 5; ++i)
    many += "r" + std::to_string(i) + ",1,0.1," + std::to_string(0.05 + 0.02 * i) + ",0.06,0.005\n";
  const std::string sites = "site,mass,diameter,velocity,depth,depth_sigma\n"
                            "north,1,0.1,0.05,0.03,0.004\n"
                            "north,1,0.1,0.3,0.12,0.004\n"
                            "south,1,0.1,0.1,0.06,0.004\n";
  const std::string both = "id,mass,diameter,velocity,depth,depth_sigma,duration,duration_sigma\n"
                           "a,1,0.1,0.1,0.0739,0.003,2.31,0.05\n";
  const std::string bad = "id,mass,diameter,velocity,depth,depth_sigma\n"
                          "a,1,0.1,0.1,0.0739,0.005\n"
                          "b,1,0.1,0.1,0.0739,-1\n";
  return {{"one", one, kPhiKnownRho, 1},
          {"many", many, kPhiKnownRho, 5},
          {"sites", sites, kPhiKnownRho, 2},
          {"both", both, {"--gravity", "0.006", "--solve-for", "both"}, 1},
          {"keep-going", bad, with(kPhiKnownRho, {"--keep-going"}), 2}};
}

TEST(InvertCommand, BatchJsonParsesForEveryKindOfFile) {
  // Formerly a segmentation fault: the rows' JSON walked a destroyed temporary.
  for (const auto& f : batch_files()) {
    const std::string path = temp_path("json_" + f.name + ".csv");
    write_text(path, f.text);
    const Outcome r = invert(with({"--batch", path, "--format", "json"}, f.extra));
    ASSERT_EQ(r.rc, 0) << f.name << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_TRUE(j.is_array()) << f.name;
    ASSERT_EQ(j.size(), f.rows) << f.name;
    for (const auto& row : j) {
      EXPECT_TRUE(row.contains("lines")) << f.name;
      EXPECT_TRUE(row.contains("error") || row.contains("flags")) << f.name;
      if (row.contains("flags")) {
        EXPECT_TRUE(row.contains("derived_inputs")) << f.name;
        EXPECT_TRUE(row.contains("warnings")) << f.name;
      }
    }
    if (f.name == "sites") {
      EXPECT_EQ(j[0]["site"], "north");
    }
    if (f.name == "one") {
      EXPECT_EQ(j[0]["id"], "a");
      EXPECT_TRUE(j[0]["mass"].is_number());   // numeric cells as numbers
    }
    if (f.name == "keep-going") {
      EXPECT_NE(j[1]["error"].get<std::string>().find("depth_sigma = -1 is out of range"),
                std::string::npos);
    }
    std::remove(path.c_str());
  }
}

TEST(InvertCommand, BatchTableAndMarkdownAreTablesOfOneColumnCount) {
  // Formerly CSV whatever --format said.
  for (const auto& f : batch_files()) {
    const std::string path = temp_path("table_" + f.name + ".csv");
    write_text(path, f.text);
    const Outcome md = invert(with({"--batch", path, "--format", "markdown"}, f.extra));
    ASSERT_EQ(md.rc, 0) << f.name << ": " << md.err;
    EXPECT_EQ(md.out.rfind("| ", 0), 0u) << md.out;
    EXPECT_EQ(lines_of(md.out).size(), f.rows + 2) << md.out;   // header, rule, rows
    expect_one_markdown_column_count(md.out);
    const Outcome t = invert(with({"--batch", path, "--format", "table"}, f.extra));
    ASSERT_EQ(t.rc, 0) << f.name << ": " << t.err;
    EXPECT_EQ(lines_of(t.out).size(), f.rows + 1) << t.out;
    EXPECT_EQ(t.out.find("mass,diameter"), std::string::npos) << t.out;   // not the CSV
    expect_one_table_width(t.out);
    EXPECT_NE(t.out.find("median"), std::string::npos) << t.out;
    std::remove(path.c_str());
  }
}

TEST(InvertCommand, BatchMarkdownEscapesABarInALabel) {
  const std::string path = temp_path("bar.csv");
  write_text(path, "label,mass,diameter,velocity,depth,depth_sigma\n"
                   "a|b,1,0.1,0.1,0.0739,0.005\n");
  const Outcome r = invert(with({"--batch", path, "--format", "markdown"}, kPhiKnownRho));
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("a\\|b"), std::string::npos) << r.out;
  expect_one_markdown_column_count(r.out);
  std::remove(path.c_str());
}

TEST(InvertCommand, BatchFlagAndColumnForOneFieldIsExit2NamingBoth) {
  const std::string path = temp_path("gravity_col.csv");
  write_text(path, "gravity,mass,diameter,velocity,depth,depth_sigma\n"
                   "0.006,1,0.1,0.1,0.0739,0.005\n");
  const Outcome r = invert({"--batch", path, "--gravity", "1", "--solve-for", "friction-angle",
                            "--bulk-density", "1400"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("--gravity cannot be combined with the gravity column of " + path),
            std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  // A flag for a column the file lacks still fills it.
  const Outcome ok = invert({"--batch", path, "--solve-for", "friction-angle", "--bulk-density",
                             "1400"});
  EXPECT_EQ(ok.rc, 0) << ok.err;
  std::remove(path.c_str());
}

// Fr = 1 / sqrt(2e-4 x 1) = 70.7: beyond the tested Fr <= 10.
const std::vector<std::string> kHighFroude{"--mass", "100", "--diameter", "1", "--gravity", "2e-4",
                                           "--velocity", "1", "--depth", "0.5", "--depth-sigma",
                                           "0.05", "--solve-for", "friction-angle",
                                           "--bulk-density", "1400"};

TEST(InvertCommand, BeyondTheTestedFroudeNumberIsSaidInEveryFormat) {
  const Outcome t = invert(kHighFroude);
  ASSERT_EQ(t.rc, 0) << t.err;
  EXPECT_NE(t.out.find("warning: Fr = 70.71 > 10: beyond the range the model was tested on"),
            std::string::npos) << t.out;
  EXPECT_NE(t.out.find("beyond_tested_froude"), std::string::npos) << t.out;
  const Outcome md = invert(with(kHighFroude, {"--format", "markdown"}));
  EXPECT_NE(md.out.find("warning: Fr = 70.71 > 10"), std::string::npos) << md.out;
  const Outcome csv = invert(with(kHighFroude, {"--format", "csv"}));
  ASSERT_EQ(csv.rc, 0);
  const auto l = lines_of(csv.out);
  ASSERT_EQ(l.size(), 2u) << csv.out;
  EXPECT_NE(l[0].find(",flags,"), std::string::npos);
  EXPECT_NE(l[0].find(",warnings"), std::string::npos);
  EXPECT_NE(l[1].find("beyond_tested_froude"), std::string::npos);
  EXPECT_NE(l[1].find("Fr = 70.71 > 10"), std::string::npos);
  const auto j = nlohmann::json::parse(invert(with(kHighFroude, {"--format", "json"})).out);
  const auto flags = j["flags"].get<std::vector<std::string>>();
  EXPECT_NE(std::find(flags.begin(), flags.end(), "beyond_tested_froude"), flags.end());
  ASSERT_EQ(j["warnings"].size(), 1u);
  EXPECT_NE(j["warnings"][0].get<std::string>().find("Fr = 70.71 > 10"), std::string::npos);
  // 1e-12: the Froude number is v / sqrt(g D), one division and a square root.
  EXPECT_NEAR(j["derived_inputs"][0]["froude"].get<double>(), 1.0 / std::sqrt(2e-4), 1e-12);
  // In a batch row too.
  const std::string path = temp_path("fr.csv");
  write_text(path, "mass,diameter,velocity,depth,depth_sigma\n100,1,1,0.5,0.05\n");
  const Outcome b = invert({"--batch", path, "--gravity", "2e-4", "--solve-for", "friction-angle",
                            "--bulk-density", "1400"});
  ASSERT_EQ(b.rc, 0) << b.err;
  EXPECT_NE(b.out.find("beyond_tested_froude"), std::string::npos) << b.out;
  EXPECT_NE(b.out.find("line 2: Fr = 70.71 > 10"), std::string::npos) << b.out;
  std::remove(path.c_str());
}

TEST(InvertCommand, DerivedInputsAreShownAndSaidToBeDerived) {
  const auto j = nlohmann::json::parse(
      invert(with(kBase, {"--solve-for", "friction-angle", "--bulk-density", "1400", "--format",
                          "json"})).out);
  const auto& d = j["derived_inputs"][0];
  // 1e-12: m / (pi D^3 / 6) is a handful of roundings.
  EXPECT_NEAR(d["projectile_density"].get<double>(), 6.0 / (3.14159265358979323846 * 1e-3),
              1e-12 * 1909.9);
  EXPECT_EQ(d["projectile_density_source"], "sphere");
  EXPECT_EQ(d["diameter_source"], "given");
  EXPECT_TRUE(d["regime"] == "I" || d["regime"] == "II") << d;
  EXPECT_TRUE(j["warnings"].empty());
  const Outcome t = invert(with(kBase, {"--solve-for", "friction-angle", "--bulk-density", "1400"}));
  EXPECT_NE(t.out.find("1909.9 kg/m^3 (derived: m / sphere volume)"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("regime (at the median)"), std::string::npos) << t.out;
}

TEST(InvertCommand, AreaAloneUsesTheEffectiveDiameterAndWarnsOfTheSphereDensity) {
  // An Apollo-like pad: 1800 kg, 0.694 m^2 at 1.62 m/s^2. Formerly: "--diameter is required".
  const std::vector<std::string> pad{"--mass", "1800", "--area", "0.694", "--gravity", "1.62",
                                     "--velocity", "1", "--depth", "0.19", "--depth-sigma", "0.02",
                                     "--solve-for", "friction-angle", "--bulk-density", "1400",
                                     "--format", "json"};
  const Outcome r = invert(pad);
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& d = j["derived_inputs"][0];
  // 1e-15 relative: D' = 2 sqrt(A / pi) evaluated once.
  EXPECT_NEAR(d["diameter"].get<double>(), 2.0 * std::sqrt(0.694 / 3.14159265358979323846),
              1e-15);
  EXPECT_EQ(d["diameter_source"], "area");
  ASSERT_EQ(j["warnings"].size(), 1u) << r.out;
  EXPECT_NE(j["warnings"][0].get<std::string>().find("a lander or a pad is not a sphere"),
            std::string::npos);
  // With the pad's density given there is nothing to warn of.
  const Outcome given = invert(with(pad, {"--projectile-density", "300"}));
  ASSERT_EQ(given.rc, 0) << given.err;
  const auto jg = nlohmann::json::parse(given.out);
  EXPECT_TRUE(jg["warnings"].empty()) << given.out;
  EXPECT_EQ(jg["derived_inputs"][0]["projectile_density_source"], "given");
  // Same D' as predict: a --diameter-sigma needs the diameter it is the sigma of.
  const Outcome sd = invert(with(pad, {"--diameter-sigma", "0.01"}));
  EXPECT_EQ(sd.rc, 2);
  EXPECT_NE(sd.err.find("--diameter-sigma needs --diameter"), std::string::npos) << sd.err;
}

TEST(InvertCommand, FigureCarriesTheFlagsAndDistinctContours) {
  // One parameter against a prior bound (a depth only the largest angles reach).
  inversion::SiteProblem site;
  site.solve_for = inversion::FreeSet::friction_angle;
  site.gravity_mps2.value = 0.006;
  site.bulk_density_kgpm3.value = 1400;
  site.friction_angle_prior = {10.0, 30.0};
  inversion::Impact im;
  im.label = "the impact";
  im.mass_kg.value = 1;
  im.diameter_m.value = 0.1;
  im.velocity_mps.value = 0.1;
  im.obs.depth_m = 0.03;
  im.obs.depth_sigma_m = 0.002;
  site.impacts.push_back(im);
  const auto one = make_report(site, {false}, inversion::site_grid_posterior(
                                                  inversion::JointModel(site)));
  ASSERT_TRUE(one.post.caveats.has(util::Flag::at_prior_bound));
  const FigureScript f1 = figure_script(one);
  EXPECT_NE(f1.script.find("flags: "), std::string::npos);
  EXPECT_NE(f1.script.find("at_prior_bound"), std::string::npos);
  EXPECT_NE(f1.script.find("'prior bound'"), std::string::npos);   // the bound drawn
  // Two parameters: 68 % and 95 % contours in their own styles with a key; marginals in units.
  site.solve_for = inversion::FreeSet::both;
  site.impacts[0].obs.depth_m = 0.0739;
  site.impacts[0].obs.duration_s = 2.31;
  site.impacts[0].obs.duration_sigma_s = 0.05;
  inversion::SiteGridOptions small;
  small.panels_2d = 4;   // a coarse figure grid keeps the test fast; the script is the same
  const auto two = make_report(site, {false},
                               inversion::site_grid_posterior(inversion::JointModel(site), small));
  const FigureScript f2 = figure_script(two);
  EXPECT_NE(f2.script.find("title '68 % HPD'"), std::string::npos) << f2.script;
  EXPECT_NE(f2.script.find("title '95 % HPD'"), std::string::npos);
  EXPECT_NE(f2.script.find("$c68 using 1:2 with lines lw 2.5 lc rgb 'black' dt 1"), std::string::npos);
  EXPECT_NE(f2.script.find("$c95 using 1:2 with lines lw 2 lc rgb '#d95f02' dt 2"), std::string::npos);
  EXPECT_NE(f2.script.find("set ylabel 'density [1/deg]'"), std::string::npos);
  EXPECT_NE(f2.script.find("set xlabel 'density [1/(kg/m^3)]'"), std::string::npos);
}

TEST(InvertCommand, TwoOutputsOnOnePathOrAnOutputOverAnInputIsExit2) {
  const std::string same = temp_path("same.png");
  std::remove(same.c_str());
  const auto args = with(kBase, {"--solve-for", "friction-angle", "--bulk-density", "1400"});
  const Outcome r = invert(with(args, {"--posterior", same, "--plot", same}));
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--plot = " + same + " is also the output --posterior"), std::string::npos)
      << r.err;
  EXPECT_FALSE(exists(same));
  // Spelt differently, the same file.
  const std::string dir = "/tmp/";
  const Outcome dots = invert(with(args, {"--posterior", same, "--plot",
                                          "/tmp/./" + same.substr(dir.size())}));
  EXPECT_EQ(dots.rc, 2) << dots.err;
  // Relative spellings of one file that does not exist yet.
  const Outcome rel = invert(with(args, {"--posterior", "regolith_test_rel.csv", "--plot",
                                         "./regolith_test_rel.csv"}));
  EXPECT_EQ(rel.rc, 2) << rel.err;
  EXPECT_FALSE(exists("regolith_test_rel.csv"));
  // An output over an input.
  const std::string constants = temp_path("in_constants.toml");
  write_text(constants, "schema = \"regolith-constants-1\"\nmethod = \"test\"\nsource = \"t\"\n"
                        "[scaling]\nalpha = 19.6\neta = 3.7\nz1_ratio = 0.4\n");
  const std::string before = [&] {
    std::ifstream f(constants);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  }();
  const Outcome over = invert(with(args, {"--constants", constants, "--posterior", constants}));
  EXPECT_EQ(over.rc, 2);
  EXPECT_NE(over.err.find("--posterior = " + constants + " is also the input --constants"),
            std::string::npos) << over.err;
  std::ifstream f(constants);
  std::stringstream after;
  after << f.rdbuf();
  EXPECT_EQ(after.str(), before);
  std::remove(constants.c_str());
}

TEST(InvertCommand, ExtremeInputsAreExit2NamingTheFieldAndRange) {
  struct Bad {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<std::string> phi{"--solve-for", "friction-angle", "--bulk-density", "1400"};
  auto a = [&](std::vector<std::string> x) {
    std::vector<std::string> base{"--mass", "1", "--diameter", "0.1", "--gravity", "0.006",
                                  "--velocity", "0.1", "--depth", "0.0739", "--depth-sigma",
                                  "0.005"};
    for (std::size_t i = 0; i + 1 < x.size(); i += 2) {
      const auto it = std::find(base.begin(), base.end(), x[i]);
      if (it != base.end()) *(it + 1) = x[i + 1];
      else base.insert(base.end(), {x[i], x[i + 1]});
    }
    return with(base, phi);
  };
  const std::vector<Bad> cases{
      // The forward model's ranges (model/input_ranges.h), the ones predict accepts.
      {a({"--mass", "1e308"}), "--mass = 1e+308 is out of range: must lie in [1e-09, 1e+12] kg"},
      {a({"--diameter", "1e-320"}), "--diameter = 9.99989e-321 is out of range: must lie in [1e-06, 10000] m"},
      {a({"--diameter", "1e23", "--mass", "1"}),
       "--diameter = 1e+23 is out of range: must lie in [1e-06, 10000] m"},
      {a({"--diameter", "1000"}),
       "the projectile density m / (pi D^3 / 6) = 1.90986e-09 kg/m^3 from --mass and --diameter "
       "is out of range: must lie in [0.001, 1e+09] kg/m^3"},
      {a({"--gravity", "1e308"}), "--gravity = 1e+308 is out of range: must lie in [1e-09, 10000] m/s^2"},
      {a({"--velocity", "1e308"}), "--velocity = 1e+308 is out of range: must lie in [0, 10000] m/s"},
      {a({"--velocity", "1e4", "--gravity", "1e-9", "--diameter", "1e-6", "--mass", "1e-12"}),
       "--mass = 1e-12 is out of range: must lie in [1e-09, 1e+12] kg"},
      {a({"--mass-sigma", "2"}), "--mass-sigma = 2 is out of range: must lie in (0, 1] kg (at most --mass)"},
      {with(a({}), {"--alpha", "1e300"}), "--alpha = 1e+300 is out of range: must lie in [0.001, 10000]"},
      {{"--mass", "1", "--diameter", "0.1", "--gravity", "0.006", "--velocity", "0.1", "--depth",
        "0.07", "--depth-sigma", "0.005", "--solve-for", "friction-angle", "--bulk-density", "0.5"},
       "--bulk-density = 0.5 is out of range: must lie in [1, 30000] kg/m^3"},
      {{"--mass", "1", "--diameter", "0.1", "--gravity", "0.006", "--velocity", "0.1", "--depth",
        "0.07", "--depth-sigma", "0.005", "--solve-for", "bulk-density", "--friction-angle", "30",
        "--bulk-density-range", "1e-300:1e308"},
       "--bulk-density-range = 1e-300:1e308 is out of range: must be LO:HI with 1 <= LO < HI <= 30000 (kg/m^3)"},
  };
  for (const auto& b : cases) {
    const Outcome r = invert(b.args);
    EXPECT_EQ(r.rc, 2) << b.message;
    EXPECT_EQ(r.out, "");
    EXPECT_NE(r.err.find(b.message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

TEST(InvertCommand, TheEdgesOfTheAcceptedRangesGiveAnswersWithoutNaN) {
  // The forward model's edges (model/input_ranges.h): what predict accepts, invert accepts.
  const std::vector<std::vector<std::string>> edges{
      {"--gravity", "1e-9"}, {"--gravity", "1e4"}, {"--velocity", "0"}, {"--velocity", "1e4"},
      {"--froude", "1e12"},
      {"--alpha", "0.001"}, {"--alpha", "1e4"}, {"--eta", "1e4"}, {"--z1-ratio", "100"},
      {"--projectile-density", "0.001"}, {"--projectile-density", "1e9"}};
  for (const auto& e : edges) {
    for (const char* solve : {"friction-angle", "both"}) {
      std::vector<std::string> args{"--mass", "1", "--diameter", "0.1", "--gravity", "0.006",
                                    "--velocity", "0.1", "--depth", "0.0739", "--depth-sigma",
                                    "0.005", "--solve-for", solve, "--format", "json"};
      if (std::string(solve) == "friction-angle")
        args.insert(args.end(), {"--bulk-density", "1400"});
      const auto it = std::find(args.begin(), args.end(),
                                e[0] == "--froude" ? std::string("--velocity") : e[0]);
      if (it != args.end()) {
        *it = e[0];
        *(it + 1) = e[1];
      } else {
        args.insert(args.end(), e.begin(), e.end());
      }
      const Outcome r = invert(args);
      // An edge may have no posterior (exit 2, named), never an internal error or a NaN.
      EXPECT_TRUE(r.rc == 0 || r.rc == 2) << e[0] << " " << e[1] << ": " << r.err;
      if (r.rc == 0) {
        EXPECT_NO_THROW(nlohmann::json::parse(r.out)) << e[0] << " " << e[1];
        EXPECT_EQ(r.out.find("nan"), std::string::npos) << e[0] << " " << e[1];
      } else {
        EXPECT_EQ(r.err.find("internal"), std::string::npos) << r.err;
      }
    }
  }
}

TEST(InvertCommand, BatchBothWithAnExtremeMassIsARowErrorNotAnInternalError) {
  // Formerly "internal error" (exit 1): a NaN reached Boost.
  const std::string path = temp_path("extreme.csv");
  write_text(path, "mass,diameter,velocity,depth,depth_sigma,duration,duration_sigma\n"
                   "1e308,0.1,0.1,0.0739,0.003,2.31,0.05\n"
                   "1,0.1,0.1,0.0739,0.003,2.31,0.05\n");
  const std::vector<std::string> args{"--batch", path, "--gravity", "0.006", "--solve-for", "both"};
  const Outcome r = invert(args);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find(path + " line 2: mass = 1e+308 is out of range: must lie in [1e-09, 1e+12] kg"),
            std::string::npos) << r.err;
  const Outcome k = invert(with(args, {"--keep-going", "--format", "json"}));
  ASSERT_EQ(k.rc, 0) << k.err;
  const auto j = nlohmann::json::parse(k.out);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_TRUE(j[0].contains("error"));
  EXPECT_TRUE(j[1].contains("friction_angle_median"));
  std::remove(path.c_str());
}

TEST(InvertCommand, ALowDensityRowWithSpeedAndDurationIsBoundedAndFlagged) {
  // Formerly past 20 s: with the data far out of the model's reach, each likelihood call's
  // adaptive mode search ran thousands of backtracking steps. Now each search has a budget and
  // the posterior says where it was hit.
  const Outcome r = invert({"--mass", "1", "--diameter", "0.1", "--gravity", "0.006", "--velocity",
                            "0.1", "--velocity-sigma", "0.005", "--depth", "0.074", "--depth-sigma",
                            "0.005", "--duration", "2.3", "--duration-sigma", "0.05",
                            "--solve-for", "friction-angle", "--bulk-density", "10", "--format",
                            "json"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto flags = j["flags"].get<std::vector<std::string>>();
  EXPECT_NE(std::find(flags.begin(), flags.end(), "nuisance_search_capped"), flags.end()) << r.out;
  EXPECT_NE(std::find(flags.begin(), flags.end(), "observation_outside_model_range"), flags.end());
}

TEST(InvertCommand, AGridBeyondItsWorkBudgetIsRefusedUpFront) {
  // Formerly minutes: three nuisances of 24 points each (13,824 nodes per likelihood call,
  // ~6,000 calls). Now refused before any work, pointing at the sampler.
  const Outcome r = invert({"--mass", "1", "--diameter", "0.1", "--gravity", "0.006",
                            "--velocity", "0.1", "--depth", "0.074", "--depth-sigma", "0.005",
                            "--duration", "2.3", "--duration-sigma", "0.05", "--solve-for",
                            "friction-angle", "--bulk-density", "10", "--velocity-sigma", "0.005",
                            "--gravity-sigma", "0.001", "--mass-sigma", "0.1"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--method grid: the grid would need about"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("beyond its budget of 8e+06: use --method mcmc"), std::string::npos)
      << r.err;
}

TEST(InvertCommand, InvalidUtf8InALabelStillGivesValidJson) {
  // Formerly "internal error: [json.exception.type_error.316]".
  const std::string path = temp_path("utf8.csv");
  write_text(path, "label,mass,diameter,velocity,depth,depth_sigma\n"
                   "caf\xe9 \xff,1,0.1,0.1,0.0739,0.005\n");
  const Outcome r = invert(with({"--batch", path, "--format", "json"}, kPhiKnownRho));
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j[0]["label"], "caf\xef\xbf\xbd \xef\xbf\xbd");   // each bad byte as U+FFFD
  // The site name of a site file, and an error message quoting a bad cell, likewise.
  write_text(path, "site,mass,diameter,velocity,depth,depth_sigma\n"
                   "\xc3\x28,1,0.1,0.1,0.0739,\xfe\n");
  const Outcome s = invert(with({"--batch", path, "--format", "json", "--keep-going"}, kPhiKnownRho));
  ASSERT_EQ(s.rc, 0) << s.err;
  EXPECT_NO_THROW(nlohmann::json::parse(s.out)) << s.out;
  std::remove(path.c_str());
}

TEST(InvertCommand, McmcCountsAreIntegersAndItsMessagesNameTheParameter) {
  const Outcome r = invert(with(kBase, {"--velocity-sigma", "0.005", "--solve-for",
                                        "friction-angle", "--bulk-density", "1400",
                                        "--friction-angle-range", "10:21", "--method", "mcmc",
                                        "--steps", "400", "--max-steps", "400", "--format",
                                        "json"}));
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["walkers"].is_number_integer()) << j["walkers"];
  EXPECT_EQ(j["walkers"], 32);
  EXPECT_TRUE(j["steps"].is_number_integer());
  EXPECT_TRUE(j["burn_in_steps"].is_number_integer());
  EXPECT_EQ(j["nuisance"], "sampled jointly: velocity");
  ASSERT_FALSE(j["messages"].empty()) << r.out;
  for (const auto& m : j["messages"])
    EXPECT_NE(m.get<std::string>().find(": friction-angle: "), std::string::npos) << m;
}

TEST(InvertCommand, NuisanceTextHasOneWordingOnEveryPath) {
  // The single-impact grid and the site grid (gravity makes it a site problem) word their rules
  // alike: "gauss-hermite N points (name)", joined by " x ".
  const auto single = nlohmann::json::parse(
      invert(with(kBase, {"--velocity-sigma", "0.005", "--solve-for", "friction-angle",
                          "--bulk-density", "1400", "--format", "json"})).out);
  const auto site = nlohmann::json::parse(
      invert(with(kBase, {"--velocity-sigma", "0.005", "--gravity-sigma", "0.0003", "--solve-for",
                          "friction-angle", "--bulk-density", "1400", "--format", "json"})).out);
  const std::regex one("gauss-hermite [0-9]+ points \\(velocity\\)");
  const std::regex two("gauss-hermite [0-9]+ points \\(gravity\\) x gauss-hermite [0-9]+ "
                       "points \\(velocity\\)");
  EXPECT_TRUE(std::regex_match(single["nuisance"].get<std::string>(), one)) << single["nuisance"];
  EXPECT_TRUE(std::regex_match(site["nuisance"].get<std::string>(), two)) << site["nuisance"];
}

TEST(InvertCommand, NoProgressOnAStreamThatIsNotATerminalAndQuietIsAccepted) {
  const auto args = with(kBase, {"--solve-for", "both", "--duration", "2.31", "--duration-sigma",
                                 "0.05"});
  const Outcome r = invert(with(args, {"--format", "json"}));
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.err, "");   // the test's stream is not a terminal: nothing drawn on it
  const Outcome q = invert(with(args, {"--quiet", "--format", "json"}));
  ASSERT_EQ(q.rc, 0) << q.err;
  // --quiet silences progress only: the same result.
  EXPECT_EQ(nlohmann::json::parse(q.out)["friction_angle_median"],
            nlohmann::json::parse(r.out)["friction_angle_median"]);
}

}  // namespace
}  // namespace regolith::cli
